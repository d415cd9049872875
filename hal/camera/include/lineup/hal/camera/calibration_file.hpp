#pragma once
// The stereo calibration file: what `lineup calibrate` writes and the real stereo backends
// (`v4l2`, `replay`) read to rectify the raw pair. OpenCV FileStorage YAML (`%YAML:1.0`) with
// the matrices of cv::stereoCalibrate and cv::stereoRectify:
//
//   image_width, image_height     pixels of the raw images
//   K1, D1, K2, D2                intrinsics and distortion (OpenCV's model, 4..14 coefficients)
//   R, T                          right camera from left: x_right = R x_left + T (T in metres)
//   R1, R2, P1, P2                rectifying rotations and the rectified projections (3x4)
//   rms_px                        reprojection error of the calibration
//
// Plain numbers here (row-major): the header needs no OpenCV.

#include <memory>
#include <string>
#include <vector>

#include "lineup/hal/camera.hpp"

namespace lineup::hal::camera {

struct StereoCalibrationFile {
  int image_width = 0, image_height = 0;
  std::vector<double> K1, D1, K2, D2;  // 3x3, 1xN
  std::vector<double> R, T;            // 3x3, 3x1
  std::vector<double> R1, R2, P1, P2;  // 3x3, 3x3, 3x4, 3x4
  double rms_px = 0.0;
};

// Throws std::runtime_error "<path>: key '<key>': <what is wrong>" for a missing file, a missing
// key, a matrix of the wrong shape, or a geometry that cannot be a rectified pair (the right
// camera must lie along +x of the left one after rectification).
StereoCalibrationFile load_calibration_file(const std::string& path);
void save_calibration_file(const std::string& path, const StereoCalibrationFile& c);
// The rectified pair's pinhole model (fx, fy, cx, cy from P1; baseline -P2[0][3] / P2[0][0]).
StereoCalibration rectified(const StereoCalibrationFile& c);

// Maps raw pairs to rectified ones (cv::initUndistortRectifyMap once, cv::remap per pair).
class Rectifier {
 public:
  explicit Rectifier(const StereoCalibrationFile& c);
  ~Rectifier();
  Rectifier(const Rectifier&) = delete;
  Rectifier& operator=(const Rectifier&) = delete;
  // Rectifies `raw` (left or right) in place: same size, step = width. Throws
  // std::invalid_argument when its size is not the calibration's.
  void rectify(bool left_side, MonoFrame& raw) const;
  const StereoCalibration& calibration() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace lineup::hal::camera
