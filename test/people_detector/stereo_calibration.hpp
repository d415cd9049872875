#pragma once
// A rectified pinhole calibration in msg::CameraCalibration form, as stereo_camera publishes it
// (docs/components/stereo_camera.md), for tests that build camera/stereo samples themselves.
#include <lineup/msg/camera.hpp>

#include <cstdint>

namespace lineup::test {

inline void rectified_calibration(msg::CameraCalibration& c, double f_px, double cx_px,
                                  double cy_px, double baseline_m, std::uint32_t width,
                                  std::uint32_t height, bool right) {
  c.K() = {f_px, 0.0, cx_px, 0.0, f_px, cy_px, 0.0, 0.0, 1.0};
  c.D().fill(0.0);
  c.R() = {1.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 1.0};
  c.P() = {f_px, 0.0, cx_px, right ? -f_px * baseline_m : 0.0, 0.0, f_px, cy_px, 0.0,
           0.0,  0.0, 1.0,   0.0};
  c.baseline_m(baseline_m);
  c.width(width);
  c.height(height);
  c.distortion_model(msg::CALIBRATION_DISTORTION_NONE);
  c.valid(1);
}

}  // namespace lineup::test
