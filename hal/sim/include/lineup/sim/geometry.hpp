#pragma once
// The simulator's 2-D geometry is lineup_map's (hal/map, lineup/geom/geometry.hpp); these names
// bring it into lineup::sim.

#include <lineup/geom/geometry.hpp>

#include "lineup/sim/types.hpp"

namespace lineup::sim {

using geom::Box2;
using geom::Circle;
using geom::Ellipse;
using geom::RayHit;

using geom::closest_point;
using geom::compose;
using geom::contains;
using geom::cross;
using geom::dot;
using geom::heading_to;
using geom::intersect;
using geom::inverse;
using geom::norm;
using geom::operator*;
using geom::operator+;
using geom::operator-;
using geom::overlaps;
using geom::position;
using geom::to_body;
using geom::to_world;
using geom::unit;
using geom::wrap_angle;

}  // namespace lineup::sim
