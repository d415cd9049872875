#pragma once
// Stereo calibration from chessboard image pairs (`lineup calibrate`): corners found in both
// images of each pair, each camera calibrated, then cv::stereoCalibrate with the intrinsics
// fixed and cv::stereoRectify. A plain function; OpenCV stays in the .cpp.

#include <string>
#include <utility>
#include <vector>

#include "lineup/hal/camera.hpp"
#include "lineup/hal/camera/calibration_file.hpp"

namespace lineup::hal::camera {

struct Chessboard {
  int inner_cols = 9;    // inner corners along a row
  int inner_rows = 6;    // inner corners along a column
  double square_m = 0.025;
};

struct StereoCalibrationResult {
  StereoCalibrationFile file;           // rms_px = stereoCalibrate's reprojection error
  std::size_t pairs_used = 0;
  std::vector<std::string> skipped;     // "<pair label>: <why>"
  double left_rms_px = 0.0, right_rms_px = 0.0;  // of each camera alone
};

struct LabelledPair {
  std::string label;  // for messages, e.g. the file names
  MonoFrame left, right;
};

// Throws std::runtime_error when the images differ in size or fewer than `min_pairs` pairs show
// the whole board in both images (the message lists why each pair was skipped).
StereoCalibrationResult calibrate_stereo(const std::vector<LabelledPair>& pairs, const Chessboard& board,
                                         std::size_t min_pairs = 4);

}  // namespace lineup::hal::camera
