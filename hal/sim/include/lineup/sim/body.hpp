#pragma once
// Bodies: drawing varied people, and where a body is at a given height above the floor (for the
// 2-D range sensors and collisions).
//
// Vertical layout used by the range sensors (the renderer may refine it):
//   legs   z in [0, 0.47 H]: two circles, leg_radius, leg_separation apart, under the chest centre
//   torso  z in [0.47 H, shoulder], shoulder = H - 2 head_radius - neck_length: chest ellipse,
//          semi-axes chest_depth/2 (forward) and shoulder_width/2 (sideways)
//   arms   z in [0.42 H, shoulder]: two circles, arm_radius, just outside the chest ellipse
// Collisions use the torso ellipse widened by the arms (the widest part at bumper height).

#include <cstdint>
#include <optional>
#include <utility>
#include <vector>

#include "lineup/sim/geometry.hpp"
#include "lineup/sim/rng.hpp"
#include "lineup/sim/types.hpp"

namespace lineup::sim {

struct BodyDistribution {
  std::pair<double, double> height_m{1.50, 1.95};      // uniform
  std::pair<double, double> girth{0.0, 1.0};           // 0 slim .. 1 broad (uniform)
  std::pair<double, double> head_radius_m{0.085, 0.105};
  double hat_probability = 0.15;
};

// Per-person overrides (scenario: line.bodies[i], people[i].body).
struct BodyOverride {
  std::optional<double> height_m;
  std::optional<double> girth;
  std::optional<double> head_radius_m;
  std::optional<bool> hat;
};

// Girth g in [0, 1] gives shoulder width 0.38 + 0.14 g m and chest depth 0.20 + 0.14 g m.
BodyShape draw_body(const BodyDistribution& dist, const BodyOverride& override_with, Rng& rng);

struct Footprint {
  std::vector<Circle> circles;
  std::optional<Ellipse> ellipse;
};

double crotch_height_m(const BodyShape& b);
double shoulder_height_m(const BodyShape& b);
// The person's cross-section at height z_m (empty above the head).
Footprint footprint_at_height(const Person& p, double z_m);
// The ellipse used for collisions and for checking that a person stands clear of walls.
Ellipse body_footprint(const Person& p);

}  // namespace lineup::sim
