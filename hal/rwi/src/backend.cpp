// The `rwi` MobileBase and Bumpers backends (one rwi::Device per serial device, shared by both)
// and the `none` RangeRing and LaserStripe backends (for a robot whose sonar ring or striper has
// no driver: they report nothing). Registered when liblineup_hal_rwi is loaded. Calls from the
// component only touch the device's mailbox and snapshots; reports are handed to the component's
// executor with Context::post.
#include <chrono>
#include <cmath>
#include <map>
#include <memory>

#include <lineup/core/context.hpp>
#include <lineup/hal/registry.hpp>
#include <spdlog/spdlog.h>

#include "lineup/hal/rwi/config.hpp"
#include "lineup/hal/rwi/device.hpp"

namespace lineup::hal::rwi {

namespace {

// One device per serial path in the process, shared by the base and the bumpers.
std::shared_ptr<Device> device_for(Context& ctx) {
  static std::mutex mutex;
  static std::map<std::string, std::weak_ptr<Device>> devices;
  Config c = load_config(ctx.params());
  std::lock_guard<std::mutex> lock(mutex);
  if (auto d = devices[c.device].lock()) return d;
  auto d = std::make_shared<Device>(c);
  devices[c.device] = d;
  ctx.log().info("rwi: base controller on {} at {} baud", c.device, c.baud);
  return d;
}

class RwiBase final : public MobileBase {
 public:
  explicit RwiBase(Context& ctx) : ctx_(ctx), device_(device_for(ctx)) {
    std::weak_ptr<int> alive = alive_;
    listener_ = device_->add_listener([this, alive, &ctx] {
      ctx.post([this, alive] {
        if (alive.expired()) return;
        if (auto o = device_->odometry()) deliver(*o);
      });
    });
    watch_ = ctx.wall_timer(std::chrono::milliseconds(200), [this] { watch(); });
  }
  ~RwiBase() override { device_->remove_listener(listener_); }
  void set_velocity(double v_mps, double omega_radps) override { device_->set_velocity(v_mps, omega_radps); }
  void stop() override { device_->set_velocity(0.0, 0.0); }
  std::optional<BaseOdometry> odometry() const override { return last_; }
  BaseStatus state() const override {
    const auto s = device_->status();
    BaseStatus b;
    b.stamp = ctx_.now();
    b.connected = s.connected;
    b.motors_enabled = s.connected && s.motors_enabled;
    b.bumped = s.any_bump();
    b.battery_v = s.battery_v;
    return b;
  }
  void on_odometry(std::function<void(const BaseOdometry&)> listener) override { listener_fn_ = std::move(listener); }

 private:
  void deliver(const Odometry& o) {
    BaseOdometry b;
    b.stamp = ctx_.now();
    b.x_m = o.x_m;
    b.y_m = o.y_m;
    b.theta_rad = o.theta_rad;
    b.v_mps = o.v_mps;
    b.omega_radps = o.omega_radps;
    b.distance_m = o.distance_m;
    last_ = b;
    if (listener_fn_) listener_fn_(b);
  }
  void watch() {
    const auto s = device_->status();
    if (s.connects != last_status_.connects) ctx_.log().info("rwi: base controller connected (connection {})", s.connects);
    if (s.link_failures != last_status_.link_failures) ctx_.log().error("rwi: link failed, base stopped: {}", s.last_error);
    if (s.watchdog_fired != last_status_.watchdog_fired) ctx_.log().warn("rwi: {}", s.last_error);
    if (s.error_reports != last_status_.error_reports) ctx_.log().error("rwi: {}", s.last_error);
    last_status_ = s;
  }
  Context& ctx_;
  std::shared_ptr<Device> device_;
  std::shared_ptr<int> alive_ = std::make_shared<int>(0);
  int listener_ = -1;
  std::optional<BaseOdometry> last_;
  std::function<void(const BaseOdometry&)> listener_fn_;
  Status last_status_;
  Timer watch_;
};

class RwiBumpers final : public Bumpers {
 public:
  explicit RwiBumpers(Context& ctx) : ctx_(ctx), device_(device_for(ctx)) {
    std::weak_ptr<int> alive = alive_;
    listener_ = device_->add_listener([this, alive, &ctx] {
      ctx.post([this, alive] {
        if (!alive.expired()) deliver();
      });
    });
  }
  ~RwiBumpers() override { device_->remove_listener(listener_); }
  std::optional<BumpReading> latest() const override { return last_; }
  void on_reading(std::function<void(const BumpReading&)> listener) override { listener_fn_ = std::move(listener); }

 private:
  void deliver() {
    const auto s = device_->status();
    if (s.bumped.empty()) return;  // the reports carry no bump field
    if (last_ && last_->pressed == s.bumped) return;  // only changes
    BumpReading r;
    r.stamp = ctx_.now();
    r.pressed = s.bumped;
    const double n = static_cast<double>(s.bumped.size());
    for (std::size_t i = 0; i < s.bumped.size(); ++i) {
      r.angle_rad.push_back(std::remainder(2.0 * M_PI * static_cast<double>(i) / n, 2.0 * M_PI));
      r.width_rad.push_back(2.0 * M_PI / n);
    }
    last_ = r;
    if (listener_fn_) listener_fn_(r);
  }
  Context& ctx_;
  std::shared_ptr<Device> device_;
  std::shared_ptr<int> alive_ = std::make_shared<int>(0);
  int listener_ = -1;
  std::optional<BumpReading> last_;
  std::function<void(const BumpReading&)> listener_fn_;
};

class NoRangeRing final : public RangeRing {
 public:
  explicit NoRangeRing(Context& ctx) { ctx.log().warn("sonar backend 'none': no sonar readings on this robot"); }
  RangeRingGeometry geometry() const override {
    RangeRingGeometry g;  // Xavier's layout: 24 transducers, i x 15 degrees
    for (int i = 0; i < 24; ++i) g.angle_rad.push_back(std::remainder(i * M_PI / 12.0, 2.0 * M_PI));
    return g;
  }
  std::optional<RangeRingReading> latest() const override { return std::nullopt; }
  void on_reading(std::function<void(const RangeRingReading&)>) override {}
};

class NoLaserStripe final : public LaserStripe {
 public:
  explicit NoLaserStripe(Context& ctx) { ctx.log().warn("laser stripe backend 'none': no stripe readings on this robot"); }
  std::optional<LaserStripeReading> latest() const override { return std::nullopt; }
  void on_reading(std::function<void(const LaserStripeReading&)>) override {}
};

const bool registered = [] {
  Registry<MobileBase>::instance().add("rwi", [](Context& ctx) { return std::make_unique<RwiBase>(ctx); });
  Registry<Bumpers>::instance().add("rwi", [](Context& ctx) { return std::make_unique<RwiBumpers>(ctx); });
  Registry<RangeRing>::instance().add("none", [](Context& ctx) { return std::make_unique<NoRangeRing>(ctx); });
  Registry<LaserStripe>::instance().add("none", [](Context& ctx) { return std::make_unique<NoLaserStripe>(ctx); });
  return true;
}();

}  // namespace

}  // namespace lineup::hal::rwi
