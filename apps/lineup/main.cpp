// lineup: the command-line tool.
//   lineup topic list              topics seen on the domain, with types and endpoint counts
//   lineup topic echo TOPIC        print samples (readable text, or --json lines)
//   lineup topic hz TOPIC          measure the publish rate
//   lineup host list               hosts and component states, from heartbeats
#include <signal.h>
#include <spdlog/spdlog.h>
#include <lineup/core/context.hpp>
#include <lineup/core/executor.hpp>
#include <lineup/core/header.hpp>
#include <lineup/core/host.hpp>
#include <lineup/core/participant.hpp>
#include <lineup/msg/type_info.hpp>
#include <lineup/topics.hpp>

#include <CLI/CLI.hpp>
#include <algorithm>
#include <atomic>
#include <cmath>
#include <condition_variable>
#include <cstdio>
#include <cstdlib>
#include <map>
#include <mutex>
#include <thread>

#include "calibrate_command.hpp"
#include "detect_command.hpp"
#include "errand_commands.hpp"
#include "json_text.hpp"

namespace {

using namespace std::chrono_literals;
using SteadyClock = std::chrono::steady_clock;

std::atomic<bool> g_interrupted{false};
extern "C" void on_signal(int) { g_interrupted = true; }

struct Common {
  int domain = -1;
  std::string profile;
  std::string profiles_file;
};

int default_domain() {
  const char* env = std::getenv("LINEUP_DOMAIN");
  return env ? std::atoi(env) : 0;
}

std::unique_ptr<lineup::Participant> make_participant(const Common& c, bool observe) {
  lineup::ParticipantOptions o;
  o.domain_id = c.domain >= 0 ? c.domain : default_domain();
  o.name = "lineup-cli";
  o.profile = c.profile;
  o.profiles_file = c.profiles_file;
  o.observe_graph = observe;
  return std::make_unique<lineup::Participant>(o);
}

// Sleeps up to `d`, in small steps, until interrupted or `done()` holds.
template <class Done>
void wait_for(std::chrono::duration<double> d, Done done) {
  const auto deadline = SteadyClock::now() + std::chrono::duration_cast<SteadyClock::duration>(d);
  while (!g_interrupted && SteadyClock::now() < deadline && !done())
    std::this_thread::sleep_for(20ms);
}

struct TopicRow {
  std::string type;
  int writers = 0, readers = 0;
  bool reliable = false, transient_local = false;
};

std::map<std::string, TopicRow> topic_table(const lineup::Participant& p) {
  std::map<std::string, TopicRow> rows;
  for (const auto& e : p.discovered_endpoints()) {
    auto& r = rows[e.topic];
    r.type = e.type;
    if (e.writer) {
      ++r.writers;
      r.reliable |= e.reliable;
      r.transient_local |= e.transient_local;
    } else {
      ++r.readers;
    }
  }
  return rows;
}

int topic_list(const Common& c, double wait_s) {
  auto p = make_participant(c, true);
  wait_for(std::chrono::duration<double>(wait_s), [] { return false; });
  auto rows = topic_table(*p);
  if (rows.empty()) {
    std::printf("no topics seen on domain %d in %.1f s\n", p->options().domain_id, wait_s);
    return 0;
  }
  std::size_t w = 5;
  for (const auto& [name, r] : rows) w = std::max(w, name.size());
  std::printf("%-*s  %-30s  %7s  %7s\n", static_cast<int>(w), "TOPIC", "TYPE", "WRITERS",
              "READERS");
  for (const auto& [name, r] : rows) {
    std::printf("%-*s  %-30s  %7d  %7d\n", static_cast<int>(w), name.c_str(), r.type.c_str(),
                r.writers, r.readers);
  }
  return 0;
}

// Waits for a writer of `topic` and returns the QoS preset that matches it.
struct Resolved {
  const lineup::msg::TypeInfo* type = nullptr;
  lineup::QosPreset qos = lineup::QosPreset::kSensor;
};

Resolved resolve_topic(const lineup::Participant& p, const std::string& topic, double timeout_s) {
  Resolved out;
  TopicRow row;
  wait_for(std::chrono::duration<double>(timeout_s), [&] {
    auto rows = topic_table(p);
    auto it = rows.find(topic);
    if (it == rows.end() || it->second.writers == 0) return false;
    row = it->second;
    return true;
  });
  if (row.type.empty()) {
    throw std::runtime_error("no writer of topic '" + topic + "' seen in " +
                             std::to_string(timeout_s) + " s");
  }
  out.type = lineup::msg::find_type(row.type);
  if (out.type == nullptr)
    throw std::runtime_error("topic '" + topic + "' has type " + row.type +
                             ", unknown to this tool");
  // A reader must not ask for more than the writers offer.
  out.qos = !row.reliable
                ? lineup::QosPreset::kSensor
                : (row.transient_local ? lineup::QosPreset::kState : lineup::QosPreset::kEvent);
  return out;
}

struct ToolNode {
  lineup::WallClock clock;
  std::unique_ptr<lineup::Participant> participant;
  std::unique_ptr<lineup::Executor> executor;
  std::unique_ptr<lineup::Context> context;

  ToolNode(const Common& c, bool observe) {
    participant = make_participant(c, observe);
    executor = std::make_unique<lineup::Executor>("cli", clock);
    lineup::ContextOptions o;
    o.name = "cli";
    o.participant = participant.get();
    o.executor = executor.get();
    o.clock = &clock;
    context = std::make_unique<lineup::Context>(std::move(o));
    executor->set_dispatching(true);
  }
  ~ToolNode() { executor->stop(); }
};

int topic_echo(const Common& c, const std::string& topic, bool json, int count, double timeout_s) {
  ToolNode node(c, true);
  const Resolved r = resolve_topic(*node.participant, topic, timeout_s);
  std::mutex m;
  std::condition_variable cv;
  int printed = 0;
  auto sub = node.context->make_subscription(topic, *r.type, r.qos, [&](const void* sample) {
    std::string out;
    r.type->to_json(sample, out);
    if (json) {
      std::printf("%s\n", out.c_str());
    } else {
      std::printf("---\n%s", lineup::cli::json_to_text(out).c_str());
    }
    std::fflush(stdout);
    std::lock_guard<std::mutex> lock(m);
    ++printed;
    cv.notify_all();
  });
  std::unique_lock<std::mutex> lock(m);
  while (!g_interrupted && (count <= 0 || printed < count)) cv.wait_for(lock, 50ms);
  lock.unlock();
  sub.reset();
  return 0;
}

int topic_hz(const Common& c, const std::string& topic, double duration_s, double timeout_s) {
  ToolNode node(c, true);
  const Resolved r = resolve_topic(*node.participant, topic, timeout_s);
  std::mutex m;
  std::vector<double> gaps_s;
  SteadyClock::time_point last{};
  std::uint64_t total = 0;
  auto sub = node.context->make_subscription(topic, *r.type, r.qos, [&](const void*) {
    const auto now = SteadyClock::now();
    std::lock_guard<std::mutex> lock(m);
    if (total++ > 0) gaps_s.push_back(std::chrono::duration<double>(now - last).count());
    last = now;
  });
  const auto end =
      SteadyClock::now() + std::chrono::duration_cast<SteadyClock::duration>(
                               std::chrono::duration<double>(duration_s > 0 ? duration_s : 1e9));
  while (!g_interrupted && SteadyClock::now() < end) {
    std::this_thread::sleep_for(std::min<SteadyClock::duration>(1s, end - SteadyClock::now()));
    std::lock_guard<std::mutex> lock(m);
    if (gaps_s.empty()) {
      std::printf("%s: no samples yet\n", topic.c_str());
    } else {
      double sum = 0, sq = 0;
      for (double g : gaps_s) sum += g;
      const double mean = sum / static_cast<double>(gaps_s.size());
      for (double g : gaps_s) sq += (g - mean) * (g - mean);
      const auto [mn, mx] = std::minmax_element(gaps_s.begin(), gaps_s.end());
      std::printf("%s: rate %.3f Hz  min %.4f s  max %.4f s  std %.4f s  window %zu\n",
                  topic.c_str(), 1.0 / mean, *mn, *mx,
                  std::sqrt(sq / static_cast<double>(gaps_s.size())), gaps_s.size());
    }
    std::fflush(stdout);
  }
  sub.reset();
  return 0;
}

int host_list(const Common& c, double wait_s) {
  ToolNode node(c, false);
  std::mutex m;
  std::map<std::string, std::string> hosts;  // name/pid -> description
  auto sub =
      node.context->subscribe(lineup::topics::kHeartbeat, [&](const lineup::msg::Heartbeat& hb) {
        std::string text = hb.host_name().to_string() + " (pid " + std::to_string(hb.pid()) +
                           ", up " + std::to_string(static_cast<long>(hb.uptime_s())) + " s)\n";
        for (const auto& cs : hb.components()) {
          const auto state = static_cast<lineup::ComponentState>(cs.state());
          text += "  " + cs.name().to_string() + "  " + cs.type_name().to_string() + "  " +
                  lineup::to_string(state);
          if (cs.error().size() > 0) text += "  error: " + cs.error().to_string();
          text += "\n";
        }
        std::lock_guard<std::mutex> lock(m);
        hosts[hb.host_name().to_string() + "/" + std::to_string(hb.pid())] = text;
      });
  wait_for(std::chrono::duration<double>(wait_s), [] { return false; });
  sub.reset();
  std::lock_guard<std::mutex> lock(m);
  if (hosts.empty())
    std::printf("no host heard on domain %d in %.1f s\n", node.participant->options().domain_id,
                wait_s);
  for (const auto& [key, text] : hosts) std::printf("%s", text.c_str());
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"lineup: look at a running Lineup system"};
  app.require_subcommand(1);
  Common common;
  app.add_option("--domain", common.domain, "DDS domain id (default: $LINEUP_DOMAIN or 0)")
      ->check(CLI::Range(0, 232));
  app.add_option("--profile", common.profile, "DDS participant profile (default: lineup_loopback)");
  app.add_option("--profiles-file", common.profiles_file, "DDS XML profiles file");

  auto* topic = app.add_subcommand("topic", "topics on the domain")->require_subcommand(1);
  double wait_s = 1.5;
  auto* list = topic->add_subcommand("list", "list topics with their types and endpoints");
  list->add_option("--wait", wait_s, "discovery time (s)")->check(CLI::PositiveNumber);

  std::string topic_name;
  bool json = false;
  int count = 0;
  double timeout_s = 5.0;
  auto* echo = topic->add_subcommand("echo", "print the samples of a topic");
  echo->add_option("topic", topic_name, "topic name")->required();
  echo->add_flag("--json", json, "one JSON object per line");
  echo->add_option("-n,--count", count, "stop after N samples (0: until Ctrl-C)")
      ->check(CLI::NonNegativeNumber);
  echo->add_option("--timeout", timeout_s, "how long to wait for a writer (s)")
      ->check(CLI::PositiveNumber);

  double duration_s = 0;
  auto* hz = topic->add_subcommand("hz", "measure the rate of a topic");
  hz->add_option("topic", topic_name, "topic name")->required();
  hz->add_option("--duration", duration_s, "stop after this many seconds (0: until Ctrl-C)")
      ->check(CLI::NonNegativeNumber);
  hz->add_option("--timeout", timeout_s, "how long to wait for a writer (s)")
      ->check(CLI::PositiveNumber);

  auto* host = app.add_subcommand("host", "hosts on the domain")->require_subcommand(1);
  double host_wait_s = 2.5;
  auto* hlist = host->add_subcommand("list", "hosts and their components' states, from heartbeats");
  hlist->add_option("--wait", host_wait_s, "listening time (s)")->check(CLI::PositiveNumber);

  lineup::cli::add_detect_command(app);  // lineup detect (detect_command.cpp)
  lineup::cli::add_calibrate_command(app);  // lineup calibrate (calibrate_command.cpp)

  lineup::cli::add_errand_commands(app, {&common.domain, &common.profile, &common.profiles_file});
  CLI11_PARSE(app, argc, argv);
  ::signal(SIGINT, on_signal);
  ::signal(SIGTERM, on_signal);
  spdlog::set_level(spdlog::level::warn);
  try {
    if (list->parsed()) return topic_list(common, wait_s);
    if (echo->parsed()) return topic_echo(common, topic_name, json, count, timeout_s);
    if (hz->parsed()) return topic_hz(common, topic_name, duration_s, timeout_s);
    if (hlist->parsed()) return host_list(common, host_wait_s);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "lineup: %s\n", e.what());
    return 1;
  }
  return 0;
}
