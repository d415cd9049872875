#pragma once
// Personal space of a person standing in line, as a radius over the direction relative to the
// body's facing (0 = straight ahead, pi = straight behind; symmetric left/right).
//
// ESTIMATE, not the paper's measurements (its Figure 3 is not in our copy): front 0.65 m,
// front-diagonal 0.55, side 0.45, back-diagonal 0.40, back 0.40, interpolated smoothly
// (cosine-eased between the five directions, so r is C1 and stays between neighbouring values).
// See docs/simulator.md and /work/shared/notes/personal-space.md. Replaceable per scenario.
//
// A line is a chain of personal spaces (paper, Section 2, Figure 1): for A ahead of B,
//   closest  = max(r_A(toward B), r_B(toward A))   (overlapping, neither inside the other's space)
//   farthest = r_A(toward B) + r_B(toward A)       (touching)

#include "lineup/sim/types.hpp"

namespace lineup::sim {

struct PersonalSpace {
  double front_m = 0.65;
  double front_diagonal_m = 0.55;
  double side_m = 0.45;
  double back_diagonal_m = 0.40;
  double back_m = 0.40;

  // bearing_rad: direction of interest relative to the person's facing (any value, wrapped).
  double radius_m(double bearing_rad) const;
  // Radius of the person at `self` toward the point `other`.
  double radius_toward_m(const Pose2& self, Vec2 other) const;
};

struct Spacing {
  double closest_m = 0.0;
  double farthest_m = 0.0;
};

// Closest and farthest centre-to-centre spacing between `ahead` and `behind`, for the
// directions between them as they stand.
Spacing line_spacing(const PersonalSpace& ps, const Pose2& ahead, const Pose2& behind);

}  // namespace lineup::sim
