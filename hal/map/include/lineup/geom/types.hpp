#pragma once
// Planar vocabulary shared by the simulator, the map and navigation: SI units, x and y on the
// floor, angles counter-clockwise.

namespace lineup::geom {

struct Vec2 {
  double x_m = 0.0;
  double y_m = 0.0;
};

struct Pose2 {
  double x_m = 0.0;
  double y_m = 0.0;
  double theta_rad = 0.0;  // heading, counter-clockwise from +x
};

}  // namespace lineup::geom
