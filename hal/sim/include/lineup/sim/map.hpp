#pragma once
// The simulator's floor plan is lineup_map's occupancy grid and places (hal/map,
// lineup/map/occupancy_map.hpp), the same files navigation reads; these names bring it into
// lineup::sim.

#include <lineup/map/occupancy_map.hpp>

#include "lineup/sim/geometry.hpp"
#include "lineup/sim/types.hpp"

namespace lineup::sim {

using map::Cell;
using map::kFree;
using map::kOccupied;
using map::kUnknown;
using map::Places;

using map::blocked;
using map::blocked_at;
using map::cast_ray;
using map::cell_centre;
using map::cell_of;
using map::circle_hits_map;
using map::ellipse_hits_map;
using map::load_map;
using map::load_places;
using map::places_path_for;
using map::save_map;
using map::save_places;

}  // namespace lineup::sim
