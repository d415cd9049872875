// In-process host with the simulator and the base driver (backend: sim) on the simulated clock:
// velocity commands on base/cmd_vel move the odometry as commanded in simulated time, the
// speed limit holds, and the watchdog stops the base when commands stop.
#include <catch2/catch.hpp>
#include <lineup/core/context.hpp>
#include <lineup/core/executor.hpp>
#include <lineup/core/host.hpp>
#include <lineup/core/participant.hpp>
#include <lineup/topics.hpp>

#include <chrono>
#include <cmath>
#include <mutex>
#include <vector>

#include "support/eventually.hpp"
#include "support/observer.hpp"

using lineup::test::eventually;
using namespace std::chrono_literals;

namespace {

constexpr int kDomain = 101;

struct Observer : lineup::test::Observer {
  Observer() : lineup::test::Observer(kDomain) {}
};

struct OdomSample {
  double t_s, x_m, y_m, theta_rad, v_mps;
};

lineup::HostConfig sim_host(const std::string& scenario = "scenarios/empty_counter.yaml") {
  return lineup::parse_host_config(
      "host: {name: sim_base_test, domain: " + std::to_string(kDomain) +
          ", clock: sim}\n"
          "components:\n"
          "  - {name: simulator, library: simulator,\n"
          "     parameters: {scenario: '" + scenario + "', real_time_factor: 4.0}}\n"
          "  - {name: base, library: base_driver, parameters: {backend: sim}}\n",
      "<test>");
}

}  // namespace

TEST_CASE("velocity commands move the simulated base as commanded, and the watchdog stops it") {
  Observer obs;
  std::mutex m;
  std::vector<OdomSample> odom;
  std::vector<lineup::msg::BaseState> states;
  auto odom_sub = obs.context.subscribe(lineup::topics::kBaseOdom, [&](const lineup::msg::Odometry& o) {
    std::lock_guard<std::mutex> lock(m);
    odom.push_back({static_cast<double>(o.header().stamp_ns()) * 1e-9, o.pose().x_m(), o.pose().y_m(),
                    o.pose().theta_rad(), o.twist().vx_mps()});
  });
  auto state_sub = obs.context.subscribe(lineup::topics::kBaseState, [&](const lineup::msg::BaseState& s) {
    std::lock_guard<std::mutex> lock(m);
    states.push_back(s);
  });
  auto cmd = obs.context.publisher(lineup::topics::kBaseCmdVel);

  lineup::Host host(sim_host());
  host.start();
  for (const auto& s : host.status()) REQUIRE(s.state == lineup::ComponentState::kActive);

  auto latest = [&] {
    std::lock_guard<std::mutex> lock(m);
    return odom.empty() ? OdomSample{-1, 0, 0, 0, 0} : odom.back();
  };
  auto mean_v = [&](double from_s, double to_s) {
    std::lock_guard<std::mutex> lock(m);
    double sum = 0.0;
    int n = 0;
    for (const auto& o : odom) {
      if (o.t_s > from_s && o.t_s <= to_s) {
        sum += o.v_mps;
        ++n;
      }
    }
    return n > 0 ? sum / n : -1.0;
  };
  REQUIRE(eventually([&] { return latest().t_s >= 0.0; }));
  const OdomSample start = latest();

  // Commands every 20 ms of wall time (80 ms simulated at 4x), well within the 0.5 s watchdog.
  auto last_sent = std::chrono::steady_clock::now() - 1s;
  auto send = [&](double v, double omega) {
    if (std::chrono::steady_clock::now() - last_sent < 20ms) return;
    last_sent = std::chrono::steady_clock::now();
    lineup::msg::VelocityCommand c;
    c.v_mps(v);
    c.omega_radps(omega);
    c.source(lineup::msg::VELOCITY_SOURCE_TELEOP);
    cmd.publish(c);
  };

  // 0.1 m/s straight ahead: 0.33 s to ramp up (0.3 m/s^2), then steady.
  REQUIRE(eventually([&] {
    send(0.1, 0.0);
    return latest().t_s >= start.t_s + 1.0;
  }, 10s));
  const OdomSample a = latest();
  REQUIRE(eventually([&] {
    send(0.1, 0.0);
    return latest().t_s >= a.t_s + 2.0;
  }, 10s));
  const OdomSample b = latest();
  const double dt_s = b.t_s - a.t_s;
  const double moved_m = std::hypot(b.x_m - a.x_m, b.y_m - a.y_m);
  // The reported velocity is measured over one 10 ms step with odometry noise: average it.
  CHECK(mean_v(a.t_s, b.t_s) == Approx(0.1).margin(0.005));
  CHECK(moved_m == Approx(0.1 * dt_s).epsilon(0.1));
  CHECK(std::abs(b.theta_rad - start.theta_rad) < 0.05);
  CHECK(b.x_m - start.x_m > 0.0);  // forward along the odometry frame's x axis

  // Asking for 0.5 m/s gives the 0.20 m/s top speed (reached 0.33 s after the step up).
  REQUIRE(eventually([&] {
    send(0.5, 0.0);
    return latest().t_s >= b.t_s + 0.5;
  }, 10s));
  const OdomSample c0 = latest();
  REQUIRE(eventually([&] {
    send(0.5, 0.0);
    return latest().t_s >= c0.t_s + 1.0;
  }, 10s));
  const OdomSample c = latest();
  CHECK(mean_v(c0.t_s, c.t_s) == Approx(0.20).margin(0.005));
  CHECK(std::hypot(c.x_m - c0.x_m, c.y_m - c0.y_m) / (c.t_s - c0.t_s) == Approx(0.20).epsilon(0.05));

  // Commands stop: within watchdog 0.5 s + braking (0.2 m/s at the robot's 0.3 m/s^2) the base
  // stands, and base/state says the watchdog tripped.
  const double stopped_sending_s = c.t_s;
  REQUIRE(eventually([&] {
    const auto o = latest();
    return o.t_s > stopped_sending_s && std::abs(o.v_mps) < 1e-3;
  }, 10s));
  CHECK(latest().t_s <= stopped_sending_s + 0.5 + 0.67 + 0.3);
  REQUIRE(eventually([&] {
    std::lock_guard<std::mutex> lock(m);
    return !states.empty() && states.back().watchdog_tripped() == 1;
  }));
  {
    std::lock_guard<std::mutex> lock(m);
    CHECK(states.back().v_limit_mps() == Approx(0.20));
    CHECK(states.back().motors_enabled() == 1);
    CHECK(states.back().bumped() == 0);
  }
  host.stop();
}

TEST_CASE("driving into a wall bumps: the base stops and stays stopped until base/clear_bump") {
  Observer obs;
  std::mutex m;
  std::vector<OdomSample> odom;
  lineup::msg::BaseState state;
  bool have_state = false;
  auto odom_sub = obs.context.subscribe(lineup::topics::kBaseOdom, [&](const lineup::msg::Odometry& o) {
    std::lock_guard<std::mutex> lock(m);
    odom.push_back({static_cast<double>(o.header().stamp_ns()) * 1e-9, o.pose().x_m(), o.pose().y_m(),
                    o.pose().theta_rad(), o.twist().vx_mps()});
  });
  auto state_sub = obs.context.subscribe(lineup::topics::kBaseState, [&](const lineup::msg::BaseState& s) {
    std::lock_guard<std::mutex> lock(m);
    state = s;
    have_state = true;
  });
  auto cmd = obs.context.publisher(lineup::topics::kBaseCmdVel);
  auto clear = obs.context.publisher(lineup::topics::kBaseClearBump);
  lineup::Host host(sim_host(LINEUP_TEST_SCENARIO_DIR "/wall_ahead.yaml"));
  host.start();
  auto latest = [&] {
    std::lock_guard<std::mutex> lock(m);
    return odom.empty() ? OdomSample{-1, 0, 0, 0, 0} : odom.back();
  };
  auto bumped = [&] {
    std::lock_guard<std::mutex> lock(m);
    return have_state && state.bumped() == 1;
  };
  auto last_sent = std::chrono::steady_clock::now() - 1s;
  auto send = [&](double v) {
    if (std::chrono::steady_clock::now() - last_sent < 20ms) return;
    last_sent = std::chrono::steady_clock::now();
    lineup::msg::VelocityCommand c;
    c.v_mps(v);
    cmd.publish(c);
  };
  // 0.49 m to the wall at 0.2 m/s: the bump comes after about 2.6 s of simulated time.
  REQUIRE(eventually([&] {
    send(0.2);
    return bumped();
  }, 10s));
  const OdomSample at_bump = latest();
  CHECK(at_bump.x_m == Approx(0.49).margin(0.05));

  // Backing away is refused while latched: the base stays where it is, for 1.5 s simulated.
  REQUIRE(eventually([&] {
    send(-0.1);
    return latest().t_s >= at_bump.t_s + 1.5;
  }, 10s));
  const OdomSample held = latest();
  CHECK(std::abs(held.x_m - at_bump.x_m) < 0.01);
  CHECK(std::abs(held.v_mps) < 0.02);
  CHECK(bumped());

  // Cleared: now it backs away (v = omega = 0 on base/clear_bump).
  clear.publish(lineup::msg::VelocityCommand{});
  REQUIRE(eventually([&] {
    send(-0.1);
    return latest().x_m < held.x_m - 0.05;
  }, 10s));
  REQUIRE(eventually([&] {
    send(-0.1);
    return !bumped();
  }));
  host.stop();
}
