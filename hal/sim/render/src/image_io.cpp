#include "lineup/sim/render/image_io.hpp"

#include <cmath>
#include <stdexcept>

#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>

#include "texture.hpp"

namespace lineup::sim::render {

void write_png(const Image8& image, const std::string& path) {
  if (image.empty()) throw std::runtime_error("write_png: " + path + ": the image is empty");
  const cv::Mat mat(image.height, image.width, CV_8UC1,
                    const_cast<std::uint8_t*>(image.data.data()));  // NOLINT: read only
  bool ok = false;
  try {
    ok = cv::imwrite(path, mat);
  } catch (const cv::Exception& e) {
    throw std::runtime_error("write_png: " + path + ": " + e.what());
  }
  if (!ok) throw std::runtime_error("write_png: cannot write " + path);
}

Image8 depth_to_image8(const DepthImage& depth, double max_depth_m) {
  Image8 out;
  out.resize(depth.width, depth.height);
  for (std::size_t i = 0; i < depth.data.size(); ++i) {
    const double z = depth.data[i];
    double g = std::isfinite(z) && max_depth_m > 0.0 ? 255.0 * (1.0 - z / max_depth_m) : 0.0;
    g = g < 0.0 ? 0.0 : (g > 255.0 ? 255.0 : g);
    out.data[i] = static_cast<std::uint8_t>(g + 0.5);
  }
  return out;
}

Image8 labels_to_image8(const LabelImage& labels) {
  Image8 out;
  out.resize(labels.width, labels.height);
  for (std::size_t i = 0; i < labels.data.size(); ++i) {
    const Label l = labels.data[i];
    std::uint8_t g = 0;
    switch (label_kind(l)) {
      case SurfaceKind::kNone:
        g = 0;
        break;
      case SurfaceKind::kFloor:
        g = 40;
        break;
      case SurfaceKind::kCeiling:
        g = 20;
        break;
      case SurfaceKind::kWall:
        g = 70;
        break;
      case SurfaceKind::kBox:
        g = 100;
        break;
      case SurfaceKind::kPerson:
        g = static_cast<std::uint8_t>(130 + detail::mix32(label_index(l) + 1u) % 120u);
        break;
    }
    out.data[i] = g;
  }
  return out;
}

}  // namespace lineup::sim::render
