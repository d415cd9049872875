// head_driver with `backend: ptu` and base_driver with `backend: rwi`, in one in-process host,
// pointed at the emulators' pseudo-terminals: commands on head/cmd and base/cmd_vel reach the
// devices, head/state and base/odom report them, and when the devices stop answering the
// drivers report it (head/state fault, base/state motors off) and the base is stopped.
#include <catch2/catch.hpp>
#include <lineup/core/host.hpp>
#include <lineup/topics.hpp>

#include <cmath>
#include <map>
#include <mutex>

#include <lineup/hal/registry.hpp>
#include <yaml-cpp/yaml.h>

#include "lineup/hal/ptu/emulator.hpp"
#include "lineup/hal/rwi/emulator.hpp"
#include "support/eventually.hpp"
#include "support/observer.hpp"

using lineup::test::eventually;
using namespace std::chrono_literals;

namespace {
constexpr int kDomain = 212;
}

TEST_CASE("head and base drivers run the real backends against the emulators") {
  lineup::hal::ptu::Emulator ptu;
  lineup::hal::rwi::Emulator rwi;
  lineup::test::Observer obs(kDomain);
  std::mutex m;
  std::optional<lineup::msg::PanTiltState> head;
  std::optional<lineup::msg::Odometry> odom;
  std::optional<lineup::msg::BaseState> base;
  auto s1 = obs.context.subscribe(lineup::topics::kHeadState, [&](const lineup::msg::PanTiltState& s) {
    std::lock_guard<std::mutex> lock(m);
    head = s;
  });
  auto s2 = obs.context.subscribe(lineup::topics::kBaseOdom, [&](const lineup::msg::Odometry& o) {
    std::lock_guard<std::mutex> lock(m);
    odom = o;
  });
  auto s3 = obs.context.subscribe(lineup::topics::kBaseState, [&](const lineup::msg::BaseState& s) {
    std::lock_guard<std::mutex> lock(m);
    base = s;
  });
  auto head_cmd = obs.context.publisher(lineup::topics::kHeadCmd);
  auto cmd_vel = obs.context.publisher(lineup::topics::kBaseCmdVel);

  lineup::Host host(lineup::parse_host_config(
      "host: {name: hw_test, domain: " + std::to_string(kDomain) + "}\n"
      "components:\n"
      "  - {name: head, library: head_driver, parameters: {backend: ptu, ptu_device: '" + ptu.path() +
          "', ptu_reply_timeout_s: 0.25, ptu_reconnect_s: 0.1}}\n"
      "  - {name: base, library: base_driver, parameters: {backend: rwi, rwi_device: '" + rwi.path() +
          "', sonar_backend: none, laser_backend: none, rwi_status_period_s: 0.05, rwi_watchdog_s: 0.5,\n"
      "     rwi_status_timeout_s: 0.3, rwi_reconnect_s: 0.1}}\n",
      "<test>"));
  host.start();
  for (const auto& s : host.status()) REQUIRE(s.state == lineup::ComponentState::kActive);

  auto get = [&](auto& v) {
    std::lock_guard<std::mutex> lock(m);
    return v;
  };
  REQUIRE(eventually([&] {
    auto h = get(head);
    return h && h->calibrated() == 1 && h->fault() == 0;
  }, 10s));
  // The head reports the unit's own limits (PTU-46-17.5: +-3090 positions of 185.1428").
  CHECK(get(head)->pan_max_rad() == Approx(3090 * 185.1428 / 3600 * M_PI / 180).epsilon(1e-4));

  lineup::msg::PanTiltCommand hc;
  hc.pan_rad(0.4f);
  hc.tilt_rad(-0.2f);
  auto head_sent = std::chrono::steady_clock::now() - 1s;
  REQUIRE(eventually([&] {
    if (std::chrono::steady_clock::now() - head_sent > 100ms) {
      head_sent = std::chrono::steady_clock::now();
      head_cmd.publish(hc);
    }
    auto h = get(head);
    return h && std::abs(h->pan_rad() - 0.4f) < 0.002f && std::abs(h->tilt_rad() + 0.2f) < 0.002f;
  }, 10s));

  // Drive: commands every 50 ms, within the driver's 0.5 s watchdog.
  auto last = std::chrono::steady_clock::now() - 1s;
  auto drive = [&](double v) {
    if (std::chrono::steady_clock::now() - last < 50ms) return;
    last = std::chrono::steady_clock::now();
    lineup::msg::VelocityCommand c;
    c.v_mps(v);
    c.source(lineup::msg::VELOCITY_SOURCE_TELEOP);
    cmd_vel.publish(c);
  };
  REQUIRE(eventually([&] {
    drive(0.1);
    auto o = get(odom);
    return o && o->twist().vx_mps() > 0.095 && o->pose().x_m() > 0.05;
  }, 10s));
  CHECK(rwi.state().trans_velocity == Approx(0.1 * 27300).margin(30));
  REQUIRE(eventually([&] {
    auto b = get(base);
    return b && b->motors_enabled() == 1;
  }, 3s));

  // Both devices stop answering: the drivers report it and the base is halted.
  ptu.set_silent(true);
  rwi.set_silent(true);
  REQUIRE(eventually([&] {
    drive(0.1);
    auto h = get(head);
    auto b = get(base);
    return h && h->fault() == 1 && b && b->motors_enabled() == 0;
  }, 10s));
  REQUIRE(eventually([&] {
    drive(0.1);
    return rwi.state().trans_velocity == 0;
  }, 5s));

  // They come back: re-initialised, and moving again only on fresh commands.
  ptu.set_silent(false);
  rwi.set_silent(false);
  REQUIRE(eventually([&] {
    auto h = get(head);
    return h && h->fault() == 0;
  }, 10s));
  REQUIRE(eventually([&] {
    drive(0.1);
    return rwi.state().trans_velocity > 2000;
  }, 10s));
  host.stop();
  // On shutdown the base is halted.
  REQUIRE(eventually([&] { return rwi.state().trans_velocity == 0; }, 5s));
}

TEST_CASE("config/robot.yaml starts its base and head when its serial devices are the emulators") {
  lineup::hal::ptu::Emulator ptu;
  lineup::hal::rwi::Emulator rwi;
  auto config = lineup::load_host_config(LINEUP_TEST_ROBOT_YAML);
  config.domain_id = kDomain + 1;
  config.name = "robot_yaml_test";
  // Only the serial devices have emulators: the cameras and the sound device are not here.
  std::erase_if(config.components, [](const auto& c) { return c.name != "base" && c.name != "head"; });
  REQUIRE(config.components.size() == 2);
  auto replace = [](std::string& text, const std::string& from, const std::string& to) {
    const auto at = text.find(from);
    REQUIRE(at != std::string::npos);
    text.replace(at, from.size(), to);
  };
  for (auto& c : config.components) {
    if (c.name == "base") replace(c.parameters_yaml, "/dev/ttyS0", rwi.path());
    if (c.name == "head") replace(c.parameters_yaml, "/dev/ttyS1", ptu.path());
  }
  lineup::Host host(config);
  host.start();
  for (const auto& s : host.status()) REQUIRE(s.state == lineup::ComponentState::kActive);
  REQUIRE(eventually([&] { return rwi.state().direct_mode && rwi.state().reports_sent > 0; }, 10s));
  REQUIRE(eventually([&] { return ptu.state().terse && !ptu.state().echo; }, 10s));
  host.stop();
}

// Every component of the real robot's deployment names a backend that exists (none of them
// `sim`), under each of its backend keys.
TEST_CASE("config/robot.yaml names a real, registered backend for every device") {
  namespace hal = lineup::hal;
  const auto config = lineup::load_host_config(LINEUP_TEST_ROBOT_YAML);
  std::map<std::string, std::string> libraries;
  for (const auto& c : config.components) {
    libraries[c.name] = c.library;
    const YAML::Node p = YAML::Load(c.parameters_yaml);
    REQUIRE(p["backend"]);
    for (const auto& kv : p) {
      const auto key = kv.first.as<std::string>();
      if (key != "backend" && !key.ends_with("_backend")) continue;
      const auto name = kv.second.as<std::string>();
      INFO(c.name << "." << key << " = " << name);
      CHECK(name != "sim");
      bool known = false;
      if (c.library == "base_driver") {
        known = key == "backend"           ? hal::Registry<hal::MobileBase>::instance().contains(name)
                : key == "sonar_backend"   ? hal::Registry<hal::RangeRing>::instance().contains(name)
                : key == "laser_backend"   ? hal::Registry<hal::LaserStripe>::instance().contains(name)
                : key == "bumpers_backend" ? hal::Registry<hal::Bumpers>::instance().contains(name)
                                           : false;
      } else if (c.library == "head_driver") {
        known = hal::Registry<hal::PanTilt>::instance().contains(name);
      } else if (c.library == "speech") {
        known = hal::Registry<hal::Speech>::instance().contains(name);
      } else if (c.library == "stereo_camera") {
        known = hal::Registry<hal::StereoCamera>::instance().contains(name);
      } else if (c.library == "cup_camera") {
        known = hal::Registry<hal::Camera>::instance().contains(name);
      }
      CHECK(known);
    }
  }
  CHECK(libraries == std::map<std::string, std::string>{{"base", "base_driver"},
                                                        {"head", "head_driver"},
                                                        {"speech", "speech"},
                                                        {"stereo", "stereo_camera"},
                                                        {"cup", "cup_camera"}});
}
