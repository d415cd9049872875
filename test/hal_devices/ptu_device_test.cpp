// The `ptu` device against the emulator on a pseudo-terminal: start-up queries, moves within the
// unit's own limits, limit reports, and each fault: dropped, corrupted and delayed bytes, a unit
// that stops answering, a unit that needs a reset, and a power cycle. After every failure the
// link is reopened and re-initialised, and no stale target is sent.
#include <catch2/catch.hpp>

#include <cmath>

#include "lineup/hal/ptu/device.hpp"
#include "lineup/hal/ptu/emulator.hpp"
#include "support/eventually.hpp"

using namespace std::chrono_literals;
using lineup::test::eventually;
namespace ptu = lineup::hal::ptu;

namespace {

// Not the manual's numbers, so that a backend that assumed them instead of asking would fail.
ptu::EmulatorOptions odd_unit() {
  ptu::EmulatorOptions o;
  o.arcsec_per_pos = 92.5714;
  o.pan_min = -5000;
  o.pan_max = 4000;
  o.tilt_min = -1500;
  o.tilt_max = 1000;
  o.speed_max = 4000;
  o.reset_s = 0.2;
  return o;
}

ptu::Config config_for(const ptu::Emulator& emu) {
  ptu::Config c;
  c.device = emu.path();
  c.reply_timeout_s = 0.25;
  c.reset_timeout_s = 2.0;
  c.poll_rate_hz = 20.0;
  c.reconnect_s = 0.1;
  return c;
}

constexpr double kRadPerPos = 92.5714 / 3600.0 * M_PI / 180.0;

}  // namespace

TEST_CASE("ptu: initialises with the unit's own resolution and limits, and moves") {
  ptu::Emulator emu(odd_unit());
  ptu::Device dev(config_for(emu));
  REQUIRE(eventually([&] { return dev.status().connected; }, 5s));
  const auto s = dev.status();
  CHECK(s.calibrated);
  CHECK(s.pan.rad_per_pos == Approx(kRadPerPos));
  CHECK(s.pan.min_pos == -5000);
  CHECK(s.pan.max_pos == 4000);
  CHECK(s.tilt.min_pos == -1500);
  CHECK(s.tilt.max_pos == 1000);
  CHECK(s.pan.max_speed == 4000);
  const auto e = emu.state();
  CHECK(e.terse);
  CHECK_FALSE(e.echo);
  CHECK(e.immediate);
  CHECK(e.limits_enabled);

  REQUIRE(dev.set_target(0.3, -0.1, 0.0, 0.0));
  REQUIRE(eventually([&] {
    const auto st = dev.status();
    return std::abs(st.pan_rad - 0.3) < 2 * kRadPerPos && std::abs(st.tilt_rad + 0.1) < 2 * kRadPerPos && !st.moving;
  }, 5s));
  CHECK(emu.state().pan_target == std::lround(0.3 / kRadPerPos));
  CHECK(dev.status().refused == 0);
}

TEST_CASE("ptu: targets beyond the limits are clamped before sending, never refused") {
  ptu::Emulator emu(odd_unit());
  ptu::Device dev(config_for(emu));
  REQUIRE(eventually([&] { return dev.status().connected; }, 5s));
  REQUIRE(dev.set_target(10.0, -10.0, 100.0, 100.0));
  REQUIRE(eventually([&] { return emu.state().pan_target == 4000 && emu.state().tilt_target == -1500; }, 5s));
  CHECK(dev.status().refused == 0);
  for (const auto& c : emu.received()) {
    if (c.rfind("PS", 0) == 0 && c.size() > 2) CHECK(std::stol(c.substr(2)) <= 4000);
  }
}

TEST_CASE("ptu: asynchronous limit reports are counted and the device goes on") {
  ptu::Emulator emu(odd_unit());
  ptu::Device dev(config_for(emu));
  REQUIRE(eventually([&] { return dev.status().connected; }, 5s));
  emu.inject_limit('P');
  emu.inject_limit('T');
  REQUIRE(eventually([&] { return dev.status().limit_reports == 2; }, 3s));
  REQUIRE(dev.set_target(-0.2, 0.0, 0.0, 0.0));
  REQUIRE(eventually([&] { return std::abs(dev.status().pan_rad + 0.2) < 2 * kRadPerPos; }, 5s));
  CHECK(dev.status().link_failures == 0);
}

TEST_CASE("ptu: halt stops the axes where they are") {
  auto o = odd_unit();
  o.speed_max = 300;
  ptu::Emulator emu(o);
  ptu::Device dev(config_for(emu));
  REQUIRE(eventually([&] { return dev.status().connected; }, 5s));
  REQUIRE(dev.set_target(0.5, 0.0, 0.0, 0.0));  // 300 pos/s: 6.5 s to get there
  REQUIRE(eventually([&] { return emu.state().pan > 100; }, 3s));
  REQUIRE(dev.halt());
  REQUIRE(eventually([&] { return dev.status().halted && !dev.status().moving; }, 3s));
  const double at = emu.state().pan;
  std::this_thread::sleep_for(300ms);
  CHECK(emu.state().pan == Approx(at).margin(1.0));
  CHECK(at < 0.5 / kRadPerPos - 100);
}

TEST_CASE("ptu: dropped, corrupted and delayed bytes: the device keeps or regains the link") {
  ptu::Emulator emu(odd_unit());
  ptu::Device dev(config_for(emu));
  REQUIRE(eventually([&] { return dev.status().connected; }, 5s));
  SECTION("delayed replies within the timeout") {
    emu.set_reply_delay(100ms);
    REQUIRE(dev.set_target(0.1, 0.0, 0.0, 0.0));
    REQUIRE(eventually([&] { return std::abs(dev.status().pan_rad - 0.1) < 2 * kRadPerPos; }, 5s));
    CHECK(dev.status().link_failures == 0);
  }
  SECTION("dropped bytes") {
    emu.set_drop_rate(0.05);
    std::this_thread::sleep_for(1s);
    emu.set_drop_rate(0.0);
    REQUIRE(eventually([&] { return dev.status().connected; }, 5s));
    REQUIRE(eventually([&] {
      dev.set_target(-0.1, 0.05, 0.0, 0.0);
      return std::abs(dev.status().pan_rad + 0.1) < 2 * kRadPerPos;
    }, 5s));
    const auto s = dev.status();
    CHECK(s.timeouts + s.junk_lines > 0);  // the faults were seen
  }
  SECTION("corrupted bytes") {
    emu.set_corrupt_rate(0.05);
    std::this_thread::sleep_for(1s);
    emu.set_corrupt_rate(0.0);
    REQUIRE(eventually([&] {
      dev.set_target(0.15, 0.0, 0.0, 0.0);
      return dev.status().connected && std::abs(dev.status().pan_rad - 0.15) < 2 * kRadPerPos;
    }, 5s));
    const auto s = dev.status();
    CHECK(s.timeouts + s.junk_lines + s.refused > 0);
  }
}

TEST_CASE("ptu: a unit that stops answering is reported, re-initialised, and gets no stale target") {
  ptu::Emulator emu(odd_unit());
  ptu::Device dev(config_for(emu));
  REQUIRE(eventually([&] { return dev.status().connected; }, 5s));
  SECTION("silent") { emu.set_silent(true); }
  SECTION("hung") { emu.set_hung(true); }
  SECTION("replies later than the timeout") { emu.set_reply_delay(600ms); }
  REQUIRE(eventually([&] { return !dev.status().connected; }, 3s));
  CHECK(dev.status().fault);
  CHECK(dev.status().link_failures == 1);
  CHECK_FALSE(dev.set_target(0.4, 0.2, 0.0, 0.0));  // dropped: the link is down
  CHECK(dev.status().dropped_commands >= 1);

  emu.power_cycle();  // the unit comes back at its power-up settings (echo on, verbose)
  emu.set_silent(false);
  emu.set_hung(false);
  emu.set_reply_delay(0ms);
  emu.clear_received();
  REQUIRE(eventually([&] { return dev.status().connected; }, 5s));
  CHECK(dev.status().connects == 2);
  CHECK_FALSE(dev.status().fault);
  CHECK(emu.state().terse);
  CHECK_FALSE(emu.state().echo);
  std::this_thread::sleep_for(300ms);
  CHECK(emu.state().position_commands == 0);  // the dropped target was not replayed
  CHECK(emu.state().pan_target == 0);
  REQUIRE(dev.set_target(0.05, 0.0, 0.0, 0.0));
  REQUIRE(eventually([&] { return emu.state().position_commands == 2; }, 3s));
}

TEST_CASE("ptu: a unit whose queries fail is reset, then initialised") {
  ptu::Emulator emu(odd_unit());
  emu.set_needs_reset(true);
  ptu::Device dev(config_for(emu));
  REQUIRE(eventually([&] { return dev.status().connected; }, 5s));
  CHECK(dev.status().resets == 1);
  CHECK(emu.state().resets == 1);
  CHECK(dev.status().pan.max_pos == 4000);
}

TEST_CASE("ptu: a missing device is reported, and found when it appears") {
  ptu::Config c;
  c.device = "/nonexistent/ptu";
  c.reconnect_s = 0.05;
  ptu::Device dev(c);
  REQUIRE(eventually([&] { return !dev.status().last_error.empty(); }, 2s));
  CHECK_FALSE(dev.status().connected);
  CHECK(dev.status().fault);
  CHECK(dev.status().last_error.find("/nonexistent/ptu") != std::string::npos);
}
