// drivers::HeadDriver — the pan-tilt head behind one component (backend by name).
//
// | topic      | dir | type                | QoS     | rate                  | notes                         |
// |------------|-----|---------------------|---------|-----------------------|-------------------------------|
// | head/cmd   | in  | msg::PanTiltCommand | command | on demand             | rad, rad/s; halt = 1 stops    |
// | head/state | out | msg::PanTiltState   | state   | state_rate_hz (20 Hz) | position, speeds, limits      |
//
// Parameters: backend (default "sim"), state_rate_hz (20). The sim backend adds
// sim_pan_speed_max_radps and sim_tilt_speed_max_radps (1.5).
#include <chrono>
#include <memory>

#include <lineup/core/component.hpp>
#include <lineup/core/header.hpp>
#include <lineup/hal/registry.hpp>
#include <lineup/topics.hpp>

namespace drivers {

namespace hal = lineup::hal;
namespace msg = lineup::msg;

class HeadDriver final : public lineup::Component {
 public:
  void on_configure(lineup::Context& ctx) override {
    ctx_ = &ctx;
    const double hz = ctx.params().get_in_range<double>("state_rate_hz", 20.0, 0.1, 200.0, "head/state rate, Hz");
    head_ = hal::open<hal::PanTilt>(ctx);
    pub_ = ctx.publisher(lineup::topics::kHeadState);
    sub_ = ctx.subscribe(lineup::topics::kHeadCmd, [this](const msg::PanTiltCommand& c) {
      if (c.halt() != 0) {
        head_->halt();
      } else {
        head_->set_target(c.pan_rad(), c.tilt_rad(), c.pan_speed_radps(), c.tilt_speed_radps());
      }
      publish();
    });
    timer_ = ctx.timer(std::chrono::duration_cast<lineup::Nanos>(std::chrono::duration<double>(1.0 / hz)),
                       [this] { publish(); });
  }
  void on_deactivate() override {
    if (head_) head_->halt();
  }
  void on_cleanup() override {
    timer_.reset();
    sub_.reset();
    head_.reset();
  }

 private:
  void publish() {
    const auto s = head_->state();
    const auto l = head_->limits();
    msg::PanTiltState m;
    lineup::stamp(m.header(), ctx_->now(), seq_++, "head");
    m.pan_rad(static_cast<float>(s.pan_rad));
    m.tilt_rad(static_cast<float>(s.tilt_rad));
    m.pan_speed_radps(static_cast<float>(s.pan_speed_radps));
    m.tilt_speed_radps(static_cast<float>(s.tilt_speed_radps));
    m.pan_min_rad(static_cast<float>(l.pan_min_rad));
    m.pan_max_rad(static_cast<float>(l.pan_max_rad));
    m.tilt_min_rad(static_cast<float>(l.tilt_min_rad));
    m.tilt_max_rad(static_cast<float>(l.tilt_max_rad));
    m.pan_speed_max_radps(static_cast<float>(l.pan_speed_max_radps));
    m.tilt_speed_max_radps(static_cast<float>(l.tilt_speed_max_radps));
    m.moving(s.moving ? 1 : 0);
    m.halted(s.halted ? 1 : 0);
    m.calibrated(s.calibrated ? 1 : 0);
    m.fault(s.fault ? 1 : 0);
    pub_.publish(m);
  }
  lineup::Context* ctx_ = nullptr;
  std::unique_ptr<hal::PanTilt> head_;
  lineup::Publisher<msg::PanTiltState> pub_;
  lineup::Subscription sub_;
  lineup::Timer timer_;
  std::uint64_t seq_ = 0;
};

}  // namespace drivers

LINEUP_REGISTER_COMPONENT(drivers::HeadDriver)
