#include "lineup/hal/camera/stereo_calibration.hpp"

#include <opencv2/calib3d.hpp>
#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>

#include <stdexcept>

namespace lineup::hal::camera {

namespace {

cv::Mat view(const MonoFrame& f) {
  return cv::Mat(static_cast<int>(f.height), static_cast<int>(f.width), CV_8UC1,
                 const_cast<std::uint8_t*>(f.data.data()), f.step);
}

std::vector<double> flat(const cv::Mat& m) {
  cv::Mat d;
  m.convertTo(d, CV_64F);
  d = d.reshape(1, 1);
  return std::vector<double>(d.begin<double>(), d.end<double>());
}

bool find_corners(const cv::Mat& image, const cv::Size& pattern, std::vector<cv::Point2f>& corners) {
  if (!cv::findChessboardCorners(image, pattern, corners, cv::CALIB_CB_ADAPTIVE_THRESH | cv::CALIB_CB_NORMALIZE_IMAGE))
    return false;
  cv::cornerSubPix(image, corners, cv::Size(11, 11), cv::Size(-1, -1),
                   cv::TermCriteria(cv::TermCriteria::EPS + cv::TermCriteria::COUNT, 50, 1e-3));
  return true;
}

}  // namespace

StereoCalibrationResult calibrate_stereo(const std::vector<LabelledPair>& pairs, const Chessboard& board,
                                         std::size_t min_pairs) {
  if (board.inner_cols < 2 || board.inner_rows < 2 || board.square_m <= 0)
    throw std::runtime_error("chessboard: need at least 2x2 inner corners and a positive square size");
  if (pairs.empty()) throw std::runtime_error("no image pairs");
  const cv::Size pattern(board.inner_cols, board.inner_rows);
  const cv::Size size(static_cast<int>(pairs.front().left.width), static_cast<int>(pairs.front().left.height));
  std::vector<cv::Point3f> grid;
  for (int r = 0; r < board.inner_rows; ++r)
    for (int c = 0; c < board.inner_cols; ++c)
      grid.emplace_back(static_cast<float>(c * board.square_m), static_cast<float>(r * board.square_m), 0.0f);

  StereoCalibrationResult out;
  std::vector<std::vector<cv::Point3f>> object;
  std::vector<std::vector<cv::Point2f>> left_points, right_points;
  for (const auto& p : pairs) {
    for (const MonoFrame* f : {&p.left, &p.right})
      if (static_cast<int>(f->width) != size.width || static_cast<int>(f->height) != size.height)
        throw std::runtime_error(p.label + ": " + std::to_string(f->width) + "x" + std::to_string(f->height) +
                                 " image, the first pair is " + std::to_string(size.width) + "x" +
                                 std::to_string(size.height));
    std::vector<cv::Point2f> l, r;
    const bool found_l = find_corners(view(p.left), pattern, l);
    const bool found_r = found_l && find_corners(view(p.right), pattern, r);
    if (!found_l || !found_r) {
      out.skipped.push_back(p.label + ": chessboard not found in the " + (found_l ? "right" : "left") + " image");
      continue;
    }
    object.push_back(grid);
    left_points.push_back(std::move(l));
    right_points.push_back(std::move(r));
  }
  out.pairs_used = object.size();
  if (out.pairs_used < min_pairs) {
    std::string why;
    for (const auto& s : out.skipped) why += "\n  " + s;
    throw std::runtime_error("the chessboard (" + std::to_string(board.inner_cols) + "x" +
                             std::to_string(board.inner_rows) + " inner corners) was found in both images of " +
                             std::to_string(out.pairs_used) + " pairs, at least " + std::to_string(min_pairs) +
                             " are needed" + why);
  }

  cv::Mat K1, D1, K2, D2, R, T, E, F, R1, R2, P1, P2, Q;
  std::vector<cv::Mat> rv, tv;
  const int mono_flags = cv::CALIB_FIX_K3;
  out.left_rms_px = cv::calibrateCamera(object, left_points, size, K1, D1, rv, tv, mono_flags);
  out.right_rms_px = cv::calibrateCamera(object, right_points, size, K2, D2, rv, tv, mono_flags);
  const double rms = cv::stereoCalibrate(object, left_points, right_points, K1, D1, K2, D2, size, R, T, E, F,
                                         cv::CALIB_FIX_INTRINSIC,
                                         cv::TermCriteria(cv::TermCriteria::COUNT + cv::TermCriteria::EPS, 100, 1e-6));
  cv::stereoRectify(K1, D1, K2, D2, size, R, T, R1, R2, P1, P2, Q, cv::CALIB_ZERO_DISPARITY, 0.0);

  auto& c = out.file;
  c.image_width = size.width;
  c.image_height = size.height;
  c.K1 = flat(K1);
  c.D1 = flat(D1);
  c.K2 = flat(K2);
  c.D2 = flat(D2);
  c.R = flat(R);
  c.T = flat(T);
  c.R1 = flat(R1);
  c.R2 = flat(R2);
  c.P1 = flat(P1);
  c.P2 = flat(P2);
  c.rms_px = rms;
  if (c.P2.at(3) >= 0)
    throw std::runtime_error("the right camera is not to the right of the left one (P2[0][3] >= 0): left and right swapped?");
  return out;
}

}  // namespace lineup::hal::camera
