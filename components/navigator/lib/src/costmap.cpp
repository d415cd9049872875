#include "lineup/nav/costmap.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <stdexcept>
#include <string>

namespace lineup::nav {

namespace {

constexpr float kFar = 1e9f;

// 1-D squared distance transform of f (Felzenszwalb & Huttenlocher, "Distance Transforms of
// Sampled Functions", 2012): d[q] = min_p (q - p)^2 + f[p], by the lower envelope of parabolas.
void dt_1d(const std::vector<double>& f, std::vector<double>& d, std::vector<int>& v, std::vector<double>& z) {
  const int n = static_cast<int>(f.size());
  const double inf = std::numeric_limits<double>::infinity();
  auto meet = [&](int q, int p) {
    return ((f[q] + static_cast<double>(q) * q) - (f[p] + static_cast<double>(p) * p)) / (2.0 * (q - p));
  };
  int k = 0;
  v[0] = 0;
  z[0] = -inf;
  z[1] = inf;
  for (int q = 1; q < n; ++q) {
    double s = meet(q, v[k]);
    while (s <= z[k]) {
      --k;
      s = meet(q, v[k]);
    }
    ++k;
    v[k] = q;
    z[k] = s;
    z[k + 1] = inf;
  }
  k = 0;
  for (int q = 0; q < n; ++q) {
    while (z[k + 1] < q) ++k;
    const double dq = q - v[k];
    d[q] = dq * dq + f[v[k]];
  }
}

double smooth_between(double a, double b, double t) {
  const double s = t * t * (3.0 - 2.0 * t);  // smoothstep: C1, stays between a and b
  return a + (b - a) * s;
}

}  // namespace

std::vector<float> distance_transform(const std::vector<bool>& seed, int width, int height) {
  constexpr double kBig = 1e12;  // > any squared distance on a grid we load, exact in double
  std::vector<double> sq(static_cast<std::size_t>(width) * height);
  for (std::size_t i = 0; i < sq.size(); ++i) sq[i] = seed[i] ? 0.0 : kBig;
  const int n = std::max(width, height);
  std::vector<double> f, d, z(n + 1);
  std::vector<int> v(n);
  f.resize(height);
  d.resize(height);
  for (int c = 0; c < width; ++c) {  // columns
    for (int r = 0; r < height; ++r) f[r] = sq[static_cast<std::size_t>(r) * width + c];
    dt_1d(f, d, v, z);
    for (int r = 0; r < height; ++r) sq[static_cast<std::size_t>(r) * width + c] = d[r];
  }
  f.resize(width);
  d.resize(width);
  for (int r = 0; r < height; ++r) {  // then rows
    for (int c = 0; c < width; ++c) f[c] = sq[static_cast<std::size_t>(r) * width + c];
    dt_1d(f, d, v, z);
    for (int c = 0; c < width; ++c) sq[static_cast<std::size_t>(r) * width + c] = d[c];
  }
  std::vector<float> out(sq.size());
  for (std::size_t i = 0; i < sq.size(); ++i) out[i] = sq[i] >= kBig * 0.5 ? kFar : static_cast<float>(std::sqrt(sq[i]));
  return out;
}

double PersonalSpaceModel::radius_m(double bearing_rad) const {
  const double a = std::abs(geom::wrap_angle(bearing_rad));  // 0..pi, symmetric
  const double step = std::numbers::pi / 4.0;
  const double r[5] = {front_m, front_diagonal_m, side_m, back_diagonal_m, back_m};
  const int i = std::min(3, static_cast<int>(a / step));
  return smooth_between(r[i], r[i + 1], std::clamp(a / step - i, 0.0, 1.0));
}

void CostmapConfig::validate() const {
  auto need = [](bool ok, const char* field, const std::string& what) {
    if (!ok) throw std::invalid_argument(std::string("costmap: ") + field + " " + what);
  };
  need(robot_radius_m > 0.0 && robot_radius_m < 2.0, "robot_radius_m", "must be in (0, 2) m");
  need(inflation_m >= 0.0 && inflation_m < 5.0, "inflation_m", "must be in [0, 5) m");
  need(cost_decay_per_m >= 0.0, "cost_decay_per_m", "must be >= 0");
  need(obstacle_persist_s >= 0.0, "obstacle_persist_s", "must be >= 0 s");
  need(window_m > 0.0, "window_m", "must be > 0 m");
  need(personal_space_cost < kLethal, "personal_space_cost", "must be below the lethal cost 254");
  for (double r : {personal_space.front_m, personal_space.front_diagonal_m, personal_space.side_m,
                   personal_space.back_diagonal_m, personal_space.back_m}) {
    need(r >= 0.0 && r < 5.0, "personal_space", "radii must be in [0, 5) m");
  }
}

Costmap::Costmap(const OccupancyMap& map, CostmapConfig config) : map_(map), config_(config) {
  config_.validate();
  if (map_.width <= 0 || map_.height <= 0) throw std::invalid_argument("costmap: the map '" + map_.name + "' is empty");
  std::vector<bool> seed(map_.occupancy.size());
  for (int r = 0; r < map_.height; ++r) {
    for (int c = 0; c < map_.width; ++c) seed[index({c, r})] = map::blocked(map_, {c, r});
  }
  static_dist_m_ = distance_transform(seed, map_.width, map_.height);
  // Centre-to-centre distance minus half a cell: the distance to the blocked cell's nearest edge (within half a cell).
  for (auto& d : static_dist_m_) d = d >= kFar ? kFar : static_cast<float>(std::max(0.0, d - 0.5) * map_.resolution_m);
  update();
}

std::uint8_t Costmap::cost_of_clearance(double d_m) const {
  const double r = config_.robot_radius_m;
  if (d_m <= r) return kLethal;
  const double beyond = d_m - r;
  if (beyond >= config_.inflation_m) return 0;
  return static_cast<std::uint8_t>(std::lround(kInscribedCost * std::exp(-config_.cost_decay_per_m * beyond)));
}

void Costmap::add_points(const std::vector<Vec2>& points_W, double t_s) {
  for (const auto& p : points_W) {
    if (std::isfinite(p.x_m) && std::isfinite(p.y_m)) points_.push_back({p, t_s});
  }
}

void Costmap::prune(Vec2 robot_W, double t_s) {
  const double w = config_.window_m;
  std::erase_if(points_, [&](const TimedPoint& tp) {
    return t_s - tp.t_s > config_.obstacle_persist_s || geom::norm(tp.p_W - robot_W) > w;
  });
}

void Costmap::update(bool include_sensed) {
  cost_.resize(static_dist_m_.size());
  for (std::size_t i = 0; i < cost_.size(); ++i) cost_[i] = cost_of_clearance(static_dist_m_[i]);
  const double reach = config_.robot_radius_m + config_.inflation_m;
  const int reach_cells = static_cast<int>(std::ceil(reach / map_.resolution_m));
  for (const auto& tp : points_) {
    if (!include_sensed) break;
    const Cell c0 = cell_of(tp.p_W);
    for (int dr = -reach_cells; dr <= reach_cells; ++dr) {
      for (int dc = -reach_cells; dc <= reach_cells; ++dc) {
        const Cell c{c0.col + dc, c0.row + dr};
        if (!inside(c)) continue;
        const double d = geom::norm(centre(c) - tp.p_W);
        if (d > reach) continue;
        auto& cell = cost_[index(c)];
        cell = std::max(cell, cost_of_clearance(d));
      }
    }
  }
  for (const auto& person : people_) {
    const double r_max = std::max({config_.personal_space.front_m, config_.personal_space.side_m,
                                   config_.personal_space.back_m, config_.personal_space.front_diagonal_m,
                                   config_.personal_space.back_diagonal_m});
    const int n = static_cast<int>(std::ceil(r_max / map_.resolution_m));
    const Cell c0 = cell_of(geom::position(person.pose_W));
    for (int dr = -n; dr <= n; ++dr) {
      for (int dc = -n; dc <= n; ++dc) {
        const Cell c{c0.col + dc, c0.row + dr};
        if (!inside(c)) continue;
        auto& cell = cost_[index(c)];
        if (cell == kLethal) continue;
        const Vec2 p = centre(c);
        const std::uint8_t pc = people_cost(p);
        cell = std::max(cell, pc);
      }
    }
  }
}

std::uint8_t Costmap::people_cost(Vec2 p_W) const {
  std::uint8_t best = 0;
  for (const auto& person : people_) {
    const Vec2 at = geom::position(person.pose_W);
    const Vec2 d = p_W - at;
    const double dist = geom::norm(d);
    const double bearing = std::atan2(d.y_m, d.x_m) - person.pose_W.theta_rad;
    if (dist < config_.personal_space.radius_m(bearing)) best = std::max(best, config_.personal_space_cost);
  }
  return best;
}

std::uint8_t Costmap::cost(Cell c) const {
  if (!inside(c)) return kLethal;
  return cost_[index(c)];
}

double Costmap::static_clearance_m(Vec2 p_W) const {
  const Cell c = cell_of(p_W);
  if (!inside(c)) return 0.0;
  return static_dist_m_[index(c)];
}

double Costmap::clearance_m(Vec2 p_W) const {
  // The nearest point by squared distance, one square root at the end: this runs for every
  // transient point at every pose the local controller scores, and std::hypot per point was 3.6 %
  // of a trial's CPU.
  const double s = static_clearance_m(p_W);
  double d2 = s * s;
  for (const auto& tp : points_) {
    const double dx = tp.p_W.x_m - p_W.x_m;
    const double dy = tp.p_W.y_m - p_W.y_m;
    d2 = std::min(d2, dx * dx + dy * dy);
  }
  return std::sqrt(d2);
}

}  // namespace lineup::nav
