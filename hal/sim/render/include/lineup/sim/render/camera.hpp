#pragma once
// The simulated stereo pair on the pan-tilt head: intrinsics, mounting and rigid transforms.
//
// Frames (REP 103): world W and robot R have z up; the robot's x points forward, y left. The
// head frame P turns with pan about the robot's z (counter-clockwise > 0, 0 = straight ahead);
// the tilt frame T turns about P's y by tilt (> 0 looks down, as in idl/head.idl). The optical
// frames CL (left camera) and CR (right camera) have z forward, x right, y down. The pair is
// rectified by construction: both cameras have the same intrinsics and parallel optical axes,
// CR is CL shifted by baseline_m along CL's +x.
//
//   X_WCL = X_WR * X_RP(pan) * X_PT(tilt) * X_TCL

#include <array>
#include <cstdint>

#include "lineup/sim/types.hpp"

namespace lineup::sim::render {

struct Vec3 {
  double x = 0.0;
  double y = 0.0;
  double z = 0.0;
};

// A rigid transform X_AB: p_A = rotation * p_B + translation_m. rotation is row-major.
struct Transform3 {
  std::array<double, 9> rotation{1, 0, 0, 0, 1, 0, 0, 0, 1};
  Vec3 translation_m;

  Vec3 apply(const Vec3& p_B) const;
  Vec3 rotate(const Vec3& v_B) const;
  Transform3 inverse() const;
  Transform3 operator*(const Transform3& X_BC) const;
};

// The robot's pose on the floor as a 3-D transform X_WR.
Transform3 robot_in_world(const Pose2& X_WR);

struct HeadState {
  double pan_rad = 0.0;   // counter-clockwise > 0
  double tilt_rad = 0.0;  // > 0 looks down
};

// Where the head and the cameras sit on the robot.
struct StereoMount {
  double pan_axis_x_m = 0.0;      // pan axis in the robot frame (forward of the base centre)
  double pan_axis_y_m = 0.0;      // (to the left)
  double tilt_axis_z_m = 1.20;    // tilt axis above the floor (Xavier's head)
  double camera_forward_m = 0.0;  // midpoint of the two optical centres, in the tilt frame
  double camera_up_m = 0.0;
};

struct CameraIntrinsics {
  int width_px = 0;
  int height_px = 0;
  double fx_px = 0.0;
  double fy_px = 0.0;
  double cx_px = 0.0;  // principal point; pixel centres are at integer coordinates
  double cy_px = 0.0;
};

struct StereoCameraConfig {
  int width_px = 640;
  int height_px = 480;
  double focal_px = 500.0;  // fx = fy; 500 px at 640 wide is a 65 degree horizontal field
  double cx_px = -1.0;      // < 0: the image centre, (width_px - 1) / 2
  double cy_px = -1.0;      // < 0: (height_px - 1) / 2
  double baseline_m = 0.12;
  double noise_sigma = 2.0;      // Gaussian image noise, grey levels (0 = none)
  std::uint64_t noise_seed = 1;  // combined with each render's frame seed
  double max_depth_m = 30.0;     // surfaces deeper than this (optical z) are not seen: background
  int supersample = 1;           // n x n rays per pixel (grey levels averaged), 1..4
  int threads = 1;               // rows split over this many threads, 1..64; same result for any
  // Keep what each pixel was given while the cameras stand still, and trace again only where a
  // person moved, came or went (same images, bit for bit; one renderer per camera pair).
  bool background_cache = true;
  StereoMount mount;

  // Throws std::invalid_argument naming the field and the expected range.
  void validate() const;
  // The same camera at a lower (or higher) resolution: sizes, focal length and principal point
  // scaled by `factor` (e.g. 0.5 renders 320x240 with the same field of view).
  StereoCameraConfig scaled(double factor) const;
  CameraIntrinsics intrinsics() const;
};

// Camera poses in the world for the given robot pose and head state.
Transform3 left_camera_in_world(const StereoMount& mount, double baseline_m, const Pose2& X_WR,
                                const HeadState& head);
Transform3 right_camera_in_world(const StereoMount& mount, double baseline_m, const Pose2& X_WR,
                                 const HeadState& head);

}  // namespace lineup::sim::render
