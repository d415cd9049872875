#pragma once
// Global planner: A* over the costmap's cells, 8-connected, with the step cost weighted by the
// cell cost (so the path keeps off walls where there is room), then smoothed by shortcutting
// (a straight segment replaces a stretch of path when it is no costlier anywhere) and resampled.
// A plain library: no DDS.
#include <optional>
#include <string>
#include <vector>

#include "lineup/nav/costmap.hpp"

namespace lineup::nav {

struct PlannerConfig {
  double cost_weight = 3.0;           // step cost = length * (1 + cost_weight * cost / kInscribedCost)
  double resample_step_m = 0.10;      // spacing of the returned waypoints
  double start_escape_m = 0.40;       // the robot may leave the lethal zone if it starts in it
  std::size_t max_expansions = 2'000'000;
  void validate() const;  // throws std::invalid_argument
};

enum class PlanError { kNone, kOutsideMap, kInWall, kInInflatedZone, kStartBlocked, kUnreachable };
const char* to_string(PlanError e);

struct Plan {
  std::vector<Vec2> path_W;  // from the start to the goal, resample_step_m apart
  double length_m = 0.0;
  std::size_t expansions = 0;
};

struct PlanResult {
  std::optional<Plan> plan;
  PlanError error = PlanError::kNone;
  std::string reason;  // human-readable, names the point and why
};

// Checks a goal position alone (outside the map, in a wall, in the inflated zone).
PlanError check_goal(const Costmap& costmap, Vec2 goal_W);

PlanResult plan_path(const Costmap& costmap, Vec2 start_W, Vec2 goal_W, const PlannerConfig& config = {});

// Length of a polyline.
double path_length(const std::vector<Vec2>& path);

}  // namespace lineup::nav
