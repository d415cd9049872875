#pragma once
// The map as a likelihood field: for every cell the distance to the nearest blocked cell
// (occupied, unknown, or outside the grid; lineup::map::blocked) and inside walls to the nearest
// free cell, computed once at load with cv::distanceTransform. Lookups are O(1); points off the
// grid are deep inside a wall.

#include <cmath>
#include <cstdint>
#include <vector>

#include "lineup/geom/types.hpp"
#include "lineup/map/occupancy_map.hpp"

namespace lineup::localizer {

class LikelihoodField {
 public:
  // max_distance_m caps the stored distances (farther is all the same to the sensor models).
  explicit LikelihoodField(const map::OccupancyMap& map, double max_distance_m = 2.0);

  // Distance from p_M to the nearest wall face (the boundary between free and blocked cells),
  // m, from either side, capped at max_distance_m: an endpoint inside a wall scores as badly as
  // one as far in front of it.
  double distance_m(geom::Vec2 p_M) const { return std::abs(signed_distance_m(p_M)); }
  // As distance_m, but negative inside blocked cells (and off the grid).
  double signed_distance_m(geom::Vec2 p_M) const {
    const int col = static_cast<int>(std::floor((p_M.x_m - origin_x_m_) * inv_resolution_));
    const int row = static_cast<int>(std::floor((p_M.y_m - origin_y_m_) * inv_resolution_));
    if (col < 0 || row < 0 || col >= width_ || row >= height_) return -max_distance_m_;
    return distance_m_[static_cast<std::size_t>(row) * width_ + col];
  }

  // The signed distance interpolated bilinearly between cell centres: continuous, zero on the
  // wall faces.
  double interpolated_signed_distance_m(geom::Vec2 p_M) const;

  // Range along a ray from `origin` to the first wall, by sphere tracing on the distance field
  // (to about 5 mm, on the interpolated field); -1 when there is none within max_range_m.
  double trace_m(geom::Vec2 origin_M, double direction_rad, double max_range_m) const;

  double resolution_m() const { return resolution_m_; }
  double max_distance_m() const { return max_distance_m_; }
  // Centres of the cells at least `clearance_m` from any blocked cell (where a robot can stand).
  std::vector<geom::Vec2> free_positions(double clearance_m) const;

 private:
  int width_ = 0;
  int height_ = 0;
  double resolution_m_ = 0.05;
  double inv_resolution_ = 20.0;
  double origin_x_m_ = 0.0;
  double origin_y_m_ = 0.0;
  double max_distance_m_ = 2.0;
  std::vector<float> distance_m_;  // signed; row-major from the bottom row, like OccupancyMap
};

}  // namespace lineup::localizer
