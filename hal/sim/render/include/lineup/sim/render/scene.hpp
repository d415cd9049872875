#pragma once
// The static part of the rendered world: a textured floor, walls extruded from the occupied
// cells of an occupancy map, an optional ceiling, and boxes standing on the floor (the coffee
// counter). Built once per map; people are given to each render.

#include <cstdint>
#include <memory>
#include <vector>

#include "lineup/sim/types.hpp"

namespace lineup::sim::render {

namespace detail {
struct SceneTextures;
}  // namespace detail
class StereoRenderer;

// An oriented box standing on the floor.
struct Box {
  Pose2 pose;             // centre of the footprint; theta_rad = direction of the length axis
  double length_m = 2.0;  // along the box's x
  double depth_m = 0.6;   // along the box's y
  double height_m = 1.0;  // floor to top
  std::uint32_t texture_seed = 0;
};

struct SceneStyle {
  double wall_height_m = 2.5;
  bool ceiling = true;  // a textured ceiling closes the room (else walls end in the void)
  double ceiling_height_m = 2.5;
  bool unknown_is_wall = true;  // map cells of value 255 (unknown) are walls too
  bool outside_is_wall = true;  // so is everything outside the grid (as for the range sensors)
  std::uint8_t occupied_threshold = 50;  // cells with this value or more (and < 255) are walls
  double floor_tile_m = 0.5;             // square floor tiles, each its own shade, 1 cm grout
  std::uint32_t texture_seed = 7;        // floor, walls, ceiling
};

// The first wall met by a horizontal ray.
struct WallHit {
  bool hit = false;
  double distance_m = 0.0;  // along the ray, in the units of the direction given
  bool x_face = false;      // true: the face is perpendicular to world x (normal along +-x)
};

class StaticScene {
 public:
  // Floor (and ceiling) only.
  StaticScene();
  explicit StaticScene(std::vector<Box> boxes, SceneStyle style = {});
  // Occupied cells become walls, except cells whose centre lies inside a box's footprint (a
  // counter drawn into the map as well as given as a box is rendered once, as the box).
  // Throws std::invalid_argument for a map whose occupancy size does not match width x height,
  // a non-positive resolution or a rotated origin.
  explicit StaticScene(const OccupancyMap& map, std::vector<Box> boxes = {}, SceneStyle style = {});

  const SceneStyle& style() const { return style_; }
  const std::vector<Box>& boxes() const { return boxes_; }
  bool has_map() const { return width_ > 0 && height_ > 0; }

  // First wall along (x, y) + s * (dx, dy), 0 <= s <= max_s; (dx, dy) need not be unit length.
  // Empty space is skipped with a Chebyshev distance map, then exact cell-by-cell steps. From a
  // point inside a wall (or outside the grid, when that is solid) nothing is hit.
  WallHit cast_walls(double x_m, double y_m, double dx, double dy, double max_s) const;

  // Whether the wall grid holds a wall at this world point (outside the grid: outside_is_wall;
  // false everywhere without a map).
  bool is_wall(double x_m, double y_m) const;

  // The wall grid's geometry (cells, lower-left corner, cell edge); all 0 without a map.
  int width_cells() const { return width_; }
  int height_cells() const { return height_; }
  double origin_x_m() const { return origin_x_m_; }
  double origin_y_m() const { return origin_y_m_; }
  double resolution_m() const { return resolution_m_; }

 private:
  friend class StereoRenderer;
  void validate_style() const;

  SceneStyle style_;
  std::vector<Box> boxes_;
  // Wall grid, row-major from the bottom row like OccupancyMap.
  int width_ = 0;
  int height_ = 0;
  double origin_x_m_ = 0.0;
  double origin_y_m_ = 0.0;
  double resolution_m_ = 0.0;
  // Per cell: 0 for a wall; else the Chebyshev distance (in cells, capped at 255) to the nearest
  // wall cell, so every cell closer than that is free.
  std::vector<std::uint8_t> free_rings_;
  // Baked floor, wall and ceiling textures (shared between scenes of the same style).
  std::shared_ptr<const detail::SceneTextures> textures_;
  // Unique per constructed scene (copies share it: same content): the renderer's background
  // cache is valid only for the scene it was filled from.
  std::uint64_t id_ = 0;
};

}  // namespace lineup::sim::render
