#pragma once
// Separable blur of small float planes with OpenCV (the rims of the Hough transform).

#include <span>

namespace lineup::people_detection::detail {

// out = in blurred by `kernel` (odd length, symmetric) along both axes, zero outside the plane.
// Both planes are w x h, row-major without padding; they must not overlap.
void blur_plane(const float* in, float* out, int w, int h, std::span<const float> kernel);

}  // namespace lineup::people_detection::detail
