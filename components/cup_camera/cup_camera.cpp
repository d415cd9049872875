// drivers::CupCamera — the cup-holder camera driver: mono8 images of the cup holder from the
// HAL Camera backend named by `backend`, published as cup/image. It does not decide whether a
// cup is there: the cup_detector component turns cup/image into cup/state.
//
// | topic     | dir | type           | QoS    | rate                                 | notes                     |
// |-----------|-----|----------------|--------|--------------------------------------|---------------------------|
// | cup/image | out | msg::MonoImage | sensor | as the camera (sim: cup_camera_rate_hz, 5 Hz); on demand: as asked | mono8, stamp = capture time |
// | camera/cup/demand | in | msg::CameraDemand | event | from each consumer, ~1 Hz | on_demand only |
//
// Parameters: backend (default "sim"), exposure_s (0 = automatic), gain_db (0), on_demand
// (false: stream all the time; true: only as fast as the live demands on camera/cup/demand ask,
// as the stereo camera does: docs/components/stereo_camera.md). The sim backend reads the
// simulator's rendered sim/cup/image (with lighting drift, flicker and noise) and passes the rate
// on to it.
#include <algorithm>
#include <cstring>
#include <memory>

#include <lineup/core/camera_demand.hpp>
#include <lineup/core/component.hpp>
#include <lineup/core/header.hpp>
#include <lineup/hal/registry.hpp>
#include <lineup/topics.hpp>
#include <spdlog/spdlog.h>

namespace drivers {

namespace hal = lineup::hal;
namespace msg = lineup::msg;

class CupCamera final : public lineup::Component {
 public:
  void on_configure(lineup::Context& ctx) override {
    ctx_ = &ctx;
    hal::CameraSettings settings;
    settings.exposure_s =
        ctx.params().get_in_range<double>("exposure_s", 0.0, 0.0, 1.0, "exposure time, s; 0 = automatic");
    settings.gain_db = ctx.params().get_in_range<double>("gain_db", 0.0, -20.0, 40.0, "analogue gain, dB");
    const bool on_demand = ctx.param<bool>("on_demand", false,
                                           "stream only as fast as camera/cup/demand asks (nothing when nobody asks)");
    camera_ = hal::open<hal::Camera>(ctx);
    camera_->apply(settings);
    pub_ = ctx.publisher(lineup::topics::kCupImage);
    camera_->on_frame([this](const hal::MonoFrame& f) { publish(f); });
    if (on_demand) {
      demand_.configure(ctx, lineup::topics::kCameraCupDemand,
                        [this](double rate_hz) { return camera_->set_rate_hz(rate_hz); });
    }
  }
  void on_activate() override { demand_.activate(); }
  void on_deactivate() override { demand_.deactivate(); }
  void on_cleanup() override {
    demand_.cleanup();
    camera_.reset();
  }

 private:
  void publish(const hal::MonoFrame& f) {
    if (!demand_.wanted(f.capture_stamp)) return;
    auto loan = pub_.loan();
    if (!loan) {
      if (dropped_++ == 0) ctx_->log().warn("cup/image: no loan (pool exhausted), frame dropped");
      return;
    }
    msg::MonoImage& m = *loan;
    const std::size_t bytes = static_cast<std::size_t>(f.step) * f.height;
    if (bytes > m.data().size() || bytes > f.data.size()) {
      if (dropped_++ == 0) ctx_->log().warn("cup/image: frame {} larger than the topic's buffer, dropped", f.seq);
      return;  // the loan is discarded
    }
    lineup::stamp(m.header(), f.capture_stamp, seq_++, "cup_camera");
    m.width(f.width);
    m.height(f.height);
    m.step(f.step);
    m.data_size(static_cast<std::uint32_t>(bytes));
    m.exposure_s(static_cast<float>(f.settings.exposure_s));
    m.gain_db(static_cast<float>(f.settings.gain_db));
    m.encoding(msg::IMAGE_ENCODING_MONO8);
    m.reserved().fill(0);
    std::memcpy(m.data().data(), f.data.data(), bytes);
    loan.publish();
    demand_.kept(f.capture_stamp);
  }

  lineup::Context* ctx_ = nullptr;
  std::unique_ptr<hal::Camera> camera_;
  lineup::Publisher<msg::MonoImage> pub_;
  std::uint64_t seq_ = 0;
  std::uint64_t dropped_ = 0;
  lineup::OnDemandRate demand_;  // on demand when configured (parameter on_demand)
};

}  // namespace drivers

LINEUP_REGISTER_COMPONENT(drivers::CupCamera)
