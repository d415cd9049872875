#pragma once
// Internal: vector arithmetic and ray-solid intersections for the renderer.
// Rays are o + t * d with d not necessarily unit length; every intersection returns the ray
// parameter t of the entry point, so depth along the optical axis is t when d's optical-z is 1.

#include <cmath>
#include <limits>

#include "lineup/sim/render/camera.hpp"
#include "lineup/sim/render/image.hpp"

namespace lineup::sim::render::detail {

inline constexpr double kInf = std::numeric_limits<double>::infinity();
inline constexpr double kMinT = 1e-6;  // hits closer than this are ignored (origin inside)

inline Vec3 operator+(const Vec3& a, const Vec3& b) { return {a.x + b.x, a.y + b.y, a.z + b.z}; }
inline Vec3 operator-(const Vec3& a, const Vec3& b) { return {a.x - b.x, a.y - b.y, a.z - b.z}; }
inline Vec3 operator*(double s, const Vec3& a) { return {s * a.x, s * a.y, s * a.z}; }
inline double dot(const Vec3& a, const Vec3& b) { return a.x * b.x + a.y * b.y + a.z * b.z; }
inline double norm(const Vec3& a) { return std::sqrt(dot(a, a)); }
inline Vec3 normalized(const Vec3& a) {
  const double n = norm(a);
  return n > 0.0 ? (1.0 / n) * a : a;
}

// A vertical elliptic cylinder with flat caps: semi-axis a1 along the horizontal unit vector
// (e1x, e1y), semi-axis a2 along its left perpendicular (-e1y, e1x), z from z0 to z1.
struct VCylinder {
  double cx = 0.0;
  double cy = 0.0;
  double e1x = 1.0;
  double e1y = 0.0;
  double inv_a1 = 1.0;
  double inv_a2 = 1.0;
  double z0 = 0.0;
  double z1 = 1.0;
  BodyPart part = BodyPart::kNone;

  static VCylinder circle(double x, double y, double r, double zb, double zt, BodyPart p) {
    VCylinder c;
    c.cx = x;
    c.cy = y;
    c.inv_a1 = c.inv_a2 = 1.0 / r;
    c.z0 = zb;
    c.z1 = zt;
    c.part = p;
    return c;
  }
};

struct Sphere {
  Vec3 c;
  double r = 0.0;
};

// Entry of the ray into the cylinder, if it is in (kMinT, t_max). Outward normal in n.
inline bool intersect(const VCylinder& c, const Vec3& o, const Vec3& d, double t_max, double& t,
                      Vec3& n) {
  const double qx = o.x - c.cx;
  const double qy = o.y - c.cy;
  const double q1 = (qx * c.e1x + qy * c.e1y) * c.inv_a1;
  const double q2 = (-qx * c.e1y + qy * c.e1x) * c.inv_a2;
  const double d1 = (d.x * c.e1x + d.y * c.e1y) * c.inv_a1;
  const double d2 = (-d.x * c.e1y + d.y * c.e1x) * c.inv_a2;
  const double a = d1 * d1 + d2 * d2;
  const double b = q1 * d1 + q2 * d2;
  const double cc = q1 * q1 + q2 * q2 - 1.0;
  double ts0 = -kInf;
  double ts1 = kInf;
  if (a < 1e-18) {
    if (cc > 0.0) return false;
  } else {
    const double disc = b * b - a * cc;
    if (disc < 0.0) return false;
    const double s = std::sqrt(disc);
    ts0 = (-b - s) / a;
    ts1 = (-b + s) / a;
  }
  double tz0 = -kInf;
  double tz1 = kInf;
  if (std::abs(d.z) < 1e-15) {
    if (o.z < c.z0 || o.z > c.z1) return false;
  } else {
    const double inv = 1.0 / d.z;
    tz0 = (c.z0 - o.z) * inv;
    tz1 = (c.z1 - o.z) * inv;
    if (tz0 > tz1) std::swap(tz0, tz1);
  }
  const double tin = ts0 > tz0 ? ts0 : tz0;
  const double tout = ts1 < tz1 ? ts1 : tz1;
  if (tin > tout || tin < kMinT || tin >= t_max) return false;
  t = tin;
  if (ts0 >= tz0) {
    const double p1 = q1 + t * d1;
    const double p2 = q2 + t * d2;
    // Gradient of (l1/a1)^2 + (l2/a2)^2 in world coordinates.
    const double g1 = p1 * c.inv_a1;
    const double g2 = p2 * c.inv_a2;
    const double gx = g1 * c.e1x - g2 * c.e1y;
    const double gy = g1 * c.e1y + g2 * c.e1x;
    const double inv_len = 1.0 / std::sqrt(gx * gx + gy * gy);
    n = {gx * inv_len, gy * inv_len, 0.0};
  } else {
    n = {0.0, 0.0, d.z > 0.0 ? -1.0 : 1.0};
  }
  return true;
}

inline bool intersect(const Sphere& s, const Vec3& o, const Vec3& d, double t_max, double& t,
                      Vec3& n) {
  const Vec3 q = o - s.c;
  const double a = dot(d, d);
  const double b = dot(q, d);
  const double cc = dot(q, q) - s.r * s.r;
  const double disc = b * b - a * cc;
  if (disc < 0.0) return false;
  const double t0 = (-b - std::sqrt(disc)) / a;
  if (t0 < kMinT || t0 >= t_max) return false;
  t = t0;
  n = (1.0 / s.r) * (q + t * d);
  return true;
}

// Entry and exit of the ray through the infinite vertical circular cylinder (x-cx)^2+(y-cy)^2=r^2.
inline bool vertical_circle_span(double cx, double cy, double r, const Vec3& o, const Vec3& d,
                                 double& t0, double& t1) {
  const double qx = o.x - cx;
  const double qy = o.y - cy;
  const double a = d.x * d.x + d.y * d.y;
  const double cc = qx * qx + qy * qy - r * r;
  if (a < 1e-18) {
    if (cc > 0.0) return false;
    t0 = -kInf;
    t1 = kInf;
    return true;
  }
  const double b = qx * d.x + qy * d.y;
  const double disc = b * b - a * cc;
  if (disc < 0.0) return false;
  const double s = std::sqrt(disc);
  t0 = (-b - s) / a;
  t1 = (-b + s) / a;
  return true;
}

}  // namespace lineup::sim::render::detail
