#pragma once
// A run's trace: the robot (true pose, odometry, velocities, bump panels, place in line, cup) and
// every person (pose, role, line index) at sampled times. Written as CSV (shortest exact decimal
// form of every double, so equal files mean bit-identical traces) and as a top-down PNG like the
// paper's Figures 8 and 16: map, counter, 1 m grid, people as chest ellipses with orientation
// arrows coloured by role, the robot's path and the robot as a circle.

#include <array>
#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "lineup/sim/map.hpp"
#include "lineup/sim/robot.hpp"
#include "lineup/sim/types.hpp"

namespace lineup::sim {

class World;

struct TraceSample {
  std::int64_t time_ns = 0;
  Pose2 robot_pose;
  Odometry odometry;
  double v_mps = 0.0;
  double omega_rad_s = 0.0;
  std::uint32_t bump_bits = 0;
  int robot_line_index = -1;
  bool cup_in_holder = false;
  std::vector<Person> people;
};

struct Trace {
  std::string scenario;
  double robot_radius_m = 0.31;
  std::vector<TraceSample> samples;

  void record(const World& world);
};

// Header: t_s,entity,id,x_m,y_m,theta_rad,role,line_index,v_mps,omega_rad_s,bump_bits,
//         odom_x_m,odom_y_m,odom_theta_rad,cup_in_holder,height_m
// One row for the robot (entity "robot", id 0) and one per person per sample.
std::string trace_csv(const Trace& trace);
void write_trace_csv(const Trace& trace, const std::filesystem::path& path);

struct TracePngOptions {
  double pixels_per_m = 60.0;
  // World region to draw, [x0, y0, x1, y1]; default: everything in the trace plus 1.5 m, within
  // the map.
  std::optional<std::array<double, 4>> region_m;
  bool draw_odometry = true;  // the odometry path (mapped to the world through the start pose)
  bool draw_start = true;     // people as they stood at the first sample, faint
  // Which sample's people to draw in colour; default: the first with the robot in line, else the
  // last sample.
  std::optional<std::size_t> snapshot_index;
};

// A title and legend band sits above the map. Throws std::runtime_error if the image cannot be
// written. Returns {width, height} of the image in pixels.
std::pair<int, int> write_trace_png(const Trace& trace, const OccupancyMap& map, const Places& places,
                                    const std::filesystem::path& path, const TracePngOptions& options = {});

}  // namespace lineup::sim
