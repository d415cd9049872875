#pragma once
// 2-D range sensor models against the map and the people (people as their cross-sections at the
// sensor's height, see body.hpp). Ranges are from the sensor; NaN means no echo / no return.
//
// Sonar ring: `count` transducers on the rim, transducer i at bearing i * 360/count degrees from
// the front (counter-clockwise), pointing outward. A beam is `rays_per_beam` rays spread evenly
// over `beam_width`; the reading is the nearest ray that returns an echo. A ray whose incidence
// angle (between the ray and the surface normal) exceeds `grazing_angle` returns no echo (specular
// reflection away from the transducer). The whole beam misses with `miss_probability`. Then
// Gaussian noise with sigma = noise_sigma_m + noise_fraction * range; readings outside
// [min_range, max_range] are NaN (closer than min_range is lost in the transducer's ring-down).
//
// Laser stripe: `rays` rays evenly over `fov` about the robot's front, from the mount point, at
// leg height; NaN outside [min_range, max_range] or with miss_probability; Gaussian noise.

#include <cstdint>
#include <vector>

#include "lineup/sim/geometry.hpp"
#include "lineup/sim/map.hpp"
#include "lineup/sim/rng.hpp"
#include "lineup/sim/types.hpp"

namespace lineup::sim {

struct SonarParams {
  int count = 24;
  double ring_radius_m = 0.31;
  double height_m = 0.60;
  double beam_width_rad = 25.0 * 3.14159265358979323846 / 180.0;
  int rays_per_beam = 7;
  double min_range_m = 0.15;
  double max_range_m = 6.5;
  double miss_probability = 0.02;
  double grazing_angle_rad = 70.0 * 3.14159265358979323846 / 180.0;
  double noise_sigma_m = 0.01;
  double noise_fraction = 0.01;
};

struct LaserParams {
  int rays = 64;
  double fov_rad = 30.0 * 3.14159265358979323846 / 180.0;
  double height_m = 0.30;
  Vec2 mount_R{0.28, 0.0};  // in the robot frame
  double min_range_m = 0.10;
  double max_range_m = 4.0;
  double miss_probability = 0.0;
  double noise_sigma_m = 0.005;
};

// Obstacles at one height, besides the map.
struct Obstacles {
  std::vector<Circle> circles;
  std::vector<Ellipse> ellipses;
};
Obstacles obstacles_at_height(const std::vector<Person>& people, double z_m);

// Nearest hit along one ray over the map and the obstacles.
std::optional<RayHit> cast(const OccupancyMap& map, const Obstacles& obstacles, Vec2 origin, double direction_rad,
                           double max_range_m);

struct RangeScan {
  std::int64_t stamp_ns = 0;
  std::vector<double> ranges_m;  // NaN: no echo
};

// Transducer poses in the robot frame.
std::vector<Pose2> sonar_geometry(const SonarParams& p);
RangeScan sense_sonar(const SonarParams& p, const Pose2& robot_W, const OccupancyMap& map, const Obstacles& obstacles,
                      Rng& rng);

// Ray i at bearing -fov/2 + i * fov / (rays - 1) from the robot's front (right to left).
double laser_ray_bearing_rad(const LaserParams& p, int i);
RangeScan sense_laser(const LaserParams& p, const Pose2& robot_W, const OccupancyMap& map, const Obstacles& obstacles,
                      Rng& rng);

}  // namespace lineup::sim
