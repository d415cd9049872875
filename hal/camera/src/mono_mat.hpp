#pragma once
// Private to lineup_hal_camera_core: an OpenCV image as a hal::MonoFrame.
#include <opencv2/core.hpp>

#include "lineup/hal/camera.hpp"

namespace lineup::hal::camera {

// Copies an 8-bit image into a MonoFrame (step = width), turning BGR or BGRA into grey first.
// Throws std::runtime_error for other depths or channel counts. Stamp and seq are left 0.
MonoFrame to_mono(const cv::Mat& image);

}  // namespace lineup::hal::camera
