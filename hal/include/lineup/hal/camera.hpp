#pragma once
// hal::Camera: a monochrome camera (each of the stereo pair, and the cup-holder camera).
// No backend yet: the simulated cameras wait for the stereo renderer (hal/sim/render), real ones
// for their own issue.

#include <cstdint>
#include <functional>
#include <optional>
#include <vector>

#include "lineup/core/clock.hpp"
#include "lineup/hal/export.hpp"

namespace lineup::hal {

struct CameraSettings {
  double exposure_s = 0.0;  // 0: automatic
  double gain_db = 0.0;
};

// One mono8 image; pixel (row r, column c) is data[r * step + c].
struct MonoFrame {
  Nanos capture_stamp{0};  // middle of the exposure, on the component's clock
  std::uint64_t seq = 0;
  std::uint32_t width = 0;
  std::uint32_t height = 0;
  std::uint32_t step = 0;
  CameraSettings settings;
  std::vector<std::uint8_t> data;
};

class LINEUP_HAL_EXPORT Camera {
 public:
  virtual ~Camera();
  virtual CameraSettings settings() const = 0;
  virtual void apply(const CameraSettings& settings) = 0;
  virtual std::optional<MonoFrame> latest() const = 0;
  virtual void on_frame(std::function<void(const MonoFrame&)> listener) = 0;
};

}  // namespace lineup::hal
