#include "lineup/people_detection/head_mount.hpp"

#include <cmath>

namespace lineup::people_detection {

namespace {

constexpr double kPi = 3.14159265358979323846;

// L's origin (the left optical centre) in the pan frame P: R_y(tilt) t_TCL.
void left_centre_in_pan(const HeadMount& m, const HeadAngles& h, double baseline_m, double& x,
                        double& y, double& z) {
  const double c = std::cos(h.tilt_rad), s = std::sin(h.tilt_rad);
  const double fx = m.camera_forward_m, fy = m.camera_lateral_m + 0.5 * baseline_m,
               fz = m.camera_up_m;
  x = c * fx + s * fz;
  y = fy;
  z = -s * fx + c * fz;
}

}  // namespace

CameraLevel camera_level(const HeadMount& mount, const HeadAngles& head, double baseline_m) {
  double x = 0.0, y = 0.0, z = 0.0;
  left_centre_in_pan(mount, head, baseline_m, x, y, z);
  return CameraLevel{mount.tilt_axis_z_m + z, head.tilt_rad};
}

LevelToRobot::LevelToRobot(const HeadMount& mount, const HeadAngles& head, double baseline_m)
    : pan_(head.pan_rad), c_(std::cos(head.pan_rad)), s_(std::sin(head.pan_rad)),
      tx_(mount.pan_axis_x_m), ty_(mount.pan_axis_y_m) {
  double z = 0.0;
  left_centre_in_pan(mount, head, baseline_m, ox_, oy_, z);
}

FloorPoint LevelToRobot::point(double x_L_m, double z_L_m) const {
  const double px = ox_ + z_L_m;  // L's z is P's x, L's x is P's -y
  const double py = oy_ - x_L_m;
  return {tx_ + c_ * px - s_ * py, ty_ + s_ * px + c_ * py};
}

double LevelToRobot::heading(double orientation_L_rad) const {
  // facing (f_x, f_z) in L is (f_z, -f_x) in P: atan2(-f_x, f_z) = -orientation_L.
  return std::remainder(pan_ - orientation_L_rad, 2.0 * kPi);
}

double LevelToRobot::axis(double angle_L_rad) const {
  // direction (cos a, sin a) in L's (x, z) is (sin a, -cos a) in P: angle a - pi/2.
  double a = std::fmod(angle_L_rad - 0.5 * kPi + pan_, kPi);
  if (a < 0.0) a += kPi;
  if (a >= kPi) a -= kPi;
  return a;
}

RobotFrameDetection LevelToRobot::transform(const Detection& d) const {
  RobotFrameDetection r;
  r.position = point(d.x_m, d.z_m);
  r.chest_height_m = d.chest_height_m;
  r.theta_rad = heading(d.orientation_rad);
  r.chest_angle_rad = axis(d.chest.angle_rad);
  r.head = d.head.found ? point(d.head.x_m, d.head.z_m) : r.position;
  r.range_m = std::hypot(r.position.x_m, r.position.y_m);
  return r;
}

}  // namespace lineup::people_detection
