// The `lineup` tool's errand commands against the errand component (in-process host with the
// speech component and scripted peers): order with --wait to DONE, errand status, errand cancel.
#include <catch2/catch.hpp>
#include <lineup/core/host.hpp>
#include <lineup/topics.hpp>

#include <sys/wait.h>

#include <cstdio>
#include <future>
#include <string>

#include "fake_peers.hpp"
#include "support/eventually.hpp"
#include "support/observer.hpp"

using lineup::test::eventually;
using namespace std::chrono_literals;
namespace msg = lineup::msg;

namespace {

constexpr int kDomain = 191;

struct Run {
  int code = -1;
  std::string out;
};

// Runs `lineup ARGS` (stderr into the output too) and returns its exit code and output.
Run lineup_tool(const std::string& args) {
  const std::string cmd = std::string(LINEUP_TOOL) + " " + args + " 2>&1";
  Run r;
  FILE* p = ::popen(cmd.c_str(), "r");
  REQUIRE(p != nullptr);
  char buf[512];
  while (std::fgets(buf, sizeof buf, p) != nullptr) r.out += buf;
  const int status = ::pclose(p);
  r.code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  return r;
}

lineup::HostConfig errand_host() {
  return lineup::parse_host_config(
      "host: {name: errand_cli_test, domain: " + std::to_string(kDomain) +
          "}\n"
          "components:\n"
          "  - {name: speech, library: speech,\n"
          "     parameters: {backend: sim, sim_speech_base_s: 0.05, sim_speech_s_per_char: "
          "0.002}}\n"
          "  - {name: errand, library: errand, parameters: {tick_rate_hz: 20}}\n",
      "<test>");
}

}  // namespace

TEST_CASE(
    "lineup order coffee --wait runs to DONE; errand status shows it; errand cancel stops one") {
  lineup::test::Observer obs(kDomain);
  lineup::test::FakePeers peers(obs);
  lineup::Host host(errand_host());
  host.start();
  peers.publish_initial(5.0, 11.0);

  // Before any order: status says IDLE; cancel has nothing to cancel.
  Run idle = lineup_tool("errand status --timeout 5");
  INFO(idle.out);
  CHECK(idle.code == 0);
  CHECK(idle.out.find("IDLE") != std::string::npos);
  Run nothing = lineup_tool("errand cancel --timeout 5");
  INFO(nothing.out);
  CHECK(nothing.code == 1);
  CHECK(nothing.out.find("nothing to cancel") != std::string::npos);

  // The whole errand, returning to a named place, followed to the end.
  Run order = lineup_tool(
      "order coffee --return-to arrival --phrase 'A coffee, black, please.' --wait --timeout 10");
  INFO(order.out);
  CHECK(order.code == 0);
  // errand/status is latched (keep last 1): a phase shorter than the tool's reading may be
  // skipped, so only the first line, the long return and the last line are checked.
  // The first line is the first status of this order the tool read: GOING_TO_COUNTER, or a
  // later phase when the fake navigator's answer came first (seen on a fast run).
  const auto first_line = order.out.substr(0, order.out.find('\n'));
  CHECK(first_line.find("order ") == 0);
  CHECK(first_line.find("IDLE") == std::string::npos);
  CHECK(first_line.find("FAILED") == std::string::npos);
  CHECK(order.out.find("RETURNING") != std::string::npos);
  const auto last_line = order.out.substr(order.out.rfind("order ", order.out.size() - 2));
  CHECK(last_line.find("DONE") != std::string::npos);
  CHECK(last_line.find("100%") != std::string::npos);
  const auto events = peers.event_names();
  CHECK(std::find(events.begin(), events.end(), "say A coffee, black, please.") != events.end());
  CHECK(std::find(events.begin(), events.end(), "nav go 17.75 1.60") != events.end());  // `arrival`

  Run done = lineup_tool("errand status");
  INFO(done.out);
  CHECK(done.code == 0);
  CHECK(done.out.find("DONE") != std::string::npos);
  CHECK(done.out.find("100%") != std::string::npos);

  // An errand that does not get to the counter, cancelled from the tool.
  peers.navigator_succeeds = false;
  Run started = lineup_tool("order coffee");
  INFO(started.out);
  CHECK(started.code == 0);
  CHECK(started.out.find("GOING_TO_COUNTER") != std::string::npos);
  Run cancel = lineup_tool("errand cancel");
  INFO(cancel.out);
  CHECK(cancel.code == 0);
  CHECK(cancel.out.find("FAILED") != std::string::npos);
  CHECK(cancel.out.find("cancelled in GOING_TO_COUNTER") != std::string::npos);
  REQUIRE(eventually([&] {
    const auto e = peers.event_names();
    return !e.empty() && e.back() == "nav cancel";
  }));

  // Bad input: an unknown place is refused before anything is sent.
  Run bad = lineup_tool("order coffee --return-to nowhere");
  INFO(bad.out);
  CHECK(bad.code == 1);
  CHECK(bad.out.find("no place 'nowhere'") != std::string::npos);
  host.stop();
}
