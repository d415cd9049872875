#include "lineup/sim/map_generator.hpp"

#include <numbers>

namespace lineup::sim {

namespace {

struct Rect {
  double x0_m, y0_m, x1_m, y1_m;
};

void fill(OccupancyMap& map, const Rect& r, std::uint8_t value, bool only_unknown = false) {
  for (int row = 0; row < map.height; ++row) {
    for (int col = 0; col < map.width; ++col) {
      const Vec2 c = cell_centre(map, {col, row});
      if (c.x_m < r.x0_m || c.x_m > r.x1_m || c.y_m < r.y0_m || c.y_m > r.y1_m) continue;
      auto& cell = map.occupancy[static_cast<std::size_t>(row) * map.width + col];
      if (!only_unknown || cell == kUnknown) cell = value;
    }
  }
}

void fill_box(OccupancyMap& map, const Box2& b, std::uint8_t value) {
  for (int row = 0; row < map.height; ++row) {
    for (int col = 0; col < map.width; ++col) {
      if (contains(b, cell_centre(map, {col, row}))) {
        map.occupancy[static_cast<std::size_t>(row) * map.width + col] = value;
      }
    }
  }
}

Pose2 pose_deg(double x_m, double y_m, double theta_deg) {
  return {x_m, y_m, theta_deg * std::numbers::pi / 180.0};
}

}  // namespace

Floor make_xavier_floor() {
  Floor f;
  OccupancyMap& m = f.map;
  m.name = "xavier_floor";
  m.resolution_m = 0.05;
  m.origin = {0.0, 0.0, 0.0};
  m.width = 600;   // 30 m
  m.height = 400;  // 20 m
  m.occupancy.assign(static_cast<std::size_t>(m.width) * m.height, kUnknown);

  constexpr double kWall = 0.2;
  const Rect lab{1.0, 6.0, 9.0, 16.0};
  const Rect corridor{9.0, 9.0, 16.0, 11.0};
  const Rect foyer{16.0, 1.0, 29.0, 19.0};
  for (const Rect& r : {lab, corridor, foyer}) {
    fill(m, {r.x0_m - kWall, r.y0_m - kWall, r.x1_m + kWall, r.y1_m + kWall}, kOccupied, true);
  }
  for (const Rect& r : {lab, corridor, foyer}) fill(m, r, kFree);
  // Doorways out of the foyer (where people arrive and leave; beyond them is unknown).
  fill(m, {17.0, 0.8, 18.5, 1.0}, kFree);
  fill(m, {21.0, 19.0, 23.0, 19.2}, kFree);
  // A lab bench along the lab's north wall and a bench seat in the foyer.
  fill(m, {2.0, 14.5, 5.0, 15.3}, kOccupied);
  fill(m, {19.5, 1.0, 22.5, 1.5}, kOccupied);
  // The coffee counter: customers on its west side, the attendant behind it on the east.
  f.places.counter = Box2{{26.5, 14.0, 0.0}, 0.8, 3.0};
  f.places.counter_height_m = 1.05;
  fill_box(m, f.places.counter, kOccupied);

  f.places.map_file = "xavier_floor.yaml";
  auto& p = f.places.poses;
  p["lab_home"] = pose_deg(5.0, 11.0, 0.0);
  p["lab_door"] = pose_deg(9.6, 10.0, 0.0);
  p["foyer_entrance"] = pose_deg(16.6, 10.0, 0.0);
  p["counter"] = pose_deg(26.5, 14.0, 180.0);           // box centre, facing its customers
  p["point_of_service"] = pose_deg(25.6, 14.0, 0.0);    // 0.5 m from the counter's face, facing it
  p["attendant"] = pose_deg(27.5, 14.0, 180.0);
  p["line_approach"] = pose_deg(25.6, 12.5, 90.0);      // 1.5 m beside the point of service
  p["arrival"] = pose_deg(17.75, 1.6, 90.0);            // late joiners come in at the south door
  p["exit_waypoint"] = pose_deg(25.0, 16.4, 150.0);     // served people leave north of the line
  p["exit"] = pose_deg(22.0, 18.6, 90.0);
  p["line_side"] = pose_deg(23.0, 17.5, -90.0);         // late joiners who walk up from the side
  p["line_near"] = pose_deg(23.6, 16.0, -90.0);         // ... and those who stand 2 m off the line's end
  return f;
}

void save_floor(const Floor& floor, const std::filesystem::path& dir) {
  std::filesystem::create_directories(dir);
  const auto yaml = dir / (floor.map.name + ".yaml");
  save_map(floor.map, yaml);
  save_places(floor.places, places_path_for(yaml));
}

}  // namespace lineup::sim
