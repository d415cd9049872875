#pragma once
// Local controller for a synchro-drive base (v and omega independent): a dynamic window.
// Every control period it samples (v, omega) pairs reachable within the acceleration limits,
// rolls each forward as a constant arc over a short horizon, drops the ones that come closer to
// an obstacle than the robot's radius plus a margin, and scores the rest on heading to a carrot
// point on the path, distance to it, clearance, cost (personal space) and speed. A large heading
// error turns the robot on the spot first (a synchro-drive base can). When no moving pair is
// admissible it brakes and reports `blocked`. A plain library: no DDS.
#include <cstddef>
#include <vector>

#include "lineup/nav/costmap.hpp"

namespace lineup::nav {

struct ControllerConfig {
  double max_v_mps = 0.20;        // Xavier's safety limit
  double max_omega_radps = 0.8;
  double accel_mps2 = 0.3;        // as the base: the window is what the base can reach in a period
  double rot_accel_radps2 = 1.5;
  double period_s = 0.1;          // control period
  double horizon_s = 2.0;         // roll-out of each candidate
  double sim_step_s = 0.1;
  int v_samples = 7;
  int omega_samples = 15;
  double lookahead_m = 0.6;       // carrot distance along the path
  double safety_margin_m = 0.06;  // clearance kept beyond the robot's radius
  double rotate_in_place_rad = 0.9;  // heading error beyond which the robot turns on the spot
  double heading_gain = 1.5;      // omega = gain * heading error when turning on the spot
  double w_heading = 1.0, w_distance = 1.0, w_clearance = 0.3, w_speed = 0.4, w_cost = 0.5;
  void validate() const;  // throws std::invalid_argument naming the field
};

struct ControlOutput {
  double v_mps = 0.0;
  double omega_radps = 0.0;
  bool blocked = false;     // no admissible moving pair toward the path
  bool rotating = false;    // turning on the spot toward the path
  double clearance_m = 0.0; // of the chosen roll-out, beyond the robot's radius
};

class LocalController {
 public:
  explicit LocalController(ControllerConfig config);
  const ControllerConfig& config() const { return config_; }

  // Starts following a new path (progress back to its start).
  void set_path(std::vector<Vec2> path_W);
  const std::vector<Vec2>& path() const { return path_; }
  // Index of the path point nearest the robot, monotone along the path.
  std::size_t progress() const { return progress_; }
  // Remaining length along the path from the robot.
  double remaining_m(Vec2 robot_W) const;

  // One control step. v_now/omega_now: the velocities commanded last step (the window's
  // centre). max_v_mps/max_omega_radps: this goal's limits (<= the config's; 0 = config's).
  ControlOutput compute(const Costmap& costmap, const Pose2& X_WR, double v_now, double omega_now,
                        double max_v_mps = 0.0, double max_omega_radps = 0.0);

  // Turn on the spot toward a heading (final alignment at the goal), within the limits.
  ControlOutput rotate_to(double heading_rad, const Pose2& X_WR, double omega_now, double max_omega_radps = 0.0) const;
  // Brake: the slowest velocities reachable in one period.
  ControlOutput brake(double v_now, double omega_now) const;

 private:
  Vec2 carrot(Vec2 robot_W);

  ControllerConfig config_;
  std::vector<Vec2> path_;
  std::size_t progress_ = 0;
};

}  // namespace lineup::nav
