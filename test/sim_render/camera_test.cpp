// Camera mounting and intrinsics of the simulated stereo pair.
#include <catch2/catch.hpp>

#include <cmath>
#include <stdexcept>

#include "lineup/sim/render/camera.hpp"

namespace lr = lineup::sim::render;
using lineup::sim::Pose2;

namespace {

void check_vec(const lr::Vec3& a, const lr::Vec3& b, double tol = 1e-9) {
  CHECK(a.x == Approx(b.x).margin(tol));
  CHECK(a.y == Approx(b.y).margin(tol));
  CHECK(a.z == Approx(b.z).margin(tol));
}

}  // namespace

TEST_CASE("optical frame looks along the robot's x at head height", "[camera]") {
  const lr::StereoMount mount;  // tilt axis at 1.2 m, cameras on it
  const lr::Transform3 X_WCL = lr::left_camera_in_world(mount, 0.12, Pose2{1.0, 2.0, 0.0}, {});
  const lr::Transform3 X_WCR = lr::right_camera_in_world(mount, 0.12, Pose2{1.0, 2.0, 0.0}, {});
  // Left camera 6 cm to the robot's left (+y), right camera 6 cm to its right.
  check_vec(X_WCL.translation_m, {1.0, 2.06, 1.2});
  check_vec(X_WCR.translation_m, {1.0, 1.94, 1.2});
  // Optical z forward (+x), x right (-y), y down (-z).
  check_vec(X_WCL.rotate({0, 0, 1}), {1, 0, 0});
  check_vec(X_WCL.rotate({1, 0, 0}), {0, -1, 0});
  check_vec(X_WCL.rotate({0, 1, 0}), {0, 0, -1});
  // The right camera is the left one shifted by the baseline along its optical +x.
  const lr::Vec3 p = X_WCL.inverse().apply(X_WCR.translation_m);
  check_vec(p, {0.12, 0.0, 0.0});
}

TEST_CASE("pan turns left, positive tilt looks down, robot heading composes", "[camera]") {
  const lr::StereoMount mount;
  const double half_pi = std::acos(0.0);
  // Robot facing +y, head panned +90 degrees: the cameras look along -x.
  const lr::Transform3 X =
      lr::left_camera_in_world(mount, 0.12, Pose2{0, 0, half_pi}, {half_pi, 0});
  check_vec(X.rotate({0, 0, 1}), {-1, 0, 0});
  // Tilt +30 degrees: the optical axis points down by 30 degrees.
  const double tilt = 30.0 * half_pi / 90.0;
  const lr::Transform3 Y = lr::left_camera_in_world(mount, 0.12, Pose2{}, {0.0, tilt});
  check_vec(Y.rotate({0, 0, 1}), {std::cos(tilt), 0.0, -std::sin(tilt)});
  // Composition and inverse.
  const lr::Transform3 I = Y * Y.inverse();
  check_vec(I.apply({0.3, -0.2, 0.7}), {0.3, -0.2, 0.7});
}

TEST_CASE("camera offset in the tilt frame moves with the tilt", "[camera]") {
  lr::StereoMount mount;
  mount.camera_forward_m = 0.1;
  const double tilt = std::acos(0.0);  // straight down
  const lr::Transform3 X = lr::left_camera_in_world(mount, 0.0 + 1e-9, Pose2{}, {0.0, tilt});
  check_vec(X.translation_m, {0.0, 0.0, 1.1}, 1e-6);
}

TEST_CASE("config validation names the field; scaling keeps the field of view", "[camera]") {
  lr::StereoCameraConfig c;
  CHECK_NOTHROW(c.validate());
  const lr::CameraIntrinsics k = c.intrinsics();
  CHECK(k.cx_px == 319.5);
  CHECK(k.cy_px == 239.5);
  c.baseline_m = 0.0;
  CHECK_THROWS_WITH(c.validate(), Catch::Contains("baseline_m"));
  c = {};
  c.supersample = 9;
  CHECK_THROWS_WITH(c.validate(), Catch::Contains("supersample"));
  c = {};
  const lr::StereoCameraConfig half = c.scaled(0.5);
  CHECK(half.width_px == 320);
  CHECK(half.height_px == 240);
  CHECK(half.focal_px == 250.0);
  CHECK(half.intrinsics().cx_px == 159.5);
}
