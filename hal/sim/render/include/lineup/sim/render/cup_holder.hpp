#pragma once
// The cup-holder camera: a small camera above the cup holder on the front of the robot, looking
// straight down into it. The holder is a round hole in the robot's deck; the attendant's cup is a
// light cylinder with a lid standing in it. The image changes strongly when a cup is put in, and
// only by image noise between two frames of the same state.
//
// Frame of the scene: origin on the deck surface at the holder's axis, z up; the camera's
// optical axis points down (-z), its image x along the deck's +x.

#include <cstdint>
#include <vector>

#include "lineup/sim/render/image.hpp"

namespace lineup::sim::render {

struct CupHolderCameraConfig {
  int width_px = 160;
  int height_px = 120;
  double focal_px = 140.0;        // 60 degree horizontal field at 160 wide
  double camera_height_m = 0.25;  // optical centre above the deck
  double hole_radius_m = 0.045;
  double hole_depth_m = 0.10;
  double rim_width_m = 0.008;  // a light ring around the hole
  double cup_radius_m = 0.040;
  double cup_top_m = 0.03;      // top of the cup's lid above the deck
  double cup_offset_x_m = 0.0;  // where the cup stands in the hole (its play in the holder)
  double cup_offset_y_m = 0.0;
  double noise_sigma = 2.0;        // grey levels
  std::uint32_t texture_seed = 3;  // deck texture
  // Lighting of this frame: grey = gain * shaded grey + offset_grey, then the noise.
  double gain = 1.0;
  double offset_grey = 0.0;

  // Throws std::invalid_argument naming the field.
  void validate() const;
  bool operator==(const CupHolderCameraConfig&) const = default;
};

// Light that changes from frame to frame, so that a detector cannot compare raw grey levels:
// a slow drift (daylight, people passing the lamp) and per-frame flicker (mains lamps against
// the exposure), both multiplicative, plus a small offset flicker.
struct CupLighting {
  double drift_amplitude = 0.12;     // relative, sinusoidal
  double drift_period_s = 47.0;      // simulated seconds
  double flicker_amplitude = 0.06;   // relative, uniform in +-amplitude per frame
  double offset_amplitude_grey = 4;  // grey levels, uniform in +-amplitude per frame

  // Throws std::invalid_argument naming the field.
  void validate() const;
};

// The gain and offset of one frame: a function of (lighting, time_s, frame, seed) only.
void cup_lighting(const CupLighting& lighting, double time_s, std::uint64_t frame, std::uint64_t seed,
                  double& gain, double& offset_grey);

// Renders one frame. `seed` drives only the image noise: the same seed gives the same image.
Image8 render_cup_holder(bool cup_present, std::uint64_t seed,
                         const CupHolderCameraConfig& config = {});

// The same images, bit for bit, for a camera that renders one frame after another: the holder's
// shading (ray cast, textured) is kept for each cup state while the scene's geometry stays the
// same, and each frame applies only its lighting (gain, offset) and noise.
class CupHolderRenderer {
 public:
  Image8 render(bool cup_present, std::uint64_t seed, const CupHolderCameraConfig& config);

 private:
  struct Cached {
    CupHolderCameraConfig scene;
    std::vector<float> shaded;
  };
  Cached cached_[2];  // without, with the cup
};

}  // namespace lineup::sim::render
