#include "lineup/sim/line_path.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <stdexcept>

namespace lineup::sim {

namespace {
constexpr double kExtension_m = 60.0;  // straight continuation beyond the last point
}

LinePath::LinePath(std::vector<Vec2> points) : points_(std::move(points)) {
  if (points_.size() < 2) throw std::invalid_argument("a line path needs at least two points");
  // Drop repeated points, then extend straight beyond the end.
  std::vector<Vec2> clean{points_.front()};
  for (std::size_t i = 1; i < points_.size(); ++i) {
    if (norm(points_[i] - clean.back()) > 1e-9) clean.push_back(points_[i]);
  }
  if (clean.size() < 2) throw std::invalid_argument("a line path needs two distinct points");
  const Vec2 d = clean.back() - clean[clean.size() - 2];
  clean.push_back(clean.back() + (kExtension_m / norm(d)) * d);
  points_ = std::move(clean);
  s_m_.resize(points_.size());
  s_m_[0] = 0.0;
  for (std::size_t i = 1; i < points_.size(); ++i) s_m_[i] = s_m_[i - 1] + norm(points_[i] - points_[i - 1]);
}

LinePath LinePath::arc(Vec2 head, double direction_rad, double curvature_rad_per_m, double length_m) {
  std::vector<Vec2> pts{head};
  if (curvature_rad_per_m == 0.0) {
    pts.push_back(head + length_m * unit(direction_rad));
    return LinePath(std::move(pts));
  }
  constexpr double kStep_m = 0.05;
  const int n = std::max(1, static_cast<int>(std::ceil(length_m / kStep_m)));
  const double r = 1.0 / curvature_rad_per_m;
  // Centre of the turning circle is to the left (curvature > 0) of the start direction.
  const Vec2 centre = head + r * unit(direction_rad + std::numbers::pi / 2.0);
  for (int i = 1; i <= n; ++i) {
    const double s = length_m * i / n;
    const double phi = direction_rad - std::numbers::pi / 2.0 + s * curvature_rad_per_m;
    pts.push_back(centre + r * unit(phi));
  }
  return LinePath(std::move(pts));
}

LinePath LinePath::polyline(std::vector<Vec2> points) { return LinePath(std::move(points)); }

std::size_t LinePath::segment_of(double s_m) const {
  const auto it = std::upper_bound(s_m_.begin(), s_m_.end(), s_m);
  const auto i = static_cast<std::size_t>(std::max<std::ptrdiff_t>(0, (it - s_m_.begin()) - 1));
  return std::min(i, points_.size() - 2);
}

Vec2 LinePath::at(double s_m) const {
  const std::size_t i = segment_of(s_m);
  const double len = s_m_[i + 1] - s_m_[i];
  const double t = (s_m - s_m_[i]) / len;
  return points_[i] + t * (points_[i + 1] - points_[i]);
}

double LinePath::direction_at(double s_m) const {
  const std::size_t i = segment_of(s_m);
  return heading_to(points_[i], points_[i + 1]);
}

double LinePath::project(Vec2 p, double* lateral_m) const {
  double best_d = std::numeric_limits<double>::infinity();
  double best_s = 0.0;
  for (std::size_t i = 0; i + 1 < points_.size(); ++i) {
    const Vec2 a = points_[i];
    const Vec2 ab = points_[i + 1] - a;
    const double t = std::clamp(dot(p - a, ab) / dot(ab, ab), 0.0, 1.0);
    const double d = norm(p - (a + t * ab));
    if (d < best_d) {
      best_d = d;
      best_s = s_m_[i] + t * (s_m_[i + 1] - s_m_[i]);
    }
  }
  if (lateral_m) *lateral_m = best_d;
  return best_s;
}

double LinePath::first_at_distance(double from_s_m, Vec2 centre, double distance_m) const {
  const Vec2 start = at(from_s_m);
  if (norm(start - centre) >= distance_m) return from_s_m;
  for (std::size_t i = segment_of(from_s_m); i + 1 < points_.size(); ++i) {
    const double s0 = std::max(from_s_m, s_m_[i]);
    const Vec2 a = at(s0);
    const Vec2 b = points_[i + 1];
    const Vec2 ab = b - a;
    const double len = norm(ab);
    if (len <= 0.0) continue;
    const Vec2 u = (1.0 / len) * ab;
    // |a + t u - centre| = distance, leaving the circle: the larger root.
    const Vec2 ac = a - centre;
    const double bq = dot(ac, u);
    const double cq = dot(ac, ac) - distance_m * distance_m;
    const double disc = bq * bq - cq;
    if (disc < 0.0) continue;
    const double t = -bq + std::sqrt(disc);
    if (t >= 0.0 && t <= len) return s0 + t;
  }
  return s_m_.back();
}

Slot place_behind(const LinePath& path, const PersonalSpace& ps, const Pose2& ahead, double ahead_s_m,
                  double spacing_fraction, double facing_offset_rad) {
  const Vec2 a = position(ahead);
  double dir = path.direction_at(ahead_s_m);  // direction from `ahead` to the one behind
  Slot slot;
  for (int iter = 0; iter < 30; ++iter) {
    const double r_a = ps.radius_m(dir - ahead.theta_rad);
    const double r_b = ps.radius_m(-facing_offset_rad);  // the one behind faces `ahead`, turned by the offset
    slot.spacing = {std::max(r_a, r_b), r_a + r_b};
    slot.spacing_m = slot.spacing.closest_m + spacing_fraction * (slot.spacing.farthest_m - slot.spacing.closest_m);
    slot.s_m = path.first_at_distance(ahead_s_m, a, slot.spacing_m);
    const Vec2 b = path.at(slot.s_m);
    const double new_dir = heading_to(a, b);
    const bool converged = std::abs(wrap_angle(new_dir - dir)) < 1e-13;
    dir = new_dir;
    slot.pose = {b.x_m, b.y_m, wrap_angle(dir + std::numbers::pi + facing_offset_rad)};
    if (converged) break;
  }
  // Report the spacing for the final directions.
  slot.spacing = line_spacing(ps, ahead, slot.pose);
  return slot;
}

}  // namespace lineup::sim
