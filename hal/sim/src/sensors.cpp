#include "lineup/sim/sensors.hpp"

#include <cmath>
#include <limits>
#include <numbers>

#include "lineup/sim/body.hpp"

namespace lineup::sim {

namespace {
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
}

Obstacles obstacles_at_height(const std::vector<Person>& people, double z_m) {
  Obstacles o;
  for (const Person& p : people) {
    const Footprint f = footprint_at_height(p, z_m);
    o.circles.insert(o.circles.end(), f.circles.begin(), f.circles.end());
    if (f.ellipse) o.ellipses.push_back(*f.ellipse);
  }
  return o;
}

std::optional<RayHit> cast(const OccupancyMap& map, const Obstacles& obstacles, Vec2 origin, double direction_rad,
                           double max_range_m) {
  std::optional<RayHit> best = cast_ray(map, origin, direction_rad, max_range_m);
  double limit = best ? best->range_m : max_range_m;
  for (const Circle& c : obstacles.circles) {
    if (auto h = intersect(origin, direction_rad, limit, c)) {
      best = h;
      limit = h->range_m;
    }
  }
  for (const Ellipse& e : obstacles.ellipses) {
    if (auto h = intersect(origin, direction_rad, limit, e)) {
      best = h;
      limit = h->range_m;
    }
  }
  return best;
}

std::vector<Pose2> sonar_geometry(const SonarParams& p) {
  std::vector<Pose2> g;
  for (int i = 0; i < p.count; ++i) {
    const double a = 2.0 * std::numbers::pi * i / p.count;
    g.push_back({p.ring_radius_m * std::cos(a), p.ring_radius_m * std::sin(a), wrap_angle(a)});
  }
  return g;
}

RangeScan sense_sonar(const SonarParams& p, const Pose2& robot_W, const OccupancyMap& map, const Obstacles& obstacles,
                      Rng& rng) {
  RangeScan scan;
  scan.ranges_m.reserve(static_cast<std::size_t>(p.count));
  const double cos_grazing = std::cos(p.grazing_angle_rad);
  for (const Pose2& X_RS : sonar_geometry(p)) {
    const Pose2 X_WS = compose(robot_W, X_RS);
    double nearest = std::numeric_limits<double>::infinity();
    for (int k = 0; k < p.rays_per_beam; ++k) {
      const double off = p.rays_per_beam == 1 ? 0.0 : p.beam_width_rad * (static_cast<double>(k) / (p.rays_per_beam - 1) - 0.5);
      const double dir = X_WS.theta_rad + off;
      const auto hit = cast(map, obstacles, position(X_WS), dir, p.max_range_m);
      if (!hit) continue;
      const double cos_incidence = -dot(unit(dir), hit->normal);
      if (cos_incidence < cos_grazing) continue;  // grazing: the echo goes elsewhere
      nearest = std::min(nearest, hit->range_m);
    }
    double r = kNaN;
    const bool missed = rng.bernoulli(p.miss_probability);
    if (std::isfinite(nearest) && !missed) {
      r = rng.normal(nearest, p.noise_sigma_m + p.noise_fraction * nearest);
      if (r < p.min_range_m || r > p.max_range_m) r = kNaN;
    }
    scan.ranges_m.push_back(r);
  }
  return scan;
}

double laser_ray_bearing_rad(const LaserParams& p, int i) {
  if (p.rays <= 1) return 0.0;
  return -0.5 * p.fov_rad + p.fov_rad * i / (p.rays - 1);
}

RangeScan sense_laser(const LaserParams& p, const Pose2& robot_W, const OccupancyMap& map, const Obstacles& obstacles,
                      Rng& rng) {
  RangeScan scan;
  scan.ranges_m.reserve(static_cast<std::size_t>(p.rays));
  const Vec2 origin = to_world(robot_W, p.mount_R);
  for (int i = 0; i < p.rays; ++i) {
    const auto hit = cast(map, obstacles, origin, robot_W.theta_rad + laser_ray_bearing_rad(p, i), p.max_range_m);
    double r = kNaN;
    const bool missed = rng.bernoulli(p.miss_probability);
    if (hit && !missed) {
      r = rng.normal(hit->range_m, p.noise_sigma_m);
      if (r < p.min_range_m || r > p.max_range_m) r = kNaN;
    }
    scan.ranges_m.push_back(r);
  }
  return scan;
}

}  // namespace lineup::sim
