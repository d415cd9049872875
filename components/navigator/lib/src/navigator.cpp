#include "lineup/nav/navigator.hpp"

#include <chrono>
#include <cmath>
#include <cstdio>
#include <stdexcept>

namespace lineup::nav {

namespace {

std::string fmt_s(double s) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.1f", s);
  return buf;
}

}  // namespace

const char* to_string(GoalState s) {
  switch (s) {
    case GoalState::kNone: return "none";
    case GoalState::kAccepted: return "accepted";
    case GoalState::kActive: return "active";
    case GoalState::kSucceeded: return "succeeded";
    case GoalState::kAborted: return "aborted";
    case GoalState::kRejected: return "rejected";
    case GoalState::kCancelled: return "cancelled";
  }
  return "?";
}

void NavigatorConfig::validate() const {
  costmap.validate();
  planner.validate();
  controller.validate();
  auto need = [](bool ok, const char* field, const char* what) {
    if (!ok) throw std::invalid_argument(std::string("navigator: ") + field + " " + what);
  };
  need(xy_tolerance_m > 0.0 && xy_tolerance_m < 5.0, "xy_tolerance_m", "must be in (0, 5) m");
  need(yaw_tolerance_rad > 0.0 && yaw_tolerance_rad <= 3.15, "yaw_tolerance_rad", "must be in (0, pi] rad");
  need(replan_period_s > 0.0, "replan_period_s", "must be > 0 s");
  need(blocked_replan_s > 0.0, "blocked_replan_s", "must be > 0 s");
  need(blocked_timeout_s > blocked_replan_s, "blocked_timeout_s", "must be > blocked_replan_s");
  need(time_factor >= 1.0, "time_factor", "must be >= 1");
  need(time_slack_s >= 0.0, "time_slack_s", "must be >= 0 s");
  need(pose_timeout_s > 0.0, "pose_timeout_s", "must be > 0 s");
}

Navigator::Navigator(const OccupancyMap& map, NavigatorConfig config)
    : config_((config.validate(), config)), costmap_(map, config.costmap), controller_(config.controller) {}

void Navigator::finish(GoalState s, std::string reason) {
  status_.state = s;
  status_.reason = std::move(reason);
  status_.eta_s = -1.0;
  if (s == GoalState::kSucceeded) status_.distance_remaining_m = 0.0;
  blocked_since_s_.reset();
  aligning_ = false;
}

bool Navigator::replan(const Pose2& X_WR, double t_s) {
  costmap_.prune(geom::position(X_WR), t_s);
  costmap_.update(true);
  const auto t0 = std::chrono::steady_clock::now();
  PlanResult r = plan_path(costmap_, geom::position(X_WR), geom::position(goal_.target_W), config_.planner);
  last_plan_wall_s_ = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  last_plan_s_ = t_s;
  ++replans_;
  if (!r.plan) return false;
  controller_.set_path(std::move(r.plan->path_W));
  return true;
}

Status Navigator::go(const Goal& goal, const Pose2& X_WR, double t_s) {
  if (active()) {
    const std::uint32_t old = status_.goal_id;
    finish(GoalState::kAborted, "preempted by goal " + std::to_string(goal.id));
    (void)old;
  }
  goal_ = goal;
  status_ = Status{};
  status_.goal_id = goal.id;
  last_ = {};
  blocked_since_s_.reset();
  replanned_while_blocked_ = false;
  aligning_ = false;
  const double v_max = goal.max_v_mps > 0.0 ? std::min(goal.max_v_mps, config_.controller.max_v_mps)
                                           : config_.controller.max_v_mps;
  if (!std::isfinite(goal.target_W.x_m) || !std::isfinite(goal.target_W.y_m) ||
      !std::isfinite(goal.target_W.theta_rad)) {
    status_.state = GoalState::kRejected;
    status_.reason = "goal has a non-finite coordinate";
    return status_;
  }
  // What the floor plan says first: outside the map, in a wall, unreachable are refusals.
  costmap_.prune(geom::position(X_WR), t_s);
  costmap_.update(false);
  const auto t0 = std::chrono::steady_clock::now();
  PlanResult r = plan_path(costmap_, geom::position(X_WR), geom::position(goal.target_W), config_.planner);
  last_plan_wall_s_ = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  if (!r.plan) {
    status_.state = GoalState::kRejected;
    status_.reason = r.reason;
    return status_;
  }
  double length = r.plan->length_m;
  controller_.set_path(std::move(r.plan->path_W));
  // Then around what the sensors see now, if that finds a way (else the static path, and the
  // controller stops for what blocks it).
  if (costmap_.point_count() > 0 && replan(X_WR, t_s)) length = path_length(controller_.path());
  last_plan_s_ = t_s;
  goal_start_s_ = t_s;
  last_pose_s_ = t_s;
  deadline_s_ = t_s + config_.time_factor * length / v_max + config_.time_slack_s;
  status_.state = GoalState::kAccepted;
  status_.distance_remaining_m = length;
  status_.eta_s = length / (0.8 * v_max);
  return status_;
}

Status Navigator::cancel(std::uint32_t id) {
  if (active() && (id == 0 || id == status_.goal_id)) finish(GoalState::kCancelled, "cancelled");
  return status_;
}

Command Navigator::tick(const std::optional<Pose2>& X_WR, double t_s, bool bumped) {
  const ControllerConfig& cc = config_.controller;
  if (!active()) {
    last_ = {};
    return last_;
  }
  auto brake = [&] {
    const auto b = controller_.brake(last_.v_mps, last_.omega_radps);
    last_ = {b.v_mps, b.omega_radps};
    return last_;
  };
  if (bumped) {
    finish(GoalState::kAborted, "bumped: a bump panel is pressed");
    last_ = {};
    return last_;
  }
  if (!X_WR) {
    if (t_s - last_pose_s_ > config_.pose_timeout_s) return brake();
    return last_;
  }
  last_pose_s_ = t_s;
  const Pose2& X = *X_WR;
  status_.state = GoalState::kActive;
  if (t_s > deadline_s_) {
    finish(GoalState::kAborted, "timed out after " + fmt_s(t_s - goal_start_s_) + " s");
    return brake();
  }
  const double v_max = goal_.max_v_mps > 0.0 ? std::min(goal_.max_v_mps, cc.max_v_mps) : cc.max_v_mps;
  const double xy_tol = goal_.xy_tolerance_m > 0.0 ? goal_.xy_tolerance_m : config_.xy_tolerance_m;
  const bool yaw_free = goal_.yaw_tolerance_rad < 0.0;
  const double yaw_tol = goal_.yaw_tolerance_rad > 0.0 ? goal_.yaw_tolerance_rad : config_.yaw_tolerance_rad;
  const Vec2 p = geom::position(X);
  const double to_goal = geom::norm(geom::position(goal_.target_W) - p);
  costmap_.prune(p, t_s);

  // At the goal position: turn to the goal heading, then stop.
  if (to_goal <= xy_tol || (aligning_ && to_goal <= 2.0 * xy_tol)) {
    aligning_ = true;
    status_.distance_remaining_m = to_goal;
    const double yaw_err = geom::wrap_angle(goal_.target_W.theta_rad - X.theta_rad);
    if (std::abs(last_.v_mps) > 1e-3) return brake();
    if (yaw_free || std::abs(yaw_err) <= yaw_tol) {
      finish(GoalState::kSucceeded, "");
      return brake();
    }
    const auto r = controller_.rotate_to(goal_.target_W.theta_rad, X, last_.omega_radps, goal_.max_omega_radps);
    last_ = {r.v_mps, r.omega_radps};
    status_.eta_s = std::abs(yaw_err) / cc.max_omega_radps;
    return last_;
  }
  aligning_ = false;

  if (t_s - last_plan_s_ >= config_.replan_period_s) replan(X, t_s);
  const ControlOutput out = controller_.compute(costmap_, X, last_.v_mps, last_.omega_radps, goal_.max_v_mps,
                                                goal_.max_omega_radps);
  if (out.blocked) {
    if (!blocked_since_s_) {
      blocked_since_s_ = t_s;
      replanned_while_blocked_ = false;
    }
    const double blocked_for = t_s - *blocked_since_s_;
    if (blocked_for >= config_.blocked_timeout_s) {
      finish(GoalState::kAborted, "blocked by an obstacle for " + fmt_s(blocked_for) + " s");
      return brake();
    }
    if (blocked_for >= config_.blocked_replan_s && !replanned_while_blocked_) {
      replan(X, t_s);
      replanned_while_blocked_ = true;
    }
    if (replanned_while_blocked_ && t_s - last_plan_s_ >= config_.blocked_replan_s) replanned_while_blocked_ = false;
  } else {
    blocked_since_s_.reset();
  }
  last_ = {out.v_mps, out.omega_radps};
  status_.distance_remaining_m = controller_.remaining_m(p);
  status_.eta_s = status_.distance_remaining_m / (0.8 * v_max);
  return last_;
}

}  // namespace lineup::nav
