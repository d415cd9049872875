#pragma once
// Synthetic worlds for the localisation tests: a corridor map built in code and range sensors
// cast on it with lineup::map::cast_ray (an ideal, independent model: the nearest echo of a few
// rays across each sonar cone, Gaussian noise, no echo beyond the maximum range).
#include <cmath>
#include <limits>
#include <numbers>
#include <random>

#include "lineup/geom/geometry.hpp"
#include "lineup/localizer/mcl.hpp"
#include "lineup/map/occupancy_map.hpp"

namespace lineup::test {

// 14 m x 6 m. A corridor 2 m wide along x (x 0.5..9, y 0.5..2.5) with an alcove on its north
// side (x 4..5, y 2.5..3.5), opening into a room at its east end (x 9..13, y 0.5..5.5).
inline map::OccupancyMap corridor_map() {
  map::OccupancyMap m;
  m.name = "corridor";
  m.resolution_m = 0.05;
  m.width = 280;
  m.height = 120;
  m.occupancy.assign(static_cast<std::size_t>(m.width) * m.height, map::kOccupied);
  auto fill_free = [&](double x0, double y0, double x1, double y1) {
    for (int r = 0; r < m.height; ++r) {
      for (int c = 0; c < m.width; ++c) {
        const auto p = map::cell_centre(m, {c, r});
        if (p.x_m > x0 && p.x_m < x1 && p.y_m > y0 && p.y_m < y1) {
          m.occupancy[static_cast<std::size_t>(r) * m.width + c] = map::kFree;
        }
      }
    }
  };
  fill_free(0.5, 0.5, 9.0, 2.5);
  fill_free(4.0, 2.5, 5.0, 3.5);
  fill_free(9.0, 0.5, 13.0, 5.5);
  return m;
}

class SyntheticSensors {
 public:
  explicit SyntheticSensors(const map::OccupancyMap& map, std::uint64_t seed = 3) : map_(map), rng_(seed) {}

  localizer::RangeScan sonar(const geom::Pose2& X_MB) {
    localizer::RangeScan s;
    s.beam_width_rad = 25.0 * std::numbers::pi / 180.0;
    s.range_min_m = 0.15;
    s.range_max_m = 6.5;
    std::normal_distribution<double> noise(0.0, 1.0);
    for (int i = 0; i < 24; ++i) {
      const double bearing = i * 2.0 * std::numbers::pi / 24.0;
      const geom::Vec2 o_B = 0.31 * geom::unit(bearing);
      const geom::Vec2 o_M = geom::to_world(X_MB, o_B);
      double best = std::numeric_limits<double>::infinity();
      for (int k = -3; k <= 3; ++k) {
        const double a = X_MB.theta_rad + bearing + k * s.beam_width_rad / 6.0;
        if (const auto hit = map::cast_ray(map_, o_M, a, s.range_max_m)) best = std::min(best, hit->range_m);
      }
      if (std::isfinite(best)) best += (0.01 + 0.01 * best) * noise(rng_);
      s.beams.push_back({o_B, bearing, best});
    }
    return s;
  }

  localizer::RangeScan laser(const geom::Pose2& X_MB) {
    localizer::RangeScan s;
    s.range_min_m = 0.1;
    s.range_max_m = 4.0;
    std::normal_distribution<double> noise(0.0, 0.005);
    const geom::Vec2 o_B{0.28, 0.0};
    const geom::Vec2 o_M = geom::to_world(X_MB, o_B);
    const double fov = 30.0 * std::numbers::pi / 180.0;
    for (int i = 0; i < 64; ++i) {
      const double bearing = -0.5 * fov + i * fov / 63.0;
      double r = std::numeric_limits<double>::infinity();
      if (const auto hit = map::cast_ray(map_, o_M, X_MB.theta_rad + bearing, s.range_max_m)) {
        r = hit->range_m + noise(rng_);
      }
      s.beams.push_back({o_B, bearing, r});
    }
    return s;
  }

 private:
  const map::OccupancyMap& map_;
  std::mt19937_64 rng_;
};

}  // namespace lineup::test
