// `sim` backends of the cameras. The stereo pair: the simulator's rendered frames.
//
// | topic             | dir | type             | QoS    | notes                                   |
// |-------------------|-----|------------------|--------|-----------------------------------------|
// | sim/camera/stereo | in  | msg::StereoFrame | sensor | both images, stamp = simulated capture  |
//
// The simulator renders both cameras of one instant into one sample, so pairing is by
// construction; the backend checks that the two images and the calibration agree and that the
// geometry fits the buffers, and drops (counts) samples that do not.
#include <spdlog/spdlog.h>
#include <lineup/core/header.hpp>
#include <lineup/topics.hpp>

#include "sim_backends.hpp"

namespace lineup::hal::sim {

namespace {

bool valid_geometry(std::uint32_t w, std::uint32_t h, std::uint32_t step, std::size_t capacity) {
  return w > 0 && h > 0 && step >= w && static_cast<std::size_t>(step) * h <= capacity;
}

// A camera's rate request to the simulator (it renders only that many images per second).
bool ask_rate(Context& ctx, Publisher<msg::CameraDemand>& pub, std::uint64_t& seq, const char* who, double rate_hz) {
  msg::CameraDemand d;
  lineup::stamp(d.header(), ctx.now(), seq++, who);
  d.requester(who);
  d.rate_hz(static_cast<float>(rate_hz));
  d.hold_s(0.0f);
  return pub.publish(d);
}

class SimStereoCamera final : public StereoCamera {
 public:
  explicit SimStereoCamera(Context& ctx) : ctx_(ctx) {
    sub_ =
        ctx.subscribe(topics::kSimCameraStereo, [this](const msg::StereoFrame& f) { receive(f); });
    rate_pub_ = ctx.publisher(topics::kSimCameraStereoRate);
  }
  // The simulator renders at this rate (capped by its camera_rate_hz); the last request holds.
  bool set_rate_hz(double rate_hz) override { return ask_rate(ctx_, rate_pub_, rate_seq_, "stereo", rate_hz); }
  StereoCalibration calibration() const override { return calibration_; }
  void on_pair(std::function<void(const StereoPairView&)> listener) override {
    listener_ = std::move(listener);
  }
  std::uint64_t pairs_received() const override { return received_; }

 private:
  void receive(const msg::StereoFrame& f) {
    const auto& lc = f.left_calibration();
    const auto& rc = f.right_calibration();
    const bool same = f.left_width() == f.right_width() && f.left_height() == f.right_height() &&
                      f.left_step() == f.right_step();
    const bool fits =
        valid_geometry(f.left_width(), f.left_height(), f.left_step(), f.left().size());
    const bool calibrated = lc.valid() == 1 && rc.valid() == 1 && lc.width() == f.left_width() &&
                            lc.height() == f.left_height() && lc.baseline_m() > 0.0 &&
                            lc.K()[0] > 0.0;
    if (!same || !fits || !calibrated) {
      if (rejected_++ == 0) {
        ctx_.log().warn(
            "sim stereo camera: frame {} rejected ({}), further rejections counted silently",
            f.header().seq(),
            !same   ? "left and right differ"
            : !fits ? "bad geometry"
                    : "no calibration");
      }
      return;
    }
    ++received_;
    calibration_.width = lc.width();
    calibration_.height = lc.height();
    calibration_.fx_px = lc.K()[0];
    calibration_.fy_px = lc.K()[4];
    calibration_.cx_px = lc.K()[2];
    calibration_.cy_px = lc.K()[5];
    calibration_.baseline_m = lc.baseline_m();
    calibration_.valid = true;
    if (!listener_) return;
    StereoPairView v;
    v.capture_stamp = Nanos(static_cast<std::int64_t>(f.header().stamp_ns()));
    v.seq = f.header().seq();
    v.width = f.left_width();
    v.height = f.left_height();
    v.step = f.left_step();
    v.left = f.left().data();
    v.right = f.right().data();
    v.settings.exposure_s = f.exposure_s();
    v.settings.gain_db = f.gain_db();
    v.calibration = calibration_;
    listener_(v);
  }

  Context& ctx_;
  StereoCalibration calibration_;
  std::uint64_t received_ = 0;
  std::uint64_t rejected_ = 0;
  Subscription sub_;
  Publisher<msg::CameraDemand> rate_pub_;
  std::uint64_t rate_seq_ = 0;
  std::function<void(const StereoPairView&)> listener_;
};

// `sim` backend of the cup-holder camera: the simulator's rendered sim/cup/image. The simulated
// camera has fixed exposure and gain; apply() records the settings and they are reported back.
//
// | topic         | dir | type              | QoS    | notes                                    |
// |---------------|-----|-------------------|--------|------------------------------------------|
// | sim/cup/image | in  | msg::MonoImage    | sensor | mono8, stamp = simulated capture time   |
// | sim/cup/rate  | out | msg::CameraDemand | state  | set_rate_hz: the images the simulator renders |
class SimMonoCamera final : public Camera {
 public:
  explicit SimMonoCamera(Context& ctx) : ctx_(ctx) {
    sub_ = ctx.subscribe(topics::kSimCupImage, [this](const msg::MonoImage& m) { receive(m); });
    rate_pub_ = ctx.publisher(topics::kSimCupCameraRate);
  }
  // The simulator renders at this rate (capped by its cup_camera_rate_hz); the last request holds.
  bool set_rate_hz(double rate_hz) override { return ask_rate(ctx_, rate_pub_, rate_seq_, "cup_camera", rate_hz); }
  CameraSettings settings() const override { return settings_; }
  void apply(const CameraSettings& settings) override { settings_ = settings; }
  std::optional<MonoFrame> latest() const override { return latest_; }
  void on_frame(std::function<void(const MonoFrame&)> listener) override { listener_ = std::move(listener); }

 private:
  void receive(const msg::MonoImage& m) {
    const bool fits = valid_geometry(m.width(), m.height(), m.step(), m.data().size()) &&
                      m.data_size() == static_cast<std::size_t>(m.step()) * m.height();
    if (!fits || m.encoding() != msg::IMAGE_ENCODING_MONO8) {
      if (rejected_++ == 0) {
        ctx_.log().warn("sim cup camera: image {} rejected ({}), further rejections counted silently",
                        m.header().seq(), !fits ? "bad geometry" : "not mono8");
      }
      return;
    }
    MonoFrame f;
    f.capture_stamp = Nanos(static_cast<std::int64_t>(m.header().stamp_ns()));
    f.seq = m.header().seq();
    f.width = m.width();
    f.height = m.height();
    f.step = m.step();
    f.settings.exposure_s = m.exposure_s();
    f.settings.gain_db = m.gain_db();
    f.data.assign(m.data().begin(), m.data().begin() + m.data_size());
    latest_ = std::move(f);
    if (listener_) listener_(*latest_);
  }

  Context& ctx_;
  CameraSettings settings_;
  std::optional<MonoFrame> latest_;
  std::uint64_t rejected_ = 0;
  Subscription sub_;
  Publisher<msg::CameraDemand> rate_pub_;
  std::uint64_t rate_seq_ = 0;
  std::function<void(const MonoFrame&)> listener_;
};

}  // namespace

void register_backends(Registry<Camera>& r) {
  r.add("sim", [](Context& ctx) { return std::make_unique<SimMonoCamera>(ctx); });
}

void register_backends(Registry<StereoCamera>& r) {
  r.add("sim", [](Context& ctx) { return std::make_unique<SimStereoCamera>(ctx); });
}

}  // namespace lineup::hal::sim
