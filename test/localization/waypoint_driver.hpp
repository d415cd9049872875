#pragma once
// A test-side driver for the localisation tests and benchmark: follows waypoints on the robot's
// TRUE pose (ground truth, allowed for tests and evaluation only), turning in place when the
// heading is off, as a synchro-drive can. Not the robot's navigation.
#include <algorithm>
#include <cmath>
#include <cstddef>
#include <utility>
#include <vector>

#include "lineup/geom/geometry.hpp"

namespace lineup::test {

// Lab -> lab door -> corridor -> foyer entrance -> across the foyer to the line's approach.
inline std::vector<geom::Vec2> lab_corridor_foyer_route() {
  return {{7.0, 10.5}, {9.6, 10.0}, {13.0, 10.0}, {16.6, 10.0}, {19.5, 11.0}, {22.0, 12.5}, {23.5, 12.0}};
}

class WaypointDriver {
 public:
  explicit WaypointDriver(std::vector<geom::Vec2> route, double speed_mps = 0.2, double max_omega_radps = 0.8)
      : route_(std::move(route)), speed_mps_(speed_mps), max_omega_radps_(max_omega_radps) {}

  // Velocity command (v_mps, omega_radps) toward the next waypoint; (0, 0) when done.
  std::pair<double, double> command(const geom::Pose2& X_WB) {
    while (next_ < route_.size() && geom::norm(route_[next_] - geom::position(X_WB)) < 0.25) ++next_;
    if (done()) return {0.0, 0.0};
    const double err = geom::wrap_angle(geom::heading_to(geom::position(X_WB), route_[next_]) - X_WB.theta_rad);
    const double omega = std::clamp(2.0 * err, -max_omega_radps_, max_omega_radps_);
    const double v = std::abs(err) < 0.35 ? speed_mps_ * std::cos(err) : 0.0;
    return {v, omega};
  }
  bool done() const { return next_ >= route_.size(); }
  std::size_t next() const { return next_; }

 private:
  std::vector<geom::Vec2> route_;
  double speed_mps_;
  double max_omega_radps_;
  std::size_t next_ = 0;
};

}  // namespace lineup::test
