#pragma once
// The navigation costmap: the floor plan inflated by the robot's radius with a cost gradient
// beyond it, plus the obstacles the sonar ring and the laser stripe see (kept for a short time
// inside a rolling window around the robot), plus soft personal-space costs around detected
// people. A plain library: no DDS.
//
// Cost of a cell (0..254), from its clearance d (distance from the cell centre to the nearest
// blocked map cell or sensed obstacle point):
//   d <= robot_radius_m                      -> kLethal (the robot's centre may not go there)
//   robot_radius_m < d < r + inflation_m     -> kInscribedCost * exp(-decay * (d - r))
//   beyond                                   -> 0
// plus, outside the lethal zone, personal_space_cost inside a person's personal space
// (the larger of the two costs counts).
#include <cstdint>
#include <vector>

#include "lineup/map/occupancy_map.hpp"

namespace lineup::nav {

using geom::Pose2;
using geom::Vec2;
using map::Cell;
using map::OccupancyMap;

inline constexpr std::uint8_t kLethal = 254;
inline constexpr std::uint8_t kInscribedCost = 200;

// Personal space radius over the direction relative to a person's facing. ESTIMATE (the
// project's default, docs/simulator.md): front 0.65 m, front-diagonal 0.55, side 0.45,
// back-diagonal 0.40, back 0.40, smoothly interpolated in between.
struct PersonalSpaceModel {
  double front_m = 0.65;
  double front_diagonal_m = 0.55;
  double side_m = 0.45;
  double back_diagonal_m = 0.40;
  double back_m = 0.40;
  // bearing_rad: direction relative to the person's facing (0 = in front).
  double radius_m(double bearing_rad) const;
};

struct CostmapConfig {
  double robot_radius_m = 0.31;     // RWI B24
  double inflation_m = 0.45;        // width of the cost gradient beyond the robot's radius
  double cost_decay_per_m = 6.0;    // exponential decay of the gradient
  double obstacle_persist_s = 1.0;  // sensed points are forgotten after this
  double window_m = 3.0;            // sensed points farther than this from the robot are dropped
  std::uint8_t personal_space_cost = 150;  // cost inside a person's personal space (soft)
  PersonalSpaceModel personal_space;
  void validate() const;  // throws std::invalid_argument naming the field
};

// A person in the map frame.
struct PersonObs {
  Pose2 pose_W;  // position and facing
};

class Costmap {
 public:
  Costmap(const OccupancyMap& map, CostmapConfig config);

  const OccupancyMap& map() const { return map_; }
  const CostmapConfig& config() const { return config_; }

  // Sensed obstacle points in the map frame at time t_s (seconds on the caller's clock).
  void add_points(const std::vector<Vec2>& points_W, double t_s);
  // Forgets points older than obstacle_persist_s and farther than window_m from robot_W.
  void prune(Vec2 robot_W, double t_s);
  void clear_points() { points_.clear(); }
  void set_people(std::vector<PersonObs> people) { people_ = std::move(people); }
  const std::vector<PersonObs>& people() const { return people_; }
  std::size_t point_count() const { return points_.size(); }

  // Recomputes the cost grid from the static map and the people, plus the current points
  // unless include_sensed is false (the floor plan alone).
  void update(bool include_sensed = true);

  bool inside(Cell c) const { return map_.inside(c.col, c.row); }
  Cell cell_of(Vec2 p_W) const { return map::cell_of(map_, p_W); }
  Vec2 centre(Cell c) const { return map::cell_centre(map_, c); }
  std::uint8_t cost(Cell c) const;  // kLethal outside the map
  std::uint8_t cost_at(Vec2 p_W) const { return cost(cell_of(p_W)); }

  // Distance from p_W to the nearest blocked map cell (static, grid-exact to half a cell).
  double static_clearance_m(Vec2 p_W) const;
  // Distance to the nearest blocked map cell or sensed point.
  double clearance_m(Vec2 p_W) const;
  // Personal-space cost at a point (0 outside everyone's personal space).
  std::uint8_t people_cost(Vec2 p_W) const;

 private:
  struct TimedPoint {
    Vec2 p_W;
    double t_s;
  };
  std::size_t index(Cell c) const { return static_cast<std::size_t>(c.row) * map_.width + c.col; }
  std::uint8_t cost_of_clearance(double d_m) const;

  OccupancyMap map_;
  CostmapConfig config_;
  std::vector<float> static_dist_m_;  // per cell: Euclidean distance to the nearest blocked cell
  std::vector<std::uint8_t> cost_;    // per cell, after update()
  std::vector<TimedPoint> points_;
  std::vector<PersonObs> people_;
};

// Exact Euclidean distance transform (Felzenszwalb-Huttenlocher) of a grid: for every cell the
// distance, in cells, to the nearest cell with `seed` true. Cells with no seed anywhere get a
// large value (1e9).
std::vector<float> distance_transform(const std::vector<bool>& seed, int width, int height);

}  // namespace lineup::nav
