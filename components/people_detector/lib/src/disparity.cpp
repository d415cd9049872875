#include "disparity.hpp"

#include <cmath>

#include <opencv2/calib3d.hpp>
#include <opencv2/core.hpp>

namespace lineup::people_detection::detail {

struct DisparityMatcher::Impl {
  DisparityConfig config;
  cv::Ptr<cv::StereoMatcher> matcher;
  cv::Mat disp16;
};

DisparityMatcher::DisparityMatcher(const DisparityConfig& config) : impl_(std::make_unique<Impl>()) {
  impl_->config = config;
  const int bs = config.block_size_px;
  if (config.matcher == MatcherKind::kSgbm) {
    impl_->matcher = cv::StereoSGBM::create(0, config.num_disparities, bs, 8 * bs * bs,
                                            32 * bs * bs, config.disp12_max_diff_px, 63,
                                            config.uniqueness_ratio_pct, config.speckle_window_px,
                                            config.speckle_range_px, cv::StereoSGBM::MODE_SGBM);
  } else {
    auto bm = cv::StereoBM::create(config.num_disparities, bs);
    bm->setUniquenessRatio(config.uniqueness_ratio_pct);
    bm->setSpeckleWindowSize(config.speckle_window_px);
    bm->setSpeckleRange(config.speckle_range_px);
    bm->setDisp12MaxDiff(config.disp12_max_diff_px);
    bm->setTextureThreshold(10);
    impl_->matcher = bm;
  }
}

DisparityMatcher::~DisparityMatcher() = default;

bool DisparityMatcher::compute(const MonoImageView& left, const MonoImageView& right,
                               DisparityImage& out, std::string& reason) {
  const cv::Mat l(left.height_px, left.width_px, CV_8UC1,
                  const_cast<std::uint8_t*>(left.data.data()));
  const cv::Mat r(right.height_px, right.width_px, CV_8UC1,
                  const_cast<std::uint8_t*>(right.data.data()));
  try {
    impl_->matcher->compute(l, r, impl_->disp16);
  } catch (const cv::Exception& e) {
    reason = std::string("stereo matcher failed: ") + e.what();
    return false;
  }
  const cv::Mat& d = impl_->disp16;
  if (d.type() != CV_16SC1 || d.rows != left.height_px || d.cols != left.width_px) {
    reason = "stereo matcher returned an unexpected disparity image";
    return false;
  }
  out.width_px = d.cols;
  out.height_px = d.rows;
  out.disparity_px.resize(static_cast<std::size_t>(d.rows) * static_cast<std::size_t>(d.cols));
  for (int v = 0; v < d.rows; ++v) {
    const auto* row = d.ptr<short>(v);
    float* o = out.disparity_px.data() + static_cast<std::size_t>(v) * d.cols;
    for (int u = 0; u < d.cols; ++u) o[u] = row[u] > 0 ? static_cast<float>(row[u]) / 16.0f : 0.0f;
  }
  return true;
}

}  // namespace lineup::people_detection::detail
