// The `ptu` PanTilt backend: a thin adapter from hal::PanTilt to ptu::Device, registered by
// name when liblineup_hal_ptu is loaded. Every call only touches the device's mailbox and
// snapshot, so the component's executor never waits for the serial line. A wall timer logs
// link failures, reconnections and refused commands.
#include <algorithm>
#include <chrono>

#include <lineup/core/context.hpp>
#include <lineup/hal/registry.hpp>
#include <spdlog/spdlog.h>

#include "lineup/hal/ptu/config.hpp"
#include "lineup/hal/ptu/device.hpp"

namespace lineup::hal::ptu {

namespace {

void axis_range(const AxisLimits& a, int sign, double& lo, double& hi) {
  const double x = sign * a.min_pos * a.rad_per_pos, y = sign * a.max_pos * a.rad_per_pos;
  lo = std::min(x, y);
  hi = std::max(x, y);
}

class PtuPanTilt final : public PanTilt {
 public:
  explicit PtuPanTilt(Context& ctx) : ctx_(ctx), device_(load_config(ctx.params())) {
    ctx.log().info("ptu: pan-tilt unit on {} at {} baud", device_.config().device, device_.config().baud);
    watch_ = ctx.wall_timer(std::chrono::milliseconds(200), [this] { watch(); });
  }
  PanTiltLimits limits() const override {
    const auto s = device_.status();
    PanTiltLimits l;
    if (!s.calibrated) return l;  // the HAL's nominal limits until the unit has told its own
    axis_range(s.pan, device_.config().pan_sign, l.pan_min_rad, l.pan_max_rad);
    axis_range(s.tilt, device_.config().tilt_sign, l.tilt_min_rad, l.tilt_max_rad);
    l.pan_speed_max_radps = s.pan.max_speed * s.pan.rad_per_pos;
    l.tilt_speed_max_radps = s.tilt.max_speed * s.tilt.rad_per_pos;
    return l;
  }
  void set_target(double pan_rad, double tilt_rad, double pan_speed, double tilt_speed) override {
    if (!device_.set_target(pan_rad, tilt_rad, pan_speed, tilt_speed) && !warned_drop_) {
      ctx_.log().warn("ptu: targets dropped while the unit is not connected");
      warned_drop_ = true;  // once per outage
    }
  }
  void halt() override { device_.halt(); }
  PanTiltStatus state() const override {
    const auto s = device_.status();
    PanTiltStatus out;
    out.stamp = ctx_.now();
    out.pan_rad = s.pan_rad;
    out.tilt_rad = s.tilt_rad;
    out.pan_speed_radps = s.pan_speed_radps;
    out.tilt_speed_radps = s.tilt_speed_radps;
    out.moving = s.moving;
    out.halted = s.halted;
    out.calibrated = s.calibrated;
    out.fault = s.fault || !s.connected;
    return out;
  }

 private:
  void watch() {
    const auto s = device_.status();
    if (s.connects != last_.connects) {
      ctx_.log().info("ptu: unit initialised (connection {})", s.connects);
      warned_drop_ = false;
    }
    if (s.link_failures != last_.link_failures) ctx_.log().error("ptu: link failed: {}", s.last_error);
    if (s.refused != last_.refused) ctx_.log().warn("ptu: command refused: {}", s.last_error);
    if (s.limit_reports != last_.limit_reports) ctx_.log().warn("ptu: limit reached ({} reports)", s.limit_reports);
    if (s.resets != last_.resets) ctx_.log().warn("ptu: unit reset");
    last_ = s;
  }
  Context& ctx_;
  Device device_;
  Status last_;
  bool warned_drop_ = false;
  Timer watch_;
};

const bool registered = [] {
  Registry<PanTilt>::instance().add("ptu", [](Context& ctx) { return std::make_unique<PtuPanTilt>(ctx); });
  return true;
}();

}  // namespace

}  // namespace lineup::hal::ptu
