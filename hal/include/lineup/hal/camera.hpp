#pragma once
// hal::Camera: a monochrome camera (the cup-holder camera). Backends: `sim` (the simulator's
// sim/cup/image).
// hal::StereoCamera: the rectified stereo pair on the pan-tilt head, delivered as pairs of mono8
// images with one capture stamp and the pair's pinhole calibration. Backends: `sim` (the
// simulator's sim/camera/stereo); real cameras come in their own issue.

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
  // Asks the device for about rate_hz frames per second (0: none for now). False when it cannot
  // change its rate (the driver then drops the frames it does not need).
  virtual bool set_rate_hz(double /*rate_hz*/) { return false; }
};

// Pinhole calibration of a rectified pair: both cameras share the intrinsics, the right optical
// centre lies baseline_m along the left camera's +x.
struct StereoCalibration {
  std::uint32_t width = 0;  // pixels
  std::uint32_t height = 0;
  double fx_px = 0.0;
  double fy_px = 0.0;
  double cx_px = 0.0;
  double cy_px = 0.0;
  double baseline_m = 0.0;
  bool valid = false;
};

// One pair, borrowed: the pointers are valid only during the listener call.
struct StereoPairView {
  Nanos capture_stamp{0};  // both images, on the component's clock (simulated time in simulation)
  std::uint64_t seq = 0;   // the device's frame counter
  std::uint32_t width = 0;
  std::uint32_t height = 0;
  std::uint32_t step = 0;  // bytes per row, both images
  const std::uint8_t* left = nullptr;
  const std::uint8_t* right = nullptr;
  CameraSettings settings;
  StereoCalibration calibration;
};

class LINEUP_HAL_EXPORT StereoCamera {
 public:
  virtual ~StereoCamera();
  // The last calibration received (valid = false before the first pair).
  virtual StereoCalibration calibration() const = 0;
  // Called on the component's executor for every pair.
  virtual void on_pair(std::function<void(const StereoPairView&)> listener) = 0;
  virtual std::uint64_t pairs_received() const = 0;
  // Asks the device for about rate_hz pairs per second (0: none for now). False when the device
  // cannot change its rate (the driver then drops the pairs it does not need). The simulator's
  // camera renders only what is asked for: most of a simulated run's CPU is the rendered pair.
  virtual bool set_rate_hz(double /*rate_hz*/) { return false; }
};

}  // namespace lineup::hal
