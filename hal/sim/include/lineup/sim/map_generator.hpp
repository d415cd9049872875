#pragma once
// The standard floor plan, generated: a lab room, a corridor and a foyer with a coffee counter,
// 30 m x 20 m at 0.05 m/cell. `lineup_make_map <dir>` writes it as config/maps/xavier_floor.*;
// a test checks that the committed files equal what this function makes.

#include "lineup/sim/map.hpp"

namespace lineup::sim {

struct Floor {
  OccupancyMap map;
  Places places;
};

Floor make_xavier_floor();

// Writes <dir>/<map.name>.yaml, .pgm and .places.yaml.
void save_floor(const Floor& floor, const std::filesystem::path& dir);

}  // namespace lineup::sim
