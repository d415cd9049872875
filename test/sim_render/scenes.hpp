#pragma once
// Test scenes for the renderer: occupancy maps built in code and people with fixed seeds.

#include <cmath>
#include <cstdint>
#include <string>
#include <vector>

#include "lineup/sim/types.hpp"

namespace lineup::sim::render::test {

// An empty map of w x h metres, origin (x0, y0), with `border` cells of wall around it.
inline OccupancyMap room_map(double w_m, double h_m, double x0_m = 0.0, double y0_m = 0.0,
                             int border = 2, double res_m = 0.05) {
  OccupancyMap m;
  m.name = "test_room";
  m.resolution_m = res_m;
  m.origin = {x0_m, y0_m, 0.0};
  m.width = static_cast<int>(std::lround(w_m / res_m));
  m.height = static_cast<int>(std::lround(h_m / res_m));
  m.occupancy.assign(static_cast<std::size_t>(m.width) * m.height, 0);
  for (int r = 0; r < m.height; ++r) {
    for (int c = 0; c < m.width; ++c) {
      if (c < border || r < border || c >= m.width - border || r >= m.height - border) {
        m.occupancy[static_cast<std::size_t>(r) * m.width + c] = 100;
      }
    }
  }
  return m;
}

// Marks the cells of the rectangle [x0, x1) x [y0, y1) (world metres) occupied.
inline void fill(OccupancyMap& m, double x0, double y0, double x1, double y1,
                 std::uint8_t v = 100) {
  for (int r = 0; r < m.height; ++r) {
    for (int c = 0; c < m.width; ++c) {
      const double x = m.origin.x_m + (c + 0.5) * m.resolution_m;
      const double y = m.origin.y_m + (r + 0.5) * m.resolution_m;
      if (x >= x0 && x < x1 && y >= y0 && y < y1) {
        m.occupancy[static_cast<std::size_t>(r) * m.width + c] = v;
      }
    }
  }
}

inline Person person(std::uint32_t id, double x, double y, double theta, std::uint32_t seed = 0) {
  Person p;
  p.id = id;
  p.pose = {x, y, theta};
  p.body.texture_seed = seed;
  return p;
}

}  // namespace lineup::sim::render::test
