#include "lineup/hal/ptu/device.hpp"

#include <sys/eventfd.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <deque>
#include <utility>
#include <vector>

#include "lineup/hal/serial/serial_port.hpp"

namespace lineup::hal::ptu {

namespace {

using Clock = std::chrono::steady_clock;
using serial::Millis;

Millis millis(double s) { return Millis(static_cast<long>(std::lround(std::max(0.0, s) * 1000.0))); }

constexpr double kRadPerArcsec = M_PI / (180.0 * 3600.0);

}  // namespace

// The port, the parser and the events it has completed but nobody has taken yet.
class Device::Link {
 public:
  Link(Device& device) : device_(device) {}
  serial::Port port;

  // Sends `cmd` and waits for its reply (limit reports on the way are counted). nullopt on a
  // timeout or an I/O error (io_failed() tells which).
  std::optional<Event> transact(const std::string& cmd) { return transact(cmd, millis(device_.config_.reply_timeout_s)); }
  std::optional<Event> transact(const std::string& cmd, Millis timeout) {
    if (!port.write_all(cmd, Millis(1000))) {
      io_failed_ = true;
      return std::nullopt;
    }
    const auto deadline = Clock::now() + timeout;
    while (true) {
      if (auto e = take_reply()) return e;
      const auto left = std::chrono::duration_cast<Millis>(deadline - Clock::now());
      if (left.count() <= 0 || device_.stop_) return std::nullopt;
      if (!pump(left, -1)) return std::nullopt;
    }
  }
  // Waits for input up to `timeout` (or the wake fd), handling limit reports; replies that
  // nobody asked for are dropped as junk. False on an I/O error.
  bool idle(Millis timeout, int wake_fd) {
    if (!pump(timeout, wake_fd)) return false;
    while (auto e = take_reply()) {
      std::lock_guard<std::mutex> lock(device_.mutex_);
      ++device_.status_.junk_lines;
    }
    return true;
  }
  // Reads for `quiet` and throws the input away.
  void drain(Millis quiet) {
    const auto end = Clock::now() + quiet;
    std::uint8_t buf[256];
    while (Clock::now() < end && !device_.stop_) {
      if (port.read_some(buf, sizeof buf, Millis(10)) < 0) break;
    }
    parser_.reset();
    events_.clear();
  }
  bool io_failed() const { return io_failed_; }
  std::uint64_t junk() const { return parser_.junk_lines(); }

 private:
  bool pump(Millis timeout, int wake_fd) {
    std::uint8_t buf[256];
    const long n = port.read_some(buf, sizeof buf, timeout, wake_fd);
    if (n < 0) {
      io_failed_ = true;
      return false;
    }
    std::vector<Event> got;
    parser_.feed(buf, static_cast<std::size_t>(n), got);
    for (auto& e : got) {
      if (e.kind == Event::Kind::kPanLimit || e.kind == Event::Kind::kTiltLimit) {
        std::lock_guard<std::mutex> lock(device_.mutex_);
        ++device_.status_.limit_reports;
        device_.status_.last_error = e.kind == Event::Kind::kPanLimit ? "pan limit reached" : "tilt limit reached";
      } else {
        events_.push_back(std::move(e));
      }
    }
    std::lock_guard<std::mutex> lock(device_.mutex_);
    device_.status_.junk_lines = junk_base_ + parser_.junk_lines();
    return true;
  }
  std::optional<Event> take_reply() {
    if (events_.empty()) return std::nullopt;
    Event e = std::move(events_.front());
    events_.pop_front();
    return e;
  }

 public:
  std::uint64_t junk_base_ = 0;

 private:
  Device& device_;
  LineParser parser_;
  std::deque<Event> events_;
  bool io_failed_ = false;
};

Device::Device(Config config) : config_(std::move(config)) {
  wake_fd_ = eventfd(0, EFD_NONBLOCK | EFD_CLOEXEC);
  thread_ = std::thread([this] { run(); });
}

Device::~Device() {
  stop_ = true;
  if (wake_fd_ >= 0) {
    const std::uint64_t one = 1;
    [[maybe_unused]] auto w = ::write(wake_fd_, &one, sizeof one);
  }
  if (thread_.joinable()) thread_.join();
  if (wake_fd_ >= 0) ::close(wake_fd_);
}

bool Device::set_target(double pan_rad, double tilt_rad, double pan_speed_radps, double tilt_speed_radps) {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    if (!status_.connected) {
      ++status_.dropped_commands;
      return false;
    }
    pending_ = Target{pan_rad, tilt_rad, pan_speed_radps, tilt_speed_radps, false};
  }
  const std::uint64_t one = 1;
  [[maybe_unused]] auto w = ::write(wake_fd_, &one, sizeof one);
  return true;
}

bool Device::halt() {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    if (!status_.connected) {
      ++status_.dropped_commands;
      return false;
    }
    pending_ = Target{0, 0, 0, 0, true};
  }
  const std::uint64_t one = 1;
  [[maybe_unused]] auto w = ::write(wake_fd_, &one, sizeof one);
  return true;
}

Status Device::status() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return status_;
}

void Device::fail(const std::string& why) {
  std::lock_guard<std::mutex> lock(mutex_);
  if (status_.connected) ++status_.link_failures;
  status_.connected = false;
  status_.moving = false;
  status_.fault = true;
  status_.last_error = why;
  if (pending_) {
    ++status_.dropped_commands;
    pending_.reset();
  }
}

void Device::run() {
  std::uint64_t junk = 0;
  while (!stop_) {
    Link link(*this);
    link.junk_base_ = junk;
    if (!link.port.open(config_.device, config_.baud)) {
      fail(link.port.error());
    } else if (!initialise(link)) {
      fail(link.io_failed() ? link.port.error() : "initialisation failed: " + status().last_error);
    } else {
      serve(link);  // returns on a link failure or stop
    }
    junk = link.junk_base_ + link.junk();
    link.port.close();
    if (stop_) break;
    // Wait before reopening (interrupted by the destructor).
    const auto until = Clock::now() + millis(config_.reconnect_s);
    while (!stop_ && Clock::now() < until) {
      std::uint64_t v;
      [[maybe_unused]] auto r = ::read(wake_fd_, &v, sizeof v);
      std::this_thread::sleep_for(Millis(10));
    }
  }
  std::lock_guard<std::mutex> lock(mutex_);
  status_.connected = false;
}

bool Device::initialise(Link& link) {
  for (int attempt = 0; attempt < 2 && !stop_; ++attempt) {
    // A lone delimiter ends any partial command; then settings, then the unit's own numbers.
    if (!link.port.write_all(std::string(" "), Millis(1000))) return false;
    link.drain(Millis(100));
    bool ok = true;
    for (const char* c : {"FT", "ED", "CI", "I", "LE"}) {
      auto r = link.transact(command(c));
      if (link.io_failed()) return false;
      if (!r || r->kind != Event::Kind::kOk) {
        ok = false;
        std::lock_guard<std::mutex> lock(mutex_);
        status_.last_error = std::string(c) + (r ? ": refused: " + r->text : ": no reply");
        break;
      }
    }
    if (ok) link.drain(Millis(50));  // anything echoed before ED took effect
    double values[10] = {};
    const char* queries[10] = {"PR", "TR", "PN", "PX", "TN", "TX", "PL", "PU", "TL", "TU"};
    for (int i = 0; ok && i < 10; ++i) {
      auto r = link.transact(command(queries[i]));
      if (link.io_failed()) return false;
      std::optional<double> v;
      if (r && r->kind == Event::Kind::kOk) v = reply_number(r->text);
      if (!v) {
        ok = false;
        std::lock_guard<std::mutex> lock(mutex_);
        status_.last_error = std::string(queries[i]) + (r ? ": bad reply '" + r->text + "'" : ": no reply");
        break;
      }
      values[i] = *v;
    }
    if (ok && !(values[0] > 0 && values[1] > 0 && values[2] < values[3] && values[4] < values[5] &&
                values[6] <= values[7] && values[8] <= values[9] && values[7] > 0 && values[9] > 0)) {
      ok = false;
      std::lock_guard<std::mutex> lock(mutex_);
      status_.last_error = "the unit reported inconsistent limits or resolution";
    }
    std::optional<double> pan, tilt;
    if (ok) {
      auto p = link.transact(command("PP"));
      auto t = link.transact(command("TP"));
      if (p && p->kind == Event::Kind::kOk) pan = reply_number(p->text);
      if (t && t->kind == Event::Kind::kOk) tilt = reply_number(t->text);
      ok = pan && tilt;
    }
    if (ok) {
      std::lock_guard<std::mutex> lock(mutex_);
      status_.pan = {std::lround(values[2]), std::lround(values[3]), std::lround(values[6]), std::lround(values[7]),
                     values[0] * kRadPerArcsec};
      status_.tilt = {std::lround(values[4]), std::lround(values[5]), std::lround(values[8]), std::lround(values[9]),
                      values[1] * kRadPerArcsec};
      status_.pan_rad = config_.pan_sign * *pan * status_.pan.rad_per_pos;
      status_.tilt_rad = config_.tilt_sign * *tilt * status_.tilt.rad_per_pos;
      status_.pan_speed_radps = status_.tilt_speed_radps = 0.0;
      status_.connected = true;
      status_.calibrated = true;
      status_.fault = false;
      status_.moving = false;
      status_.halted = false;
      ++status_.connects;
      pending_.reset();  // nothing from before the link came up is sent
      return true;
    }
    if (link.io_failed() || stop_ || attempt > 0) return false;
    // Reset and home, then try once more.
    {
      std::lock_guard<std::mutex> lock(mutex_);
      ++status_.resets;
    }
    if (!link.port.write_all(command("R"), Millis(1000))) return false;
    const auto deadline = Clock::now() + millis(config_.reset_timeout_s);
    bool homed = false;
    while (!stop_ && Clock::now() < deadline) {
      // transact() with an empty command just waits for the next reply.
      auto r = link.transact(std::string(), std::chrono::duration_cast<Millis>(deadline - Clock::now()));
      if (link.io_failed()) break;
      if (r && r->kind == Event::Kind::kOk) {
        homed = true;
        break;
      }
    }
    if (!homed) {
      std::lock_guard<std::mutex> lock(mutex_);
      status_.last_error = "no reply to reset within " + std::to_string(config_.reset_timeout_s) + " s";
      return false;
    }
  }
  return false;
}

bool Device::serve(Link& link) {
  const auto poll_period = millis(1.0 / config_.poll_rate_hz);
  AxisLimits pan, tilt;
  int sign_p = config_.pan_sign, sign_t = config_.tilt_sign;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    pan = status_.pan;
    tilt = status_.tilt;
  }
  long pan_pos = 0, tilt_pos = 0;
  std::optional<long> pan_goal, tilt_goal;
  auto last_poll = Clock::time_point{};
  int timeouts_in_row = 0;
  auto to_pos = [](double rad, int sign, const AxisLimits& l) {
    const double p = rad / (sign * l.rad_per_pos);
    if (!std::isfinite(p)) return l.min_pos;
    return std::clamp(static_cast<long>(std::lround(std::clamp(p, -1e9, 1e9))), l.min_pos, l.max_pos);
  };
  auto to_speed = [](double radps, const AxisLimits& l) {
    if (!(radps > 0) || !std::isfinite(radps)) return l.max_speed;
    return std::clamp(static_cast<long>(std::lround(std::min(radps / l.rad_per_pos, 1e9))), l.min_speed, l.max_speed);
  };
  // One command or query; on a refusal the fault is recorded; false when the link failed.
  auto ask = [&](const std::string& cmd, std::optional<double>* value) {
    auto r = link.transact(cmd);
    if (link.io_failed()) {
      fail(link.port.error());
      return false;
    }
    if (!r) {
      {
        std::lock_guard<std::mutex> lock(mutex_);
        ++status_.timeouts;
      }
      if (++timeouts_in_row >= 2) {
        fail("no reply to '" + cmd.substr(0, cmd.size() - 1) + "'");
        return false;
      }
      link.drain(Millis(50));  // a late reply must not answer the next command
      return true;
    }
    timeouts_in_row = 0;
    if (r->kind == Event::Kind::kError) {
      std::lock_guard<std::mutex> lock(mutex_);
      ++status_.refused;
      status_.fault = true;
      status_.last_error = cmd.substr(0, cmd.size() - 1) + ": " + r->text;
    } else if (value != nullptr) {
      *value = reply_number(r->text);
    }
    return true;
  };

  while (!stop_) {
    std::optional<Target> t;
    {
      std::lock_guard<std::mutex> lock(mutex_);
      t.swap(pending_);
    }
    if (t) {
      if (t->halt) {
        // Where the axes are now (not at the last poll), so that they do not turn back.
        std::optional<double> p, q;
        if (!ask(command("PP"), &p) || !ask(command("TP"), &q)) return false;
        if (p) pan_pos = std::lround(*p);
        if (q) tilt_pos = std::lround(*q);
        pan_goal = pan_pos;
        tilt_goal = tilt_pos;
        if (!ask(command("PP", pan_pos), nullptr) || !ask(command("TP", tilt_pos), nullptr)) return false;
      } else {
        pan_goal = to_pos(t->pan_rad, sign_p, pan);
        tilt_goal = to_pos(t->tilt_rad, sign_t, tilt);
        if (!ask(command("PS", to_speed(t->pan_speed, pan)), nullptr) || !ask(command("PP", *pan_goal), nullptr) ||
            !ask(command("TS", to_speed(t->tilt_speed, tilt)), nullptr) || !ask(command("TP", *tilt_goal), nullptr)) {
          return false;
        }
      }
      std::lock_guard<std::mutex> lock(mutex_);
      ++status_.moves_sent;
      status_.halted = t->halt;
      if (!t->halt && status_.refused == 0) status_.fault = false;
      last_poll = {};  // report the new motion at once
    }
    const auto now = Clock::now();
    if (now - last_poll >= poll_period) {
      std::optional<double> p, q;
      if (!ask(command("PP"), &p) || !ask(command("TP"), &q)) return false;
      const double dt = last_poll == Clock::time_point{} ? 0.0 : std::chrono::duration<double>(now - last_poll).count();
      last_poll = now;
      std::lock_guard<std::mutex> lock(mutex_);
      if (p) {
        const double rad = sign_p * *p * pan.rad_per_pos;
        status_.pan_speed_radps = dt > 0 ? (rad - status_.pan_rad) / dt : 0.0;
        status_.pan_rad = rad;
        pan_pos = std::lround(*p);
      }
      if (q) {
        const double rad = sign_t * *q * tilt.rad_per_pos;
        status_.tilt_speed_radps = dt > 0 ? (rad - status_.tilt_rad) / dt : 0.0;
        status_.tilt_rad = rad;
        tilt_pos = std::lround(*q);
      }
      status_.moving = (pan_goal && *pan_goal != pan_pos) || (tilt_goal && *tilt_goal != tilt_pos);
    }
    const auto wait = std::chrono::duration_cast<Millis>(last_poll + poll_period - Clock::now());
    if (!link.idle(std::max(Millis(1), wait), wake_fd_)) {
      fail(link.port.error());
      return false;
    }
    std::uint64_t v;
    [[maybe_unused]] auto r = ::read(wake_fd_, &v, sizeof v);
  }
  return true;
}

}  // namespace lineup::hal::ptu
