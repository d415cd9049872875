#pragma once
// The floor plan: an occupancy grid in the ROS map_server convention (YAML + P5 PGM pair) and its
// sidecar of named places (`<name>.places.yaml`: the coffee counter's box, the point of service,
// the attendant's place, the robot's home, ...).
//
// Map YAML keys (all required unless marked): image (path relative to the YAML), resolution
// (m/cell), origin [x_m, y_m, yaw_rad] (yaw must be 0), negate (0/1), occupied_thresh,
// free_thresh, mode (optional, only "trinary"). Pixel p gives occupancy probability
// (255 - p) / 255 (p / 255 if negate): above occupied_thresh occupied (100), below free_thresh free
// (0), otherwise unknown (255). The first PGM row is the top (highest y) of the map.

#include <filesystem>
#include <map>
#include <optional>
#include <string>

#include <cstdint>
#include <vector>

#include "lineup/geom/geometry.hpp"

namespace lineup::map {

using geom::Box2;
using geom::Circle;
using geom::Ellipse;
using geom::Pose2;
using geom::RayHit;
using geom::Vec2;

// Occupancy grid in the ROS map_server convention (YAML + PGM): cell (0, 0) is the lower-left
// corner at `origin`; row r = 0 is the bottom row of the map.
struct OccupancyMap {
  std::string name;
  double resolution_m = 0.05;  // cell edge
  Pose2 origin;                // world pose of the lower-left corner of cell (0, 0) (theta 0 only)
  int width = 0;               // cells
  int height = 0;              // cells
  std::vector<std::uint8_t> occupancy;  // row-major from the bottom row; 0 free, 100 occupied, 255 unknown

  bool inside(int col, int row) const { return col >= 0 && row >= 0 && col < width && row < height; }
  std::uint8_t at(int col, int row) const { return occupancy[static_cast<std::size_t>(row) * width + col]; }
};

inline constexpr std::uint8_t kFree = 0;
inline constexpr std::uint8_t kOccupied = 100;
inline constexpr std::uint8_t kUnknown = 255;

// Throws std::runtime_error naming the file and the key (or the PGM problem).
OccupancyMap load_map(const std::filesystem::path& yaml_path);
// Writes `yaml_path` and the PGM beside it (same stem, .pgm), trinary: free 254, occupied 0,
// unknown 205, negate 0, occupied_thresh 0.65, free_thresh 0.196.
void save_map(const OccupancyMap& map, const std::filesystem::path& yaml_path);

// Cell containing a world point (may be outside the grid).
struct Cell {
  int col = 0;
  int row = 0;
};
Cell cell_of(const OccupancyMap& map, Vec2 p_W);
Vec2 cell_centre(const OccupancyMap& map, Cell c);
// Blocked: occupied, unknown, or outside the grid (the robot may not go there; rays stop there).
bool blocked(const OccupancyMap& map, Cell c);
bool blocked_at(const OccupancyMap& map, Vec2 p_W);

// Ray cast through the grid (exact cell traversal): distance from `origin` to the first blocked
// cell's boundary along the ray, with the normal of the cell face that was crossed. nullopt if
// nothing is hit within max_range_m. A ray starting in a blocked cell hits at range 0.
std::optional<RayHit> cast_ray(const OccupancyMap& map, Vec2 origin, double direction_rad,
                               double max_range_m);

// Does a circle overlap any blocked cell? When it does and `contacts` is given, the nearest point
// of each overlapping cell is appended (world frame).
bool circle_hits_map(const OccupancyMap& map, const Circle& c, std::vector<Vec2>* contacts = nullptr);
bool ellipse_hits_map(const OccupancyMap& map, const Ellipse& e);

// Named places and the counter, from the map's sidecar YAML:
//   map: xavier_floor.yaml            # the map these places belong to (checked to exist)
//   counter: {x_m, y_m, theta_deg, size_x_m, size_y_m, height_m}
//   poses:
//     point_of_service: {x_m, y_m, theta_deg}   # required: where the head of the line stands
//     attendant: {x_m, y_m, theta_deg}          # required
//     lab_home: {...}, ...                      # any others
struct Places {
  std::string map_file;  // as written in the file (relative to it)
  Box2 counter;
  double counter_height_m = 1.05;
  std::map<std::string, Pose2> poses;

  // Throws std::out_of_range naming the place if absent.
  const Pose2& pose(const std::string& name) const;
  bool has(const std::string& name) const { return poses.count(name) != 0; }
};

Places load_places(const std::filesystem::path& yaml_path);
void save_places(const Places& places, const std::filesystem::path& yaml_path);
// "<dir>/<stem>.places.yaml" for "<dir>/<stem>.yaml".
std::filesystem::path places_path_for(const std::filesystem::path& map_yaml_path);

}  // namespace lineup::map
