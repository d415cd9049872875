// The real camera backends, registered by name when liblineup_hal_camera is loaded:
//
//   Camera        `replay` (an image sequence)   `v4l2` (one V4L2 camera)
//   StereoCamera  `replay` (raw pairs)           `v4l2` (two V4L2 cameras, paired by time stamp)
//
// Frames are produced on their own threads (one per camera; replay: one per sequence), the
// stereo pairs rectified there with the calibration file, and handed to the component's
// executor with Context::post; at most two hand-overs wait at a time, later frames are dropped
// (counted) so that a slow component does not pile up images. Posted work holds the backend
// weakly, so what is still queued when it goes is dropped. docs/hal/cameras.md.
#include <atomic>
#include <memory>

#include <lineup/core/context.hpp>
#include <lineup/hal/registry.hpp>
#include <spdlog/spdlog.h>

#include "lineup/hal/camera/calibration_file.hpp"
#include "lineup/hal/camera/capture.hpp"
#include "lineup/hal/camera/pairing.hpp"
#include "lineup/hal/camera/replay.hpp"

namespace lineup::hal::camera {

namespace {

using namespace std::chrono_literals;

constexpr int kMaxWaitingHandovers = 2;

Nanos seconds(double s) { return std::chrono::duration_cast<Nanos>(std::chrono::duration<double>(s)); }

// Hands values from producer threads to the component's executor.
template <class Target>
class Handover {
 public:
  Handover(Context& ctx, std::shared_ptr<Target> target) : ctx_(ctx), target_(std::move(target)) {}
  template <class V>
  bool post(V value) {
    if (waiting_->load() >= kMaxWaitingHandovers) {
      ++dropped_;
      return false;
    }
    ++*waiting_;
    std::weak_ptr<Target> weak = target_;
    ctx_.post([weak, waiting = waiting_, v = std::make_shared<V>(std::move(value))] {
      --*waiting;
      if (auto t = weak.lock()) t->deliver(std::move(*v));
    });
    return true;
  }
  std::uint64_t dropped() const { return dropped_; }

 private:
  Context& ctx_;
  std::shared_ptr<Target> target_;
  std::shared_ptr<std::atomic<int>> waiting_ = std::make_shared<std::atomic<int>>(0);
  std::atomic<std::uint64_t> dropped_{0};
};

std::function<void(const std::string&)> warner(Context& ctx, const char* what) {
  return [&ctx, what](const std::string& m) { ctx.log().warn("{}: {}", what, m); };
}

// ---- the mono camera -------------------------------------------------------------------------

struct MonoTarget {
  std::optional<MonoFrame> latest;
  std::function<void(const MonoFrame&)> listener;
  void deliver(MonoFrame&& f) {
    latest = std::move(f);
    if (listener) listener(*latest);
  }
};

class ThreadedCamera final : public Camera {
 public:
  ThreadedCamera(Context& ctx, std::string what) : ctx_(ctx), what_(std::move(what)), handover_(ctx, target_) {}
  ~ThreadedCamera() override {
    capture_.reset();  // producers first: nothing is posted after this
    replay_.reset();
    target_.reset();
  }
  void start_v4l2(std::unique_ptr<FrameSource> source) {
    capture_ = std::make_unique<CaptureThread>(
        std::move(source), [c = &ctx_] { return c->now(); }, [this](MonoFrame&& f) { handover_.post(std::move(f)); },
        warner(ctx_, "v4l2 camera"));
  }
  void start_replay(std::vector<ReplayEntry> entries, double speed, bool loop) {
    replay_ = std::make_unique<ReplayPlayer>(
        std::move(entries), ctx_.now(), speed, loop,
        [this](Nanos, std::uint64_t, std::vector<MonoFrame>&& images) {
          images[0].settings = settings_snapshot();
          handover_.post(std::move(images[0]));
        },
        warner(ctx_, "replay camera"));
  }
  CameraSettings settings() const override { return capture_ ? capture_->settings() : settings_snapshot(); }
  void apply(const CameraSettings& s) override {
    if (capture_) capture_->apply(s);
    std::lock_guard<std::mutex> lock(mutex_);
    settings_ = s;  // replay: recorded and reported back
  }
  std::optional<MonoFrame> latest() const override { return target_->latest; }
  void on_frame(std::function<void(const MonoFrame&)> listener) override { target_->listener = std::move(listener); }

 private:
  CameraSettings settings_snapshot() const {
    std::lock_guard<std::mutex> lock(mutex_);
    return settings_;
  }
  Context& ctx_;
  std::string what_;
  std::shared_ptr<MonoTarget> target_ = std::make_shared<MonoTarget>();
  Handover<MonoTarget> handover_;
  mutable std::mutex mutex_;
  CameraSettings settings_;
  std::unique_ptr<CaptureThread> capture_;
  std::unique_ptr<ReplayPlayer> replay_;
};

V4l2Config v4l2_mode(Parameters& p) {
  V4l2Config c;
  c.width = p.get_in_range<int>("v4l2_width", 640, 16, 4096, "image width, px");
  c.height = p.get_in_range<int>("v4l2_height", 480, 16, 4096, "image height, px");
  c.fps = p.get_in_range<double>("v4l2_fps", 30.0, 1.0, 240.0, "frame rate, Hz");
  c.exposure_units_per_s = p.get_in_range<double>("v4l2_exposure_units_per_s", 1e4, 1.0, 1e7,
                                                  "device exposure units per second (V4L2: 100 us units)");
  c.gain_per_db = p.get_in_range<double>("v4l2_gain_per_db", 1.0, 0.0, 1000.0,
                                         "device gain units per dB (camera-specific)");
  return c;
}

std::string required(Parameters& p, const char* key, const char* what) {
  const auto v = p.get<std::string>(key, "", what);
  if (v.empty()) p.fail(key, "is required");
  return v;
}

// Runs `f`, turning its std::runtime_error into a ConfigError naming the component and key.
template <class F>
auto refuse_as_config(Context& ctx, const char* key, F&& f) {
  try {
    return f();
  } catch (const ConfigError&) {
    throw;
  } catch (const std::exception& e) {
    ctx.params().fail(key, e.what());
  }
}

std::unique_ptr<Camera> make_v4l2_camera(Context& ctx) {
  auto& p = ctx.params();
  auto config = v4l2_mode(p);
  config.device = required(p, "v4l2_device", "camera device, e.g. /dev/v4l/by-id/...");
  std::vector<std::string> warnings;
  auto source = refuse_as_config(ctx, "v4l2_device", [&] { return open_v4l2(config, warnings); });
  for (const auto& w : warnings) ctx.log().warn("v4l2 camera: {}", w);
  auto cam = std::make_unique<ThreadedCamera>(ctx, "v4l2");
  cam->start_v4l2(std::move(source));
  ctx.log().info("v4l2 camera {}: {}x{} at {} Hz", config.device, config.width, config.height, config.fps);
  return cam;
}

std::unique_ptr<Camera> make_replay_camera(Context& ctx) {
  auto& p = ctx.params();
  const auto path = required(p, "replay_path", "index file (stamp_ns,image) or its directory");
  const double speed = p.get_in_range<double>("replay_speed", 1.0, 0.01, 100.0, "playback speed factor");
  const bool loop = p.get<bool>("replay_loop", false, "start again after the last frame");
  auto entries = refuse_as_config(ctx, "replay_path", [&] {
    auto e = load_replay_index(path, 1);
    read_mono(e.front().files[0]);  // readable
    return e;
  });
  ctx.log().info("replay camera: {} frames from {}", entries.size(), path);
  auto cam = std::make_unique<ThreadedCamera>(ctx, "replay");
  cam->start_replay(std::move(entries), speed, loop);
  return cam;
}

// ---- the stereo pair -------------------------------------------------------------------------

struct StereoTarget {
  StereoCalibration calibration;
  std::uint64_t received = 0;
  std::function<void(const StereoPairView&)> listener;
  void deliver(StereoFrames&& p) {
    ++received;
    if (!listener) return;
    StereoPairView v;
    v.capture_stamp = p.left.capture_stamp;  // the pair's stamp: the left camera's (skew within the limit)
    v.seq = p.left.seq;
    v.width = p.left.width;
    v.height = p.left.height;
    v.step = p.left.step;
    v.left = p.left.data.data();
    v.right = p.right.data.data();
    v.settings = p.left.settings;
    v.calibration = calibration;
    listener(v);
  }
};

class ThreadedStereoCamera final : public StereoCamera {
 public:
  ThreadedStereoCamera(Context& ctx, const StereoCalibrationFile& file, Nanos max_skew)
      : ctx_(ctx), rectifier_(file), assembler_(max_skew), handover_(ctx, target_) {
    target_->calibration = rectifier_.calibration();
  }
  ~ThreadedStereoCamera() override {
    left_.reset();
    right_.reset();
    replay_.reset();
    target_.reset();
  }
  void start_v4l2(std::unique_ptr<FrameSource> left, std::unique_ptr<FrameSource> right, const CameraSettings& s) {
    auto make = [&](std::unique_ptr<FrameSource> src, bool left_side) {
      auto t = std::make_unique<CaptureThread>(
          std::move(src), [c = &ctx_] { return c->now(); },
          [this, left_side](MonoFrame&& f) {
            for (auto& pair : assembler_.push(left_side, std::move(f))) deliver(std::move(pair));
          },
          warner(ctx_, "v4l2 stereo camera"));
      t->apply(s);
      return t;
    };
    left_ = make(std::move(left), true);
    right_ = make(std::move(right), false);
  }
  void start_replay(std::vector<ReplayEntry> entries, double speed, bool loop) {
    replay_ = std::make_unique<ReplayPlayer>(
        std::move(entries), ctx_.now(), speed, loop,
        [this](Nanos, std::uint64_t, std::vector<MonoFrame>&& images) {
          StereoFrames p;
          p.left = std::move(images[0]);
          p.right = std::move(images[1]);
          deliver(std::move(p));
        },
        warner(ctx_, "replay stereo camera"));
  }
  StereoCalibration calibration() const override { return rectifier_.calibration(); }
  void on_pair(std::function<void(const StereoPairView&)> listener) override { target_->listener = std::move(listener); }
  std::uint64_t pairs_received() const override { return target_->received; }

 private:
  // On a producer thread: rectify, then hand over.
  void deliver(StereoFrames&& p) {
    try {
      rectifier_.rectify(true, p.left);
      rectifier_.rectify(false, p.right);
    } catch (const std::invalid_argument& e) {
      if (bad_size_++ == 0) ctx_.log().warn("stereo camera: pair dropped: {} (further ones counted)", e.what());
      return;
    }
    handover_.post(std::move(p));
  }
  Context& ctx_;
  Rectifier rectifier_;
  StereoAssembler assembler_;
  std::shared_ptr<StereoTarget> target_ = std::make_shared<StereoTarget>();
  Handover<StereoTarget> handover_;
  std::atomic<std::uint64_t> bad_size_{0};
  std::unique_ptr<CaptureThread> left_, right_;
  std::unique_ptr<ReplayPlayer> replay_;
};

StereoCalibrationFile calibration_of(Context& ctx) {
  const auto path = required(ctx.params(), "calibration_file", "stereo calibration (lineup calibrate)");
  return refuse_as_config(ctx, "calibration_file", [&] { return load_calibration_file(path); });
}

std::unique_ptr<StereoCamera> make_v4l2_stereo(Context& ctx) {
  auto& p = ctx.params();
  auto mode = v4l2_mode(p);
  auto left = mode, right = mode;
  left.device = required(p, "v4l2_left_device", "left camera device");
  right.device = required(p, "v4l2_right_device", "right camera device");
  CameraSettings s;
  s.exposure_s = p.get_in_range<double>("exposure_s", 0.01, 0.0, 1.0, "exposure, s (both cameras; 0 = automatic)");
  s.gain_db = p.get_in_range<double>("gain_db", 0.0, -20.0, 40.0, "analogue gain, dB (both cameras)");
  const double skew_s = p.get_in_range<double>("max_skew_s", 0.016, 0.0, 1.0, "largest left/right stamp difference of a pair");
  const auto file = calibration_of(ctx);
  if (file.image_width != mode.width || file.image_height != mode.height)
    p.fail("calibration_file", "is for " + std::to_string(file.image_width) + "x" + std::to_string(file.image_height) +
                                   " images, the cameras are set to " + std::to_string(mode.width) + "x" +
                                   std::to_string(mode.height));
  std::vector<std::string> warnings;
  auto l = refuse_as_config(ctx, "v4l2_left_device", [&] { return open_v4l2(left, warnings); });
  auto r = refuse_as_config(ctx, "v4l2_right_device", [&] { return open_v4l2(right, warnings); });
  for (const auto& w : warnings) ctx.log().warn("v4l2 stereo camera: {}", w);
  auto cam = std::make_unique<ThreadedStereoCamera>(ctx, file, seconds(skew_s));
  cam->start_v4l2(std::move(l), std::move(r), s);
  return cam;
}

std::unique_ptr<StereoCamera> make_replay_stereo(Context& ctx) {
  auto& p = ctx.params();
  const auto path = required(p, "replay_path", "index file (stamp_ns,left,right) or its directory");
  const double speed = p.get_in_range<double>("replay_speed", 1.0, 0.01, 100.0, "playback speed factor");
  const bool loop = p.get<bool>("replay_loop", false, "start again after the last pair");
  const auto file = calibration_of(ctx);
  auto entries = refuse_as_config(ctx, "replay_path", [&] { return load_replay_index(path, 2); });
  ctx.log().info("replay stereo camera: {} pairs from {}", entries.size(), path);
  auto cam = std::make_unique<ThreadedStereoCamera>(ctx, file, Nanos(0));
  cam->start_replay(std::move(entries), speed, loop);
  return cam;
}

const bool registered = [] {
  Registry<Camera>::instance().add("v4l2", make_v4l2_camera);
  Registry<Camera>::instance().add("replay", make_replay_camera);
  Registry<StereoCamera>::instance().add("v4l2", make_v4l2_stereo);
  Registry<StereoCamera>::instance().add("replay", make_replay_stereo);
  return true;
}();

}  // namespace

}  // namespace lineup::hal::camera
