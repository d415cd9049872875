#pragma once
// The shape of a line of people: a path from the point of service (s = 0) away from the counter,
// straight, curved (an arc) or a polyline, extended straight beyond its end. People stand on it,
// each at a centre-to-centre distance from the one ahead that lies between the closest and the
// farthest personal-space spacing.

#include <vector>

#include "lineup/sim/geometry.hpp"
#include "lineup/sim/personal_space.hpp"

namespace lineup::sim {

class LinePath {
 public:
  LinePath() = default;
  // From `head` along direction_rad, turning left by curvature_rad_per_m (negative: right).
  static LinePath arc(Vec2 head, double direction_rad, double curvature_rad_per_m, double length_m = 40.0);
  // Through `points`, the first being the head of the line.
  static LinePath polyline(std::vector<Vec2> points);

  Vec2 at(double s_m) const;
  double direction_at(double s_m) const;  // direction of increasing s (away from the counter)
  // Arc length of the path point nearest to p; lateral distance in *lateral_m if given.
  double project(Vec2 p, double* lateral_m = nullptr) const;
  // The first s >= from_s_m at which the path is at least distance_m from `centre`.
  double first_at_distance(double from_s_m, Vec2 centre, double distance_m) const;
  const std::vector<Vec2>& points() const { return points_; }

 private:
  explicit LinePath(std::vector<Vec2> points);
  std::size_t segment_of(double s_m) const;
  std::vector<Vec2> points_;
  std::vector<double> s_m_;  // arc length at each point
};

struct Slot {
  Pose2 pose;        // where to stand and which way to face
  double s_m = 0.0;  // arc length on the path
  Spacing spacing;   // closest and farthest spacing to the one ahead, for this pose
  double spacing_m = 0.0;
};

// Where someone stands behind `ahead` (at arc length ahead_s_m): at spacing
// closest + spacing_fraction * (farthest - closest), facing the one ahead turned by
// facing_offset_rad. The spacing and the direction depend on each other on a curved path; they
// are iterated to a fixed point.
Slot place_behind(const LinePath& path, const PersonalSpace& ps, const Pose2& ahead, double ahead_s_m,
                  double spacing_fraction, double facing_offset_rad);

}  // namespace lineup::sim
