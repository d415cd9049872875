#pragma once
// Planar vocabulary of the line model: points and poses in one frame (the map, usually), SI units,
// angles counter-clockwise from +x in radians.
#include <cmath>
#include <numbers>

namespace lineup::line {

struct Vec2 {
  double x_m = 0.0;
  double y_m = 0.0;
};

struct Pose2 {
  double x_m = 0.0;
  double y_m = 0.0;
  double theta_rad = 0.0;
};

inline constexpr double kPi = std::numbers::pi;

inline Vec2 operator+(Vec2 a, Vec2 b) { return {a.x_m + b.x_m, a.y_m + b.y_m}; }
inline Vec2 operator-(Vec2 a, Vec2 b) { return {a.x_m - b.x_m, a.y_m - b.y_m}; }
inline Vec2 operator*(double s, Vec2 a) { return {s * a.x_m, s * a.y_m}; }
inline double dot(Vec2 a, Vec2 b) { return a.x_m * b.x_m + a.y_m * b.y_m; }
inline double cross(Vec2 a, Vec2 b) { return a.x_m * b.y_m - a.y_m * b.x_m; }
inline double norm(Vec2 a) { return std::hypot(a.x_m, a.y_m); }
inline Vec2 unit(double theta_rad) { return {std::cos(theta_rad), std::sin(theta_rad)}; }
inline Vec2 position(const Pose2& p) { return {p.x_m, p.y_m}; }
inline double heading(Vec2 from, Vec2 to) { return std::atan2(to.y_m - from.y_m, to.x_m - from.x_m); }

// Wraps to [-pi, pi).
inline double wrap_angle(double a_rad) {
  const double two_pi = 2.0 * kPi;
  double a = std::fmod(a_rad + kPi, two_pi);
  if (a < 0.0) a += two_pi;
  return a - kPi;
}

// p_W = X_WB * p_B.
inline Vec2 to_world(const Pose2& X_WB, Vec2 p_B) {
  const double c = std::cos(X_WB.theta_rad), s = std::sin(X_WB.theta_rad);
  return {X_WB.x_m + c * p_B.x_m - s * p_B.y_m, X_WB.y_m + s * p_B.x_m + c * p_B.y_m};
}
// p_B = X_WB^-1 * p_W.
inline Vec2 to_body(const Pose2& X_WB, Vec2 p_W) {
  const double c = std::cos(X_WB.theta_rad), s = std::sin(X_WB.theta_rad);
  const double dx = p_W.x_m - X_WB.x_m, dy = p_W.y_m - X_WB.y_m;
  return {c * dx + s * dy, -s * dx + c * dy};
}
// X_AC = X_AB * X_BC.
inline Pose2 compose(const Pose2& X_AB, const Pose2& X_BC) {
  const Vec2 p = to_world(X_AB, {X_BC.x_m, X_BC.y_m});
  return {p.x_m, p.y_m, wrap_angle(X_AB.theta_rad + X_BC.theta_rad)};
}
// X_BA = X_AB^-1.
inline Pose2 inverse(const Pose2& X_AB) {
  const double c = std::cos(X_AB.theta_rad), s = std::sin(X_AB.theta_rad);
  return {-(c * X_AB.x_m + s * X_AB.y_m), s * X_AB.x_m - c * X_AB.y_m, wrap_angle(-X_AB.theta_rad)};
}

}  // namespace lineup::line
