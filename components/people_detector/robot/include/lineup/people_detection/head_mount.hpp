#pragma once
// From the detector's level frame to the robot frame, through the pan-tilt head. Plain C++, no
// middleware.
//
// Frames (REP 103, as the simulator's camera model, hal/sim/render/camera.hpp):
//   R  robot ("base"): on the floor under the base centre, x forward, y left, z up.
//   P  pan frame: at (pan_axis_x_m, pan_axis_y_m, tilt_axis_z_m) in R, turned by pan about z
//      (counter-clockwise > 0).
//   T  tilt frame: P turned by tilt about P's y (> 0 looks down).
//   CL left optical frame (x right, y down, z forward): its centre at (camera_forward_m,
//      camera_lateral_m + baseline_m / 2, camera_up_m) in T; the right camera is baseline_m
//      further right.
//   L  the detector's level frame (lineup/people_detection/detector.hpp): origin at CL's
//      centre, x = CL's x, y straight down, z forward along the floor (P's x).
// So p_R = t_RP + R_z(pan) (o_P + (z_L, -x_L, -y_L)), with o_P = R_y(tilt) t_TCL.

#include <cstdint>

#include "lineup/people_detection/detector.hpp"

namespace lineup::people_detection {

// Where the head and the stereo pair sit on the robot (defaults: the simulator's mount).
struct HeadMount {
  double pan_axis_x_m = 0.0;   // pan axis, forward of the base centre
  double pan_axis_y_m = 0.0;   // ... to the left
  double tilt_axis_z_m = 1.20;  // tilt axis above the floor
  double camera_forward_m = 0.0;  // midpoint of the two optical centres, in the tilt frame
  double camera_lateral_m = 0.0;  // (to the left)
  double camera_up_m = 0.0;
};

struct HeadAngles {
  double pan_rad = 0.0;   // counter-clockwise > 0
  double tilt_rad = 0.0;  // > 0 looks down
};

// The left camera's height above the floor and tilt, as the detector wants them.
CameraLevel camera_level(const HeadMount& mount, const HeadAngles& head, double baseline_m);

// A point on the floor in the robot frame.
struct FloorPoint {
  double x_m = 0.0;
  double y_m = 0.0;
};

// A detection of the level frame L turned into the robot frame R.
struct RobotFrameDetection {
  FloorPoint position;       // chest ellipse centre on the floor
  double chest_height_m = 0.0;
  double theta_rad = 0.0;    // facing direction, counter-clockwise from R's +x, (-pi, pi]
  double chest_angle_rad = 0.0;  // major axis, counter-clockwise from R's +x, [0, pi)
  FloorPoint head;           // head circle centre (= position when no head was found)
  double range_m = 0.0;      // distance of position from the base centre
};

class LevelToRobot {
 public:
  LevelToRobot(const HeadMount& mount, const HeadAngles& head, double baseline_m);
  FloorPoint point(double x_L_m, double z_L_m) const;
  // orientation_rad of detector.hpp (atan2(facing_x, facing_z) in L) to a heading in R.
  double heading(double orientation_L_rad) const;
  // A major-axis angle of detector.hpp (from L's +x towards +z) to R, in [0, pi).
  double axis(double angle_L_rad) const;
  RobotFrameDetection transform(const Detection& d) const;

 private:
  double pan_ = 0.0, c_ = 1.0, s_ = 0.0;
  double ox_ = 0.0, oy_ = 0.0;  // L's origin in P (x, y)
  double tx_ = 0.0, ty_ = 0.0;  // P's origin in R
};

}  // namespace lineup::people_detection
