#include "lineup/sim/render/camera.hpp"

#include <cmath>
#include <stdexcept>
#include <string>

namespace lineup::sim::render {

namespace {

Transform3 rotation_z(double a) {
  const double c = std::cos(a);
  const double s = std::sin(a);
  Transform3 X;
  X.rotation = {c, -s, 0, s, c, 0, 0, 0, 1};
  return X;
}

Transform3 rotation_y(double a) {
  const double c = std::cos(a);
  const double s = std::sin(a);
  Transform3 X;
  X.rotation = {c, 0, s, 0, 1, 0, -s, 0, c};
  return X;
}

Transform3 translation(double x, double y, double z) {
  Transform3 X;
  X.translation_m = {x, y, z};
  return X;
}

// Optical frame (z forward, x right, y down) in a body frame (x forward, y left, z up).
Transform3 optical_in_body() {
  Transform3 X;
  X.rotation = {0, 0, 1, -1, 0, 0, 0, -1, 0};
  return X;
}

Transform3 camera_in_world(const StereoMount& mount, double lateral_m, const Pose2& X_WR,
                           const HeadState& head) {
  const Transform3 X_RP = translation(mount.pan_axis_x_m, mount.pan_axis_y_m, mount.tilt_axis_z_m) *
                          rotation_z(head.pan_rad);
  const Transform3 X_PT = rotation_y(head.tilt_rad);
  const Transform3 X_TC =
      translation(mount.camera_forward_m, lateral_m, mount.camera_up_m) * optical_in_body();
  return robot_in_world(X_WR) * X_RP * X_PT * X_TC;
}

[[noreturn]] void bad(const std::string& field, const std::string& expected, double value) {
  throw std::invalid_argument("stereo camera config: " + field + " must be " + expected + " (got " +
                              std::to_string(value) + ")");
}

}  // namespace

Vec3 Transform3::rotate(const Vec3& v) const {
  const auto& r = rotation;
  return {r[0] * v.x + r[1] * v.y + r[2] * v.z, r[3] * v.x + r[4] * v.y + r[5] * v.z,
          r[6] * v.x + r[7] * v.y + r[8] * v.z};
}

Vec3 Transform3::apply(const Vec3& p) const {
  const Vec3 v = rotate(p);
  return {v.x + translation_m.x, v.y + translation_m.y, v.z + translation_m.z};
}

Transform3 Transform3::inverse() const {
  Transform3 X;
  const auto& r = rotation;
  X.rotation = {r[0], r[3], r[6], r[1], r[4], r[7], r[2], r[5], r[8]};
  const Vec3 t = X.rotate(translation_m);
  X.translation_m = {-t.x, -t.y, -t.z};
  return X;
}

Transform3 Transform3::operator*(const Transform3& X_BC) const {
  Transform3 X;
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 3; ++j) {
      double s = 0.0;
      for (int k = 0; k < 3; ++k) s += rotation[3 * i + k] * X_BC.rotation[3 * k + j];
      X.rotation[3 * i + j] = s;
    }
  }
  X.translation_m = apply(X_BC.translation_m);
  return X;
}

Transform3 robot_in_world(const Pose2& X_WR) {
  Transform3 X = rotation_z(X_WR.theta_rad);
  X.translation_m = {X_WR.x_m, X_WR.y_m, 0.0};
  return X;
}

Transform3 left_camera_in_world(const StereoMount& mount, double baseline_m, const Pose2& X_WR,
                                const HeadState& head) {
  return camera_in_world(mount, 0.5 * baseline_m, X_WR, head);
}

Transform3 right_camera_in_world(const StereoMount& mount, double baseline_m, const Pose2& X_WR,
                                 const HeadState& head) {
  return camera_in_world(mount, -0.5 * baseline_m, X_WR, head);
}

void StereoCameraConfig::validate() const {
  if (width_px < 8 || width_px > 8192) bad("width_px", "in [8, 8192]", width_px);
  if (height_px < 8 || height_px > 8192) bad("height_px", "in [8, 8192]", height_px);
  if (!(focal_px > 0.0) || !std::isfinite(focal_px)) bad("focal_px", "> 0", focal_px);
  if (!(baseline_m > 0.0) || baseline_m > 10.0) bad("baseline_m", "in (0, 10]", baseline_m);
  if (!(noise_sigma >= 0.0) || noise_sigma > 100.0) bad("noise_sigma", "in [0, 100]", noise_sigma);
  if (!(max_depth_m > 0.0)) bad("max_depth_m", "> 0", max_depth_m);
  if (supersample < 1 || supersample > 4) bad("supersample", "in [1, 4]", supersample);
  if (threads < 1 || threads > 64) bad("threads", "in [1, 64]", threads);
  if (!std::isfinite(cx_px)) bad("cx_px", "finite (< 0 for the image centre)", cx_px);
  if (!std::isfinite(cy_px)) bad("cy_px", "finite (< 0 for the image centre)", cy_px);
  if (!(mount.tilt_axis_z_m > 0.0)) bad("mount.tilt_axis_z_m", "> 0", mount.tilt_axis_z_m);
}

StereoCameraConfig StereoCameraConfig::scaled(double factor) const {
  if (!(factor > 0.0)) bad("scale factor", "> 0", factor);
  StereoCameraConfig c = *this;
  const CameraIntrinsics k = intrinsics();
  c.width_px = static_cast<int>(std::lround(width_px * factor));
  c.height_px = static_cast<int>(std::lround(height_px * factor));
  c.focal_px = focal_px * factor;
  // Pixel centres at integer coordinates: the image edge (-0.5) stays the image edge.
  c.cx_px = cx_px < 0.0 ? -1.0 : (k.cx_px + 0.5) * factor - 0.5;
  c.cy_px = cy_px < 0.0 ? -1.0 : (k.cy_px + 0.5) * factor - 0.5;
  return c;
}

CameraIntrinsics StereoCameraConfig::intrinsics() const {
  CameraIntrinsics k;
  k.width_px = width_px;
  k.height_px = height_px;
  k.fx_px = focal_px;
  k.fy_px = focal_px;
  k.cx_px = cx_px < 0.0 ? 0.5 * (width_px - 1) : cx_px;
  k.cy_px = cy_px < 0.0 ? 0.5 * (height_px - 1) : cy_px;
  return k;
}

}  // namespace lineup::sim::render
