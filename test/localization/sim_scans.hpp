#pragma once
// The simulator's range readings (lineup::sim, in process) as the localisation library's scans,
// the way the localizer component converts base/sonar and base/laser: +inf or NaN from the
// simulator is "no echo" (+inf). For tests and benchmarks that step sim::World directly. And
// the start pose a filter is told when it starts off the truth.
#include <cmath>
#include <cstdint>
#include <limits>
#include <numbers>
#include <random>

#include "lineup/geom/geometry.hpp"
#include "lineup/localizer/mcl.hpp"
#include "lineup/sim/sensors.hpp"

namespace lineup::test {

inline localizer::RangeScan sonar_scan(const sim::SonarParams& p, const sim::RangeScan& r) {
  localizer::RangeScan s;
  s.beam_width_rad = p.beam_width_rad;
  s.range_min_m = p.min_range_m;
  s.range_max_m = p.max_range_m;
  const auto geometry = sim::sonar_geometry(p);
  for (std::size_t i = 0; i < r.ranges_m.size() && i < geometry.size(); ++i) {
    const double range = std::isnan(r.ranges_m[i]) ? std::numeric_limits<double>::infinity() : r.ranges_m[i];
    s.beams.push_back({geom::position(geometry[i]), geometry[i].theta_rad, range});
  }
  return s;
}

inline localizer::RangeScan laser_scan(const sim::LaserParams& p, const sim::RangeScan& r) {
  localizer::RangeScan s;
  s.range_min_m = p.min_range_m;
  s.range_max_m = p.max_range_m;
  for (std::size_t i = 0; i < r.ranges_m.size(); ++i) {
    const double range = std::isnan(r.ranges_m[i]) ? std::numeric_limits<double>::infinity() : r.ranges_m[i];
    s.beams.push_back({p.mount_R, sim::laser_ray_bearing_rad(p, static_cast<int>(i)), range});
  }
  return s;
}

// The truth moved offset_m in a direction and turned offset_rad to a side, both drawn from `seed`.
inline geom::Pose2 offset_start(const geom::Pose2& truth, double offset_m, double offset_rad, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> dir(-std::numbers::pi, std::numbers::pi);
  const double a = dir(rng);
  const double sign = dir(rng) > 0.0 ? 1.0 : -1.0;
  return {truth.x_m + offset_m * std::cos(a), truth.y_m + offset_m * std::sin(a),
          geom::wrap_angle(truth.theta_rad + sign * offset_rad)};
}

}  // namespace lineup::test
