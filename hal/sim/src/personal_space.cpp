#include "lineup/sim/personal_space.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "lineup/sim/geometry.hpp"

namespace lineup::sim {

double PersonalSpace::radius_m(double bearing_rad) const {
  const double table[5] = {front_m, front_diagonal_m, side_m, back_diagonal_m, back_m};
  const double a = std::abs(wrap_angle(bearing_rad));  // [0, pi]
  const double x = std::clamp(a / (std::numbers::pi / 4.0), 0.0, 4.0);
  const int i = std::min(3, static_cast<int>(x));
  const double t = x - i;
  const double w = 0.5 * (1.0 - std::cos(std::numbers::pi * t));
  return table[i] + (table[i + 1] - table[i]) * w;
}

double PersonalSpace::radius_toward_m(const Pose2& self, Vec2 other) const {
  return radius_m(heading_to(position(self), other) - self.theta_rad);
}

Spacing line_spacing(const PersonalSpace& ps, const Pose2& ahead, const Pose2& behind) {
  const double r_a = ps.radius_toward_m(ahead, position(behind));
  const double r_b = ps.radius_toward_m(behind, position(ahead));
  return {std::max(r_a, r_b), r_a + r_b};
}

}  // namespace lineup::sim
