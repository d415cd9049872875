// `sim` backends of the base and its sensors.
//
// | topic            | dir | type                 | QoS     | notes                              |
// |------------------|-----|----------------------|---------|------------------------------------|
// | sim/base/cmd     | out | msg::VelocityCommand | command | every set_velocity()/stop() call   |
// | sim/base/odom    | in  | msg::Odometry        | sensor  | MobileBase                         |
// | sim/base/state   | in  | msg::BaseState       | state   | MobileBase (motors, battery)       |
// | sim/base/bumpers | in  | msg::BumpPanels      | sensor  | MobileBase::state().bumped, Bumpers|
// | sim/base/sonar   | in  | msg::SonarRing       | sensor  | RangeRing                          |
// | sim/base/laser   | in  | msg::LaserStripeScan | sensor  | LaserStripe                        |
#include <cmath>
#include <limits>

#include <lineup/core/header.hpp>
#include <lineup/topics.hpp>

#include "sim_backends.hpp"

namespace lineup::hal::sim {

namespace {

double finite_or_inf(float r) {
  return std::isnan(r) ? std::numeric_limits<double>::infinity() : static_cast<double>(r);
}

BumpReading to_reading(const msg::BumpPanels& m) {
  BumpReading b;
  b.stamp = Nanos(m.header().stamp_ns());
  const int n = std::min<int>(m.count(), 12);
  for (int i = 0; i < n; ++i) {
    b.pressed.push_back(m.pressed()[i] != 0);
    b.angle_rad.push_back(m.angle_rad()[i]);
    b.width_rad.push_back(m.width_rad()[i]);
  }
  b.mount_radius_m = m.mount_radius_m();
  b.mount_height_m = m.mount_height_m();
  return b;
}

class SimMobileBase final : public MobileBase {
 public:
  explicit SimMobileBase(Context& ctx) : ctx_(ctx) {
    cmd_ = ctx.publisher(topics::kSimBaseCmd);
    odom_sub_ = ctx.subscribe(topics::kSimBaseOdom, [this](const msg::Odometry& m) {
      BaseOdometry o;
      o.stamp = Nanos(m.header().stamp_ns());
      o.x_m = m.pose().x_m();
      o.y_m = m.pose().y_m();
      o.theta_rad = m.pose().theta_rad();
      o.v_mps = m.twist().vx_mps();
      o.omega_radps = m.twist().omega_radps();
      o.distance_m = distance_m_;
      odom_ = o;
      status_.connected = true;
      if (listener_) listener_(o);
    });
    state_sub_ = ctx.subscribe(topics::kSimBaseState, [this](const msg::BaseState& m) {
      status_.stamp = Nanos(m.header().stamp_ns());
      status_.connected = true;
      status_.motors_enabled = m.motors_enabled() != 0;
      status_.battery_v = m.battery_voltage_v();
      distance_m_ = m.odometer_m();
    });
    bump_sub_ = ctx.subscribe(topics::kSimBaseBumpers, [this](const msg::BumpPanels& m) {
      status_.bumped = to_reading(m).any();
    });
  }
  void set_velocity(double v_mps, double omega_radps) override { send(v_mps, omega_radps); }
  void stop() override { send(0.0, 0.0); }
  std::optional<BaseOdometry> odometry() const override { return odom_; }
  BaseStatus state() const override { return status_; }
  void on_odometry(std::function<void(const BaseOdometry&)> listener) override { listener_ = std::move(listener); }

 private:
  void send(double v_mps, double omega_radps) {
    msg::VelocityCommand c;
    stamp(c.header(), ctx_.now(), seq_++, "base");
    c.v_mps(v_mps);
    c.omega_radps(omega_radps);
    c.source(msg::VELOCITY_SOURCE_NONE);
    cmd_.publish(c);
  }
  Context& ctx_;
  Publisher<msg::VelocityCommand> cmd_;
  Subscription odom_sub_, state_sub_, bump_sub_;
  std::optional<BaseOdometry> odom_;
  BaseStatus status_;
  double distance_m_ = 0.0;
  std::uint64_t seq_ = 0;
  std::function<void(const BaseOdometry&)> listener_;
};

class SimRangeRing final : public RangeRing {
 public:
  explicit SimRangeRing(Context& ctx) : geometry_(RangeRingGeometry::xavier()) {
    sub_ = ctx.subscribe(topics::kSimBaseSonar, [this](const msg::SonarRing& m) {
      RangeRingReading r;
      r.stamp = Nanos(m.header().stamp_ns());
      RangeRingGeometry g;
      for (std::size_t i = 0; i < m.range_m().size(); ++i) {
        r.ranges_m.push_back(finite_or_inf(m.range_m()[i]));
        g.angle_rad.push_back(m.angle_rad()[i]);
      }
      g.mount_radius_m = m.mount_radius_m();
      g.mount_height_m = m.mount_height_m();
      g.beam_width_rad = m.beam_width_rad();
      g.range_min_m = m.range_min_m();
      g.range_max_m = m.range_max_m();
      geometry_ = g;
      latest_ = r;
      if (listener_) listener_(r);
    });
  }
  RangeRingGeometry geometry() const override { return geometry_; }
  std::optional<RangeRingReading> latest() const override { return latest_; }
  void on_reading(std::function<void(const RangeRingReading&)> listener) override { listener_ = std::move(listener); }

 private:
  RangeRingGeometry geometry_;
  std::optional<RangeRingReading> latest_;
  Subscription sub_;
  std::function<void(const RangeRingReading&)> listener_;
};

class SimLaserStripe final : public LaserStripe {
 public:
  explicit SimLaserStripe(Context& ctx) {
    sub_ = ctx.subscribe(topics::kSimBaseLaser, [this](const msg::LaserStripeScan& m) {
      LaserStripeReading r;
      r.stamp = Nanos(m.header().stamp_ns());
      r.angle_min_rad = m.angle_min_rad();
      r.angle_increment_rad = m.angle_increment_rad();
      r.range_min_m = m.range_min_m();
      r.range_max_m = m.range_max_m();
      r.mount_x_m = m.mount_x_m();
      r.mount_height_m = m.mount_height_m();
      const auto n = std::min<std::size_t>(m.count(), m.ranges_m().size());
      for (std::size_t i = 0; i < n; ++i) r.ranges_m.push_back(finite_or_inf(m.ranges_m()[i]));
      latest_ = r;
      if (listener_) listener_(r);
    });
  }
  std::optional<LaserStripeReading> latest() const override { return latest_; }
  void on_reading(std::function<void(const LaserStripeReading&)> listener) override { listener_ = std::move(listener); }

 private:
  std::optional<LaserStripeReading> latest_;
  Subscription sub_;
  std::function<void(const LaserStripeReading&)> listener_;
};

class SimBumpers final : public Bumpers {
 public:
  explicit SimBumpers(Context& ctx) {
    sub_ = ctx.subscribe(topics::kSimBaseBumpers, [this](const msg::BumpPanels& m) {
      latest_ = to_reading(m);
      if (listener_) listener_(*latest_);
    });
  }
  std::optional<BumpReading> latest() const override { return latest_; }
  void on_reading(std::function<void(const BumpReading&)> listener) override { listener_ = std::move(listener); }

 private:
  std::optional<BumpReading> latest_;
  Subscription sub_;
  std::function<void(const BumpReading&)> listener_;
};

}  // namespace

void register_backends(Registry<MobileBase>& r) {
  r.add("sim", [](Context& ctx) { return std::make_unique<SimMobileBase>(ctx); });
}
void register_backends(Registry<RangeRing>& r) {
  r.add("sim", [](Context& ctx) { return std::make_unique<SimRangeRing>(ctx); });
}
void register_backends(Registry<LaserStripe>& r) {
  r.add("sim", [](Context& ctx) { return std::make_unique<SimLaserStripe>(ctx); });
}
void register_backends(Registry<Bumpers>& r) {
  r.add("sim", [](Context& ctx) { return std::make_unique<SimBumpers>(ctx); });
}

}  // namespace lineup::hal::sim
