#pragma once
// Personal space of a person standing in line (paper, Section 2): a radius over the direction
// relative to the body's facing, 0 = straight ahead, pi = straight behind, the same on the left
// and the right. The table is a list of knots (direction, radius) from 0 to pi; between knots the
// radius is cosine-eased (r is C1, periodic, and never leaves the range of its two knots).
//
// DEFAULTS ARE LABELLED ESTIMATES, NOT THE PAPER'S MEASUREMENTS: the paper's Figure 3 is not in
// our copy of the text. front 0.65 m, front-diagonal 0.55, side 0.45, back-diagonal 0.40, back
// 0.40, from the proxemics literature (Hall's personal zone 0.45-1.2 m; queues keep 0.6-1.2 m
// centre to centre; /work/shared/notes/personal-space.md and docs/line_model.md). Replace them in
// config/personal_space.yaml.
//
// A plain library: no middleware.
#include <string>
#include <vector>

#include "lineup/line_model/geometry.hpp"

namespace lineup::line {

struct RadiusKnot {
  double direction_rad = 0.0;  // from the body's facing, 0..pi
  double radius_m = 0.0;
};

class PersonalSpace {
 public:
  // The labelled estimate (see above).
  PersonalSpace();
  // Knots from direction 0 to pi, strictly increasing, radii in (0, 5] m. Throws
  // std::invalid_argument naming the knot and the rule it breaks.
  explicit PersonalSpace(std::vector<RadiusKnot> knots);
  // The five-direction table (front, 45, 90, 135 degrees, back).
  static PersonalSpace from_radii(double front_m, double front_diagonal_m, double side_m,
                                  double back_diagonal_m, double back_m);

  // bearing_rad: direction of interest relative to the person's facing (any value; wrapped).
  double radius_m(double bearing_rad) const;
  // Radius of the person at `self` toward the point `other` (a coincident point: the front).
  double radius_toward_m(const Pose2& self, Vec2 other) const;

  const std::vector<RadiusKnot>& knots() const { return knots_; }
  double max_radius_m() const;
  double min_radius_m() const;

 private:
  std::vector<RadiusKnot> knots_;
};

// The five default radii, as named in the config file and docs (all estimates).
struct DefaultRadii {
  static constexpr double kFrontM = 0.65;
  static constexpr double kFrontDiagonalM = 0.55;
  static constexpr double kSideM = 0.45;
  static constexpr double kBackDiagonalM = 0.40;
  static constexpr double kBackM = 0.40;
};

// Reads config/personal_space.yaml (format in docs/line_model.md). Strict: unknown keys, missing
// keys and bad values throw std::runtime_error naming the file and the key, e.g.
// "config/personal_space.yaml: radii[2].radius_m: must be a number in (0, 5] (got -1)".
PersonalSpace load_personal_space(const std::string& path);
// The same from YAML text; `name` stands for the file in messages.
PersonalSpace parse_personal_space(const std::string& yaml_text, const std::string& name);

}  // namespace lineup::line
