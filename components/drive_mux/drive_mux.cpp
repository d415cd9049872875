// drive::DriveMux — explicit arbitration of who drives the base (rules in mux.hpp and
// docs/components/drive_mux.md).
//
// | topic           | dir | type                 | QoS     | rate              | notes |
// |-----------------|-----|----------------------|---------|-------------------|-------|
// | drive/select    | in  | msg::DriveSelect     | state   | on change         | owner: VELOCITY_SOURCE_* (NONE = nobody) |
// | nav/cmd_vel     | in  | msg::VelocityCommand | command | the navigator's   | source NAVIGATOR |
// | line/cmd_vel    | in  | msg::VelocityCommand | command | stand_in_line's   | source STAND_IN_LINE |
// | teleop/cmd_vel  | in  | msg::VelocityCommand | command | teleop's          | source TELEOP |
// | safety/cmd_vel  | in  | msg::VelocityCommand | command | on demand         | always wins (as does source SAFETY on any input) |
// | base/cmd_vel    | out | msg::VelocityCommand | command | as the owner's, and a stop every tick_rate_hz while nobody drives | source = who drives |
//
// Parameters: input_timeout_s (0.5), safety_hold_s (0.5), tick_rate_hz (10), initial_owner (0).
// The state (owner, who drives, counters) is logged on every change.
#include <chrono>

#include <lineup/core/component.hpp>
#include <lineup/core/header.hpp>
#include <lineup/topics.hpp>
#include <spdlog/spdlog.h>

#include "mux.hpp"

namespace drive {

namespace msg = lineup::msg;
namespace topics = lineup::topics;
using lineup::Nanos;

const char* source_name(std::uint8_t s) {
  switch (s) {
    case msg::VELOCITY_SOURCE_NONE: return "none";
    case msg::VELOCITY_SOURCE_TELEOP: return "teleop";
    case msg::VELOCITY_SOURCE_NAVIGATOR: return "navigator";
    case msg::VELOCITY_SOURCE_STAND_IN_LINE: return "stand_in_line";
    case msg::VELOCITY_SOURCE_ERRAND: return "errand";
    case msg::VELOCITY_SOURCE_SAFETY: return "safety";
  }
  return "unknown";
}

class DriveMux final : public lineup::Component {
 public:
  void on_configure(lineup::Context& ctx) override {
    static_assert(lineup::drive_mux::Mux::kSafety == msg::VELOCITY_SOURCE_SAFETY);
    static_assert(lineup::drive_mux::Mux::kNone == msg::VELOCITY_SOURCE_NONE);
    ctx_ = &ctx;
    auto& p = ctx.params();
    lineup::drive_mux::MuxConfig cfg;
    cfg.input_timeout_s =
        p.get_in_range<double>("input_timeout_s", 0.5, 0.05, 10.0, "the owner's commands are stale after, s");
    cfg.safety_hold_s = p.get_in_range<double>("safety_hold_s", 0.5, 0.05, 10.0, "a safety command holds for, s");
    const double tick_hz = p.get_in_range<double>("tick_rate_hz", 10.0, 1.0, 100.0, "stop rate while nobody drives, Hz");
    const int initial = p.get_in_range<int>("initial_owner", 0, 0, 5, "VELOCITY_SOURCE_* owning at start (0 = none)");
    mux_ = lineup::drive_mux::Mux(cfg);
    mux_.select(static_cast<std::uint8_t>(initial), now_s());
    out_ = ctx.publisher(topics::kBaseCmdVel);
    select_sub_ = ctx.subscribe(topics::kDriveSelect, [this](const msg::DriveSelect& s) {
      if (s.owner() > msg::VELOCITY_SOURCE_SAFETY) {
        ctx_->log().warn("drive/select: unknown owner {} dropped", s.owner());
        return;
      }
      const auto before = mux_.owner();
      if (auto stop = mux_.select(s.owner(), now_s())) send(*stop);
      if (mux_.owner() != before) log_state("owner");
    });
    auto input = [this](std::uint8_t source) {
      return [this, source](const msg::VelocityCommand& c) {
        const auto before = mux_.driver(now_s());
        const auto malformed = mux_.counters().malformed;
        if (auto out = mux_.command(source, c.source(), c.v_mps(), c.omega_radps(), c.timeout_ms(), now_s())) send(*out);
        if (mux_.counters().malformed != malformed) {
          ctx_->log().warn("{}: non-finite velocity dropped ({} so far)", source_name(source), mux_.counters().malformed);
        }
        if (mux_.driver(now_s()) != before) log_state("driver");
      };
    };
    nav_sub_ = ctx.subscribe(topics::kNavCmdVel, input(msg::VELOCITY_SOURCE_NAVIGATOR));
    line_sub_ = ctx.subscribe(topics::kLineCmdVel, input(msg::VELOCITY_SOURCE_STAND_IN_LINE));
    teleop_sub_ = ctx.subscribe(topics::kTeleopCmdVel, input(msg::VELOCITY_SOURCE_TELEOP));
    safety_sub_ = ctx.subscribe(topics::kSafetyCmdVel, input(msg::VELOCITY_SOURCE_SAFETY));
    timer_ = ctx.timer(std::chrono::duration_cast<Nanos>(std::chrono::duration<double>(1.0 / tick_hz)), [this] {
      const auto before = last_driver_;
      if (auto stop = mux_.tick(now_s())) send(*stop);
      if (mux_.driver(now_s()) != before) log_state("driver");
    });
    last_driver_ = mux_.driver(now_s());
  }
  void on_deactivate() override { send({}); }
  void on_cleanup() override {
    timer_.reset();
    select_sub_.reset();
    nav_sub_.reset();
    line_sub_.reset();
    teleop_sub_.reset();
    safety_sub_.reset();
  }

 private:
  double now_s() const { return std::chrono::duration<double>(ctx_->now()).count(); }
  void send(const lineup::drive_mux::MuxCommand& c) {
    msg::VelocityCommand m;
    lineup::stamp(m.header(), ctx_->now(), seq_++, "base");
    m.v_mps(c.v_mps);
    m.omega_radps(c.omega_radps);
    m.timeout_ms(c.timeout_ms);
    m.source(c.source);
    out_.publish(m);
  }
  void log_state(const char* what) {
    last_driver_ = mux_.driver(now_s());
    const auto& n = mux_.counters();
    ctx_->log().info("{} changed: owner {}, driving {} (passed {}, not owner {}, under safety {}, malformed {}, stops {})",
                     what, source_name(mux_.owner()), source_name(last_driver_), n.passed, n.dropped_not_owner,
                     n.dropped_safety, n.malformed, n.stops);
  }

  lineup::Context* ctx_ = nullptr;
  lineup::drive_mux::Mux mux_;
  std::uint8_t last_driver_ = 0;
  std::uint64_t seq_ = 0;
  lineup::Publisher<msg::VelocityCommand> out_;
  lineup::Subscription select_sub_, nav_sub_, line_sub_, teleop_sub_, safety_sub_;
  lineup::Timer timer_;
};

}  // namespace drive

LINEUP_REGISTER_COMPONENT(drive::DriveMux)
