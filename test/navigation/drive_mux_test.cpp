// drive_mux's rules, one test each (lineup::drive_mux::Mux, the component's core).
#include <catch2/catch.hpp>

#include "mux.hpp"

using lineup::drive_mux::Mux;

namespace {
constexpr std::uint8_t kTeleop = 1, kNav = 2, kLine = 3, kSafety = 5;
}

TEST_CASE("mux: only the owner's commands pass") {
  Mux mux;
  CHECK_FALSE(mux.command(kNav, kNav, 0.1, 0.0, 0, 0.0));  // nobody owns yet
  mux.select(kNav, 0.0);
  const auto out = mux.command(kNav, kNav, 0.1, 0.2, 300, 0.1);
  REQUIRE(out);
  CHECK(out->v_mps == 0.1);
  CHECK(out->omega_radps == 0.2);
  CHECK(out->timeout_ms == 300);
  CHECK(out->source == kNav);
  CHECK_FALSE(mux.command(kLine, kLine, 0.1, 0.0, 0, 0.2));
  CHECK_FALSE(mux.command(kTeleop, kTeleop, 0.1, 0.0, 0, 0.2));
  // The topic decides the source, not the field: a line command that claims NAVIGATOR is dropped.
  CHECK_FALSE(mux.command(kLine, kNav, 0.1, 0.0, 0, 0.2));
  CHECK(mux.counters().dropped_not_owner == 4);
}

TEST_CASE("mux: a safety command always wins, and holds for safety_hold_s") {
  Mux mux({0.5, 0.5});
  mux.select(kNav, 0.0);
  REQUIRE(mux.command(kNav, kNav, 0.2, 0.0, 0, 0.0));
  const auto s = mux.command(kSafety, kSafety, 0.0, 0.0, 0, 0.1);
  REQUIRE(s);
  CHECK(s->source == kSafety);
  CHECK(s->v_mps == 0.0);
  CHECK(mux.driver(0.2) == kSafety);
  CHECK_FALSE(mux.command(kNav, kNav, 0.2, 0.0, 0, 0.3));  // the owner waits
  CHECK(mux.counters().dropped_safety == 1);
  // SAFETY in the source field of any input wins too.
  const auto s2 = mux.command(kTeleop, kSafety, -0.05, 0.0, 0, 0.4);
  REQUIRE(s2);
  CHECK(s2->source == kSafety);
  // Still holding at 0.85 (last safety at 0.4 + 0.5).
  CHECK_FALSE(mux.tick(0.85));
  CHECK(mux.driver(0.85) == kSafety);
}

TEST_CASE("mux: a change of who drives sends one stop first") {
  Mux mux;
  const auto stop = mux.select(kNav, 0.0);
  REQUIRE(stop);
  CHECK(stop->v_mps == 0.0);
  CHECK(stop->omega_radps == 0.0);
  CHECK_FALSE(mux.select(kNav, 0.1));  // the same owner again: nothing
  REQUIRE(mux.command(kNav, kNav, 0.2, 0.0, 0, 0.1));
  const auto stop2 = mux.select(kLine, 0.2);
  REQUIRE(stop2);
  CHECK(stop2->v_mps == 0.0);
  CHECK(mux.command(kLine, kLine, 0.1, 0.0, 0, 0.25));
  // Safety lets go: one stop, then the owner's commands pass again.
  REQUIRE(mux.command(kSafety, kSafety, 0.0, 0.0, 0, 0.3));
  const auto release = mux.tick(0.9);
  REQUIRE(release);
  CHECK(release->v_mps == 0.0);
  CHECK(release->source == Mux::kNone);
  CHECK(mux.driver(0.9) == kLine);
  const auto after = mux.command(kLine, kLine, 0.1, 0.0, 0, 0.95);
  REQUIRE(after);
  CHECK(after->v_mps == 0.1);
}

TEST_CASE("mux: a stop when the owner's commands end with safety released by a command") {
  Mux mux;
  mux.select(kNav, 0.0);
  REQUIRE(mux.command(kSafety, kSafety, 0.0, 0.0, 0, 0.0));
  // The first owner command after the hold is swallowed by the one stop.
  const auto first = mux.command(kNav, kNav, 0.2, 0.0, 0, 0.6);
  REQUIRE(first);
  CHECK(first->v_mps == 0.0);
  const auto second = mux.command(kNav, kNav, 0.2, 0.0, 0, 0.7);
  REQUIRE(second);
  CHECK(second->v_mps == 0.2);
}

TEST_CASE("mux: no owner, or a silent owner, means stop") {
  Mux mux({0.5, 0.5});
  const auto idle = mux.tick(0.0);
  REQUIRE(idle);
  CHECK(idle->v_mps == 0.0);
  mux.select(kNav, 0.0);
  REQUIRE(mux.command(kNav, kNav, 0.2, 0.0, 0, 1.0));
  CHECK_FALSE(mux.tick(1.3));  // fresh
  const auto stale = mux.tick(1.6);
  REQUIRE(stale);
  CHECK(stale->v_mps == 0.0);
  mux.select(Mux::kNone, 2.0);
  CHECK_FALSE(mux.command(kNav, kNav, 0.2, 0.0, 0, 2.1));
  REQUIRE(mux.tick(2.2));
}

TEST_CASE("mux: a malformed command is dropped and counted") {
  Mux mux;
  mux.select(kNav, 0.0);
  CHECK_FALSE(mux.command(kNav, kNav, std::nan(""), 0.0, 0, 0.1));
  CHECK_FALSE(mux.command(kSafety, kSafety, 0.0, INFINITY, 0, 0.1));
  CHECK(mux.counters().malformed == 2);
  CHECK(mux.driver(0.2) == kNav);  // the malformed safety command did not take over
}
