// The errand component in an in-process host, with the real speech component (sim backend) and
// test-side scripted peers (navigator, stand_in_line, cup holder, localiser): the whole Table 2
// sequence over DDS, in order, to DONE; then a failure and a cancel.
#include <catch2/catch.hpp>
#include <lineup/core/host.hpp>
#include <lineup/topics.hpp>

#include <atomic>
#include <chrono>
#include <string>
#include <vector>

#include "fake_peers.hpp"
#include "support/eventually.hpp"
#include "support/observer.hpp"

using lineup::test::eventually;
using namespace std::chrono_literals;
namespace msg = lineup::msg;

namespace {

constexpr int kDomain = 190;

lineup::HostConfig errand_host() {
  return lineup::parse_host_config(
      "host: {name: errand_dds_test, domain: " + std::to_string(kDomain) +
          "}\n"
          "components:\n"
          "  - {name: speech, library: speech,\n"
          "     parameters: {backend: sim, sim_speech_base_s: 0.05, sim_speech_s_per_char: "
          "0.002}}\n"
          "  - {name: errand, library: errand,\n"
          "     parameters: {response_timeout_s: 3, waiting_for_cup_timeout_s: 1.5, tick_rate_hz: "
          "20}}\n",
      "<test>");
}

void send_order(lineup::Publisher<msg::ErrandOrder>& pub, std::uint32_t id, std::uint8_t action) {
  msg::ErrandOrder o;
  o.order_id(id);
  o.action(action);
  o.item("coffee");
  pub.publish(o);
}

// Sends the order until the errand takes it: it refuses orders while it has not yet heard the
// latched nav/pose (no return pose), which may come a little after discovery.
bool start_order(lineup::Publisher<msg::ErrandOrder>& pub, lineup::test::FakePeers& peers,
                 std::uint32_t id) {
  return eventually(
      [&] {
        send_order(pub, id, msg::ERRAND_ACTION_START);
        return eventually([&] { return peers.has_phase(id, msg::ERRAND_PHASE_GOING_TO_COUNTER); },
                          300ms);
      },
      10s);
}

}  // namespace

TEST_CASE(
    "the errand runs Table 2 over DDS: goals, tasks, speech and drive selections in order, then "
    "DONE") {
  lineup::test::Observer obs(kDomain);
  lineup::test::FakePeers peers(obs);
  auto orders = obs.context.publisher(lineup::topics::kErrandOrder);
  lineup::Host host(errand_host());
  host.start();
  for (const auto& s : host.status()) REQUIRE(s.state == lineup::ComponentState::kActive);
  peers.publish_initial(5.0, 11.0);  // the robot is at lab_home
  REQUIRE(eventually([&] { return orders.matched() > 0; }));
  REQUIRE(eventually([&] { return peers.has_phase(0, msg::ERRAND_PHASE_IDLE); }));

  REQUIRE(start_order(orders, peers, 21));
  REQUIRE(eventually([&] { return peers.finished(21); }, 15s));
  host.stop();

  const auto statuses = peers.statuses();
  INFO("last detail: " << statuses.back().detail().to_string());
  REQUIRE(peers.has_phase(21, msg::ERRAND_PHASE_DONE));

  const std::vector<std::string> expected = {
      "drive NONE",
      "drive NAVIGATOR",
      "nav go 25.60 12.50",  // the places file's line_approach
      "drive STAND_IN_LINE",
      "line start",
      "cup reference",
      "say Hello. One coffee, please.",
      "say Thank you! Please put it on my tab.",
      "line leave",
      "drive NAVIGATOR",
      "nav go 5.00 11.00",  // back where the order was given
      "drive NONE",
      "say I am back with your coffee."};
  auto events = peers.event_names();
  if (events.size() > expected.size()) events.resize(expected.size());  // the host's stop follows
  CHECK(events == expected);

  // Every phase of Table 2 was reported, in order, with progress never going back.
  std::vector<std::uint8_t> phases;
  float progress = 0.0f;
  for (const auto& s : statuses) {
    if (s.order_id() != 21 || s.detail().to_string().rfind("order refused", 0) == 0) continue;
    if (phases.empty() || phases.back() != s.phase()) phases.push_back(s.phase());
    CHECK(s.progress() >= progress);
    progress = s.progress();
  }
  const std::vector<std::uint8_t> expected_phases = {msg::ERRAND_PHASE_GOING_TO_COUNTER,
                                                     msg::ERRAND_PHASE_FINDING_END_OF_LINE,
                                                     msg::ERRAND_PHASE_IN_LINE,
                                                     msg::ERRAND_PHASE_ORDERING,
                                                     msg::ERRAND_PHASE_WAITING_FOR_CUP,
                                                     msg::ERRAND_PHASE_RETURNING,
                                                     msg::ERRAND_PHASE_DONE};
  CHECK(phases == expected_phases);
  CHECK(progress == Approx(1.0f));
}

TEST_CASE(
    "over DDS: a missing cup fails the errand with its reason; cancel stops navigation and the "
    "drive") {
  lineup::test::Observer obs(kDomain);
  lineup::test::FakePeers peers(obs);
  auto orders = obs.context.publisher(lineup::topics::kErrandOrder);
  lineup::Host host(errand_host());
  host.start();
  peers.publish_initial(5.0, 11.0);
  REQUIRE(eventually([&] { return orders.matched() > 0; }));

  // The navigator never arrives: cancel while going to the counter.
  peers.navigator_succeeds = false;
  REQUIRE(start_order(orders, peers, 31));
  send_order(orders, 0, msg::ERRAND_ACTION_CANCEL);
  REQUIRE(eventually([&] { return peers.finished(31); }));
  REQUIRE(eventually([&] {
    const auto e = peers.event_names();
    return !e.empty() && e.back() == "nav cancel";
  }));
  {
    const auto e = peers.event_names();
    CHECK(std::vector<std::string>(e.end() - 2, e.end()) ==
          std::vector<std::string>{"drive NONE", "nav cancel"});
    const auto st = peers.statuses().back();
    CHECK(st.detail().to_string() == "cancelled in GOING_TO_COUNTER: cancelled by the user");
  }

  // No cup comes: FAILED after waiting_for_cup_timeout_s, and the place in line is given up.
  peers.navigator_succeeds = true;
  peers.attendant_gives_cup = false;
  REQUIRE(start_order(orders, peers, 32));
  REQUIRE(eventually([&] { return peers.finished(32); }, 10s));
  CHECK(peers.statuses().back().detail().to_string() ==
        "failed in WAITING_FOR_CUP: no cup in the holder after 1.5 s");
  REQUIRE(eventually([&] {
    const auto e = peers.event_names();
    return !e.empty() && e.back() == "line cancel";
  }));
  host.stop();
}

TEST_CASE("over DDS: after a bump the errand clears the base's stop once the panels are released") {
  lineup::test::Observer obs(kDomain);
  lineup::test::FakePeers peers(obs);
  auto orders = obs.context.publisher(lineup::topics::kErrandOrder);
  auto base_state = obs.context.publisher(lineup::topics::kBaseState);
  auto bumpers = obs.context.publisher(lineup::topics::kBaseBumpers);
  std::atomic<int> clears{0};
  auto clear_sub = obs.context.subscribe(lineup::topics::kBaseClearBump, [&](const msg::VelocityCommand& c) {
    if (c.v_mps() == 0.0 && c.omega_radps() == 0.0) ++clears;
  });
  lineup::Host host(errand_host());
  host.start();
  peers.publish_initial(5.0, 11.0);
  REQUIRE(eventually([&] { return orders.matched() > 0 && base_state.matched() > 0 && clear_sub.matched() > 0; }));
  peers.navigator_succeeds = false;  // it stays on its way to the counter
  REQUIRE(start_order(orders, peers, 41));
  auto publish = [&](bool bumped, bool pressed) {
    msg::BaseState st;
    st.bumped(bumped ? 1 : 0);
    base_state.publish(st);
    msg::BumpPanels b;
    b.count(12);
    b.pressed()[3] = pressed ? 1 : 0;
    bumpers.publish(b);
  };
  publish(true, true);
  REQUIRE(eventually([&] {
    const auto st = peers.statuses();
    return !st.empty() && st.back().detail().to_string().rfind("bump 1 of at most 3", 0) == 0;
  }));
  // Pressed all along: no clear may come within 2.5 s (longer than bump_release_s).
  CHECK_FALSE(eventually([&] { return clears.load() > 0; }, 2500ms));
  publish(true, true);
  CHECK(clears.load() == 0);
  publish(true, false);  // released: cleared after bump_release_s (2 s)
  REQUIRE(eventually([&] { return clears.load() > 0; }, 5s));
  publish(false, false);
  REQUIRE(eventually([&] {
    const auto st = peers.statuses();
    return !st.empty() && st.back().detail().to_string().rfind("bump", 0) != 0;  // the detail of before
  }));
  CHECK(peers.statuses().back().phase() == msg::ERRAND_PHASE_GOING_TO_COUNTER);
  send_order(orders, 0, msg::ERRAND_ACTION_CANCEL);
  REQUIRE(eventually([&] { return peers.finished(41); }));
  host.stop();
}

TEST_CASE("config/sim_coffee.yaml parses and names every component of the errand in simulation") {
  const auto cfg = lineup::load_host_config(LINEUP_SOURCE_CONFIG_DIR "/sim_coffee.yaml");
  CHECK(cfg.simulated_clock);
  std::vector<std::string> libraries;
  for (const auto& c : cfg.components) libraries.push_back(c.library);
  const std::vector<std::string> expected = {
      "simulator",     "base_driver",     "head_driver",  "speech",    "cup_camera",
      "stereo_camera", "people_detector", "cup_detector", "localizer", "navigator",
      "stand_in_line", "drive_mux",       "errand"};
  CHECK(libraries == expected);
}
