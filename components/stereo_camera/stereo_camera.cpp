// drivers::StereoCamera — the rectified stereo pair on the pan-tilt head behind one component
// (backend by name), identical in simulation and on the robot. See
// docs/components/stereo_camera.md.
//
// | topic         | dir | type             | QoS    | rate                      | notes |
// |---------------|-----|------------------|--------|---------------------------|----------------------------------------|
// | camera/stereo | out | msg::StereoFrame | sensor | per pair (sim: camera_rate_hz, 5 Hz) | mono8
// left/right, calibration; loaned |
// | camera/stereo/demand | in | msg::CameraDemand | event | from each consumer, ~1 Hz | on_demand only |
//
// Parameters: backend (default "sim"), frame_id ("stereo_left": the left optical frame, z
// forward, x right, y down), on_demand (false). Pairs whose capture stamp does not advance are
// dropped (counted). The header stamp is the pair's capture time on the host's clock (simulated
// time in simulation).
//
// on_demand: true streams only as fast as the live demands on camera/stereo/demand ask (their
// highest rate_hz; nothing when none is live). The rate is passed to the device
// (hal::StereoCamera::set_rate_hz: the simulator then renders only those pairs) and, for devices
// that cannot change it, enforced here by dropping the pairs in between.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstring>
#include <memory>
#include <string>

#include <spdlog/spdlog.h>
#include <lineup/core/camera_demand.hpp>
#include <lineup/core/component.hpp>
#include <lineup/core/header.hpp>
#include <lineup/hal/registry.hpp>
#include <lineup/topics.hpp>

namespace drivers {

namespace hal = lineup::hal;
namespace msg = lineup::msg;

void fill_calibration(msg::CameraCalibration& c, const hal::StereoCalibration& k, bool right) {
  c.K() = {k.fx_px, 0.0, k.cx_px, 0.0, k.fy_px, k.cy_px, 0.0, 0.0, 1.0};
  c.D().fill(0.0);
  c.R() = {1.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 1.0};
  c.P() = {k.fx_px, 0.0,     k.cx_px, right ? -k.fx_px * k.baseline_m : 0.0,
           0.0,     k.fy_px, k.cy_px, 0.0,
           0.0,     0.0,     1.0,     0.0};
  c.baseline_m(k.baseline_m);
  c.width(k.width);
  c.height(k.height);
  c.distortion_model(msg::CALIBRATION_DISTORTION_NONE);
  c.valid(k.valid ? 1 : 0);
  c.reserved().fill(0);
}

class StereoCamera final : public lineup::Component {
 public:
  void on_configure(lineup::Context& ctx) override {
    ctx_ = &ctx;
    frame_id_ =
        ctx.param<std::string>("frame_id", "stereo_left", "frame of the left optical centre");
    const bool on_demand = ctx.param<bool>("on_demand", false,
                                           "stream only as fast as camera/stereo/demand asks (nothing when nobody asks)");
    camera_ = hal::open<hal::StereoCamera>(ctx);
    pub_ = ctx.publisher(lineup::topics::kCameraStereo);
    camera_->on_pair([this](const hal::StereoPairView& p) { publish(p); });
    if (on_demand) {
      demand_.configure(ctx, lineup::topics::kCameraStereoDemand,
                        [this](double rate_hz) { return camera_->set_rate_hz(rate_hz); });
    }
  }
  void on_activate() override {
    active_ = true;
    demand_.activate();
  }
  void on_deactivate() override {
    active_ = false;
    demand_.deactivate();
  }
  void on_cleanup() override {
    demand_.cleanup();
    camera_.reset();
  }

 private:
  // On demand: is this pair wanted? (The device may deliver more than asked, or at its own rate.)
  bool wanted(lineup::Nanos stamp) const { return demand_.wanted(stamp); }

  void publish(const hal::StereoPairView& p) {
    if (!active_) return;
    if (!wanted(p.capture_stamp)) {
      ++not_needed_;
      return;
    }
    if (have_last_ && p.capture_stamp <= last_stamp_) {
      if (dropped_++ == 0)
        ctx_->log().warn("stereo pair {} dropped: its stamp does not advance", p.seq);
      return;
    }
    const auto max_w = static_cast<std::uint32_t>(640), max_h = static_cast<std::uint32_t>(480);
    if (p.width == 0 || p.height == 0 || p.width > max_w || p.height > max_h || p.step < p.width ||
        !p.calibration.valid) {
      if (dropped_++ == 0)
        ctx_->log().warn("stereo pair {} dropped: {}x{} step {} or no calibration", p.seq, p.width,
                         p.height, p.step);
      return;
    }
    auto loan = pub_.loan();
    if (!loan) {
      if (no_loan_++ == 0)
        ctx_->log().warn("camera/stereo: no loan available (pool exhausted), pair dropped");
      return;
    }
    msg::StereoFrame& f = *loan;
    lineup::stamp(f.header(), p.capture_stamp, seq_++, frame_id_);
    fill_calibration(f.left_calibration(), p.calibration, false);
    fill_calibration(f.right_calibration(), p.calibration, true);
    // Repacked without row padding: step = width.
    f.left_width(p.width);
    f.left_height(p.height);
    f.left_step(p.width);
    f.right_width(p.width);
    f.right_height(p.height);
    f.right_step(p.width);
    f.exposure_s(static_cast<float>(p.settings.exposure_s));
    f.gain_db(static_cast<float>(p.settings.gain_db));
    for (std::uint32_t r = 0; r < p.height; ++r) {
      std::memcpy(f.left().data() + static_cast<std::size_t>(r) * p.width,
                  p.left + static_cast<std::size_t>(r) * p.step, p.width);
      std::memcpy(f.right().data() + static_cast<std::size_t>(r) * p.width,
                  p.right + static_cast<std::size_t>(r) * p.step, p.width);
    }
    loan.publish();
    last_stamp_ = p.capture_stamp;
    have_last_ = true;
    demand_.kept(p.capture_stamp);
  }

  lineup::Context* ctx_ = nullptr;
  std::string frame_id_;
  std::unique_ptr<hal::StereoCamera> camera_;
  lineup::Publisher<msg::StereoFrame> pub_;
  bool active_ = false;
  bool have_last_ = false;
  lineup::Nanos last_stamp_{0};
  std::uint64_t seq_ = 0, dropped_ = 0, no_loan_ = 0;
  lineup::OnDemandRate demand_;  // on demand when configured (parameter on_demand)
  std::uint64_t not_needed_ = 0;
};

}  // namespace drivers

LINEUP_REGISTER_COMPONENT(drivers::StereoCamera)
