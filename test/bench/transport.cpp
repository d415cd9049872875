// lineup_bench_transport: one-way latency through the SDK and through raw Fast DDS, with the
// same QoS (lineup::writer_qos/reader_qos) and the same participant profile, in one run.
//
//   (a) one process: one participant; the publisher and the subscriber are two contexts with
//       an executor each (as in a host). Raw: one participant, a DataWriter and a DataReader.
//   (b) two processes (this binary re-executed as a receiver), a participant each; copy API.
//   (c) as (b), with loans: Publisher::loan() + Loan::publish() / loan_sample() + write().
//
// Every case runs a 64 B-class command (lineup::msg::VelocityCommand, preset command by
// default) and a stereo frame (lineup::msg::StereoFrame, preset sensor by default). The three
// implementations of a case (SDK, raw with a listener taking on the Fast DDS thread, raw with a
// WaitSet thread) run at the same time on topics of their own, interleaved one sample at a
// time (slots sdk, raw-listener, raw-waitset, sdk, ...), so that they see the same machine.
// The stream is paced (one sample every --period-*-us); the first --warmup-* samples of each
// stream are discarded. The SDK publishes from a wall timer on its publisher's executor (as a
// component does); each raw writer writes from an application thread of its own that sleeps
// until its slots. Every reader takes loans and checks is_sample_valid() before and after use.
//
// The receiver stamps nothing: the sender writes CLOCK_MONOTONIC into header.stamp_ns right
// before the publish/write call, the receiver computes now - stamp first thing in its callback.
#include <errno.h>
#include <fcntl.h>
#include <poll.h>
#include <signal.h>
#include <spawn.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <CLI/CLI.hpp>
#include <algorithm>
#include <array>
#include <atomic>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <functional>
#include <lineup/core/clock.hpp>
#include <lineup/core/context.hpp>
#include <lineup/core/executor.hpp>
#include <lineup/core/participant.hpp>
#include <lineup/msg/base.hpp>
#include <lineup/msg/camera.hpp>
#include <memory>
#include <optional>
#include <sstream>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

#include "raw_dds.hpp"
#include "recorder.hpp"

extern char** environ;

namespace lineup::bench {
namespace {

using namespace std::chrono_literals;
using SteadyClock = std::chrono::steady_clock;

constexpr int kImpls = 3;  // index: 0 sdk, 1 raw-listener, 2 raw-waitset
constexpr std::array<const char*, kImpls> kImplNames{"sdk", "raw-listener", "raw-waitset"};

enum class Msg { kCommand, kFrame };

const char* msg_name(Msg m) { return m == Msg::kCommand ? "cmd" : "frame"; }

struct Options {
  bool quick = false;
  int domain = 66;
  std::string profiles_file;
  std::string profile;
  std::string shm_dir;
  std::string cases = "abc";
  std::size_t n_cmd = 2000, n_frame = 500;
  std::size_t warmup_cmd = 100, warmup_frame = 50;
  int period_cmd_us = 2000, period_frame_us = 5000;
  std::string cmd_preset = "command", frame_preset = "sensor";
  std::size_t repeat = 1;
  double match_timeout_s = 15.0;
  // Receiver role (the parent re-executes this binary with these).
  std::string role;
  std::string run_id;
  std::string child_case;
  std::string child_msg;
  int report_fd = -1;
};

std::optional<QosPreset> preset_from_name(const std::string& name) {
  if (name == "sensor") return QosPreset::kSensor;
  if (name == "state") return QosPreset::kState;
  if (name == "command") return QosPreset::kCommand;
  if (name == "event") return QosPreset::kEvent;
  return std::nullopt;
}

// One stream of one case: what both ends must agree on.
struct StreamSpec {
  char kind = 'a';  // 'a' one process, 'b' two processes (copy), 'c' two processes (loans)
  Msg msg = Msg::kCommand;
  std::string preset_name;
  QosPreset preset = QosPreset::kCommand;
  std::size_t n = 0, warmup = 0;
  std::chrono::microseconds period{2000};
  bool loan() const { return kind == 'c'; }
  std::size_t total() const { return n + warmup; }
};

StreamSpec make_spec(const Options& o, char kind, Msg msg) {
  StreamSpec s;
  s.kind = kind;
  s.msg = msg;
  const bool cmd = msg == Msg::kCommand;
  s.preset_name = cmd ? o.cmd_preset : o.frame_preset;
  s.preset = *preset_from_name(s.preset_name);
  s.n = cmd ? o.n_cmd : o.n_frame;
  s.warmup = cmd ? o.warmup_cmd : o.warmup_frame;
  s.period = std::chrono::microseconds(cmd ? o.period_cmd_us : o.period_frame_us);
  return s;
}

std::string topic_name(const Options& o, const StreamSpec& s, int impl) {
  return "bench_" + o.run_id + "/" + std::string(1, s.kind) + "/" + msg_name(s.msg) + "/" + kImplNames[impl];
}

// Set by SIGINT/SIGTERM: the run stops early but tears everything down (no stale /dev/shm).
std::atomic<bool> g_interrupted{false};

void on_interrupt(int) { g_interrupted.store(true); }

bool wait_until(const std::function<bool()>& pred, std::chrono::milliseconds timeout) {
  const auto deadline = SteadyClock::now() + timeout;
  while (!pred()) {
    if (SteadyClock::now() > deadline || g_interrupted.load()) return false;
    std::this_thread::sleep_for(5ms);
  }
  return true;
}

// ---------------------------------------------------------------------------------------------
// Participants: the SDK's and a raw one, from the same profile, sharing the data-sharing dir.

struct Participants {
  std::unique_ptr<Participant> sdk;
  std::unique_ptr<RawParticipant> raw;
  ~Participants() {
    raw.reset();  // its pools live in the SDK's directory, which the SDK removes when done
    sdk.reset();
  }
};

void make_participants(Participants& parts, const Options& o, const std::string& name) {
  ParticipantOptions po;
  po.domain_id = o.domain;
  po.name = name;
  po.profile = o.profile;
  po.profiles_file = o.profiles_file;
  po.shm_dir = o.shm_dir;
  parts.sdk = std::make_unique<Participant>(po);
  parts.raw = std::make_unique<RawParticipant>(o.domain, name + "_raw", o.profiles_file, o.profile, o.shm_dir);
}

// A component's surroundings in a host: a clock, an executor thread and a context.
struct SdkNode {
  WallClock clock;
  Executor executor;
  Context context;
  SdkNode(Participant& p, const std::string& name)
      : executor(name, clock), context([&] {
          ContextOptions o;
          o.name = name;
          o.participant = &p;
          o.executor = &executor;
          o.clock = &clock;
          return o;
        }()) {
    executor.set_dispatching(true);
  }
  ~SdkNode() { executor.stop(); }
  SdkNode(const SdkNode&) = delete;
  SdkNode& operator=(const SdkNode&) = delete;
};

// ---------------------------------------------------------------------------------------------
// Senders.

// A publisher with a thread of its own that publishes one sample per period, starting at
// `first`, until `total` samples are out.
class Sender {
 public:
  explicit Sender(std::size_t warmup) : warmup_(warmup) {}
  virtual ~Sender() = default;
  Sender(const Sender&) = delete;
  Sender& operator=(const Sender&) = delete;
  virtual std::size_t matched() const = 0;
  // May block until shortly before `first`.
  virtual void arm(SteadyClock::time_point first, Nanos period, std::size_t total) = 0;
  virtual void disarm() = 0;
  bool finished() const { return done_.load() >= total_.load(); }
  std::uint64_t sent() const { return sent_.load(); }      // measured samples written
  std::uint64_t failed() const { return failed_.load(); }  // writes (or loans) refused

 protected:
  void set_total(std::size_t total) { total_.store(total); }
  void count(std::uint64_t seq, bool ok) {
    if (!ok) {
      failed_.fetch_add(1);
    } else if (seq >= warmup_) {
      sent_.fetch_add(1);
    }
    done_.fetch_add(1);
  }

 private:
  std::size_t warmup_;
  std::atomic<std::size_t> total_{~std::size_t{0}};
  std::atomic<std::uint64_t> sent_{0}, failed_{0}, done_{0};
};

// A publishing component: a wall timer on its own executor publishes one sample per tick.
template <class T>
class SdkSender final : public Sender {
 public:
  SdkSender(Participant& p, const std::string& topic, const StreamSpec& spec)
      : Sender(spec.warmup), topic_(topic), loan_(spec.loan()), node_(p, "bench_pub"),
        sample_(std::make_unique<T>()) {
    publisher_ = node_.context.publisher(Topic<T>{topic_, spec.preset});
  }
  ~SdkSender() override { node_.executor.stop(); }  // no tick runs after this
  std::size_t matched() const override { return publisher_.matched(); }
  // A timer's first tick comes one period after it is made. It is made on the executor
  // thread, as a component makes its timers: an executor idle in an untimed wait does not
  // notice a timer added from another thread (see the report of this benchmark).
  void arm(SteadyClock::time_point first, Nanos period, std::size_t total) override {
    set_total(total);
    std::this_thread::sleep_until(first - period);
    node_.executor.run_sync([&] {
      timer_ = node_.context.wall_timer(period, [this, total] {
        if (next_seq_ < total) publish(next_seq_++);
      });
    }, 10s);
  }
  void disarm() override {
    node_.executor.run_sync([this] { timer_.reset(); }, 10s);
  }

 private:
  void publish(std::uint64_t seq) {
    bool ok = false;
    if (loan_) {
      if (auto loan = publisher_.loan()) {
        stamp_sample(*loan, seq);
        ok = loan.publish();
      }
    } else {
      stamp_sample(*sample_, seq);
      ok = publisher_.publish(*sample_);
    }
    count(seq, ok);
  }

  std::string topic_;
  bool loan_;
  SdkNode node_;
  std::unique_ptr<T> sample_;
  Publisher<T> publisher_;
  Timer timer_;
  std::uint64_t next_seq_ = 0;  // executor thread
};

// An application thread that sleeps until each of its slots and writes.
template <class T>
class RawSender final : public Sender {
 public:
  RawSender(RawParticipant& p, const std::string& topic, const StreamSpec& spec)
      : Sender(spec.warmup), loan_(spec.loan()), writer_(p, topic, spec.preset) {}
  ~RawSender() override { disarm(); }
  std::size_t matched() const override { return writer_.matched(); }
  void arm(SteadyClock::time_point first, Nanos period, std::size_t total) override {
    set_total(total);
    thread_ = std::thread([this, first, period, total] {
      auto next = first;
      for (std::size_t k = 0; k < total && !stop_.load(); ++k) {
        std::this_thread::sleep_until(next);
        count(k, writer_.send(k, loan_));
        // Like the SDK's timers: slots missed while this thread was held up are skipped, never
        // caught up in a burst (a burst overflows a keep-last reader).
        const auto now = SteadyClock::now();
        do {
          next += period;
        } while (next <= now);
      }
    });
  }
  void disarm() override {
    stop_.store(true);
    if (thread_.joinable()) thread_.join();
  }

 private:
  bool loan_;
  RawWriter<T> writer_;
  std::atomic<bool> stop_{false};
  std::thread thread_;
};

using Senders = std::array<std::unique_ptr<Sender>, kImpls>;

template <class T>
void make_senders(Senders& senders, Participants& parts, const Options& o, const StreamSpec& spec) {
  senders[0] = std::make_unique<SdkSender<T>>(*parts.sdk, topic_name(o, spec, 0), spec);
  senders[1] = std::make_unique<RawSender<T>>(*parts.raw, topic_name(o, spec, 1), spec);
  senders[2] = std::make_unique<RawSender<T>>(*parts.raw, topic_name(o, spec, 2), spec);
}

// ---------------------------------------------------------------------------------------------
// Receivers.

class Receiver {
 public:
  virtual ~Receiver() = default;
  virtual std::size_t matched() const = 0;
  virtual std::uint64_t dropped() const { return 0; }  // as the SDK reports it
};

template <class T>
class SdkReceiver final : public Receiver {
 public:
  SdkReceiver(Participant& p, const std::string& topic, const StreamSpec& spec, Recorder& recorder)
      : topic_(topic), node_(p, "bench_sub") {
    subscription_ = node_.context.subscribe(Topic<T>{topic_, spec.preset},
                                            [&recorder](const T& sample) { recorder.on_sample(sample); });
  }
  std::size_t matched() const override { return subscription_.matched(); }
  std::uint64_t dropped() const override { return subscription_.dropped(); }

 private:
  std::string topic_;
  SdkNode node_;
  Subscription subscription_;
};

template <class Reader>
class RawReceiver final : public Receiver {
 public:
  RawReceiver(RawParticipant& p, const std::string& topic, const StreamSpec& spec, Recorder& recorder)
      : reader_(p, topic, spec.preset, recorder) {}
  std::size_t matched() const override { return reader_.matched(); }

 private:
  Reader reader_;
};

using Receivers = std::array<std::unique_ptr<Receiver>, kImpls>;
using Recorders = std::array<std::unique_ptr<Recorder>, kImpls>;

Recorders make_recorders(const StreamSpec& spec) {
  Recorders r;
  for (auto& p : r) p = std::make_unique<Recorder>(spec.total());
  return r;
}

template <class T>
void make_receivers(Receivers& receivers, Participants& parts, const Options& o, const StreamSpec& spec,
                    Recorders& recorders) {
  receivers[0] = std::make_unique<SdkReceiver<T>>(*parts.sdk, topic_name(o, spec, 0), spec, *recorders[0]);
  receivers[1] = std::make_unique<RawReceiver<RawListenerReader<T>>>(*parts.raw, topic_name(o, spec, 1), spec,
                                                                     *recorders[1]);
  receivers[2] = std::make_unique<RawReceiver<RawWaitSetReader<T>>>(*parts.raw, topic_name(o, spec, 2), spec,
                                                                    *recorders[2]);
}

bool all_matched(const Senders& s) {
  return std::all_of(s.begin(), s.end(), [](const auto& x) { return x->matched() >= 1; });
}
bool all_matched(const Receivers& r) {
  return std::all_of(r.begin(), r.end(), [](const auto& x) { return x->matched() >= 1; });
}
bool all_received(const Recorders& r) {
  return std::all_of(r.begin(), r.end(), [](const auto& x) { return x->received() == x->total(); });
}

// The paced, interleaved stream: rounds of kImpls slots, one sample per slot, slot j of each
// round for implementation j. Each sender publishes from a thread of its own (the SDK from
// its executor's timer), which wakes once per round.
bool drive(Senders& senders, const StreamSpec& spec) {
  const auto round = spec.period * kImpls;
  const auto t0 = SteadyClock::now() + round + 20ms;
  for (int j = kImpls - 1; j >= 0; --j) senders[j]->arm(t0 + spec.period * j, round, spec.total());
  const auto timeout = std::chrono::duration_cast<std::chrono::milliseconds>(round * spec.total() + 5s);
  const bool finished = wait_until([&] {
    return std::all_of(senders.begin(), senders.end(), [](const auto& x) { return x->finished(); });
  }, timeout);
  for (auto& x : senders) x->disarm();
  return finished;
}

// ---------------------------------------------------------------------------------------------
// Results.

struct ImplResult {
  std::vector<std::int64_t> latency_ns;  // measured samples received
  LatencyStats stats;
  std::uint64_t sent = 0;        // measured samples written
  std::uint64_t received = 0;    // measured samples received
  std::uint64_t failed = 0;      // writes/loans refused (all samples)
  std::uint64_t invalid = 0;     // taken but overwritten (raw) / dropped as the SDK reports (sdk)
  std::uint64_t duplicates = 0;  // received twice, or unknown sequence numbers
  std::vector<std::uint64_t> missing;  // the first few measured sequence numbers not received
};

struct CaseResult {
  StreamSpec spec;
  std::string error;
  std::array<ImplResult, kImpls> impl;
  // With --repeat: the p50 ratios sdk/raw-listener and sdk/raw-waitset of each repetition.
  std::vector<double> ratio_l, ratio_w;
  bool delivered() const {
    return error.empty() && std::all_of(impl.begin(), impl.end(), [](const ImplResult& r) { return r.received > 0; });
  }
};

void collect(CaseResult& result, const Senders& senders, const Recorders& recorders,
             const std::array<std::uint64_t, kImpls>& sdk_dropped) {
  for (int i = 0; i < kImpls; ++i) {
    ImplResult& r = result.impl[i];
    const auto latency = recorders[i]->snapshot();
    r.latency_ns = measured(latency, result.spec.warmup);
    for (std::size_t seq = result.spec.warmup; seq < latency.size() && r.missing.size() < 4; ++seq) {
      if (latency[seq] < 0) r.missing.push_back(seq);
    }
    r.stats = stats_of(r.latency_ns);
    r.received = r.stats.count;
    r.sent = senders[i] ? senders[i]->sent() : 0;
    r.failed = senders[i] ? senders[i]->failed() : 0;
    r.invalid = i == 0 ? sdk_dropped[0] : recorders[i]->invalid();
    r.duplicates = recorders[i]->duplicates();
  }
}

double p50_ratio(const LatencyStats& a, const LatencyStats& b) {
  return (a.count == 0 || b.count == 0 || b.p50_us <= 0) ? 0.0 : a.p50_us / b.p50_us;
}

// Pools the samples and counts of one more repetition into `total`.
void merge(CaseResult& total, const CaseResult& one) {
  if (total.error.empty()) total.error = one.error;
  for (int i = 0; i < kImpls; ++i) {
    ImplResult& t = total.impl[i];
    const ImplResult& r = one.impl[i];
    t.latency_ns.insert(t.latency_ns.end(), r.latency_ns.begin(), r.latency_ns.end());
    t.stats = stats_of(t.latency_ns);
    t.sent += r.sent;
    t.received += r.received;
    t.failed += r.failed;
    t.invalid += r.invalid;
    t.duplicates += r.duplicates;
    if (t.missing.empty()) t.missing = r.missing;
  }
  total.ratio_l.push_back(p50_ratio(one.impl[0].stats, one.impl[1].stats));
  total.ratio_w.push_back(p50_ratio(one.impl[0].stats, one.impl[2].stats));
}

// ---------------------------------------------------------------------------------------------
// Case (a): everything in this process.

template <class T>
CaseResult run_in_process(const Options& o, const StreamSpec& spec) {
  CaseResult result{spec, {}, {}};
  Recorders recorders = make_recorders(spec);
  std::array<std::uint64_t, kImpls> dropped{};
  Participants parts;
  make_participants(parts, o, "bench_a");
  Senders senders;
  Receivers receivers;
  make_receivers<T>(receivers, parts, o, spec, recorders);
  make_senders<T>(senders, parts, o, spec);
  const auto timeout = std::chrono::milliseconds(static_cast<int>(o.match_timeout_s * 1000));
  if (!wait_until([&] { return all_matched(senders) && all_matched(receivers); }, timeout)) {
    result.error = "endpoints did not match";
  } else {
    if (!drive(senders, spec)) {
      result.error = g_interrupted.load() ? "interrupted" : "a sender did not publish every sample in time";
    }
    wait_until([&] { return all_received(recorders); }, 500ms);
  }
  dropped[0] = receivers[0]->dropped();
  for (auto& r : receivers) r.reset();
  collect(result, senders, recorders, dropped);
  return result;
}

// ---------------------------------------------------------------------------------------------
// Cases (b) and (c): a receiver process.

// Reads lines from a file descriptor, with a timeout.
class LineReader {
 public:
  explicit LineReader(int fd) : fd_(fd) {}
  // nullopt on timeout or end of file.
  std::optional<std::string> read_line(std::chrono::milliseconds timeout) {
    const auto deadline = SteadyClock::now() + timeout;
    for (;;) {
      if (const auto nl = buffer_.find('\n'); nl != std::string::npos) {
        std::string line = buffer_.substr(0, nl);
        buffer_.erase(0, nl + 1);
        return line;
      }
      const auto left = std::chrono::duration_cast<std::chrono::milliseconds>(deadline - SteadyClock::now());
      if (left.count() <= 0) return std::nullopt;
      pollfd p{fd_, POLLIN, 0};
      const int rc = ::poll(&p, 1, static_cast<int>(left.count()));
      if (rc < 0 && errno == EINTR && !g_interrupted.load()) continue;
      if (rc <= 0) return std::nullopt;
      char chunk[65536];
      const ssize_t got = ::read(fd_, chunk, sizeof chunk);
      if (got < 0 && errno == EINTR) continue;
      if (got <= 0) return std::nullopt;
      buffer_.append(chunk, static_cast<std::size_t>(got));
    }
  }

 private:
  int fd_;
  std::string buffer_;
};

bool write_all(int fd, const std::string& text) {
  std::size_t done = 0;
  while (done < text.size()) {
    const ssize_t n = ::write(fd, text.data() + done, text.size() - done);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) return false;
    done += static_cast<std::size_t>(n);
  }
  return true;
}

// This binary, re-executed in the receiver role: stdin is the control pipe, fd 3 the report.
class ChildProcess {
 public:
  explicit ChildProcess(const std::vector<std::string>& args) {
    int control[2], report[2];
    if (::pipe2(control, O_CLOEXEC) != 0 || ::pipe2(report, O_CLOEXEC) != 0) throw std::runtime_error("pipe failed");
    // Keep the pipe ends away from 0..3, which the file actions below overwrite.
    auto lift = [](int& fd) {
      const int moved = ::fcntl(fd, F_DUPFD_CLOEXEC, 10);
      ::close(fd);
      fd = moved;
    };
    for (int* fd : {&control[0], &control[1], &report[0], &report[1]}) lift(*fd);
    posix_spawn_file_actions_t actions;
    posix_spawn_file_actions_init(&actions);
    posix_spawn_file_actions_adddup2(&actions, control[0], 0);
    posix_spawn_file_actions_adddup2(&actions, report[1], 3);
    std::vector<char*> argv;
    for (const auto& a : args) argv.push_back(const_cast<char*>(a.c_str()));
    argv.push_back(nullptr);
    const int rc = ::posix_spawn(&pid_, "/proc/self/exe", &actions, nullptr, argv.data(), environ);
    posix_spawn_file_actions_destroy(&actions);
    ::close(control[0]);
    ::close(report[1]);
    control_fd_ = control[1];
    report_fd_ = report[0];
    if (rc != 0) {
      pid_ = -1;
      throw std::runtime_error("posix_spawn failed: " + std::to_string(rc));
    }
    reader_ = std::make_unique<LineReader>(report_fd_);
  }
  ~ChildProcess() {
    close_control();
    if (pid_ > 0) wait(20s);
    if (report_fd_ >= 0) ::close(report_fd_);
  }
  ChildProcess(const ChildProcess&) = delete;
  ChildProcess& operator=(const ChildProcess&) = delete;

  std::optional<std::string> read_line(std::chrono::milliseconds timeout) { return reader_->read_line(timeout); }
  bool send_line(const std::string& line) { return control_fd_ >= 0 && write_all(control_fd_, line + "\n"); }
  // End of file on the child's stdin: it tears down and exits (also when it has not finished).
  void close_control() {
    if (control_fd_ >= 0) ::close(control_fd_);
    control_fd_ = -1;
  }
  // The child's exit status; -1 if it had to be terminated.
  int wait(std::chrono::milliseconds timeout) {
    if (pid_ <= 0) return exit_status_;
    const auto deadline = SteadyClock::now() + timeout;
    int status = 0;
    for (;;) {
      const pid_t r = ::waitpid(pid_, &status, WNOHANG);
      if (r == pid_) break;
      if (SteadyClock::now() > deadline) {
        std::fprintf(stderr, "receiver process %d did not exit; terminating it\n", static_cast<int>(pid_));
        ::kill(pid_, SIGTERM);
        ::waitpid(pid_, &status, 0);
        pid_ = -1;
        exit_status_ = -1;
        return exit_status_;
      }
      std::this_thread::sleep_for(10ms);
    }
    pid_ = -1;
    exit_status_ = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
    return exit_status_;
  }

 private:
  pid_t pid_ = -1;
  int control_fd_ = -1, report_fd_ = -1;
  int exit_status_ = -1;
  std::unique_ptr<LineReader> reader_;
};

std::vector<std::string> child_args(const Options& o, const StreamSpec& spec) {
  return {"lineup_bench_transport",
          "--role=receiver",
          "--run-id=" + o.run_id,
          "--child-case=" + std::string(1, spec.kind),
          std::string("--child-msg=") + msg_name(spec.msg),
          "--report-fd=3",
          "--domain=" + std::to_string(o.domain),
          "--profiles-file=" + o.profiles_file,
          "--profile=" + o.profile,
          "--shm-dir=" + o.shm_dir,
          "--n-cmd=" + std::to_string(o.n_cmd),
          "--n-frame=" + std::to_string(o.n_frame),
          "--warmup-cmd=" + std::to_string(o.warmup_cmd),
          "--warmup-frame=" + std::to_string(o.warmup_frame),
          "--cmd-preset=" + o.cmd_preset,
          "--frame-preset=" + o.frame_preset,
          "--match-timeout=" + std::to_string(o.match_timeout_s)};
}

template <class T>
CaseResult run_two_processes(const Options& o, const StreamSpec& spec) {
  CaseResult result{spec, {}, {}};
  Recorders recorders = make_recorders(spec);
  std::array<std::uint64_t, kImpls> dropped{};
  Participants parts;
  make_participants(parts, o, std::string("bench_") + spec.kind + "_tx");
  Senders senders;
  make_senders<T>(senders, parts, o, spec);
  const auto timeout = std::chrono::milliseconds(static_cast<int>(o.match_timeout_s * 1000));
  {
    ChildProcess child(child_args(o, spec));
    const auto ready = child.read_line(timeout + 10s);
    if (!ready || *ready != "ready") {
      result.error = ready ? *ready : "receiver process not ready";
    } else if (!wait_until([&] { return all_matched(senders); }, timeout)) {
      result.error = "writers did not match the receiver process";
    } else {
      if (!drive(senders, spec)) {
        result.error = g_interrupted.load() ? "interrupted" : "a sender did not publish every sample in time";
      }
      std::this_thread::sleep_for(50ms);
      child.send_line("done");
      // "impl <i> <invalid> <dropped> <duplicates> <total> <latency_ns or -1>..." per stream, then "end".
      for (;;) {
        const auto line = child.read_line(20s);
        if (!line) {
          result.error = "receiver process sent no result";
          break;
        }
        if (*line == "end") break;
        std::istringstream in(*line);
        std::string word;
        int i = -1;
        std::uint64_t invalid = 0, sdk_dropped = 0, duplicates = 0;
        std::size_t total = 0;
        in >> word >> i >> invalid >> sdk_dropped >> duplicates >> total;
        if (word != "impl" || i < 0 || i >= kImpls || total != spec.total()) {
          result.error = "bad report line from the receiver process: " + line->substr(0, 80);
          break;
        }
        std::vector<std::int64_t> latency(total, -1);
        for (auto& v : latency) in >> v;
        recorders[i]->restore(std::move(latency), invalid, duplicates);
        dropped[i] = sdk_dropped;
      }
    }
    child.close_control();
    if (const int status = child.wait(20s); status != 0 && result.error.empty()) {
      result.error = "receiver process exited with status " + std::to_string(status);
    }
  }
  collect(result, senders, recorders, dropped);
  return result;
}

template <class T>
int receiver_role(const Options& o, const StreamSpec& spec) {
  LineReader control(0);
  auto report = [&](const std::string& text) { return write_all(o.report_fd, text); };
  Recorders recorders = make_recorders(spec);
  std::array<std::uint64_t, kImpls> dropped{};
  {
    Participants parts;
    make_participants(parts, o, std::string("bench_") + spec.kind + "_rx");
    Receivers receivers;
    make_receivers<T>(receivers, parts, o, spec, recorders);
    const auto timeout = std::chrono::milliseconds(static_cast<int>(o.match_timeout_s * 1000));
    if (!wait_until([&] { return all_matched(receivers); }, timeout)) {
      report("receiver process: readers did not match\n");
      return 1;
    }
    report("ready\n");
    // The stream lasts total * 3 periods; "done" (or end of file) ends it.
    const auto expected = spec.period * static_cast<long>(spec.total() * kImpls);
    const auto line = control.read_line(std::chrono::duration_cast<std::chrono::milliseconds>(expected) + 60s);
    if (!line || *line != "done") return 1;
    wait_until([&] { return all_received(recorders); }, 500ms);
    for (int i = 0; i < kImpls; ++i) dropped[i] = receivers[i]->dropped();
  }
  for (int i = 0; i < kImpls; ++i) {
    std::string text = "impl " + std::to_string(i) + " " + std::to_string(recorders[i]->invalid()) + " " +
                       std::to_string(dropped[i]) + " " + std::to_string(recorders[i]->duplicates()) + " " +
                       std::to_string(spec.total());
    for (const std::int64_t v : recorders[i]->snapshot()) text += " " + std::to_string(v);
    report(text + "\n");
  }
  report("end\n");
  return 0;
}

// ---------------------------------------------------------------------------------------------
// How busy the machine was: latencies mean little when other processes compete for the CPUs.

struct CpuSample {
  double busy_s = 0;   // all CPUs, everything but idle and iowait
  double steal_s = 0;  // taken by the hypervisor
  double total_s = 0;
  double own_s = 0;  // this process and its waited-for children
};

CpuSample cpu_sample() {
  CpuSample c;
  std::ifstream stat("/proc/stat");
  std::string cpu;
  unsigned long long user = 0, nice = 0, system = 0, idle = 0, iowait = 0, irq = 0, softirq = 0, steal = 0;
  stat >> cpu >> user >> nice >> system >> idle >> iowait >> irq >> softirq >> steal;
  const double tick = static_cast<double>(::sysconf(_SC_CLK_TCK));
  c.busy_s = static_cast<double>(user + nice + system + irq + softirq + steal) / tick;
  c.steal_s = static_cast<double>(steal) / tick;
  c.total_s = static_cast<double>(user + nice + system + idle + iowait + irq + softirq + steal) / tick;
  auto seconds = [](const timeval& t) { return static_cast<double>(t.tv_sec) + static_cast<double>(t.tv_usec) / 1e6; };
  for (const int who : {RUSAGE_SELF, RUSAGE_CHILDREN}) {
    rusage u{};
    ::getrusage(who, &u);
    c.own_s += seconds(u.ru_utime) + seconds(u.ru_stime);
  }
  return c;
}

void print_cpu_use(const CpuSample& before, const CpuSample& after) {
  const double total = after.total_s - before.total_s;
  if (total <= 0) return;
  const double own = after.own_s - before.own_s;
  const double others = std::max(0.0, after.busy_s - before.busy_s - own);
  const double steal = after.steal_s - before.steal_s;
  std::printf("\nCPU time during the run (%ld CPUs): this benchmark %.0f%%, other processes %.0f%%, steal %.0f%%%s\n",
              ::sysconf(_SC_NPROCESSORS_ONLN), 100 * own / total, 100 * others / total, 100 * steal / total,
              others / total > 0.05 ? "  -- the machine was not quiet: take the figures with care" : "");
}

// ---------------------------------------------------------------------------------------------
// Printing.

std::string qos_summary(QosPreset preset, const msg::TypeInfo& type, const std::string& shm_dir) {
  namespace dds = eprosima::fastdds::dds;
  const dds::DataWriterQos w = writer_qos(preset, type, shm_dir);
  const dds::DataReaderQos r = reader_qos(preset, type, shm_dir);
  std::ostringstream s;
  s << (w.reliability().kind == dds::RELIABLE_RELIABILITY_QOS ? "reliable" : "best effort") << ", "
    << (w.durability().kind == dds::VOLATILE_DURABILITY_QOS ? "volatile" : "transient local") << ", keep "
    << (w.history().kind == dds::KEEP_LAST_HISTORY_QOS ? "last " + std::to_string(w.history().depth) : "all")
    << ", max_samples " << w.resource_limits().max_samples << " (reader " << r.resource_limits().max_samples
    << "), extra_samples " << w.resource_limits().extra_samples << ", data-sharing ";
  switch (w.data_sharing().kind()) {
    case dds::DataSharingKind::AUTO: s << "automatic"; break;
    case dds::DataSharingKind::ON: s << "on"; break;
    case dds::DataSharingKind::OFF: s << "off"; break;
  }
  return s.str();
}

std::string case_label(const StreamSpec& s) {
  const char* where = s.kind == 'a' ? "(a) 1 process" : s.kind == 'b' ? "(b) 2 processes" : "(c) 2 proc zero-copy";
  std::string what = s.msg == Msg::kCommand ? "64 B " : "frame";
  return std::string(where) + ", " + what + (s.loan() ? " loan" : " copy");
}

std::string p50_p99(const LatencyStats& s) {
  if (s.count == 0) return "-";
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.1f / %.1f", s.p50_us, s.p99_us);
  return buf;
}

std::string ratio(const LatencyStats& sdk, const LatencyStats& raw) {
  if (sdk.count == 0 || raw.count == 0 || raw.p50_us <= 0 || raw.p99_us <= 0) return "-";
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.2f / %.2f", sdk.p50_us / raw.p50_us, sdk.p99_us / raw.p99_us);
  return buf;
}

void print_table(const std::vector<CaseResult>& results) {
  std::printf("\n%-32s %-18s %-22s %-21s %-13s %-13s\n", "case", "sdk p50/p99 (us)", "raw-listener p50/p99",
              "raw-waitset p50/p99", "sdk/raw-l", "sdk/raw-w");
  for (const auto& r : results) {
    std::printf("%-32s %-18s %-22s %-21s %-13s %-13s%s\n", case_label(r.spec).c_str(),
                p50_p99(r.impl[0].stats).c_str(), p50_p99(r.impl[1].stats).c_str(),
                p50_p99(r.impl[2].stats).c_str(), ratio(r.impl[0].stats, r.impl[1].stats).c_str(),
                ratio(r.impl[0].stats, r.impl[2].stats).c_str(), r.error.empty() ? "" : "  ERROR");
  }
  std::printf("(ratios: p50 ratio / p99 ratio; goal <= 1.10)\n");

  if (!results.empty() && results.front().ratio_w.size() > 1) {
    auto spread = [](std::vector<double> v) {
      std::sort(v.begin(), v.end());
      char buf[64];
      std::snprintf(buf, sizeof buf, "%.2f / %.2f / %.2f", v.front(), v[v.size() / 2], v.back());
      return std::string(buf);
    };
    std::printf("\n%-32s %-24s %-24s\n", "p50 ratio of each repetition", "sdk/raw-l min/med/max",
                "sdk/raw-w min/med/max");
    for (const auto& r : results) {
      std::printf("%-32s %-24s %-24s\n", case_label(r.spec).c_str(), spread(r.ratio_l).c_str(),
                  spread(r.ratio_w).c_str());
    }
  }

  std::printf("\n%-32s %-24s %-24s %-24s\n", "deliveries (received/sent)", "sdk", "raw-listener", "raw-waitset");
  for (const auto& r : results) {
    std::printf("%-32s", case_label(r.spec).c_str());
    for (int i = 0; i < kImpls; ++i) {
      const ImplResult& x = r.impl[i];
      std::string cell = std::to_string(x.received) + "/" + std::to_string(x.sent);
      const std::uint64_t lost = x.sent > x.received ? x.sent - x.received : 0;
      cell += " lost " + std::to_string(lost);
      if (x.invalid > 0) cell += (i == 0 ? " drop " : " ovw ") + std::to_string(x.invalid);
      if (x.failed > 0) cell += " fail " + std::to_string(x.failed);
      if (x.duplicates > 0) cell += " dup " + std::to_string(x.duplicates);
      std::printf(" %-24s", cell.c_str());
    }
    std::printf("\n");
    for (int i = 0; i < kImpls; ++i) {
      if (r.impl[i].missing.empty()) continue;
      std::printf("  %s: first sequence numbers not received (of %zu):", kImplNames[i], r.spec.total());
      for (const auto seq : r.impl[i].missing) std::printf(" %llu", static_cast<unsigned long long>(seq));
      std::printf("\n");
    }
    if (!r.error.empty()) std::printf("  error: %s\n", r.error.c_str());
  }
  std::printf("(lost = sent - received among measured samples; drop = the SDK's Subscription::dropped(), "
              "ovw = taken but overwritten (is_sample_valid false), fail = refused writes or loans)\n");

  const CaseResult* zc_cmd = nullptr;
  const CaseResult* zc_frame = nullptr;
  for (const auto& r : results) {
    if (r.spec.kind == 'c') (r.spec.msg == Msg::kCommand ? zc_cmd : zc_frame) = &r;
  }
  if (zc_cmd != nullptr && zc_frame != nullptr) {
    std::printf("\nzero-copy path (c), frame p50 / 64 B p50 (goal <= 1.5):");
    for (int i = 0; i < kImpls; ++i) {
      const auto& c = zc_cmd->impl[i].stats;
      const auto& f = zc_frame->impl[i].stats;
      if (c.count > 0 && f.count > 0 && c.p50_us > 0) {
        std::printf("  %s %.2f", kImplNames[i], f.p50_us / c.p50_us);
      } else {
        std::printf("  %s -", kImplNames[i]);
      }
    }
    std::printf("\n");
    if (zc_cmd->spec.preset != zc_frame->spec.preset) {
      std::printf("(the 64 B stream uses preset %s, the frames %s: for a like-for-like ratio run with "
                  "--cmd-preset %s)\n", zc_cmd->spec.preset_name.c_str(), zc_frame->spec.preset_name.c_str(),
                  zc_frame->spec.preset_name.c_str());
    }
  }
}

template <class T>
CaseResult run_case(const Options& o, const StreamSpec& spec) {
  std::fflush(stdout);
  try {
    return spec.kind == 'a' ? run_in_process<T>(o, spec) : run_two_processes<T>(o, spec);
  } catch (const std::exception& e) {
    CaseResult r{spec, e.what(), {}};
    return r;
  }
}

std::string env_or(const char* name, const std::string& fallback) {
  const char* v = std::getenv(name);
  return (v != nullptr && *v != '\0') ? std::string(v) : fallback;
}

int run(int argc, char** argv) {
  Options o;
  CLI::App app{"One-way latency through the Lineup SDK and through raw Fast DDS (same QoS, same profile)"};
  app.option_defaults()->always_capture_default();
  app.add_flag("--quick", o.quick, "few samples (the ctest smoke test)");
  const std::string env_domain = env_or("LINEUP_DOMAIN", "");
  if (!env_domain.empty()) o.domain = std::stoi(env_domain);
  app.add_option("--domain", o.domain, "DDS domain id (default: $LINEUP_DOMAIN, else 66)")->check(CLI::Range(0, 232));
  app.add_option("--profiles-file", o.profiles_file, "DDS profiles file (default: the SDK's)");
  app.add_option("--profile", o.profile, "participant profile (default: $LINEUP_DDS_PROFILE, else lineup_loopback)");
  app.add_option("--shm-dir", o.shm_dir, "data-sharing directory (default: $LINEUP_SHM_DIR, else /dev/shm/lineup_bench_<pid>)");
  app.add_option("--cases", o.cases, "which cases to run, e.g. abc");
  auto* n_cmd = app.add_option("--n-cmd", o.n_cmd, "measured 64 B samples per implementation");
  auto* n_frame = app.add_option("--n-frame", o.n_frame, "measured frames per implementation");
  auto* w_cmd = app.add_option("--warmup-cmd", o.warmup_cmd, "discarded 64 B samples per implementation");
  auto* w_frame = app.add_option("--warmup-frame", o.warmup_frame, "discarded frames per implementation");
  app.add_option("--period-cmd-us", o.period_cmd_us, "gap between two 64 B samples (all implementations)")
      ->check(CLI::Range(100, 1000000));
  app.add_option("--period-frame-us", o.period_frame_us, "gap between two frames (all implementations)")
      ->check(CLI::Range(100, 1000000));
  const auto presets = CLI::IsMember({"sensor", "state", "command", "event"});
  app.add_option("--cmd-preset", o.cmd_preset, "QoS preset of the 64 B stream")->check(presets);
  app.add_option("--frame-preset", o.frame_preset, "QoS preset of the frame stream")->check(presets);
  app.add_option("--repeat", o.repeat, "run every case this many times (fresh participants, threads and "
                                      "processes each time) and pool the samples")
      ->check(CLI::Range(1, 100));
  app.add_option("--match-timeout", o.match_timeout_s, "seconds to wait for endpoints to match");
  auto* hidden = app.add_option_group("");  // the receiver role, for the parent only
  hidden->add_option("--role", o.role);
  hidden->add_option("--run-id", o.run_id);
  hidden->add_option("--child-case", o.child_case);
  hidden->add_option("--child-msg", o.child_msg);
  hidden->add_option("--report-fd", o.report_fd);
  CLI11_PARSE(app, argc, argv);

  if (o.quick) {
    if (n_cmd->count() == 0) o.n_cmd = 50;
    if (n_frame->count() == 0) o.n_frame = 20;
    if (w_cmd->count() == 0) o.warmup_cmd = 10;
    if (w_frame->count() == 0) o.warmup_frame = 5;
  }
  if (o.n_cmd == 0 || o.n_frame == 0) {
    std::fprintf(stderr, "--n-cmd and --n-frame must be positive\n");
    return 2;
  }
  if (o.profiles_file.empty()) o.profiles_file = default_profiles_file();
  if (o.profile.empty()) o.profile = env_or("LINEUP_DDS_PROFILE", "lineup_loopback");
  if (o.shm_dir.empty()) o.shm_dir = env_or("LINEUP_SHM_DIR", "/dev/shm/lineup_bench_" + std::to_string(::getpid()));
  if (o.run_id.empty()) o.run_id = std::to_string(::getpid());

  if (o.role == "receiver") {
    if (o.report_fd < 0 || o.child_case.size() != 1) return 2;
    // A Ctrl-C reaches the whole process group: the parent ends this process (end of file on
    // stdin), after it has been torn down properly.
    ::signal(SIGINT, SIG_IGN);
    const Msg msg = o.child_msg == "frame" ? Msg::kFrame : Msg::kCommand;
    const StreamSpec spec = make_spec(o, o.child_case[0], msg);
    try {
      return msg == Msg::kFrame ? receiver_role<msg::StereoFrame>(o, spec)
                                : receiver_role<msg::VelocityCommand>(o, spec);
    } catch (const std::exception& e) {
      write_all(o.report_fd, std::string("receiver process: ") + e.what() + "\n");
      return 1;
    }
  }
  if (!o.role.empty()) {
    std::fprintf(stderr, "unknown role '%s'\n", o.role.c_str());
    return 2;
  }
  ::signal(SIGPIPE, SIG_IGN);
  struct sigaction interrupt {};
  interrupt.sa_handler = on_interrupt;
  ::sigaction(SIGINT, &interrupt, nullptr);
  ::sigaction(SIGTERM, &interrupt, nullptr);

  const auto& cmd_type = msg::type_info<msg::VelocityCommand>();
  const auto& frame_type = msg::type_info<msg::StereoFrame>();
  std::printf("lineup_bench_transport: domain %d, profile %s (%s), data-sharing dir %s%s\n", o.domain,
              o.profile.c_str(), o.profiles_file.c_str(), o.shm_dir.c_str(), o.quick ? ", --quick" : "");
  if (o.repeat > 1) std::printf("every case runs %zu times; the table pools their samples\n", o.repeat);
  std::printf("64 B : %.*s, %zu B, %s; preset %s: %s\n", static_cast<int>(cmd_type.name.size()),
              cmd_type.name.data(), cmd_type.size, cmd_type.plain ? "plain" : "not plain", o.cmd_preset.c_str(),
              qos_summary(*preset_from_name(o.cmd_preset), cmd_type, o.shm_dir).c_str());
  std::printf("       %zu measured + %zu warm-up samples per implementation, one sample every %d us\n", o.n_cmd,
              o.warmup_cmd, o.period_cmd_us);
  std::printf("frame: %.*s, %zu B, %s; preset %s: %s\n", static_cast<int>(frame_type.name.size()),
              frame_type.name.data(), frame_type.size, frame_type.plain ? "plain" : "not plain",
              o.frame_preset.c_str(), qos_summary(*preset_from_name(o.frame_preset), frame_type, o.shm_dir).c_str());
  std::printf("       %zu measured + %zu warm-up samples per implementation, one sample every %d us\n", o.n_frame,
              o.warmup_frame, o.period_frame_us);
  std::printf(
      "sdk: Publisher::publish()/loan() from a wall timer on the publisher's executor, callback on the\n"
      "     subscriber's executor; raw writers write from an application thread each;\n"
      "raw-listener: take in on_data_available (Fast DDS thread); raw-waitset: take on a WaitSet thread.\n"
      "The three run interleaved (one sample each in turn) on topics of their own; every reader takes\n"
      "loans and checks is_sample_valid().\n");

  const CpuSample cpu_before = cpu_sample();
  std::vector<CaseResult> results;
  for (const char kind : o.cases) {
    if (kind != 'a' && kind != 'b' && kind != 'c') {
      std::fprintf(stderr, "unknown case '%c' (use a, b, c)\n", kind);
      return 2;
    }
    for (const Msg msg : {Msg::kCommand, Msg::kFrame}) {
      CaseResult pooled{make_spec(o, kind, msg), {}, {}};
      for (std::size_t r = 0; r < o.repeat && !g_interrupted.load(); ++r) {
        Options once = o;
        once.run_id = o.run_id + "r" + std::to_string(r);  // topics of their own
        const StreamSpec spec = make_spec(once, kind, msg);
        std::printf("running %s%s ...\n", case_label(spec).c_str(),
                    o.repeat > 1 ? (" #" + std::to_string(r + 1)).c_str() : "");
        merge(pooled, msg == Msg::kFrame ? run_case<msg::StereoFrame>(once, spec)
                                         : run_case<msg::VelocityCommand>(once, spec));
      }
      results.push_back(std::move(pooled));
      if (g_interrupted.load()) break;
    }
    if (g_interrupted.load()) break;
  }
  print_table(results);
  print_cpu_use(cpu_before, cpu_sample());
  const bool all_delivered =
      std::all_of(results.begin(), results.end(), [](const CaseResult& r) { return r.delivered(); });
  if (g_interrupted.load()) {
    std::printf("\ninterrupted\n");
    return 130;
  }
  if (!all_delivered) std::printf("\nFAILED: some streams delivered no sample at all\n");
  return all_delivered ? 0 : 1;
}

}  // namespace
}  // namespace lineup::bench

int main(int argc, char** argv) { return lineup::bench::run(argc, argv); }
