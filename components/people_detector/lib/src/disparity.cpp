#include "disparity.hpp"

#include <algorithm>
#include <cmath>

#include <opencv2/calib3d.hpp>
#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>

namespace lineup::people_detection::detail {

namespace {

int sgbm_mode_of(SgbmMode m) {
  switch (m) {
    case SgbmMode::kHh:
      return cv::StereoSGBM::MODE_HH;
    case SgbmMode::kSgbm3Way:
      return cv::StereoSGBM::MODE_SGBM_3WAY;
    case SgbmMode::kHh4:
      return cv::StereoSGBM::MODE_HH4;
    case SgbmMode::kSgbm:
      break;
  }
  return cv::StereoSGBM::MODE_SGBM;
}

}  // namespace

struct DisparityMatcher::Impl {
  DisparityConfig config;
  cv::Ptr<cv::StereoMatcher> matcher;
  cv::Mat disp16;
  cv::Mat small_left, small_right;  // the downscaled pair (downscale 2 or row_step 2)
  cv::Mat padded_left, padded_right, padded_disp16;  // pad_left

  // The matcher on a pair, padded on the left when configured; disp16 is the pair's size.
  void match(const cv::Mat& left, const cv::Mat& right) {
    const int pad = config.pad_left ? config.min_disparity_px + config.num_disparities : 0;
    if (pad <= 0) {
      matcher->compute(left, right, disp16);
      return;
    }
    cv::copyMakeBorder(left, padded_left, 0, 0, pad, 0, cv::BORDER_REPLICATE);
    cv::copyMakeBorder(right, padded_right, 0, 0, pad, 0, cv::BORDER_REPLICATE);
    matcher->compute(padded_left, padded_right, padded_disp16);
    disp16 = padded_disp16.colRange(pad, pad + left.cols);
  }
};

DisparityMatcher::DisparityMatcher(const DisparityConfig& config) : impl_(std::make_unique<Impl>()) {
  impl_->config = config;
  const int bs = config.block_size_px;
  if (config.matcher == MatcherKind::kSgbm) {
    impl_->matcher = cv::StereoSGBM::create(
        config.min_disparity_px, config.num_disparities, bs, 8 * bs * bs, 32 * bs * bs,
        config.disp12_max_diff_px, 63, config.uniqueness_ratio_pct, config.speckle_window_px,
        config.speckle_range_px, sgbm_mode_of(config.sgbm_mode));
  } else {
    auto bm = cv::StereoBM::create(config.num_disparities, bs);
    bm->setMinDisparity(config.min_disparity_px);
    bm->setUniquenessRatio(config.uniqueness_ratio_pct);
    bm->setSpeckleWindowSize(config.speckle_window_px);
    bm->setSpeckleRange(config.speckle_range_px);
    bm->setDisp12MaxDiff(config.disp12_max_diff_px);
    bm->setTextureThreshold(config.bm_texture_threshold);
    bm->setPreFilterCap(config.bm_prefilter_cap);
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
  const int scale = impl_->config.downscale;
  const int row_step = scale == 1 ? std::max(1, impl_->config.row_step) : 1;
  try {
    if (scale == 1 && row_step == 1) {
      impl_->match(l, r);
    } else if (scale == 1) {
      const cv::Size squat(left.width_px, left.height_px / row_step);
      cv::resize(l, impl_->small_left, squat, 0.0, 0.0, cv::INTER_AREA);
      cv::resize(r, impl_->small_right, squat, 0.0, 0.0, cv::INTER_AREA);
      impl_->match(impl_->small_left, impl_->small_right);
    } else {
      const cv::Size small(left.width_px / scale, left.height_px / scale);
      cv::resize(l, impl_->small_left, small, 0.0, 0.0, cv::INTER_AREA);
      cv::resize(r, impl_->small_right, small, 0.0, 0.0, cv::INTER_AREA);
      impl_->match(impl_->small_left, impl_->small_right);
    }
  } catch (const cv::Exception& e) {
    reason = std::string("stereo matcher failed: ") + e.what();
    return false;
  }
  const cv::Mat& d = impl_->disp16;
  if (d.type() != CV_16SC1 || d.rows != left.height_px / (scale * row_step) ||
      d.cols != left.width_px / scale) {
    reason = "stereo matcher returned an unexpected disparity image";
    return false;
  }
  // OpenCV marks invalid pixels with (min_disparity - 1) * 16; disparity 0 is invalid for us too.
  const int min_valid = std::max(1, impl_->config.min_disparity_px * 16);
  const float to_px = static_cast<float>(scale) / 16.0f;
  out.width_px = left.width_px;
  out.height_px = left.height_px;
  out.disparity_px.assign(
      static_cast<std::size_t>(left.height_px) * static_cast<std::size_t>(left.width_px), 0.0f);
  for (int v = 0; v < left.height_px; ++v) {
    const int sv = v / (scale * row_step);
    if (sv >= d.rows) continue;
    const auto* row = d.ptr<short>(sv);
    float* o = out.disparity_px.data() + static_cast<std::size_t>(v) * left.width_px;
    const int w = std::min(left.width_px, d.cols * scale);
    if (scale == 1) {
      for (int u = 0; u < w; ++u) o[u] = row[u] >= min_valid ? row[u] * to_px : 0.0f;
    } else {
      for (int u = 0; u < w; ++u) {
        const short s = row[u / scale];
        o[u] = s >= min_valid ? s * to_px : 0.0f;
      }
    }
  }
  return true;
}

}  // namespace lineup::people_detection::detail
