#pragma once
// 2-D geometry for the world model and navigation: angles, frames, circles, ellipses, boxes,
// ray intersections. A plain library (lineup_map), no middleware.

#include <cmath>
#include <optional>

#include "lineup/geom/types.hpp"

namespace lineup::geom {

inline Vec2 operator+(Vec2 a, Vec2 b) { return {a.x_m + b.x_m, a.y_m + b.y_m}; }
inline Vec2 operator-(Vec2 a, Vec2 b) { return {a.x_m - b.x_m, a.y_m - b.y_m}; }
inline Vec2 operator*(double s, Vec2 a) { return {s * a.x_m, s * a.y_m}; }
inline double dot(Vec2 a, Vec2 b) { return a.x_m * b.x_m + a.y_m * b.y_m; }
inline double cross(Vec2 a, Vec2 b) { return a.x_m * b.y_m - a.y_m * b.x_m; }
inline double norm(Vec2 a) { return std::hypot(a.x_m, a.y_m); }
inline Vec2 unit(double theta_rad) { return {std::cos(theta_rad), std::sin(theta_rad)}; }
inline Vec2 position(const Pose2& p) { return {p.x_m, p.y_m}; }
inline double heading_to(Vec2 from, Vec2 to) { return std::atan2(to.y_m - from.y_m, to.x_m - from.x_m); }

// Wraps to [-pi, pi).
double wrap_angle(double a_rad);

// p_W = X_WB * p_B (a point given in body frame B, expressed in the world).
Vec2 to_world(const Pose2& X_WB, Vec2 p_B);
// p_B = X_WB^-1 * p_W.
Vec2 to_body(const Pose2& X_WB, Vec2 p_W);
// X_AC = X_AB * X_BC.
Pose2 compose(const Pose2& X_AB, const Pose2& X_BC);
// X_BA = X_AB^-1.
Pose2 inverse(const Pose2& X_AB);

struct Circle {
  Vec2 centre;
  double radius_m = 0.0;
};

// Ellipse with semi-axis a along its local x (rotated by theta) and b along local y.
struct Ellipse {
  Vec2 centre;
  double theta_rad = 0.0;
  double a_m = 0.0;
  double b_m = 0.0;
};

// A rectangle rotated by centre.theta_rad; size along its local x and y.
struct Box2 {
  Pose2 centre;
  double size_x_m = 0.0;
  double size_y_m = 0.0;
};

struct RayHit {
  double range_m = 0.0;
  Vec2 normal;  // unit surface normal at the hit, pointing out of the obstacle
};

// First intersection of the ray origin + t * unit(direction), t in [0, max_range], with the
// shape's boundary, approached from outside. A ray starting inside the shape gives nullopt.
std::optional<RayHit> intersect(Vec2 origin, double direction_rad, double max_range_m, const Circle& c);
std::optional<RayHit> intersect(Vec2 origin, double direction_rad, double max_range_m, const Ellipse& e);

bool contains(const Ellipse& e, Vec2 p);
bool contains(const Box2& b, Vec2 p);

// Closest point on the ellipse boundary to p (exact up to ~1e-12 m).
Vec2 closest_point(const Ellipse& e, Vec2 p);

// Overlap of a circle with an ellipse; when they overlap, `contact` is the point of the ellipse
// nearest to the circle's centre (or the ellipse centre if the circle's centre is inside it).
bool overlaps(const Circle& c, const Ellipse& e, Vec2* contact = nullptr);
bool overlaps(const Circle& a, const Circle& b, Vec2* contact = nullptr);

}  // namespace lineup::geom
