#include "lineup/nav/planner.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <numbers>
#include <queue>
#include <stdexcept>

namespace lineup::nav {

namespace {

std::string at(Vec2 p) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "(%.2f, %.2f)", p.x_m, p.y_m);
  return buf;
}

// Highest cell cost along the segment a-b (sampled at a quarter cell), kLethal if it leaves the
// map or touches a lethal cell.
std::uint8_t max_cost_on_segment(const Costmap& cm, Vec2 a, Vec2 b) {
  const double len = geom::norm(b - a);
  const double step = cm.map().resolution_m * 0.25;
  const int n = std::max(1, static_cast<int>(std::ceil(len / step)));
  std::uint8_t worst = 0;
  for (int i = 0; i <= n; ++i) {
    const double t = static_cast<double>(i) / n;
    worst = std::max(worst, cm.cost_at(a + t * (b - a)));
    if (worst == kLethal) break;
  }
  return worst;
}

std::vector<Vec2> shortcut(const Costmap& cm, const std::vector<Vec2>& path) {
  if (path.size() < 3) return path;
  // Highest cost seen along the original path from i to j, to compare shortcuts against.
  std::vector<Vec2> out{path.front()};
  std::size_t i = 0;
  while (i + 1 < path.size()) {
    std::size_t best = i + 1;
    std::uint8_t along = 0;
    for (std::size_t j = i + 1; j < path.size(); ++j) {
      along = std::max(along, cm.cost_at(path[j]));
      const std::uint8_t straight = max_cost_on_segment(cm, path[i], path[j]);
      // A shortcut may not be costlier than the stretch it replaces (plus a little slack).
      if (straight != kLethal && straight <= along + 10) best = j;
      if (geom::norm(path[j] - path[i]) > 6.0) break;  // keep segments short enough to follow
    }
    out.push_back(path[best]);
    i = best;
  }
  return out;
}

std::vector<Vec2> resample(const std::vector<Vec2>& poly, double step) {
  std::vector<Vec2> out{poly.front()};
  double carry = 0.0;
  for (std::size_t i = 1; i < poly.size(); ++i) {
    const Vec2 a = poly[i - 1];
    const Vec2 b = poly[i];
    const double len = geom::norm(b - a);
    double s = step - carry;
    while (s < len) {
      out.push_back(a + (s / len) * (b - a));
      s += step;
    }
    carry = len - (s - step);
  }
  if (geom::norm(out.back() - poly.back()) > 1e-9) out.push_back(poly.back());
  return out;
}

}  // namespace

const char* to_string(PlanError e) {
  switch (e) {
    case PlanError::kNone: return "none";
    case PlanError::kOutsideMap: return "outside the map";
    case PlanError::kInWall: return "inside a wall or unknown space";
    case PlanError::kInInflatedZone: return "too close to an obstacle (inside the inflated zone)";
    case PlanError::kStartBlocked: return "the robot's position is blocked";
    case PlanError::kUnreachable: return "unreachable";
  }
  return "?";
}

void PlannerConfig::validate() const {
  if (!(cost_weight >= 0.0)) throw std::invalid_argument("planner: cost_weight must be >= 0");
  if (!(resample_step_m > 0.0)) throw std::invalid_argument("planner: resample_step_m must be > 0 m");
  if (!(start_escape_m >= 0.0)) throw std::invalid_argument("planner: start_escape_m must be >= 0 m");
}

PlanError check_goal(const Costmap& cm, Vec2 goal_W) {
  const Cell g = cm.cell_of(goal_W);
  if (!cm.inside(g)) return PlanError::kOutsideMap;
  if (map::blocked(cm.map(), g)) return PlanError::kInWall;
  if (cm.cost(g) == kLethal) return PlanError::kInInflatedZone;
  return PlanError::kNone;
}

double path_length(const std::vector<Vec2>& path) {
  double l = 0.0;
  for (std::size_t i = 1; i < path.size(); ++i) l += geom::norm(path[i] - path[i - 1]);
  return l;
}

PlanResult plan_path(const Costmap& cm, Vec2 start_W, Vec2 goal_W, const PlannerConfig& config) {
  config.validate();
  PlanResult result;
  if (const PlanError e = check_goal(cm, goal_W); e != PlanError::kNone) {
    result.error = e;
    result.reason = std::string("goal ") + at(goal_W) + ": " + to_string(e);
    return result;
  }
  const Cell s = cm.cell_of(start_W);
  if (!cm.inside(s) || map::blocked(cm.map(), s)) {
    result.error = PlanError::kStartBlocked;
    result.reason = "start " + at(start_W) + ": " + to_string(PlanError::kStartBlocked);
    return result;
  }
  const Cell g = cm.cell_of(goal_W);
  const int w = cm.map().width;
  const int h = cm.map().height;
  const double res = cm.map().resolution_m;
  const auto idx = [w](Cell c) { return static_cast<std::size_t>(c.row) * w + c.col; };
  const std::size_t n = static_cast<std::size_t>(w) * h;
  std::vector<float> g_cost(n, std::numeric_limits<float>::infinity());
  std::vector<std::int32_t> parent(n, -1);
  std::vector<std::uint8_t> closed(n, 0);
  using Entry = std::pair<float, std::int32_t>;  // f, cell index
  std::priority_queue<Entry, std::vector<Entry>, std::greater<>> open;
  const auto heuristic = [&](Cell c) {
    return static_cast<float>(std::hypot(c.col - g.col, c.row - g.row) * res);
  };
  // Lethal cells are passable only within start_escape_m of the start (to leave a tight spot),
  // and never when blocked in the map.
  const auto passable = [&](Cell c) {
    if (!cm.inside(c)) return false;
    if (cm.cost(c) != kLethal) return true;
    if (map::blocked(cm.map(), c)) return false;
    return std::hypot(c.col - s.col, c.row - s.row) * res <= config.start_escape_m &&
           cm.static_clearance_m(cm.centre(c)) > 0.5 * cm.config().robot_radius_m;
  };
  g_cost[idx(s)] = 0.0f;
  open.push({heuristic(s), static_cast<std::int32_t>(idx(s))});
  constexpr int kDc[8] = {1, -1, 0, 0, 1, 1, -1, -1};
  constexpr int kDr[8] = {0, 0, 1, -1, 1, -1, 1, -1};
  bool found = false;
  std::size_t expansions = 0;
  while (!open.empty() && expansions < config.max_expansions) {
    const auto [f, ci] = open.top();
    open.pop();
    if (closed[ci]) continue;
    closed[ci] = 1;
    ++expansions;
    const Cell c{static_cast<int>(ci % w), static_cast<int>(ci / w)};
    if (c.col == g.col && c.row == g.row) {
      found = true;
      break;
    }
    for (int k = 0; k < 8; ++k) {
      const Cell nb{c.col + kDc[k], c.row + kDr[k]};
      if (!passable(nb)) continue;
      // No corner cutting between two impassable cells.
      if (k >= 4 && (!passable({c.col + kDc[k], c.row}) || !passable({c.col, c.row + kDr[k]}))) continue;
      const std::size_t ni = idx(nb);
      if (closed[ni]) continue;
      const double len = (k >= 4 ? std::numbers::sqrt2 : 1.0) * res;
      const std::uint8_t cost = cm.cost(nb);
      const double weight = 1.0 + config.cost_weight * std::min<double>(cost, kInscribedCost) / kInscribedCost +
                            (cost == kLethal ? 10.0 : 0.0);
      const float cand = g_cost[ci] + static_cast<float>(len * weight);
      if (cand < g_cost[ni]) {
        g_cost[ni] = cand;
        parent[ni] = ci;
        open.push({cand + heuristic(nb), static_cast<std::int32_t>(ni)});
      }
    }
  }
  if (!found) {
    result.error = PlanError::kUnreachable;
    result.reason = "goal " + at(goal_W) + ": unreachable from " + at(start_W) + " (no collision-free path)";
    return result;
  }
  std::vector<Vec2> cells;
  for (std::int32_t ci = static_cast<std::int32_t>(idx(g)); ci >= 0; ci = parent[ci]) {
    cells.push_back(cm.centre({static_cast<int>(ci % w), static_cast<int>(ci / w)}));
  }
  std::reverse(cells.begin(), cells.end());
  cells.front() = start_W;
  cells.back() = goal_W;
  Plan plan;
  plan.path_W = resample(shortcut(cm, cells), config.resample_step_m);
  plan.length_m = path_length(plan.path_W);
  plan.expansions = expansions;
  result.plan = std::move(plan);
  return result;
}

}  // namespace lineup::nav
