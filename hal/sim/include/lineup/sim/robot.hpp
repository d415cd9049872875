#pragma once
// Xavier's base: an RWI B24 synchro-drive, 24" (0.61 m) across. Translation and rotation are
// commanded independently and reached under acceleration limits; wheel odometry drifts.
//
// Integration over a step dt: each velocity moves toward its (clamped) command by at most
// acceleration * dt; the pose advances along the arc of the step's mean velocities (exact for
// constant velocities and for straight or in-place ramps).
//
// Odometry: the odometry frame is the start pose (odometry starts at 0, 0, 0). Each step's true
// distance d and rotation a are reported as
//   d' = d (1 + e_d) + N(0, k_d^2 |d|),   a' = a (1 + e_a) + N(0, k_a^2 |a| + k_ad^2 |d|)
// with scale errors e_d ~ N(0, distance_scale_sigma), e_a ~ N(0, heading_scale_sigma) drawn once.
// All zero: odometry is exact.

#include <cstdint>
#include <vector>

#include "lineup/sim/geometry.hpp"
#include "lineup/sim/rng.hpp"
#include "lineup/sim/types.hpp"

namespace lineup::sim {

struct DriveLimits {
  double max_speed_mps = 0.20;                  // Xavier's safety limit in the paper
  double max_rotation_rad_s = 0.8;
  double acceleration_mps2 = 0.3;               // estimate
  double rotation_acceleration_rad_s2 = 1.5;    // estimate
};

struct OdometryNoise {
  double distance_scale_sigma = 0.0;            // fraction, systematic (drawn once)
  double distance_sigma_m_per_sqrt_m = 0.0;
  double heading_scale_sigma = 0.0;             // fraction, systematic (drawn once)
  double heading_sigma_rad_per_sqrt_rad = 0.0;
  double heading_drift_rad_per_sqrt_m = 0.0;    // heading error from translation

  // Defaults for scenarios (estimates for a synchro-drive on a smooth floor).
  static OdometryNoise typical() { return {0.005, 0.01, 0.005, 0.01, 0.005}; }
};

struct RobotParams {
  double radius_m = 0.31;  // B24: 24" diameter
  DriveLimits limits;
  OdometryNoise odometry;
  int bump_panels = 8;     // around the rim, panel 0 centred on the front, counter-clockwise
};

struct Odometry {
  Pose2 pose;               // in the odometry frame (the start pose)
  double v_mps = 0.0;       // measured over the last step
  double omega_rad_s = 0.0;
  double distance_m = 0.0;  // total measured path length
};

class SynchroDrive {
 public:
  SynchroDrive(const RobotParams& params, const Pose2& start_W, Rng odometry_rng);

  // Clamped to the limits; held until changed.
  void command(double v_mps, double omega_rad_s);

  struct Motion {
    Pose2 pose;  // world
    double v_mps = 0.0;
    double omega_rad_s = 0.0;
    double distance_m = 0.0;  // signed
    double rotation_rad = 0.0;
  };
  Motion propose(double dt_s) const;
  // Applies a proposed motion and integrates the odometry over dt_s.
  void commit(const Motion& m, double dt_s);
  // Contact: velocities drop to zero at once, the pose stays.
  void halt(double dt_s);

  const RobotParams& params() const { return params_; }
  const Pose2& pose() const { return pose_W_; }
  double v_mps() const { return v_mps_; }
  double omega_rad_s() const { return omega_rad_s_; }
  double commanded_v_mps() const { return cmd_v_mps_; }
  double commanded_omega_rad_s() const { return cmd_omega_rad_s_; }
  const Odometry& odometry() const { return odom_; }
  Circle footprint() const { return {position(pose_W_), params_.radius_m}; }

 private:
  RobotParams params_;
  Pose2 pose_W_;
  double v_mps_ = 0.0;
  double omega_rad_s_ = 0.0;
  double cmd_v_mps_ = 0.0;
  double cmd_omega_rad_s_ = 0.0;
  Rng rng_;
  double distance_scale_ = 0.0;
  double heading_scale_ = 0.0;
  Odometry odom_;
};

// Pose after moving `distance_m` along an arc turning by `rotation_rad`.
Pose2 advance_arc(const Pose2& p, double distance_m, double rotation_rad);

// Bit i set when a contact point lies in panel i's sector (panel i centred on bearing
// i * 2 pi / n from the robot's front, counter-clockwise).
std::uint32_t bump_bits(const Pose2& robot_W, const std::vector<Vec2>& contacts_W, int panels);
int bump_panel_of(double bearing_rad, int panels);

}  // namespace lineup::sim
