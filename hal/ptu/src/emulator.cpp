#include "lineup/hal/ptu/emulator.hpp"

#include <poll.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <deque>
#include <mutex>
#include <random>
#include <set>
#include <thread>

#include "lineup/hal/serial/serial_port.hpp"

namespace lineup::hal::ptu {

using SteadyClock = std::chrono::steady_clock;

struct Emulator::Impl {
  explicit Impl(EmulatorOptions o) : options(o), rng(o.seed) { power_up(); }

  EmulatorOptions options;
  serial::PseudoTerminal pty;
  mutable std::mutex mutex;
  EmulatorState s;
  std::string token;
  std::vector<std::string> log;
  std::deque<std::pair<SteadyClock::time_point, std::string>> out;
  std::mt19937 rng;
  double drop = 0, corrupt = 0;
  std::chrono::milliseconds delay{0};
  bool silent = false, hung = false, needs_reset = false;
  bool awaiting = false;
  SteadyClock::time_point reset_done{};
  std::atomic<bool> stop{false};
  std::thread thread;

  void power_up() {
    s = EmulatorState{};
    s.pan_speed = s.tilt_speed = options.default_speed;
    token.clear();
    awaiting = false;
  }

  void reply(const std::string& text) { out.emplace_back(SteadyClock::now() + delay, text); }
  void ok() { reply("*\r\n"); }
  void value(const char* what, double v) {
    char num[32];
    if (v == std::floor(v) && std::abs(v) < 1e9) {
      std::snprintf(num, sizeof num, "%ld", static_cast<long>(v));
    } else {
      std::snprintf(num, sizeof num, "%.4f", v);  // as the manual shows: 185.1428
    }
    char buf[128];
    if (s.terse) {
      std::snprintf(buf, sizeof buf, "* %s\r\n", num);
    } else {
      std::snprintf(buf, sizeof buf, "* %s is %s\r\n", what, num);
    }
    reply(buf);
  }
  void error(const std::string& text) { reply("! " + text + "\r\n"); }

  void set_position(bool pan, long v) {
    const long lo = pan ? options.pan_min : options.tilt_min;
    const long hi = pan ? options.pan_max : options.tilt_max;
    const char* axis = pan ? "Pan" : "Tilt";
    if (s.limits_enabled && v > hi) return error(std::string("Maximum allowable ") + axis + " position is " + std::to_string(hi));
    if (s.limits_enabled && v < lo) return error(std::string("Minimum allowable ") + axis + " position is " + std::to_string(lo));
    (pan ? s.pan_target : s.tilt_target) = v;
    ++s.position_commands;
    ok();
  }
  void set_speed(bool pan, long v) {
    const char* axis = pan ? "Pan" : "Tilt";
    if (v > options.speed_max) return error(std::string(axis) + " speed cannot exceed " + std::to_string(options.speed_max) + " positions/sec");
    if (v < options.speed_min) return error("Motor speed cannot be less than " + std::to_string(options.speed_min) + " pos/sec");
    (pan ? s.pan_speed : s.tilt_speed) = v;
    ok();
  }

  void handle(std::string t) {
    for (auto& c : t) c = static_cast<char>(std::toupper(static_cast<unsigned char>(c)));
    log.push_back(t);
    ++s.commands;
    if (s.resetting) return error("Reset in progress");
    std::size_t i = 0;
    while (i < t.size() && std::isalpha(static_cast<unsigned char>(t[i])) != 0) ++i;
    const std::string name = t.substr(0, i);
    const std::string arg = t.substr(i);
    bool has_arg = !arg.empty();
    long v = 0;
    if (has_arg) {
      char* end = nullptr;
      v = std::strtol(arg.c_str(), &end, 10);
      if (end == arg.c_str() || *end != '\0') return error("Illegal argument");
    }
    const bool pan = !name.empty() && name[0] == 'P';
    if (name == "PP" || name == "TP") {
      if (has_arg) return set_position(pan, v);
      return value(pan ? "Current Pan position" : "Current Tilt position", std::lround(pan ? s.pan : s.tilt));
    }
    if (name == "PO" || name == "TO") {
      if (has_arg) return set_position(pan, (pan ? s.pan_target : s.tilt_target) + v);
      return value("Target offset", (pan ? s.pan_target - std::lround(s.pan) : s.tilt_target - std::lround(s.tilt)));
    }
    if (name == "PS" || name == "TS") {
      if (has_arg) return set_speed(pan, v);
      return value("Desired speed", pan ? s.pan_speed : s.tilt_speed);
    }
    if (has_arg && (name == "PA" || name == "TA" || name == "PB" || name == "TB")) return ok();
    if (has_arg) return error("Illegal argument");
    static const std::set<std::string> kQueries{"PR", "TR", "PN", "PX", "TN", "TX", "PL", "PU", "TL", "TU"};
    if (needs_reset && kQueries.count(name) != 0) {
      return error("Axis not calibrated: reset the unit");
    }
    if (name == "PR" || name == "TR") return value("Resolution in seconds arc per position", options.arcsec_per_pos);
    if (name == "PN") return value("Minimum Pan position", options.pan_min);
    if (name == "PX") return value("Maximum Pan position", options.pan_max);
    if (name == "TN") return value("Minimum Tilt position", options.tilt_min);
    if (name == "TX") return value("Maximum Tilt position", options.tilt_max);
    if (name == "PL" || name == "TL") return value("Minimum speed", options.speed_min);
    if (name == "PU" || name == "TU") return value("Maximum speed", options.speed_max);
    if (name == "FT") { s.terse = true; return ok(); }
    if (name == "FV") { s.terse = false; return ok(); }
    if (name == "ED") { s.echo = false; return ok(); }
    if (name == "EE") { s.echo = true; return ok(); }
    if (name == "CI" || name == "CV") return ok();
    if (name == "I") { s.immediate = true; return ok(); }
    if (name == "S") { s.immediate = false; return ok(); }
    if (name == "LE") { s.limits_enabled = true; return ok(); }
    if (name == "LD") { s.limits_enabled = false; return ok(); }
    if (name == "A") { awaiting = true; return; }
    if (name == "H" || name == "HP" || name == "HT") {
      if (name != "HT") s.pan_target = std::lround(s.pan);
      if (name != "HP") s.tilt_target = std::lround(s.tilt);
      return ok();
    }
    if (name == "R") {
      s.resetting = true;
      ++s.resets;
      s.pan_target = s.tilt_target = 0;
      reset_done = SteadyClock::now() + std::chrono::milliseconds(static_cast<long>(options.reset_s * 1000));
      return;
    }
    if (name == "V") return reply("* Pan-Tilt Controller emulator (Lineup)\r\n");
    return error("Illegal command");
  }

  void input(const std::uint8_t* data, long n) {
    for (long k = 0; k < n; ++k) {
      const char c = static_cast<char>(data[k]);
      if (s.echo) reply(std::string(1, c));
      if (c == ' ' || c == '\r' || c == '\n') {
        if (!token.empty()) handle(token);
        token.clear();
      } else if (token.size() < 64) {
        token.push_back(c);
      }
    }
  }

  void move(double dt) {
    auto step = [&](double& pos, long target, long speed, long lo, long hi, char axis) {
      const double d = static_cast<double>(target) - pos;
      const double max_step = static_cast<double>(speed) * dt;
      pos += std::clamp(d, -max_step, max_step);
      // With soft limits off a target beyond the travel stops at the hard stop and reports it.
      if (pos > hi || pos < lo) {
        pos = std::clamp(pos, static_cast<double>(lo), static_cast<double>(hi));
        if (axis == 'P') s.pan_target = std::lround(pos); else s.tilt_target = std::lround(pos);
        reply(std::string("!") + axis + "\r\n");
      }
    };
    step(s.pan, s.pan_target, s.pan_speed, options.pan_min, options.pan_max, 'P');
    step(s.tilt, s.tilt_target, s.tilt_speed, options.tilt_min, options.tilt_max, 'T');
    if (s.resetting && SteadyClock::now() >= reset_done) {
      s.resetting = false;
      needs_reset = false;
      s.pan = s.tilt = 0;
      reply("!T!T!P!P*\r\n");
    }
    if (awaiting && std::lround(s.pan) == s.pan_target && std::lround(s.tilt) == s.tilt_target) {
      awaiting = false;
      ok();
    }
  }

  void run() {
    const int fd = pty.master_fd();
    auto last = SteadyClock::now();
    std::uniform_real_distribution<double> u(0.0, 1.0);
    std::uniform_int_distribution<int> bit(0, 7);
    while (!stop) {
      pollfd p{fd, POLLIN, 0};
      ::poll(&p, 1, 2);
      std::uint8_t buf[256];
      long n = 0;
      if ((p.revents & POLLIN) != 0) n = ::read(fd, buf, sizeof buf);
      std::string send;
      {
        std::lock_guard<std::mutex> lock(mutex);
        if (n > 0 && !hung) input(buf, n);
        const auto now = SteadyClock::now();
        const double dt = std::chrono::duration<double>(now - last).count();
        last = now;
        if (!hung) move(dt);
        while (!out.empty() && out.front().first <= now) {
          if (!silent && !hung) {
            for (char c : out.front().second) {
              if (drop > 0 && u(rng) < drop) continue;
              if (corrupt > 0 && u(rng) < corrupt) c = static_cast<char>(c ^ (1 << bit(rng)));
              send.push_back(c);
            }
          }
          out.pop_front();
        }
      }
      std::size_t done = 0;
      while (done < send.size() && !stop) {
        const ssize_t w = ::write(fd, send.data() + done, send.size() - done);
        if (w > 0) {
          done += static_cast<std::size_t>(w);
        } else {
          pollfd q{fd, POLLOUT, 0};
          ::poll(&q, 1, 5);
        }
      }
    }
  }
};

Emulator::Emulator(EmulatorOptions options) : impl_(std::make_unique<Impl>(options)) {
  impl_->thread = std::thread([this] { impl_->run(); });
}

Emulator::~Emulator() {
  impl_->stop = true;
  impl_->thread.join();
}

const std::string& Emulator::path() const { return impl_->pty.slave_path(); }

void Emulator::set_drop_rate(double p) { std::lock_guard<std::mutex> l(impl_->mutex); impl_->drop = p; }
void Emulator::set_corrupt_rate(double p) { std::lock_guard<std::mutex> l(impl_->mutex); impl_->corrupt = p; }
void Emulator::set_reply_delay(std::chrono::milliseconds d) { std::lock_guard<std::mutex> l(impl_->mutex); impl_->delay = d; }
void Emulator::set_silent(bool on) { std::lock_guard<std::mutex> l(impl_->mutex); impl_->silent = on; }
void Emulator::set_hung(bool on) {
  std::lock_guard<std::mutex> l(impl_->mutex);
  impl_->hung = on;
  impl_->out.clear();
}
void Emulator::inject_limit(char axis) {
  std::lock_guard<std::mutex> l(impl_->mutex);
  impl_->reply(std::string("!") + (axis == 'T' ? 'T' : 'P') + "\r\n");
}
void Emulator::set_needs_reset(bool on) { std::lock_guard<std::mutex> l(impl_->mutex); impl_->needs_reset = on; }
void Emulator::power_cycle() {
  std::lock_guard<std::mutex> l(impl_->mutex);
  impl_->power_up();
  impl_->out.clear();
}
EmulatorState Emulator::state() const {
  std::lock_guard<std::mutex> l(impl_->mutex);
  return impl_->s;
}
std::vector<std::string> Emulator::received() const {
  std::lock_guard<std::mutex> l(impl_->mutex);
  return impl_->log;
}
void Emulator::clear_received() {
  std::lock_guard<std::mutex> l(impl_->mutex);
  impl_->log.clear();
}

}  // namespace lineup::hal::ptu
