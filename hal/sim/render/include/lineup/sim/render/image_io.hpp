#pragma once
// Writing rendered images to files, for debugging and for the offline detector tool.

#include <string>

#include "lineup/sim/render/image.hpp"

namespace lineup::sim::render {

// Writes a mono8 PNG. Throws std::runtime_error naming the file when it cannot be written.
void write_png(const Image8& image, const std::string& path);

// Depth as grey: 0 m white, max_depth_m and beyond (and +inf) black.
Image8 depth_to_image8(const DepthImage& depth, double max_depth_m);

// Labels as grey: each kind (and each person) its own shade, for a quick look.
Image8 labels_to_image8(const LabelImage& labels);

}  // namespace lineup::sim::render
