#pragma once
// Images produced by the renderer: plain row-major buffers without padding, no OpenCV.
// Pixel (column u, row v) is data[v * width + u]; u grows to the right, v downwards.

#include <cstddef>
#include <cstdint>
#include <vector>

namespace lineup::sim::render {

template <typename T>
struct Image {
  int width = 0;   // pixels
  int height = 0;  // pixels
  std::vector<T> data;

  void resize(int w, int h) {
    width = w;
    height = h;
    data.resize(static_cast<std::size_t>(w) * static_cast<std::size_t>(h));
  }
  T at(int u, int v) const { return data[static_cast<std::size_t>(v) * width + u]; }
  T& at(int u, int v) { return data[static_cast<std::size_t>(v) * width + u]; }
  bool empty() const { return data.empty(); }
};

// mono8 grey levels.
using Image8 = Image<std::uint8_t>;
// Depth in metres along the optical axis (the camera z coordinate, not the range along the
// ray), so that depth = focal_px * baseline_m / disparity_px; +infinity where the ray met
// nothing within the camera's max_depth_m.
using DepthImage = Image<float>;

// What a pixel shows, for evaluation only.
enum class SurfaceKind : std::uint8_t {
  kNone = 0,  // nothing within range (background)
  kFloor = 1,
  kCeiling = 2,
  kWall = 3,  // an occupied cell of the occupancy map, extruded
  kBox = 4,   // a box of the scene (the coffee counter)
  kPerson = 5,
};

enum class BodyPart : std::uint8_t {
  kNone = 0,
  kLeg = 1,
  kTorso = 2,
  kArm = 3,
  kNeck = 4,
  kHead = 5,
  kHat = 6,
};

// A pixel label packs kind (bits 24-31), body part (bits 16-23) and an index (bits 0-15): the
// person's id (its low 16 bits) for people, the box's index in the scene for boxes, 0 otherwise.
using Label = std::uint32_t;
using LabelImage = Image<Label>;

constexpr Label make_label(SurfaceKind kind, BodyPart part = BodyPart::kNone,
                           std::uint32_t index = 0) {
  return (static_cast<Label>(kind) << 24) | (static_cast<Label>(part) << 16) | (index & 0xffffu);
}
constexpr SurfaceKind label_kind(Label label) { return static_cast<SurfaceKind>(label >> 24); }
constexpr BodyPart label_part(Label label) { return static_cast<BodyPart>((label >> 16) & 0xffu); }
constexpr std::uint32_t label_index(Label label) { return label & 0xffffu; }

}  // namespace lineup::sim::render
