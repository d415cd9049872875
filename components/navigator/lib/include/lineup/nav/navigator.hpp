#pragma once
// The navigator's core, a plain library (no DDS): goals in, velocity commands and status out.
// It owns the costmap, the global planner and the local controller and runs the goal's state
// machine:
//
//   go(goal) -> REJECTED (reason) | ACCEPTED -> ACTIVE (distance remaining, eta)
//            -> SUCCEEDED | ABORTED (reason) | CANCELLED;  a new go() preempts the current goal.
//
// A rejected goal leaves the robot standing (the component keeps sending zero velocity).
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "lineup/nav/controller.hpp"
#include "lineup/nav/costmap.hpp"
#include "lineup/nav/planner.hpp"

namespace lineup::nav {

enum class GoalState : std::uint8_t { kNone, kAccepted, kActive, kSucceeded, kAborted, kRejected, kCancelled };
const char* to_string(GoalState s);

struct NavigatorConfig {
  CostmapConfig costmap;
  PlannerConfig planner;
  ControllerConfig controller;
  double xy_tolerance_m = 0.15;     // default when the goal gives 0
  double yaw_tolerance_rad = 0.15;  // default when the goal gives 0 (< 0 in a goal: heading is free)
  double replan_period_s = 3.0;     // replan with what the sensors see this often while active
  double blocked_replan_s = 2.0;    // blocked this long: replan around what blocks the way
  double blocked_timeout_s = 30.0;  // blocked this long: give up (ABORTED, "blocked ...")
  double time_factor = 3.0;         // goal time limit = time_factor * length / max_v + time_slack_s
  double time_slack_s = 30.0;
  double pose_timeout_s = 1.0;      // no pose for this long while active: stop (and wait)
  void validate() const;
};

struct Goal {
  std::uint32_t id = 0;
  Pose2 target_W;
  double xy_tolerance_m = 0.0;    // 0 = config default
  double yaw_tolerance_rad = 0.0; // 0 = config default, < 0 = heading free
  double max_v_mps = 0.0;         // 0 = config default
  double max_omega_radps = 0.0;
};

struct Status {
  std::uint32_t goal_id = 0;
  GoalState state = GoalState::kNone;
  double distance_remaining_m = 0.0;
  double eta_s = -1.0;
  std::string reason;
};

struct Command {
  double v_mps = 0.0;
  double omega_radps = 0.0;
};

class Navigator {
 public:
  Navigator(const OccupancyMap& map, NavigatorConfig config);

  const NavigatorConfig& config() const { return config_; }
  Costmap& costmap() { return costmap_; }
  const Costmap& costmap() const { return costmap_; }
  const Status& status() const { return status_; }
  bool active() const { return status_.state == GoalState::kAccepted || status_.state == GoalState::kActive; }
  const std::vector<Vec2>& path() const { return controller_.path(); }
  std::size_t replans() const { return replans_; }
  double last_plan_time_s() const { return last_plan_wall_s_; }

  // A new goal at time t_s with the robot at X_WR: ACCEPTED (planned) or REJECTED with a reason.
  // Preempts the current goal (which ends ABORTED with reason "preempted by goal N").
  Status go(const Goal& goal, const Pose2& X_WR, double t_s);
  // Cancels goal `id` (0 = the current one); returns the new status (unchanged if nothing matches).
  Status cancel(std::uint32_t id);

  // Sensed obstacle points (map frame) and people (map frame).
  void add_obstacles(const std::vector<Vec2>& points_W, double t_s) { costmap_.add_points(points_W, t_s); }
  void set_people(std::vector<PersonObs> people) { costmap_.set_people(std::move(people)); }

  // One control step at time t_s: the robot's pose (or nullopt if no pose yet), whether a bump
  // panel is pressed. Returns the command; status() tells what happened.
  Command tick(const std::optional<Pose2>& X_WR, double t_s, bool bumped);

 private:
  void finish(GoalState s, std::string reason);
  bool replan(const Pose2& X_WR, double t_s);

  NavigatorConfig config_;
  Costmap costmap_;
  LocalController controller_;
  Goal goal_;
  Status status_;
  Command last_;
  double goal_start_s_ = 0.0;
  double deadline_s_ = 0.0;
  double last_plan_s_ = 0.0;
  double last_pose_s_ = -1.0;
  std::optional<double> blocked_since_s_;
  bool replanned_while_blocked_ = false;
  bool aligning_ = false;
  std::size_t replans_ = 0;
  double last_plan_wall_s_ = 0.0;
};

}  // namespace lineup::nav
