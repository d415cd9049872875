// The `rwi` device against the emulator on a pseudo-terminal: direct mode, settings, velocity
// commands, odometry, bumps, the controller's watchdog re-armed, and each fault: silence, a
// hung controller, spontaneous watchdog and error messages, dropped, corrupted and delayed
// bytes, a power cycle. The base stops, the failure is reported, the link is re-opened and
// re-initialised, and no stale command is replayed.
#include <catch2/catch.hpp>

#include <cmath>

#include "lineup/hal/rwi/device.hpp"
#include "lineup/hal/rwi/emulator.hpp"
#include "lineup/hal/rwi/protocol.hpp"
#include "support/eventually.hpp"

using namespace std::chrono_literals;
using lineup::test::eventually;
namespace rwi = lineup::hal::rwi;

namespace {

rwi::Config config_for(const rwi::Emulator& emu) {
  rwi::Config c;
  c.device = emu.path();
  c.status_period_s = 0.05;
  c.watchdog_s = 0.5;
  c.status_timeout_s = 0.3;
  c.reconnect_s = 0.1;
  c.connect_timeout_s = 1.0;
  c.counts_per_cm = 250.0;  // not the default: the conversion must come from config
  return c;
}

}  // namespace

TEST_CASE("rwi: enters direct mode, sets up, and drives as commanded with odometry") {
  rwi::Emulator emu;
  rwi::Device dev(config_for(emu));
  REQUIRE(eventually([&] { return dev.status().connected; }, 5s));
  auto e = emu.state();
  CHECK(e.direct_mode);
  CHECK(e.status_period == 13);   // 0.05 s x 256
  CHECK(e.watchdog_ticks == 128); // 0.5 s x 256
  CHECK(e.trans_accel == std::lround(0.3 * 100 * 250));
  CHECK((e.status_mask & rwi::status_bit::kBumps) != 0);

  // 0.1 m/s forward = 2500 counts/s at 250 counts/cm.
  REQUIRE(dev.set_velocity(0.1, 0.0));
  REQUIRE(eventually([&] { return std::abs(emu.state().trans_velocity - 2500) < 1; }, 3s));
  CHECK(emu.state().trans_limit == 2500);
  REQUIRE(eventually([&] { return std::abs(dev.odometry()->v_mps - 0.1) < 1e-3; }, 2s));
  const auto a = *dev.odometry();
  const double pos_a = emu.state().trans_position;
  std::this_thread::sleep_for(1s);
  const auto b = *dev.odometry();
  const double moved_truth_m = (emu.state().trans_position - pos_a) / 25000.0;
  CHECK(b.x_m - a.x_m == Approx(moved_truth_m).margin(0.02));
  CHECK(std::abs(b.y_m - a.y_m) < 0.005);

  // The watchdog is re-armed from the I/O thread while the link is up.
  const auto rearms = emu.state().watchdog_rearms;
  std::this_thread::sleep_for(500ms);
  CHECK(emu.state().watchdog_rearms >= rearms + 2);
  CHECK(emu.state().watchdog_fired == 0);

  // Turning left (CCW) is the base's negative (clockwise-positive) rotation.
  REQUIRE(dev.set_velocity(0.0, 0.5));
  REQUIRE(eventually([&] { return emu.state().rot_velocity < -80; }, 3s));
  REQUIRE(eventually([&] { return dev.odometry()->omega_radps > 0.45; }, 3s));
  const double th0 = dev.odometry()->theta_rad;
  std::this_thread::sleep_for(500ms);
  CHECK(dev.odometry()->theta_rad > th0 + 0.15);
  REQUIRE(dev.set_velocity(0.0, 0.0));
  REQUIRE(eventually([&] { return emu.state().rot_velocity == 0 && emu.state().trans_velocity == 0; }, 3s));
}

TEST_CASE("rwi: bump switches are read from the status reports") {
  rwi::Emulator emu;
  rwi::Device dev(config_for(emu));
  REQUIRE(eventually([&] { return dev.status().connected; }, 5s));
  REQUIRE(eventually([&] { return dev.status().bumped.size() == 8; }, 2s));
  CHECK_FALSE(dev.status().any_bump());
  emu.set_bumps(0xFFFF & ~(1u << 2));  // panel 2 pressed (active low)
  REQUIRE(eventually([&] { return dev.status().any_bump(); }, 2s));
  CHECK(dev.status().bumped[2]);
  CHECK_FALSE(dev.status().bumped[0]);
}

TEST_CASE("rwi: a controller that stops answering: base stopped, failure reported, reconnect, nothing stale") {
  rwi::Emulator emu;
  rwi::Device dev(config_for(emu));
  REQUIRE(eventually([&] { return dev.status().connected; }, 5s));
  REQUIRE(dev.set_velocity(0.1, 0.0));
  REQUIRE(eventually([&] { return emu.state().trans_velocity > 2000; }, 3s));
  auto motions = emu.state().motion_commands;

  SECTION("silent: hears, never reports") {
    emu.set_silent(true);
    REQUIRE(eventually([&] { return !dev.status().connected; }, 3s));
    // The device still hears: the backend's best-effort halt stops it.
    REQUIRE(eventually([&] { return emu.state().trans_velocity == 0; }, 3s));
    CHECK_FALSE(dev.set_velocity(0.2, 0.0));  // dropped while down
    emu.set_silent(false);
  }
  SECTION("hung, then power-cycled") {
    emu.set_hung(true);
    REQUIRE(eventually([&] { return !dev.status().connected; }, 3s));
    CHECK_FALSE(dev.set_velocity(0.2, 0.0));
    emu.power_cycle();  // comes back in ASCII mode, halted, its counters at zero
    motions = 0;
    emu.set_hung(false);
  }
  CHECK(dev.status().fault);
  CHECK(dev.status().link_failures == 1);
  CHECK_FALSE(dev.status().last_error.empty());
  REQUIRE(eventually([&] { return dev.status().connected; }, 5s));
  CHECK(dev.status().connects == 2);
  CHECK(emu.state().direct_mode);
  std::this_thread::sleep_for(400ms);
  // Neither the command from before the failure nor the one dropped while down was replayed.
  CHECK(emu.state().trans_velocity == 0);
  CHECK(emu.state().motion_commands == motions);
  REQUIRE(dev.set_velocity(0.05, 0.0));
  REQUIRE(eventually([&] { return std::abs(emu.state().trans_velocity - 1250) < 1; }, 3s));
}

TEST_CASE("rwi: the controller's watchdog message stops the base and nothing is replayed") {
  rwi::Emulator emu;
  rwi::Device dev(config_for(emu));
  REQUIRE(eventually([&] { return dev.status().connected; }, 5s));
  REQUIRE(dev.set_velocity(0.1, 0.0));
  REQUIRE(eventually([&] { return emu.state().trans_velocity > 2000; }, 3s));
  emu.inject_watchdog();
  REQUIRE(eventually([&] { return dev.status().watchdog_fired == 1; }, 2s));
  const auto motions = emu.state().motion_commands;
  REQUIRE(eventually([&] { return emu.state().trans_velocity == 0; }, 2s));  // decelerating at TA
  std::this_thread::sleep_for(300ms);
  CHECK(emu.state().motion_commands == motions);
  CHECK(emu.state().trans_velocity == 0);
  CHECK(dev.status().connected);  // the link itself is fine
  REQUIRE(dev.set_velocity(0.1, 0.0));  // a fresh command moves it again
  REQUIRE(eventually([&] { return emu.state().trans_velocity > 2000; }, 3s));
}

TEST_CASE("rwi: an error report is acknowledged and reported") {
  rwi::Emulator emu;
  rwi::Device dev(config_for(emu));
  REQUIRE(eventually([&] { return dev.status().connected; }, 5s));
  emu.inject_error(0x20);  // battery low
  REQUIRE(eventually([&] { return dev.status().error_reports == 1; }, 2s));
  CHECK(dev.status().fault);
  CHECK(dev.status().error_flags == 0x20);
  REQUIRE(eventually([&] { return emu.state().acks == 1; }, 2s));
}

TEST_CASE("rwi: dropped, corrupted and delayed bytes") {
  rwi::Emulator emu;
  rwi::Device dev(config_for(emu));
  REQUIRE(eventually([&] { return dev.status().connected; }, 5s));
  SECTION("corrupted bytes: bad packets are counted and dropped, the link holds") {
    emu.set_corrupt_rate(0.005);
    std::this_thread::sleep_for(1500ms);
    emu.set_corrupt_rate(0.0);
    const auto s = dev.status();
    CHECK(s.bad_packets + s.bad_reports > 0);
    REQUIRE(eventually([&] { return dev.status().connected; }, 3s));
  }
  SECTION("dropped bytes") {
    emu.set_drop_rate(0.005);
    std::this_thread::sleep_for(1500ms);
    emu.set_drop_rate(0.0);
    CHECK(dev.status().bad_packets > 0);
    REQUIRE(eventually([&] { return dev.status().connected; }, 3s));
  }
  SECTION("output delayed beyond the status timeout is a link failure") {
    emu.set_output_delay(600ms);
    REQUIRE(eventually([&] { return !dev.status().connected; }, 3s));
    emu.set_output_delay(0ms);
    REQUIRE(eventually([&] { return dev.status().connected; }, 5s));
  }
  REQUIRE(dev.set_velocity(-0.05, 0.0));
  REQUIRE(eventually([&] { return std::abs(emu.state().trans_velocity + 1250) < 1; }, 3s));
  REQUIRE(eventually([&] { return dev.odometry() && dev.odometry()->v_mps < -0.04; }, 3s));
}

TEST_CASE("rwi ascii: the same device over the ASCII command language") {
  rwi::Emulator emu;
  auto c = config_for(emu);
  c.ascii = true;
  rwi::Device dev(c);
  REQUIRE(eventually([&] { return dev.status().connected; }, 5s));
  CHECK_FALSE(emu.state().direct_mode);
  CHECK(emu.state().status_period == 13);
  REQUIRE(dev.set_velocity(0.1, 0.0));
  REQUIRE(eventually([&] { return std::abs(emu.state().trans_velocity - 2500) < 1; }, 3s));
  REQUIRE(eventually([&] { return dev.odometry() && std::abs(dev.odometry()->v_mps - 0.1) < 1e-3; }, 2s));
  REQUIRE(eventually([&] { return dev.status().battery_v > 24.0; }, 7s));
  emu.inject_watchdog();
  REQUIRE(eventually([&] { return dev.status().watchdog_fired == 1; }, 2s));
  REQUIRE(eventually([&] { return emu.state().trans_velocity == 0; }, 2s));  // decelerating at TA
  emu.set_silent(true);
  REQUIRE(eventually([&] { return !dev.status().connected; }, 3s));
  emu.set_silent(false);
  REQUIRE(eventually([&] { return dev.status().connected; }, 5s));
  CHECK(dev.status().connects == 2);
  CHECK(emu.state().trans_velocity == 0);
}
