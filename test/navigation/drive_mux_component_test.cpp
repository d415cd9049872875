// The drive_mux component over DDS (wall clock): what reaches base/cmd_vel for each rule.
#include <catch2/catch.hpp>
#include <lineup/core/host.hpp>
#include <lineup/topics.hpp>

#include <chrono>
#include <mutex>
#include <thread>
#include <vector>

#include "support/eventually.hpp"
#include "support/observer.hpp"

using lineup::test::eventually;
using namespace std::chrono_literals;
namespace msg = lineup::msg;
namespace topics = lineup::topics;

TEST_CASE("drive_mux component: owner only, safety wins, a stop on every change, stop without owner") {
  constexpr int kDomain = 172;
  lineup::test::Observer obs(kDomain);
  std::mutex m;
  std::vector<msg::VelocityCommand> out;
  auto sub = obs.context.subscribe(topics::kBaseCmdVel, [&](const msg::VelocityCommand& c) {
    std::lock_guard<std::mutex> lock(m);
    out.push_back(c);
  });
  auto select = obs.context.publisher(topics::kDriveSelect);
  auto nav = obs.context.publisher(topics::kNavCmdVel);
  auto line = obs.context.publisher(topics::kLineCmdVel);
  auto safety = obs.context.publisher(topics::kSafetyCmdVel);
  lineup::Host host(lineup::parse_host_config(
      "host: {name: mux_test, domain: " + std::to_string(kDomain) +
          "}\ncomponents:\n  - {name: mux, library: drive_mux, parameters: {safety_hold_s: 0.3}}\n",
      "<test>"));
  host.start();
  auto cmd = [](double v, std::uint8_t source) {
    msg::VelocityCommand c;
    c.v_mps(v);
    c.source(source);
    return c;
  };
  auto seen = [&](auto pred) {
    std::lock_guard<std::mutex> lock(m);
    for (const auto& c : out) {
      if (pred(c)) return true;
    }
    return false;
  };
  auto clear = [&] {
    std::lock_guard<std::mutex> lock(m);
    out.clear();
  };
  // No owner: stops (v = 0, source NONE) keep coming; commands from anyone are dropped.
  REQUIRE(eventually([&] { return seen([](const auto& c) { return c.v_mps() == 0.0 && c.source() == 0; }); }, 10s));
  for (int i = 0; i < 5; ++i) {
    nav.publish(cmd(0.1, msg::VELOCITY_SOURCE_NAVIGATOR));
    std::this_thread::sleep_for(20ms);
  }
  CHECK_FALSE(seen([](const auto& c) { return c.v_mps() != 0.0; }));

  // The navigator owns: its commands pass; stand_in_line's do not.
  msg::DriveSelect sel;
  sel.owner(msg::VELOCITY_SOURCE_NAVIGATOR);
  select.publish(sel);
  REQUIRE(eventually([&] {
    nav.publish(cmd(0.1, msg::VELOCITY_SOURCE_NAVIGATOR));
    line.publish(cmd(0.15, msg::VELOCITY_SOURCE_STAND_IN_LINE));
    std::this_thread::sleep_for(20ms);
    return seen([](const auto& c) { return c.v_mps() == 0.1 && c.source() == msg::VELOCITY_SOURCE_NAVIGATOR; });
  }, 10s));
  CHECK_FALSE(seen([](const auto& c) { return c.v_mps() == 0.15; }));

  // Safety wins: its stop passes and the navigator's commands wait while it holds.
  clear();
  safety.publish(cmd(0.0, msg::VELOCITY_SOURCE_SAFETY));
  REQUIRE(eventually([&] { return seen([](const auto& c) { return c.source() == msg::VELOCITY_SOURCE_SAFETY; }); }));
  clear();
  safety.publish(cmd(0.0, msg::VELOCITY_SOURCE_SAFETY));
  nav.publish(cmd(0.1, msg::VELOCITY_SOURCE_NAVIGATOR));
  std::this_thread::sleep_for(100ms);
  CHECK_FALSE(seen([](const auto& c) { return c.v_mps() == 0.1; }));

  // A new owner: one stop first, then its commands.
  std::this_thread::sleep_for(400ms);  // let the safety hold (0.3 s) end
  clear();
  sel.owner(msg::VELOCITY_SOURCE_STAND_IN_LINE);
  select.publish(sel);
  REQUIRE(eventually([&] {
    line.publish(cmd(0.15, msg::VELOCITY_SOURCE_STAND_IN_LINE));
    std::this_thread::sleep_for(20ms);
    return seen([](const auto& c) { return c.v_mps() == 0.15; });
  }, 10s));
  {
    std::lock_guard<std::mutex> lock(m);
    REQUIRE_FALSE(out.empty());
    CHECK(out.front().v_mps() == 0.0);  // the stop came first
  }
  host.stop();
}
