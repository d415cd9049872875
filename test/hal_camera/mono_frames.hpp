#pragma once
// cv::Mat (CV_8UC1) to hal::MonoFrame, for the camera tests.
#include <opencv2/core.hpp>

#include "lineup/hal/camera.hpp"

namespace lineup::test {

inline hal::MonoFrame frame_of(const cv::Mat& m) {
  const cv::Mat c = m.isContinuous() ? m : m.clone();
  hal::MonoFrame f;
  f.width = static_cast<std::uint32_t>(c.cols);
  f.height = static_cast<std::uint32_t>(c.rows);
  f.step = f.width;
  f.data.assign(c.data, c.data + c.total());
  return f;
}

}  // namespace lineup::test
