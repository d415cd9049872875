#include "lineup/sim/render/scene.hpp"

#include "mip_texture.hpp"

#include <atomic>
#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

namespace lineup::sim::render {

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

bool inside_box(const Box& b, double x, double y) {
  const double c = std::cos(b.pose.theta_rad);
  const double s = std::sin(b.pose.theta_rad);
  const double qx = x - b.pose.x_m;
  const double qy = y - b.pose.y_m;
  const double lx = c * qx + s * qy;
  const double ly = -s * qx + c * qy;
  return std::abs(lx) <= 0.5 * b.length_m && std::abs(ly) <= 0.5 * b.depth_m;
}

std::uint64_t next_scene_id() {
  static std::atomic<std::uint64_t> next{1};
  return next.fetch_add(1);
}

int floor_clamped(double g, int n) {
  const double f = std::floor(g);
  if (f < 0.0) return 0;
  if (f >= n) return n - 1;
  return static_cast<int>(f);
}

}  // namespace

StaticScene::StaticScene() : StaticScene(std::vector<Box>{}, SceneStyle{}) {}

StaticScene::StaticScene(std::vector<Box> boxes, SceneStyle style)
    : style_(style), boxes_(std::move(boxes)), id_(next_scene_id()) {
  validate_style();
  textures_ = detail::scene_textures(style_);
}

StaticScene::StaticScene(const OccupancyMap& map, std::vector<Box> boxes, SceneStyle style)
    : style_(style), boxes_(std::move(boxes)), id_(next_scene_id()) {
  validate_style();
  textures_ = detail::scene_textures(style_);
  const std::string where = "occupancy map '" + map.name + "'";
  if (map.width < 0 || map.height < 0 ||
      map.occupancy.size() != static_cast<std::size_t>(map.width) * map.height) {
    throw std::invalid_argument(where + ": occupancy has " + std::to_string(map.occupancy.size()) +
                                " cells, expected width x height = " + std::to_string(map.width) +
                                " x " + std::to_string(map.height));
  }
  if (!(map.resolution_m > 0.0)) {
    throw std::invalid_argument(where + ": resolution_m must be > 0 (got " +
                                std::to_string(map.resolution_m) + ")");
  }
  if (map.origin.theta_rad != 0.0) {
    throw std::invalid_argument(where + ": origin theta_rad must be 0 (got " +
                                std::to_string(map.origin.theta_rad) + ")");
  }
  width_ = map.width;
  height_ = map.height;
  origin_x_m_ = map.origin.x_m;
  origin_y_m_ = map.origin.y_m;
  resolution_m_ = map.resolution_m;
  if (!has_map()) return;

  const std::size_t n = map.occupancy.size();
  std::vector<int> dist(n, 255);
  for (int row = 0; row < height_; ++row) {
    for (int col = 0; col < width_; ++col) {
      const std::uint8_t v = map.at(col, row);
      bool wall = v == 255 ? style_.unknown_is_wall : v >= style_.occupied_threshold;
      if (wall && !boxes_.empty()) {
        const double x = origin_x_m_ + (col + 0.5) * resolution_m_;
        const double y = origin_y_m_ + (row + 0.5) * resolution_m_;
        for (const Box& b : boxes_) {
          if (inside_box(b, x, y)) {
            wall = false;
            break;
          }
        }
      }
      if (wall) dist[static_cast<std::size_t>(row) * width_ + col] = 0;
    }
  }
  // Chebyshev distance transform, two passes over the 8-neighbourhood (exact for this metric).
  auto at = [&](int c, int r) -> int& { return dist[static_cast<std::size_t>(r) * width_ + c]; };
  for (int r = 0; r < height_; ++r) {
    for (int c = 0; c < width_; ++c) {
      int d = at(c, r);
      if (d == 0) continue;
      if (r > 0) {
        d = std::min(d, at(c, r - 1) + 1);
        if (c > 0) d = std::min(d, at(c - 1, r - 1) + 1);
        if (c + 1 < width_) d = std::min(d, at(c + 1, r - 1) + 1);
      }
      if (c > 0) d = std::min(d, at(c - 1, r) + 1);
      at(c, r) = d;
    }
  }
  for (int r = height_ - 1; r >= 0; --r) {
    for (int c = width_ - 1; c >= 0; --c) {
      int d = at(c, r);
      if (d == 0) continue;
      if (r + 1 < height_) {
        d = std::min(d, at(c, r + 1) + 1);
        if (c > 0) d = std::min(d, at(c - 1, r + 1) + 1);
        if (c + 1 < width_) d = std::min(d, at(c + 1, r + 1) + 1);
      }
      if (c + 1 < width_) d = std::min(d, at(c + 1, r) + 1);
      at(c, r) = d;
    }
  }
  free_rings_.resize(n);
  for (std::size_t i = 0; i < n; ++i)
    free_rings_[i] = static_cast<std::uint8_t>(std::min(dist[i], 255));
}

void StaticScene::validate_style() const {
  auto bad = [](const std::string& field, double v) {
    throw std::invalid_argument("scene style: " + field + " must be > 0 (got " + std::to_string(v) +
                                ")");
  };
  if (!(style_.wall_height_m > 0.0)) bad("wall_height_m", style_.wall_height_m);
  if (style_.ceiling && !(style_.ceiling_height_m > 0.0)) {
    bad("ceiling_height_m", style_.ceiling_height_m);
  }
  if (!(style_.floor_tile_m > 0.0)) bad("floor_tile_m", style_.floor_tile_m);
  for (std::size_t i = 0; i < boxes_.size(); ++i) {
    const Box& b = boxes_[i];
    if (!(b.length_m > 0.0) || !(b.depth_m > 0.0) || !(b.height_m > 0.0)) {
      throw std::invalid_argument("scene box " + std::to_string(i) +
                                  ": length_m, depth_m and height_m must be > 0");
    }
  }
}

bool StaticScene::is_wall(double x_m, double y_m) const {
  if (!has_map()) return false;
  const double gx = (x_m - origin_x_m_) / resolution_m_;
  const double gy = (y_m - origin_y_m_) / resolution_m_;
  if (gx < 0.0 || gy < 0.0 || gx >= width_ || gy >= height_) return style_.outside_is_wall;
  return free_rings_[static_cast<std::size_t>(gy) * width_ + static_cast<std::size_t>(gx)] == 0;
}

WallHit StaticScene::cast_walls(double x_m, double y_m, double dx, double dy, double max_s) const {
  WallHit out;
  if (!has_map() || !(max_s > 0.0)) return out;
  const double inv_res = 1.0 / resolution_m_;
  const double gx = (x_m - origin_x_m_) * inv_res;
  const double gy = (y_m - origin_y_m_) * inv_res;
  const double ux = dx * inv_res;  // cells per unit of s
  const double uy = dy * inv_res;
  const double len = std::sqrt(ux * ux + uy * uy);
  if (len < 1e-15) return out;  // vertical: no wall face is met

  // Clip to the grid's rectangle [0, width] x [0, height].
  const bool inside = gx >= 0.0 && gy >= 0.0 && gx < width_ && gy < height_;
  if (!inside && style_.outside_is_wall) return out;  // the origin is in the solid outside
  double s0 = 0.0;
  double exit_s = kInf;  // where the ray leaves the grid
  bool entry_x_face = false;
  bool exit_x_face = false;
  auto clip = [&](double g, double u, int n, bool is_x) {
    if (std::abs(u) < 1e-15) return g >= 0.0 && g < n;
    double a = -g / u;
    double b = (n - g) / u;
    if (a > b) std::swap(a, b);
    if (a > s0) {
      s0 = a;
      entry_x_face = is_x;
    }
    if (b < exit_s) {
      exit_s = b;
      exit_x_face = is_x;
    }
    return s0 < exit_s;
  };
  if (!clip(gx, ux, width_, true) || !clip(gy, uy, height_, false)) return out;
  if (s0 >= max_s) return out;
  const double s1 = std::min(max_s, exit_s);
  // Past s1: the solid outside the grid when the ray leaves it within reach, else nothing.
  auto beyond = [&]() {
    if (style_.outside_is_wall && exit_s <= max_s) {
      out.hit = true;
      out.distance_m = exit_s;
      out.x_face = exit_x_face;
    }
    return out;
  };

  const double inv_len = 1.0 / len;
  const int step_x = ux > 0.0 ? 1 : -1;
  const int step_y = uy > 0.0 ? 1 : -1;
  const double inv_ux = std::abs(ux) > 1e-15 ? 1.0 / ux : kInf;
  const double inv_uy = std::abs(uy) > 1e-15 ? 1.0 / uy : kInf;
  double s = s0;
  int col = floor_clamped(gx + s * ux, width_);
  int row = floor_clamped(gy + s * uy, height_);
  bool x_face = entry_x_face;
  if (s == 0.0 && free_rings_[static_cast<std::size_t>(row) * width_ + col] == 0) {
    return out;  // the origin is inside a wall: nothing to see from there
  }
  for (;;) {
    const std::uint8_t k = free_rings_[static_cast<std::size_t>(row) * width_ + col];
    if (k == 0) {
      out.hit = true;
      out.distance_m = s;
      out.x_face = x_face;
      return out;
    }
    if (k >= 2) {
      // Every cell within Chebyshev distance k - 1 is free: jump (a little less than) k - 1 cells.
      s += (k - 1.01) * inv_len;
      if (s >= s1) return beyond();
      col = floor_clamped(gx + s * ux, width_);
      row = floor_clamped(gy + s * uy, height_);
      continue;
    }
    // Next to a wall: one exact cell step.
    const double sx = inv_ux == kInf ? kInf : ((step_x > 0 ? col + 1 : col) - gx) * inv_ux;
    const double sy = inv_uy == kInf ? kInf : ((step_y > 0 ? row + 1 : row) - gy) * inv_uy;
    if (sx < sy) {
      s = sx;
      col += step_x;
      x_face = true;
    } else {
      s = sy;
      row += step_y;
      x_face = false;
    }
    if (s >= s1 || col < 0 || row < 0 || col >= width_ || row >= height_) return beyond();
  }
}

}  // namespace lineup::sim::render
