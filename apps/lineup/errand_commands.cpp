#include "errand_commands.hpp"

#include <signal.h>
#include <unistd.h>

#include <spdlog/spdlog.h>
#include <CLI/CLI.hpp>
#include <lineup/core/context.hpp>
#include <lineup/core/executor.hpp>
#include <lineup/core/header.hpp>
#include <lineup/core/participant.hpp>
#include <lineup/errand/errand.hpp>
#include <lineup/errand/places.hpp>
#include <lineup/topics.hpp>

#include <atomic>
#include <chrono>
#include <cmath>
#include <condition_variable>
#include <cstdio>
#include <cstdlib>
#include <deque>
#include <limits>
#include <mutex>
#include <optional>
#include <random>
#include <thread>

namespace lineup::cli {

namespace {

namespace msg = lineup::msg;
using namespace std::chrono_literals;
using Steady = std::chrono::steady_clock;

std::atomic<bool> g_stop{false};
extern "C" void on_stop_signal(int) { g_stop = true; }

struct Settings {
  double timeout_s = 10.0;
};

int domain_of(const DdsOptions& dds) {
  if (dds.domain != nullptr && *dds.domain >= 0) return *dds.domain;
  const char* env = std::getenv("LINEUP_DOMAIN");
  return env ? std::atoi(env) : 0;
}

// A participant and an executor of the tool's own, and the errand's status as it comes.
class ErrandClient {
 public:
  explicit ErrandClient(const DdsOptions& dds)
      : participant_([&] {
          ParticipantOptions o;
          o.domain_id = domain_of(dds);
          o.name = "lineup-cli-errand";
          if (dds.profile) o.profile = *dds.profile;
          if (dds.profiles_file) o.profiles_file = *dds.profiles_file;
          return o;
        }()),
        executor_("cli-errand", clock_),
        context_([this] {
          ContextOptions o;
          o.name = "cli-errand";
          o.participant = &participant_;
          o.executor = &executor_;
          o.clock = &clock_;
          return o;
        }()) {
    spdlog::set_level(spdlog::level::warn);
    executor_.set_dispatching(true);
    orders_ = context_.publisher(topics::kErrandOrder);
    status_sub_ = context_.subscribe(topics::kErrandStatus, [this](const msg::ErrandStatus& s) {
      std::lock_guard<std::mutex> lock(m_);
      queue_.push_back(s);
      cv_.notify_all();
    });
    ::signal(SIGINT, on_stop_signal);
    ::signal(SIGTERM, on_stop_signal);
  }
  ~ErrandClient() {
    status_sub_.reset();
    orders_.reset();
    executor_.stop();
  }

  int domain() const { return participant_.options().domain_id; }

  // The next status sample, within `timeout` (or until Ctrl-C).
  std::optional<msg::ErrandStatus> next(std::chrono::duration<double> timeout) {
    const auto end = Steady::now() + std::chrono::duration_cast<Steady::duration>(timeout);
    std::unique_lock<std::mutex> lock(m_);
    while (queue_.empty() && !g_stop && Steady::now() < end) cv_.wait_for(lock, 50ms);
    if (queue_.empty()) return std::nullopt;
    msg::ErrandStatus s = queue_.front();
    queue_.pop_front();
    return s;
  }

  bool wait_for_errand(double timeout_s) {
    const auto end = Steady::now() + std::chrono::duration_cast<Steady::duration>(
                                         std::chrono::duration<double>(timeout_s));
    while (orders_.matched() == 0 && !g_stop && Steady::now() < end)
      std::this_thread::sleep_for(20ms);
    return orders_.matched() > 0;
  }

  void send(const msg::ErrandOrder& o) { orders_.publish(o); }

 private:
  WallClock clock_;
  Participant participant_;
  Executor executor_;
  Context context_;
  Publisher<msg::ErrandOrder> orders_;
  Subscription status_sub_;
  std::mutex m_;
  std::condition_variable cv_;
  std::deque<msg::ErrandStatus> queue_;
};

std::string describe(const msg::ErrandStatus& s) {
  char head[96];
  std::snprintf(head, sizeof head, "order %u  %-19s %3.0f%%", s.order_id(),
                errand::to_string(static_cast<errand::Phase>(s.phase())),
                100.0 * static_cast<double>(s.progress()));
  std::string out = head;
  if (s.phase() == msg::ERRAND_PHASE_IN_LINE)
    out += "  " + std::to_string(s.people_ahead()) + " ahead";
  if (s.detail().size() > 0) out += "  " + s.detail().to_string();
  return out;
}

bool finished(const msg::ErrandStatus& s) {
  return s.phase() == msg::ERRAND_PHASE_DONE || s.phase() == msg::ERRAND_PHASE_FAILED;
}
bool running(const msg::ErrandStatus& s) {
  return s.phase() != msg::ERRAND_PHASE_IDLE && !finished(s);
}

[[noreturn]] void exit_with(int code) { throw CLI::RuntimeError(code); }

[[noreturn]] void fail(const std::string& why) {
  std::fprintf(stderr, "lineup: %s\n", why.c_str());
  exit_with(1);
}

std::uint32_t new_order_id() {
  std::random_device rd;
  std::uint32_t id = 0;
  while (id == 0) id = rd() ^ static_cast<std::uint32_t>(::getpid());
  return id;
}

struct OrderArgs {
  std::string item;
  std::string phrase;
  std::string return_to;
  std::string places = LINEUP_SOURCE_CONFIG_DIR "/maps/xavier_floor.places.yaml";
  bool wait = false;
};

[[noreturn]] void run_order(const DdsOptions& dds, const OrderArgs& a, const Settings& set) {
  msg::ErrandOrder o;
  const double nan = std::numeric_limits<double>::quiet_NaN();
  o.point_of_service().x_m(nan);  // the errand's own point of service
  o.point_of_service().y_m(nan);
  o.point_of_service().theta_rad(nan);
  o.return_pose().x_m(nan);  // where the order is given, unless --return-to
  o.return_pose().y_m(nan);
  o.return_pose().theta_rad(nan);
  if (!a.return_to.empty()) {
    errand::Pose2 p;
    try {
      p = errand::Places::load(a.places).pose(a.return_to);
    } catch (const std::exception& e) {
      fail(std::string("--return-to: ") + e.what());
    }
    o.return_pose().x_m(p.x_m);
    o.return_pose().y_m(p.y_m);
    o.return_pose().theta_rad(p.theta_rad);
  }
  if (a.item.size() > 63) fail("item: at most 63 characters");
  if (a.phrase.size() > 255) fail("--phrase: at most 255 characters");
  o.order_id(new_order_id());
  o.action(msg::ERRAND_ACTION_START);
  o.item(a.item);
  o.phrase(a.phrase);
  set_frame_id(o.header(), "map");

  ErrandClient client(dds);
  if (!client.wait_for_errand(set.timeout_s)) {
    fail("no errand component on domain " + std::to_string(client.domain()) + " (waited " +
         std::to_string(static_cast<int>(set.timeout_s)) + " s)");
  }
  // Sent again every 2 s until the errand answers (it ignores a repeat of its current order).
  const auto end = Steady::now() + std::chrono::duration_cast<Steady::duration>(
                                       std::chrono::duration<double>(set.timeout_s));
  std::optional<msg::ErrandStatus> answer;
  while (!answer && !g_stop && Steady::now() < end) {
    client.send(o);
    const auto resend = Steady::now() + 2s;
    while (!g_stop && Steady::now() < resend) {
      auto s = client.next(100ms);
      if (s && s->order_id() == o.order_id()) {
        answer = s;
        break;
      }
    }
  }
  if (!answer) {
    if (g_stop) exit_with(130);
    fail("the errand did not answer order " + std::to_string(o.order_id()));
  }
  std::printf("%s\n", describe(*answer).c_str());
  std::fflush(stdout);
  if (answer->phase() == msg::ERRAND_PHASE_FAILED) exit_with(1);
  if (!a.wait) exit_with(0);
  std::string last = describe(*answer);
  while (!g_stop) {
    auto s = client.next(1s);
    if (!s || s->order_id() != o.order_id()) continue;
    const std::string text = describe(*s);
    if (text != last) {
      std::printf("%s\n", text.c_str());
      std::fflush(stdout);
      last = text;
    }
    if (finished(*s)) exit_with(s->phase() == msg::ERRAND_PHASE_DONE ? 0 : 1);
  }
  exit_with(130);
}

[[noreturn]] void run_status(const DdsOptions& dds, bool follow, const Settings& set) {
  ErrandClient client(dds);
  auto s = client.next(std::chrono::duration<double>(set.timeout_s));
  if (!s) {
    if (g_stop) exit_with(130);
    fail("no errand status on domain " + std::to_string(client.domain()) + " in " +
         std::to_string(static_cast<int>(set.timeout_s)) + " s");
  }
  std::string last = describe(*s);
  std::printf("%s\n", last.c_str());
  std::fflush(stdout);
  while (follow && !g_stop) {
    auto n = client.next(1s);
    if (!n) continue;
    const std::string text = describe(*n);
    if (text == last) continue;
    std::printf("%s\n", text.c_str());
    std::fflush(stdout);
    last = text;
  }
  exit_with(0);
}

[[noreturn]] void run_cancel(const DdsOptions& dds, std::uint32_t order_id, const Settings& set) {
  ErrandClient client(dds);
  auto current = client.next(std::chrono::duration<double>(set.timeout_s));
  if (!current) fail("no errand status on domain " + std::to_string(client.domain()));
  if (!running(*current) || (order_id != 0 && current->order_id() != order_id)) {
    std::printf("nothing to cancel: %s\n", describe(*current).c_str());
    exit_with(1);
  }
  const std::uint32_t id = current->order_id();
  if (!client.wait_for_errand(set.timeout_s)) fail("the errand does not listen on errand/order");
  msg::ErrandOrder o;
  o.order_id(id);
  o.action(msg::ERRAND_ACTION_CANCEL);
  client.send(o);
  auto sent = Steady::now();
  const auto end = Steady::now() + std::chrono::duration_cast<Steady::duration>(
                                       std::chrono::duration<double>(set.timeout_s));
  while (!g_stop && Steady::now() < end) {
    // The cancel is sent again every second until the errand reports the order finished: a
    // sample sent just as the writer matched can be lost under load (the ctest saw the errand
    // never hear it), and a second cancel of a finished order is only logged.
    if (Steady::now() - sent >= 1s) {
      client.send(o);
      sent = Steady::now();
    }
    auto s = client.next(100ms);
    if (s && s->order_id() == id && finished(*s)) {
      std::printf("%s\n", describe(*s).c_str());
      exit_with(s->phase() == msg::ERRAND_PHASE_FAILED ? 0 : 1);
    }
  }
  fail("the errand did not confirm the cancel of order " + std::to_string(id));
}

}  // namespace

void add_errand_commands(CLI::App& app, DdsOptions dds) {
  auto settings = std::make_shared<Settings>();

  auto args = std::make_shared<OrderArgs>();
  auto* order = app.add_subcommand("order", "send the robot on an errand (the paper's Table 2)");
  order->add_option("item", args->item, "what to buy, e.g. coffee")->required();
  order->add_option("--phrase", args->phrase,
                    "what to say at the counter (default: the errand's phrase)");
  order->add_option("--return-to", args->return_to,
                    "place to bring it to (default: where the robot is now)");
  order->add_option("--places", args->places, "the map's places file, for --return-to");
  order->add_flag("--wait", args->wait, "follow the errand until DONE (exit 0) or FAILED (exit 1)");
  order
      ->add_option("--timeout", settings->timeout_s,
                   "how long to wait for the errand to answer (s)")
      ->check(CLI::PositiveNumber);
  order->callback([dds, args, settings] { run_order(dds, *args, *settings); });

  auto* errand = app.add_subcommand("errand", "the errand in progress")->require_subcommand(1);
  auto follow = std::make_shared<bool>(false);
  auto* status = errand->add_subcommand("status", "phase, progress and detail of the errand");
  status->add_flag("--follow", *follow, "print every change until Ctrl-C");
  status->add_option("--timeout", settings->timeout_s, "how long to wait for a status (s)")
      ->check(CLI::PositiveNumber);
  status->callback([dds, follow, settings] { run_status(dds, *follow, *settings); });

  auto id = std::make_shared<std::uint32_t>(0);
  auto* cancel =
      errand->add_subcommand("cancel", "stop the errand: navigation, line, speech, drive");
  cancel->add_option("--order", *id, "only this order (default: whichever runs)");
  cancel->add_option("--timeout", settings->timeout_s, "how long to wait for the errand (s)")
      ->check(CLI::PositiveNumber);
  cancel->callback([dds, id, settings] { run_cancel(dds, *id, *settings); });
}

}  // namespace lineup::cli
