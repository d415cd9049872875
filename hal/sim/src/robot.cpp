#include "lineup/sim/robot.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace lineup::sim {

Pose2 advance_arc(const Pose2& p, double distance_m, double rotation_rad) {
  // Chord of the arc: length d * sinc(a / 2), in the direction of the mean heading.
  const double half = 0.5 * rotation_rad;
  const double sinc = std::abs(half) < 1e-6 ? 1.0 - half * half / 6.0 : std::sin(half) / half;
  const double chord = distance_m * sinc;
  const double mid = p.theta_rad + half;
  return {p.x_m + chord * std::cos(mid), p.y_m + chord * std::sin(mid), wrap_angle(p.theta_rad + rotation_rad)};
}

SynchroDrive::SynchroDrive(const RobotParams& params, const Pose2& start_W, Rng odometry_rng)
    : params_(params), pose_W_(start_W), rng_(std::move(odometry_rng)) {
  distance_scale_ = rng_.normal(0.0, params_.odometry.distance_scale_sigma);
  heading_scale_ = rng_.normal(0.0, params_.odometry.heading_scale_sigma);
}

void SynchroDrive::command(double v_mps, double omega_rad_s) {
  const auto& l = params_.limits;
  cmd_v_mps_ = std::clamp(std::isfinite(v_mps) ? v_mps : 0.0, -l.max_speed_mps, l.max_speed_mps);
  cmd_omega_rad_s_ =
      std::clamp(std::isfinite(omega_rad_s) ? omega_rad_s : 0.0, -l.max_rotation_rad_s, l.max_rotation_rad_s);
}

SynchroDrive::Motion SynchroDrive::propose(double dt_s) const {
  const auto& l = params_.limits;
  Motion m;
  const double dv = l.acceleration_mps2 * dt_s;
  const double dw = l.rotation_acceleration_rad_s2 * dt_s;
  m.v_mps = v_mps_ + std::clamp(cmd_v_mps_ - v_mps_, -dv, dv);
  m.omega_rad_s = omega_rad_s_ + std::clamp(cmd_omega_rad_s_ - omega_rad_s_, -dw, dw);
  m.distance_m = 0.5 * (v_mps_ + m.v_mps) * dt_s;
  m.rotation_rad = 0.5 * (omega_rad_s_ + m.omega_rad_s) * dt_s;
  m.pose = advance_arc(pose_W_, m.distance_m, m.rotation_rad);
  return m;
}

void SynchroDrive::commit(const Motion& m, double dt_s) {
  pose_W_ = m.pose;
  v_mps_ = m.v_mps;
  omega_rad_s_ = m.omega_rad_s;
  const auto& n = params_.odometry;
  double d = m.distance_m;
  double a = m.rotation_rad;
  if (d != 0.0) d = d * (1.0 + distance_scale_) + rng_.normal(0.0, n.distance_sigma_m_per_sqrt_m * std::sqrt(std::abs(d)));
  if (m.distance_m != 0.0 || a != 0.0) {
    const double var = n.heading_sigma_rad_per_sqrt_rad * n.heading_sigma_rad_per_sqrt_rad * std::abs(a) +
                       n.heading_drift_rad_per_sqrt_m * n.heading_drift_rad_per_sqrt_m * std::abs(m.distance_m);
    a = a * (1.0 + heading_scale_) + rng_.normal(0.0, std::sqrt(var));
  }
  odom_.pose = advance_arc(odom_.pose, d, a);
  odom_.v_mps = dt_s > 0.0 ? d / dt_s : 0.0;
  odom_.omega_rad_s = dt_s > 0.0 ? a / dt_s : 0.0;
  odom_.distance_m += std::abs(d);
}

void SynchroDrive::halt(double /*dt_s*/) {
  v_mps_ = 0.0;
  omega_rad_s_ = 0.0;
  odom_.v_mps = 0.0;
  odom_.omega_rad_s = 0.0;
}

int bump_panel_of(double bearing_rad, int panels) {
  const double sector = 2.0 * std::numbers::pi / panels;
  const double a = wrap_angle(bearing_rad + 0.5 * sector);  // [-pi, pi) shifted so panel 0 starts at 0
  double x = a < 0.0 ? a + 2.0 * std::numbers::pi : a;
  int i = static_cast<int>(std::floor(x / sector));
  if (i >= panels) i = panels - 1;
  return (i + panels) % panels;
}

std::uint32_t bump_bits(const Pose2& robot_W, const std::vector<Vec2>& contacts_W, int panels) {
  std::uint32_t bits = 0;
  for (const Vec2& c : contacts_W) {
    const double bearing = heading_to(position(robot_W), c) - robot_W.theta_rad;
    bits |= 1U << bump_panel_of(bearing, panels);
  }
  return bits;
}

}  // namespace lineup::sim
