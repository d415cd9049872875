// drivers::BaseDriver — the synchro-drive base and its range sensors behind one component,
// identical in simulation and on the robot (only the `backend` parameter differs). Safety
// layer 2 of docs/components/base_driver.md: speed and acceleration limits, command watchdog,
// bump stop (hal::BaseSafety).
//
// | topic            | dir | type                 | QoS     | rate                   | notes                          |
// |------------------|-----|----------------------|---------|------------------------|--------------------------------|
// | base/cmd_vel     | in  | msg::VelocityCommand | command | >= 2 Hz while moving   | m/s, rad/s; timeout_ms honoured if shorter |
// | base/clear_bump  | in  | msg::VelocityCommand | event   | on demand              | v = omega = 0: clears the bump stop |
// | base/odom        | out | msg::Odometry        | sensor  | as the device (50 Hz)  | odometry frame "odom"          |
// | base/sonar       | out | msg::SonarRing       | sensor  | as the device (10 Hz)  | m; +inf = no echo              |
// | base/laser       | out | msg::LaserStripeScan | sensor  | as the device (10 Hz)  | m; +inf = no return            |
// | base/bumpers     | out | msg::BumpPanels      | sensor  | as the device          | pressed panels                 |
// | base/state       | out | msg::BaseState       | state   | state_rate_hz (10 Hz)  | limits, bumped, watchdog       |
//
// Parameters: backend (default "sim"), sonar_backend, laser_backend, bumpers_backend (default:
// backend; real robot: docs/hal/rwi_base.md), max_v_mps (0.20), max_omega_radps (0.8), accel_mps2
// (0.3), rot_accel_radps2 (1.5), watchdog_s (0.5), control_rate_hz (20), state_rate_hz (10).
// Timers run on the host's clock: simulated time in simulation.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <memory>

#include <lineup/core/component.hpp>
#include <lineup/core/header.hpp>
#include <lineup/hal/base_safety.hpp>
#include <lineup/hal/registry.hpp>
#include <lineup/topics.hpp>
#include <spdlog/spdlog.h>

namespace drivers {

using lineup::Nanos;
namespace hal = lineup::hal;
namespace msg = lineup::msg;
namespace topics = lineup::topics;

Nanos from_seconds(double s) { return std::chrono::duration_cast<Nanos>(std::chrono::duration<double>(s)); }

class BaseDriver final : public lineup::Component {
 public:
  void on_configure(lineup::Context& ctx) override {
    ctx_ = &ctx;
    auto& p = ctx.params();
    hal::BaseLimits limits;
    limits.max_v_mps = p.get_in_range<double>("max_v_mps", 0.20, 0.0, 2.0, "top translational speed, m/s");
    limits.max_omega_radps = p.get_in_range<double>("max_omega_radps", 0.8, 0.0, 6.0, "top rotational speed, rad/s");
    limits.accel_mps2 = p.get_in_range<double>("accel_mps2", 0.3, 0.01, 5.0, "translational acceleration limit, m/s^2");
    limits.rot_accel_radps2 =
        p.get_in_range<double>("rot_accel_radps2", 1.5, 0.01, 20.0, "rotational acceleration limit, rad/s^2");
    limits.watchdog = from_seconds(
        p.get_in_range<double>("watchdog_s", 0.5, 0.05, 10.0, "stop when no command arrives for this long, s"));
    const double control_hz = p.get_in_range<double>("control_rate_hz", 20.0, 1.0, 200.0, "command output rate, Hz");
    const double state_hz = p.get_in_range<double>("state_rate_hz", 10.0, 0.1, 100.0, "base/state rate, Hz");
    safety_ = std::make_unique<hal::BaseSafety>(limits);

    base_ = hal::open<hal::MobileBase>(ctx);
    // The sensors use the base's backend unless named apart (the real robot's sonar ring and
    // striper are not on the base controller's line).
    const auto backend = p.get<std::string>("backend", "sim");
    sonar_ = hal::open<hal::RangeRing>(ctx, "sonar_backend", backend);
    laser_ = hal::open<hal::LaserStripe>(ctx, "laser_backend", backend);
    bumpers_ = hal::open<hal::Bumpers>(ctx, "bumpers_backend", backend);

    odom_pub_ = ctx.publisher(topics::kBaseOdom);
    sonar_pub_ = ctx.publisher(topics::kBaseSonar);
    laser_pub_ = ctx.publisher(topics::kBaseLaser);
    bump_pub_ = ctx.publisher(topics::kBaseBumpers);
    state_pub_ = ctx.publisher(topics::kBaseState);

    base_->on_odometry([this](const hal::BaseOdometry& o) { publish_odometry(o); });
    sonar_->on_reading([this](const hal::RangeRingReading& r) { publish_sonar(r); });
    laser_->on_reading([this](const hal::LaserStripeReading& r) { publish_laser(r); });
    bumpers_->on_reading([this](const hal::BumpReading& b) { on_bumpers(b); });

    cmd_sub_ = ctx.subscribe(topics::kBaseCmdVel, [this](const msg::VelocityCommand& c) {
      if (!safety_->command(c.v_mps(), c.omega_radps(), ctx_->now(), std::chrono::milliseconds(c.timeout_ms()))) {
        if (!warned_bump_) ctx_->log().warn("bump stop latched: velocity commands ignored until base/clear_bump");
        warned_bump_ = true;
        return;
      }
      active_source_ = c.source();
      control();  // act on a fresh command at once
    });
    clear_sub_ = ctx.subscribe(topics::kBaseClearBump, [this](const msg::VelocityCommand& c) {
      if (c.v_mps() != 0.0 || c.omega_radps() != 0.0) {
        ctx_->log().warn("base/clear_bump refused: v_mps and omega_radps must be 0");
        return;
      }
      safety_->clear_bump();
      warned_bump_ = false;
      ctx_->log().info("bump stop cleared{}", safety_->bump_pressed() ? " (a panel is still pressed)" : "");
    });
    control_timer_ = ctx.timer(from_seconds(1.0 / control_hz), [this] { control(); });
    state_timer_ = ctx.timer(from_seconds(1.0 / state_hz), [this] { publish_state(); });
  }

  void on_deactivate() override {
    if (base_) base_->stop();
  }
  void on_cleanup() override {
    control_timer_.reset();
    state_timer_.reset();
    cmd_sub_.reset();
    clear_sub_.reset();
    bumpers_.reset();
    laser_.reset();
    sonar_.reset();
    base_.reset();
  }

 private:
  void control() {
    const bool was_tripped = safety_->watchdog_tripped();
    const auto out = safety_->update(ctx_->now());
    if (out.stopped) {
      base_->stop();
    } else {
      base_->set_velocity(out.v_mps, out.omega_radps);
    }
    if (!was_tripped && safety_->watchdog_tripped()) {
      ctx_->log().info("command watchdog: no command for {} s, base stopped",
                       std::chrono::duration<double>(safety_->limits().watchdog).count());
      publish_state();
    }
  }
  void on_bumpers(const hal::BumpReading& b) {
    const bool was_latched = safety_->bump_latched();
    safety_->bumpers(b.any());
    if (!was_latched && safety_->bump_latched()) {
      base_->stop();
      ctx_->log().warn("bump: base stopped until base/clear_bump");
      publish_state();
    }
    msg::BumpPanels m;
    lineup::stamp(m.header(), b.stamp, bump_seq_++, "base");
    const auto n = std::min<std::size_t>(b.pressed.size(), 12);
    for (std::size_t i = 0; i < n; ++i) {
      m.pressed()[i] = b.pressed[i] ? 1 : 0;
      m.angle_rad()[i] = static_cast<float>(i < b.angle_rad.size() ? b.angle_rad[i] : 0.0);
      m.width_rad()[i] = static_cast<float>(i < b.width_rad.size() ? b.width_rad[i] : 0.0);
    }
    m.count(static_cast<std::uint8_t>(n));
    m.mount_radius_m(static_cast<float>(b.mount_radius_m));
    m.mount_height_m(static_cast<float>(b.mount_height_m));
    bump_pub_.publish(m);
  }
  void publish_odometry(const hal::BaseOdometry& o) {
    msg::Odometry m;
    lineup::stamp(m.header(), o.stamp, odom_seq_++, "odom");
    m.pose().x_m(o.x_m);
    m.pose().y_m(o.y_m);
    m.pose().theta_rad(o.theta_rad);
    m.twist().vx_mps(o.v_mps);
    m.twist().omega_radps(o.omega_radps);
    odom_pub_.publish(m);
  }
  void publish_sonar(const hal::RangeRingReading& r) {
    const auto g = sonar_->geometry();
    msg::SonarRing m;
    lineup::stamp(m.header(), r.stamp, sonar_seq_++, "base");
    std::uint32_t mask = 0;
    for (std::size_t i = 0; i < 24; ++i) {
      const bool have = i < r.ranges_m.size();
      m.range_m()[i] = have ? static_cast<float>(r.ranges_m[i]) : std::nanf("");
      m.angle_rad()[i] = static_cast<float>(i < g.angle_rad.size() ? g.angle_rad[i] : 0.0);
      if (have) mask |= 1U << i;
    }
    m.fired_mask(mask);
    m.mount_radius_m(static_cast<float>(g.mount_radius_m));
    m.mount_height_m(static_cast<float>(g.mount_height_m));
    m.beam_width_rad(static_cast<float>(g.beam_width_rad));
    m.range_min_m(static_cast<float>(g.range_min_m));
    m.range_max_m(static_cast<float>(g.range_max_m));
    sonar_pub_.publish(m);
  }
  void publish_laser(const hal::LaserStripeReading& r) {
    msg::LaserStripeScan m;
    lineup::stamp(m.header(), r.stamp, laser_seq_++, "base");
    const auto n = std::min<std::size_t>(r.ranges_m.size(), m.ranges_m().size());
    for (std::size_t i = 0; i < n; ++i) m.ranges_m()[i] = static_cast<float>(r.ranges_m[i]);
    m.count(static_cast<std::uint32_t>(n));
    m.angle_min_rad(static_cast<float>(r.angle_min_rad));
    m.angle_increment_rad(static_cast<float>(r.angle_increment_rad));
    m.range_min_m(static_cast<float>(r.range_min_m));
    m.range_max_m(static_cast<float>(r.range_max_m));
    m.mount_x_m(static_cast<float>(r.mount_x_m));
    m.mount_height_m(static_cast<float>(r.mount_height_m));
    laser_pub_.publish(m);
  }
  void publish_state() {
    const auto s = base_->state();
    const auto& l = safety_->limits();
    msg::BaseState m;
    lineup::stamp(m.header(), ctx_->now(), state_seq_++, "base");
    m.battery_voltage_v(s.battery_v);
    if (const auto o = base_->odometry()) m.odometer_m(o->distance_m);
    m.v_limit_mps(static_cast<float>(l.max_v_mps));
    m.omega_limit_radps(static_cast<float>(l.max_omega_radps));
    m.motors_enabled(s.motors_enabled ? 1 : 0);
    // bumped: 1 while a panel is pressed or the bump stop is latched (cleared by base/clear_bump).
    m.bumped(s.bumped || safety_->bump_latched() ? 1 : 0);
    m.watchdog_tripped(safety_->watchdog_tripped() ? 1 : 0);
    m.active_source(active_source_);
    state_pub_.publish(m);
  }

  lineup::Context* ctx_ = nullptr;
  std::unique_ptr<hal::BaseSafety> safety_;
  std::unique_ptr<hal::MobileBase> base_;
  std::unique_ptr<hal::RangeRing> sonar_;
  std::unique_ptr<hal::LaserStripe> laser_;
  std::unique_ptr<hal::Bumpers> bumpers_;
  lineup::Publisher<msg::Odometry> odom_pub_;
  lineup::Publisher<msg::SonarRing> sonar_pub_;
  lineup::Publisher<msg::LaserStripeScan> laser_pub_;
  lineup::Publisher<msg::BumpPanels> bump_pub_;
  lineup::Publisher<msg::BaseState> state_pub_;
  lineup::Subscription cmd_sub_, clear_sub_;
  lineup::Timer control_timer_, state_timer_;
  std::uint64_t odom_seq_ = 0, sonar_seq_ = 0, laser_seq_ = 0, bump_seq_ = 0, state_seq_ = 0;
  std::uint8_t active_source_ = 0;
  bool warned_bump_ = false;
};

}  // namespace drivers

LINEUP_REGISTER_COMPONENT(drivers::BaseDriver)
