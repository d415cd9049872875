#pragma once
// camera/stereo samples as the people detector's input: checked and copied out of the
// (borrowed, possibly shared-memory) msg::StereoFrame into contiguous images. The component
// keeps one pending FrameInput (the newest) while the previous frame is being processed.

#include <lineup/msg/camera.hpp>

#include <cstdint>
#include <string>
#include <vector>

#include "lineup/people_detection/detector.hpp"

namespace lineup::people_detection {

struct FrameInput {
  int width_px = 0;
  int height_px = 0;
  std::vector<std::uint8_t> left;   // width x height, no padding
  std::vector<std::uint8_t> right;
  StereoGeometry geometry;
  std::uint64_t stamp_ns = 0;
  std::uint64_t seq = 0;

  MonoImageView left_view() const { return {width_px, height_px, left}; }
  MonoImageView right_view() const { return {width_px, height_px, right}; }
};

// Checks `f` (sizes within the buffers and equal left and right, step >= width, a valid,
// finite, rectified calibration of the image's size) and copies it into `out`. Returns an empty
// string on success, else why the frame is malformed (and `out` is unspecified).
std::string unpack_stereo_frame(const msg::StereoFrame& f, FrameInput& out);

}  // namespace lineup::people_detection
