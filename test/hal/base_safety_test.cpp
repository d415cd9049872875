// hal::BaseSafety in simulated time: watchdog, speed and acceleration limits, bump stop.
#include <catch2/catch.hpp>
#include <lineup/hal/base_safety.hpp>

#include <chrono>

using lineup::Nanos;
using namespace std::chrono_literals;

namespace {

// Runs the control loop at 20 Hz of simulated time from `from` to `to`; returns the last output.
lineup::hal::BaseSafety::Output run(lineup::hal::BaseSafety& s, Nanos from, Nanos to) {
  lineup::hal::BaseSafety::Output out;
  for (Nanos t = from; t <= to; t += 50ms) out = s.update(t);
  return out;
}

}  // namespace

TEST_CASE("the watchdog stops the base 0.5 s after the last command") {
  lineup::hal::BaseSafety s(lineup::hal::BaseLimits{});
  s.update(0ms);
  lineup::hal::BaseSafety::Output out;
  for (Nanos t{0}; t < 1000ms; t += 100ms) {  // commands at 10 Hz
    REQUIRE(s.command(0.1, 0.0, t));
    out = run(s, t + 50ms, t + 100ms);
  }
  CHECK(out.v_mps == Approx(0.1));  // ramped up: 0.3 m/s^2 reaches 0.1 m/s in 0.33 s
  CHECK_FALSE(out.stopped);
  // Last command at 1.0 s.
  s.command(0.1, 0.0, 1000ms);
  out = run(s, 1050ms, 1450ms);
  CHECK_FALSE(out.stopped);
  CHECK(out.v_mps == Approx(0.1));
  CHECK_FALSE(s.watchdog_tripped());
  out = s.update(1500ms);  // 0.5 s after the last command
  CHECK(out.stopped);
  CHECK(out.v_mps == 0.0);
  CHECK(s.watchdog_tripped());
  // A new command re-arms it.
  CHECK(s.command(0.05, 0.0, 2000ms));
  CHECK_FALSE(s.watchdog_tripped());
  CHECK_FALSE(s.update(2050ms).stopped);
}

TEST_CASE("a command's own shorter timeout is honoured, a longer one is not") {
  lineup::hal::BaseSafety s(lineup::hal::BaseLimits{});
  s.update(0ms);
  s.command(0.1, 0.0, 0ms, 200ms);
  CHECK_FALSE(s.update(150ms).stopped);
  CHECK(s.update(200ms).stopped);
  s.command(0.1, 0.0, 1000ms, 5000ms);
  CHECK_FALSE(s.update(1450ms).stopped);
  CHECK(s.update(1500ms).stopped);
}

TEST_CASE("speed limits clamp commands") {
  lineup::hal::BaseLimits limits;  // 0.20 m/s, 0.8 rad/s
  lineup::hal::BaseSafety s(limits);
  s.update(0ms);
  Nanos t{0};
  lineup::hal::BaseSafety::Output out;
  for (int i = 0; i < 60; ++i) {  // 3 s of commands at 20 Hz
    s.command(1.5, -3.0, t);
    t += 50ms;
    out = s.update(t);
  }
  CHECK(out.v_mps == Approx(0.20));
  CHECK(out.omega_radps == Approx(-0.8));
  CHECK(s.target_v_mps() == Approx(0.20));
}

TEST_CASE("acceleration limits ramp the output, up and down") {
  lineup::hal::BaseLimits limits;
  limits.accel_mps2 = 0.2;
  limits.rot_accel_radps2 = 1.0;
  lineup::hal::BaseSafety s(limits);
  s.update(0ms);
  s.command(0.2, 0.5, 0ms);
  auto out = s.update(100ms);
  CHECK(out.v_mps == Approx(0.02));       // 0.2 m/s^2 x 0.1 s
  CHECK(out.omega_radps == Approx(0.1));  // 1.0 rad/s^2 x 0.1 s
  s.command(0.2, 0.5, 100ms);
  out = s.update(400ms);
  CHECK(out.v_mps == Approx(0.08));
  CHECK(out.omega_radps == Approx(0.4));
  // Never more than accel x dt per update.
  Nanos t = 400ms;
  double last_v = out.v_mps;
  for (int i = 0; i < 40; ++i) {
    s.command(i < 20 ? 0.2 : -0.2, 0.0, t);
    t += 50ms;
    out = s.update(t);
    CHECK(std::abs(out.v_mps - last_v) <= 0.2 * 0.05 + 1e-12);
    last_v = out.v_mps;
  }
  CHECK(out.v_mps < 0.0);
}

TEST_CASE("a bump stops the base and it stays stopped until cleared") {
  lineup::hal::BaseSafety s(lineup::hal::BaseLimits{});
  s.update(0ms);
  Nanos t{0};
  for (int i = 0; i < 20; ++i) {
    s.command(0.2, 0.0, t);
    t += 50ms;
    s.update(t);
  }
  s.bumpers(true);
  CHECK(s.bump_latched());
  auto out = s.update(t);
  CHECK(out.stopped);
  CHECK(out.v_mps == 0.0);
  // Released, and commands keep coming: still stopped.
  s.bumpers(false);
  for (int i = 0; i < 20; ++i) {
    CHECK_FALSE(s.command(0.2, 0.0, t));
    t += 50ms;
    out = s.update(t);
    CHECK(out.stopped);
    CHECK(out.v_mps == 0.0);
  }
  CHECK(s.bump_latched());
  s.clear_bump();
  CHECK_FALSE(s.bump_latched());
  CHECK(s.command(0.2, 0.0, t));
  t += 50ms;
  out = s.update(t);
  CHECK_FALSE(out.stopped);
  CHECK(out.v_mps > 0.0);
}

TEST_CASE("clearing while pressed lets the robot back away; a new press latches again") {
  lineup::hal::BaseSafety s(lineup::hal::BaseLimits{});
  s.update(0ms);
  s.bumpers(true);
  CHECK(s.bump_latched());
  s.clear_bump();
  s.bumpers(true);  // still the same press
  CHECK_FALSE(s.bump_latched());
  CHECK(s.command(-0.1, 0.0, 0ms));
  s.bumpers(false);
  s.bumpers(true);  // a new press
  CHECK(s.bump_latched());
}
