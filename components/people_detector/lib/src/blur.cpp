#include "blur.hpp"

#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>

namespace lineup::people_detection::detail {

void blur_plane(const float* in, float* out, int w, int h, std::span<const float> kernel) {
  const cv::Mat src(h, w, CV_32F, const_cast<float*>(in));
  cv::Mat dst(h, w, CV_32F, out);
  const cv::Mat k(1, static_cast<int>(kernel.size()), CV_32F, const_cast<float*>(kernel.data()));
  cv::sepFilter2D(src, dst, CV_32F, k, k, cv::Point(-1, -1), 0.0, cv::BORDER_CONSTANT);
}

}  // namespace lineup::people_detection::detail
