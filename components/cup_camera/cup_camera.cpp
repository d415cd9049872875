// drivers::CupCamera — the cup-holder camera driver: mono8 images of the cup holder from the
// HAL Camera backend named by `backend`, published as cup/image. It does not decide whether a
// cup is there: the cup_detector component turns cup/image into cup/state.
//
// | topic     | dir | type           | QoS    | rate                                 | notes                     |
// |-----------|-----|----------------|--------|--------------------------------------|---------------------------|
// | cup/image | out | msg::MonoImage | sensor | as the camera (sim: cup_camera_rate_hz, 5 Hz) | mono8, stamp = capture time |
//
// Parameters: backend (default "sim"), exposure_s (0 = automatic), gain_db (0). The sim backend
// reads the simulator's rendered sim/cup/image (with lighting drift, flicker and noise).
#include <algorithm>
#include <cstring>
#include <memory>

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
    camera_ = hal::open<hal::Camera>(ctx);
    camera_->apply(settings);
    pub_ = ctx.publisher(lineup::topics::kCupImage);
    camera_->on_frame([this](const hal::MonoFrame& f) { publish(f); });
  }
  void on_cleanup() override { camera_.reset(); }

 private:
  void publish(const hal::MonoFrame& f) {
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
  }

  lineup::Context* ctx_ = nullptr;
  std::unique_ptr<hal::Camera> camera_;
  lineup::Publisher<msg::MonoImage> pub_;
  std::uint64_t seq_ = 0;
  std::uint64_t dropped_ = 0;
};

}  // namespace drivers

LINEUP_REGISTER_COMPONENT(drivers::CupCamera)
