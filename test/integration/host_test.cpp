// The host in-process: two components talking, heartbeats, lifecycle, a failing component.
#include <catch2/catch.hpp>
#include <lineup/core/context.hpp>
#include <lineup/core/executor.hpp>
#include <lineup/core/host.hpp>
#include <lineup/core/participant.hpp>
#include <lineup/msg/speech.hpp>
#include <lineup/topics.hpp>

#include <atomic>
#include <mutex>

#include "support/eventually.hpp"
#include "support/observer.hpp"

using lineup::test::eventually;
using namespace std::chrono_literals;

namespace {

constexpr int kDomain = 62;
constexpr lineup::Topic<lineup::msg::SpeechRequest> kChatter{"demo/chatter", lineup::QosPreset::kEvent};

// A participant of the test's own that watches the host from outside.
struct Observer : lineup::test::Observer {
  Observer() : lineup::test::Observer(kDomain) {}
};

lineup::HostConfig config(const std::string& components) {
  return lineup::parse_host_config("host: {name: test_host, domain: " + std::to_string(kDomain) +
                                       ", heartbeat_period_s: 0.1}\ncomponents:\n" + components,
                                   "<test>");
}

}  // namespace

TEST_CASE("two components talk through one host, and heartbeats show their states") {
  Observer obs;
  std::mutex m;
  std::vector<std::string> heard;
  std::vector<lineup::msg::Heartbeat> beats;
  auto chat = obs.context.subscribe(kChatter, [&](const lineup::msg::SpeechRequest& s) {
    std::lock_guard<std::mutex> lock(m);
    heard.push_back(s.text().to_string());
  });
  auto hb = obs.context.subscribe(lineup::topics::kHeartbeat, [&](const lineup::msg::Heartbeat& h) {
    std::lock_guard<std::mutex> lock(m);
    beats.push_back(h);
  });

  lineup::Host host(config(
      "  - {name: talker, library: talker, parameters: {rate_hz: 50, text: espresso}}\n"
      "  - {name: listener, library: listener, parameters: {log_every: 1000}}\n"));
  host.start();
  auto status = host.status();
  REQUIRE(status.size() == 2);
  CHECK(status[0].state == lineup::ComponentState::kActive);
  CHECK(status[0].type_name == "demo::Talker");
  CHECK(status[1].state == lineup::ComponentState::kActive);

  REQUIRE(eventually([&] {
    std::lock_guard<std::mutex> lock(m);
    return heard.size() >= 5;
  }));
  {
    std::lock_guard<std::mutex> lock(m);
    CHECK_THAT(heard.front(), Catch::StartsWith("espresso #"));
  }
  REQUIRE(eventually([&] {
    std::lock_guard<std::mutex> lock(m);
    for (const auto& b : beats) {
      if (b.components().size() == 2 && b.components()[0].state() == lineup::msg::COMPONENT_STATE_ACTIVE &&
          b.components()[1].state() == lineup::msg::COMPONENT_STATE_ACTIVE) {
        return b.host_name() == "test_host";
      }
    }
    return false;
  }));

  host.stop();
  for (const auto& s : host.status()) CHECK(s.state == lineup::ComponentState::kFinalized);
  // The last heartbeat tells the world the components are gone.
  REQUIRE(eventually([&] {
    std::lock_guard<std::mutex> lock(m);
    return !beats.empty() && !beats.back().components().empty() &&
           beats.back().components()[0].state() == lineup::msg::COMPONENT_STATE_FINALIZED;
  }));
}

TEST_CASE("a component that throws in configure stops the host with its name and reason") {
  lineup::Host host(config(
      "  - {name: talker, library: talker}\n"
      "  - {name: cam, library: fixture_throwing}\n"));
  CHECK_THROWS_WITH(host.start(), Catch::Contains("component 'cam' (fixture::Throwing) failed to configure") &&
                                      Catch::Contains("camera /dev/video9 not found"));
  const auto status = host.status();
  REQUIRE(status.size() == 2);
  CHECK(status[0].state == lineup::ComponentState::kFinalized);  // nothing left running
  CHECK(status[1].state == lineup::ComponentState::kError);
}

TEST_CASE("an unknown parameter stops the host before anything runs") {
  lineup::Host host(config("  - {name: talker, library: talker, parameters: {rate: 5}}\n"));
  CHECK_THROWS_WITH(host.start(), Catch::Contains("component 'talker'") && Catch::Contains("unknown parameter 'rate'"));
}

TEST_CASE("a simulated-clock host runs component timers on the clock topic") {
  Observer obs;
  std::atomic<int> heard{0};
  auto chat = obs.context.subscribe(kChatter, [&](const lineup::msg::SpeechRequest&) { ++heard; });
  auto clock_pub = obs.context.publisher(lineup::topics::kClock);
  auto c = config("  - {name: talker, library: talker, parameters: {rate_hz: 10}}\n");
  c.simulated_clock = true;
  lineup::Host host(c);
  host.start();
  // Time stands still: the talker (10 Hz on the simulated clock) says nothing.
  obs.executor().run_sync([] {}, 1s);
  CHECK(heard == 0);
  lineup::msg::Clock t;
  std::uint64_t now_ns = 0;
  REQUIRE(eventually([&] {
    now_ns += 50'000'000;  // 50 ms of simulated time per step
    t.now_ns(now_ns);
    clock_pub.publish(t);
    return heard.load() >= 3;
  }));
  // 10 Hz on the simulated clock: about one message per 100 ms of simulated time.
  CHECK(static_cast<double>(heard.load()) <= static_cast<double>(now_ns) / 1e8 + 1.0);
}

TEST_CASE("the documented example component loads and echoes") {
  Observer obs;
  constexpr lineup::Topic<lineup::msg::SpeechRequest> kEcho{"demo/echo", lineup::QosPreset::kEvent};
  std::mutex m;
  std::vector<std::string> echoed;
  auto sub = obs.context.subscribe(kEcho, [&](const lineup::msg::SpeechRequest& s) {
    std::lock_guard<std::mutex> lock(m);
    echoed.push_back(s.text().to_string());
  });
  lineup::Host host(config(
      "  - {name: echo, library: echo, parameters: {prefix: 'barista heard: '}}\n"
      "  - {name: talker, library: talker, parameters: {rate_hz: 50, text: latte}}\n"));
  host.start();
  REQUIRE(eventually([&] {
    std::lock_guard<std::mutex> lock(m);
    return echoed.size() >= 3;
  }));
  std::lock_guard<std::mutex> lock(m);
  CHECK_THAT(echoed.front(), Catch::StartsWith("barista heard: latte #"));
}
