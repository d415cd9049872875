#pragma once
// Frame sources and their capture threads. Each camera gets its own thread, so a camera that
// stalls (V4L2 grab() can block for seconds) cannot hold up another one. The V4L2 source opens
// a device through OpenCV's VideoCapture (CAP_V4L2), asks for mono8 (GREY), the resolution, the
// frame rate, manual exposure and gain, and reads each setting back.

#include <atomic>
#include <chrono>
#include <functional>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include "lineup/core/clock.hpp"
#include "lineup/hal/camera.hpp"

namespace lineup::hal::camera {

class FrameSource {
 public:
  virtual ~FrameSource() = default;
  // Waits up to `timeout` for the next frame (width, height, step and data filled); nullopt when
  // none came in time. Throws std::runtime_error when the device has failed.
  virtual std::optional<MonoFrame> grab(std::chrono::milliseconds timeout) = 0;
  // Sets exposure and gain; returns one message per setting that did not take (empty: all did).
  virtual std::vector<std::string> apply(const CameraSettings& settings) = 0;
  virtual std::string name() const = 0;
};

// One setting asked for and what the device reports back.
struct SettingCheck {
  std::string name;
  double requested = 0.0;
  double read_back = 0.0;
  double tolerance = 0.0;  // absolute
};
// "<device>: <name> requested <r>, device reports <b>" for each check off by more than its
// tolerance.
std::vector<std::string> mismatches(const std::string& device, const std::vector<SettingCheck>& checks);

struct V4l2Config {
  std::string device;  // /dev/videoN or /dev/v4l/by-id/...
  int width = 640;
  int height = 480;
  double fps = 30.0;
  double exposure_units_per_s = 1e4;  // V4L2 exposure_absolute counts 100 us
  double gain_per_db = 1.0;           // device gain units per dB: camera-specific, UNVERIFIED
};

// Opens the device and applies the mode (FOURCC GREY, CONVERT_RGB off, width, height, fps,
// buffer of 2), appending a message to `warnings` for each mode setting that did not take.
// Throws std::runtime_error naming the device when it does not exist or cannot be opened.
std::unique_ptr<FrameSource> open_v4l2(const V4l2Config& config, std::vector<std::string>& warnings);

// Runs source->grab() in a loop on its own thread, stamps each frame with `now()` when grab
// returns, numbers it, and hands it to `sink` (on this thread). Settings given to apply() are
// set on this thread before the next grab; mismatches and failures go to `warn`.
class CaptureThread {
 public:
  using Sink = std::function<void(MonoFrame&&)>;
  using Warn = std::function<void(const std::string&)>;
  CaptureThread(std::unique_ptr<FrameSource> source, std::function<Nanos()> now, Sink sink, Warn warn,
                std::chrono::milliseconds poll = std::chrono::milliseconds(200));
  ~CaptureThread();  // stops within one poll period and joins
  CaptureThread(const CaptureThread&) = delete;
  CaptureThread& operator=(const CaptureThread&) = delete;

  void apply(const CameraSettings& settings);
  CameraSettings settings() const;
  struct Stats {
    std::uint64_t frames = 0;
    std::uint64_t timeouts = 0;  // polls without a frame
    bool failed = false;         // the source threw; the thread has ended
  };
  Stats stats() const;

 private:
  void run();
  std::unique_ptr<FrameSource> source_;
  std::function<Nanos()> now_;
  Sink sink_;
  Warn warn_;
  std::chrono::milliseconds poll_;
  mutable std::mutex mutex_;
  std::optional<CameraSettings> pending_;
  CameraSettings settings_;
  Stats stats_;
  std::atomic<bool> stop_{false};
  std::thread thread_;
};

}  // namespace lineup::hal::camera
