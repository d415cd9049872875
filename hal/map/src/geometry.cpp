#include "lineup/geom/geometry.hpp"

#include <algorithm>
#include <numbers>

namespace lineup::geom {

double wrap_angle(double a_rad) {
  constexpr double kTwoPi = 2.0 * std::numbers::pi;
  double r = std::fmod(a_rad + std::numbers::pi, kTwoPi);
  if (r < 0.0) r += kTwoPi;
  return r - std::numbers::pi;
}

Vec2 to_world(const Pose2& X_WB, Vec2 p_B) {
  const double c = std::cos(X_WB.theta_rad);
  const double s = std::sin(X_WB.theta_rad);
  return {X_WB.x_m + c * p_B.x_m - s * p_B.y_m, X_WB.y_m + s * p_B.x_m + c * p_B.y_m};
}

Vec2 to_body(const Pose2& X_WB, Vec2 p_W) {
  const double c = std::cos(X_WB.theta_rad);
  const double s = std::sin(X_WB.theta_rad);
  const double dx = p_W.x_m - X_WB.x_m;
  const double dy = p_W.y_m - X_WB.y_m;
  return {c * dx + s * dy, -s * dx + c * dy};
}

Pose2 compose(const Pose2& X_AB, const Pose2& X_BC) {
  const Vec2 p = to_world(X_AB, {X_BC.x_m, X_BC.y_m});
  return {p.x_m, p.y_m, wrap_angle(X_AB.theta_rad + X_BC.theta_rad)};
}

Pose2 inverse(const Pose2& X_AB) {
  const double c = std::cos(X_AB.theta_rad);
  const double s = std::sin(X_AB.theta_rad);
  return {-(c * X_AB.x_m + s * X_AB.y_m), -(-s * X_AB.x_m + c * X_AB.y_m), wrap_angle(-X_AB.theta_rad)};
}

namespace {

// Smallest t >= 0 with |o + t d| = 1 for a ray starting outside the unit circle (d need not be
// a unit vector). nullopt if it misses or starts inside.
std::optional<double> unit_circle_entry(Vec2 o, Vec2 d) {
  const double a = dot(d, d);
  const double b = 2.0 * dot(o, d);
  const double c = dot(o, o) - 1.0;
  if (c < 0.0) return std::nullopt;  // inside
  const double disc = b * b - 4.0 * a * c;
  if (disc < 0.0 || a == 0.0) return std::nullopt;
  const double t = (-b - std::sqrt(disc)) / (2.0 * a);
  if (t < 0.0) return std::nullopt;
  return t;
}

}  // namespace

std::optional<RayHit> intersect(Vec2 origin, double direction_rad, double max_range_m, const Circle& c) {
  if (c.radius_m <= 0.0) return std::nullopt;
  const Vec2 o = (1.0 / c.radius_m) * (origin - c.centre);
  const Vec2 d = (1.0 / c.radius_m) * unit(direction_rad);
  const auto t = unit_circle_entry(o, d);
  if (!t || *t > max_range_m) return std::nullopt;
  const Vec2 hit = origin + *t * unit(direction_rad);
  return RayHit{*t, (1.0 / c.radius_m) * (hit - c.centre)};
}

std::optional<RayHit> intersect(Vec2 origin, double direction_rad, double max_range_m, const Ellipse& e) {
  if (e.a_m <= 0.0 || e.b_m <= 0.0) return std::nullopt;
  const Pose2 X_WE{e.centre.x_m, e.centre.y_m, e.theta_rad};
  const Vec2 o_E = to_body(X_WE, origin);
  const Vec2 u = unit(direction_rad - e.theta_rad);
  const Vec2 o{o_E.x_m / e.a_m, o_E.y_m / e.b_m};
  const Vec2 d{u.x_m / e.a_m, u.y_m / e.b_m};
  const auto t = unit_circle_entry(o, d);
  if (!t || *t > max_range_m) return std::nullopt;
  const Vec2 hit_E = o_E + *t * u;
  Vec2 n_E{hit_E.x_m / (e.a_m * e.a_m), hit_E.y_m / (e.b_m * e.b_m)};
  n_E = (1.0 / norm(n_E)) * n_E;
  const double c = std::cos(e.theta_rad);
  const double s = std::sin(e.theta_rad);
  return RayHit{*t, {c * n_E.x_m - s * n_E.y_m, s * n_E.x_m + c * n_E.y_m}};
}

bool contains(const Ellipse& e, Vec2 p) {
  const Vec2 q = to_body({e.centre.x_m, e.centre.y_m, e.theta_rad}, p);
  const double x = q.x_m / e.a_m;
  const double y = q.y_m / e.b_m;
  return x * x + y * y <= 1.0;
}

bool contains(const Box2& b, Vec2 p) {
  const Vec2 q = to_body(b.centre, p);
  return std::abs(q.x_m) <= 0.5 * b.size_x_m && std::abs(q.y_m) <= 0.5 * b.size_y_m;
}

namespace {

// Closest point on the axis-aligned ellipse (x/e0)^2 + (y/e1)^2 = 1, e0 >= e1 > 0, to (y0, y1)
// with y0, y1 >= 0. The closest point x satisfies x_i = e_i^2 y_i / (t + e_i^2) for the root t
// of F(t) = sum (e_i y_i / (t + e_i^2))^2 - 1, which is monotone for t > -e1^2: found by
// bisection (Eberly, "Distance from a point to an ellipse").
Vec2 closest_first_quadrant(double e0, double e1, double y0, double y1) {
  if (y1 > 0.0) {
    if (y0 > 0.0) {
      const double z0 = y0 / e0;
      const double z1 = y1 / e1;
      const double g = z0 * z0 + z1 * z1 - 1.0;
      if (g == 0.0) return {y0, y1};
      const double r0 = (e0 / e1) * (e0 / e1);
      const double n0 = r0 * z0;
      double s0 = z1 - 1.0;
      double s1 = g < 0.0 ? 0.0 : std::hypot(n0, z1) - 1.0;
      double s = 0.0;
      for (int i = 0; i < 200; ++i) {
        s = 0.5 * (s0 + s1);
        if (s == s0 || s == s1) break;
        const double ratio0 = n0 / (s + r0);
        const double ratio1 = z1 / (s + 1.0);
        const double gs = ratio0 * ratio0 + ratio1 * ratio1 - 1.0;
        if (gs > 0.0) {
          s0 = s;
        } else if (gs < 0.0) {
          s1 = s;
        } else {
          break;
        }
      }
      return {r0 * y0 / (s + r0), y1 / (s + 1.0)};
    }
    return {0.0, e1};
  }
  const double numer0 = e0 * y0;
  const double denom0 = e0 * e0 - e1 * e1;
  if (numer0 < denom0) {
    const double xde0 = numer0 / denom0;
    return {e0 * xde0, e1 * std::sqrt(std::max(0.0, 1.0 - xde0 * xde0))};
  }
  return {e0, 0.0};
}

}  // namespace

Vec2 closest_point(const Ellipse& e, Vec2 p) {
  const Pose2 X_WE{e.centre.x_m, e.centre.y_m, e.theta_rad};
  Vec2 q = to_body(X_WE, p);
  const bool swap = e.a_m < e.b_m;
  double e0 = e.a_m;
  double e1 = e.b_m;
  if (swap) {
    std::swap(e0, e1);
    std::swap(q.x_m, q.y_m);
  }
  Vec2 c = closest_first_quadrant(e0, e1, std::abs(q.x_m), std::abs(q.y_m));
  c.x_m = std::copysign(c.x_m, q.x_m);
  c.y_m = std::copysign(c.y_m, q.y_m);
  if (swap) std::swap(c.x_m, c.y_m);
  return to_world(X_WE, c);
}

bool overlaps(const Circle& c, const Ellipse& e, Vec2* contact) {
  if (contains(e, c.centre)) {
    if (contact) *contact = e.centre;
    return true;
  }
  const Vec2 q = closest_point(e, c.centre);
  if (norm(q - c.centre) < c.radius_m) {
    if (contact) *contact = q;
    return true;
  }
  return false;
}

bool overlaps(const Circle& a, const Circle& b, Vec2* contact) {
  const Vec2 d = b.centre - a.centre;
  const double dist = norm(d);
  if (dist >= a.radius_m + b.radius_m) return false;
  if (contact) *contact = dist > 0.0 ? b.centre - (b.radius_m / dist) * d : b.centre;
  return true;
}

}  // namespace lineup::geom
