#pragma once
// A test-side synchro-drive base: follows velocity commands under the same speed and
// acceleration limits as the simulator's robot, integrating exact arcs. Not the simulator: a
// few lines so that the controller and the navigator core can be tested without DDS.
#include <lineup/geom/geometry.hpp>

#include <algorithm>
#include <cmath>

namespace lineup::nav::test {

struct KinematicBase {
  geom::Pose2 pose;
  double v_mps = 0.0, omega_radps = 0.0;
  double max_v_mps = 0.20, max_omega_radps = 0.8, accel_mps2 = 0.3, rot_accel_radps2 = 1.5;

  void step(double v_cmd, double omega_cmd, double dt_s) {
    v_cmd = std::clamp(v_cmd, -max_v_mps, max_v_mps);
    omega_cmd = std::clamp(omega_cmd, -max_omega_radps, max_omega_radps);
    v_mps += std::clamp(v_cmd - v_mps, -accel_mps2 * dt_s, accel_mps2 * dt_s);
    omega_radps += std::clamp(omega_cmd - omega_radps, -rot_accel_radps2 * dt_s, rot_accel_radps2 * dt_s);
    const double mid = pose.theta_rad + 0.5 * omega_radps * dt_s;
    pose.x_m += v_mps * dt_s * std::cos(mid);
    pose.y_m += v_mps * dt_s * std::sin(mid);
    pose.theta_rad = geom::wrap_angle(pose.theta_rad + omega_radps * dt_s);
  }
};

}  // namespace lineup::nav::test
