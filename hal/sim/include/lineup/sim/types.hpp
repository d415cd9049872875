#pragma once
// Shared vocabulary of the simulator: poses, bodies, people, the occupancy map.
// Plain data, SI units, world frame: x, y on the floor, z up, angles counter-clockwise.
// No DDS, no OpenCV here: the world model, the sensor models and the renderer all use these.

#include <cstdint>
#include <string>
#include <vector>

#include <lineup/geom/types.hpp>
#include <lineup/map/occupancy_map.hpp>

namespace lineup::sim {

// The planar vocabulary and the floor plan live in lineup_map (hal/map), shared with navigation.
using geom::Pose2;
using geom::Vec2;
using map::OccupancyMap;

// The shape of a standing person, as the stereo camera sees it. The body is modelled as parts
// (legs, torso, arms, neck, head, optional hat) placed relative to the person's pose: the pose
// is the centre of the chest ellipse projected on the floor, theta the direction the chest faces.
struct BodyShape {
  double height_m = 1.70;            // floor to top of head (without hat)
  double shoulder_width_m = 0.44;    // chest ellipse, full width (major axis)
  double chest_depth_m = 0.24;       // chest ellipse, full depth (minor axis)
  double head_radius_m = 0.095;
  double head_forward_m = 0.03;      // head centre ahead of the chest centre (front/back cue)
  double neck_radius_m = 0.055;
  double neck_length_m = 0.10;
  double leg_radius_m = 0.07;
  double leg_separation_m = 0.20;    // centre to centre
  double arm_radius_m = 0.045;
  bool hat = false;
  double hat_height_m = 0.0;
  double hat_radius_m = 0.0;
  std::uint32_t texture_seed = 0;    // clothing texture (the renderer needs texture for stereo)
};

enum class Role : std::uint8_t {
  kInLine,     // standing in the line at the counter
  kBystander,  // standing near the line, not in it
  kAttendant,  // behind the counter, serves the head of the line
  kWalking,    // arriving, leaving, or moving up
};

struct Person {
  std::uint32_t id = 0;
  Pose2 pose;
  BodyShape body;
  Role role = Role::kInLine;
  int line_index = -1;  // 0 = being served / at the point of service; -1 when not in line
};

}  // namespace lineup::sim
