#pragma once
// Small occupancy maps built in code for the navigation tests (5 cm cells, origin at 0, 0).
#include <lineup/map/occupancy_map.hpp>

#include <string>

namespace lineup::nav::test {

inline map::OccupancyMap empty_room(double size_x_m, double size_y_m, const std::string& name = "room") {
  map::OccupancyMap m;
  m.name = name;
  m.resolution_m = 0.05;
  m.width = static_cast<int>(size_x_m / m.resolution_m + 0.5);
  m.height = static_cast<int>(size_y_m / m.resolution_m + 0.5);
  m.occupancy.assign(static_cast<std::size_t>(m.width) * m.height, map::kFree);
  for (int c = 0; c < m.width; ++c) {  // a wall all round, one cell thick
    m.occupancy[c] = map::kOccupied;
    m.occupancy[static_cast<std::size_t>(m.height - 1) * m.width + c] = map::kOccupied;
  }
  for (int r = 0; r < m.height; ++r) {
    m.occupancy[static_cast<std::size_t>(r) * m.width] = map::kOccupied;
    m.occupancy[static_cast<std::size_t>(r) * m.width + m.width - 1] = map::kOccupied;
  }
  return m;
}

// Fills the box [x0, x1] x [y0, y1] (metres) with `value`.
inline void fill(map::OccupancyMap& m, double x0, double y0, double x1, double y1, std::uint8_t value = map::kOccupied) {
  for (int r = 0; r < m.height; ++r) {
    for (int c = 0; c < m.width; ++c) {
      const auto p = map::cell_centre(m, {c, r});
      if (p.x_m >= x0 && p.x_m <= x1 && p.y_m >= y0 && p.y_m <= y1) {
        m.occupancy[static_cast<std::size_t>(r) * m.width + c] = value;
      }
    }
  }
}

// Two 4 x 4 m rooms side by side (x 0..4 and 4.2..8.2), a 0.2 m wall between them at x 4..4.2
// with a door of `door_m` centred at y = 2.
inline map::OccupancyMap two_rooms(double door_m) {
  auto m = empty_room(8.2, 4.0, "two_rooms");
  fill(m, 4.0, 0.0, 4.2, 2.0 - door_m / 2.0);
  fill(m, 4.0, 2.0 + door_m / 2.0, 4.2, 4.0);
  return m;
}

}  // namespace lineup::nav::test
