#pragma once
// Ray-cast rendering of the stereo pair on Xavier's pan-tilt head.
//
// Every surface carries a deterministic, band-limited texture (fractal value noise whose finer
// octaves fade out where they would alias at the pixel footprint), and Lambertian shading under a
// fixed overhead light plus a fill light, which is view-independent so the two cameras see the
// same grey level on a surface point and stereo matching finds the true disparity. Clothing
// (base shade, pattern: noise, stripes or checks, trousers, skin, hair, hat) follows from each
// BodyShape's texture_seed. Gaussian image noise is drawn per pixel from a hash of
// (noise_seed, frame_seed, camera, pixel), so a render depends only on its inputs.
//
// One renderer per thread: render() reuses scratch buffers (and, with threads > 1, runs its own
// worker threads for the duration of the call).

#include <cstdint>
#include <memory>
#include <span>
#include <vector>

#include "lineup/sim/render/camera.hpp"
#include "lineup/sim/render/image.hpp"
#include "lineup/sim/render/scene.hpp"
#include "lineup/sim/types.hpp"

namespace lineup::sim::render {

struct StereoFrame {
  Image8 left;  // rectified, mono8
  Image8 right;
  DepthImage depth;   // left camera, metres along the optical axis, +inf = nothing in range
  LabelImage labels;  // left camera, see image.hpp
  CameraIntrinsics intrinsics;  // both cameras
  double baseline_m = 0.0;
  Transform3 X_WCL;  // left optical frame in the world
  Transform3 X_WCR;  // right optical frame in the world
  // Pixels of both cameras ray-cast for this frame; the others came from the renderer's cache
  // (StereoCameraConfig::background_cache). 2 x width x height when nothing was cached.
  std::size_t traced_px = 0;
};

class StereoRenderer {
 public:
  // Throws std::invalid_argument when the config is invalid (see StereoCameraConfig::validate).
  explicit StereoRenderer(StereoCameraConfig config = {});
  ~StereoRenderer();
  StereoRenderer(const StereoRenderer&) = delete;
  StereoRenderer& operator=(const StereoRenderer&) = delete;
  StereoRenderer(StereoRenderer&&) noexcept;
  StereoRenderer& operator=(StereoRenderer&&) noexcept;

  const StereoCameraConfig& config() const;

  // Renders both cameras into `out`, reusing its buffers when the size is unchanged. The robot's
  // pose X_WR and the head state place the cameras (see camera.hpp); frame_seed varies the image
  // noise from frame to frame. Throws std::invalid_argument for a non-finite pose or head angle
  // and for a person whose body is out of range (naming the person's id).
  void render(const StaticScene& scene, std::span<const Person> people, const Pose2& X_WR,
              const HeadState& head, std::uint64_t frame_seed, StereoFrame& out);
  StereoFrame render(const StaticScene& scene, std::span<const Person> people, const Pose2& X_WR,
                     const HeadState& head, std::uint64_t frame_seed);

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace lineup::sim::render
