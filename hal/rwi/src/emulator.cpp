#include "lineup/hal/rwi/emulator.hpp"

#include <poll.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <deque>
#include <mutex>
#include <random>
#include <thread>

#include "lineup/hal/rwi/protocol.hpp"
#include "lineup/hal/serial/serial_port.hpp"

namespace lineup::hal::rwi {

using SteadyClock = std::chrono::steady_clock;

namespace {
enum class Mode { kHalt, kPositive, kNegative, kLimp };

struct Axis {
  Mode mode = Mode::kHalt;
  double v = 0;  // signed
  void step(std::uint32_t limit, std::uint32_t accel, double dt) {
    double target = 0;
    if (mode == Mode::kPositive) target = limit;
    if (mode == Mode::kNegative) target = -static_cast<double>(limit);
    if (mode == Mode::kLimp) {
      v = 0;
      return;
    }
    const double a = accel > 0 ? accel : 1e9;
    v += std::clamp(target - v, -a * dt, a * dt);
  }
  std::uint16_t status(std::uint32_t limit) const {
    int phase = 4;  // halt
    if (mode == Mode::kLimp) phase = 5;
    else if (mode != Mode::kHalt) phase = std::abs(std::abs(v) - limit) < 1 ? 2 : 1;
    else if (std::abs(v) > 0) phase = 3;
    return static_cast<std::uint16_t>((phase << 13) | (v < 0 ? 0x0800 : 0));
  }
};
}  // namespace

struct Emulator::Impl {
  explicit Impl(EmulatorOptions o) : options(o), rng(o.seed) {}
  EmulatorOptions options;
  serial::PseudoTerminal pty;
  mutable std::mutex mutex;
  EmulatorState s;
  Axis trans, rot;
  std::uint16_t bumps = 0xFFFF;
  std::uint32_t clock = 0;
  double clock_frac = 0;
  std::string ascii_line;
  CommandDecoder decoder;
  std::deque<std::pair<SteadyClock::time_point, std::vector<std::uint8_t>>> out;
  std::mt19937 rng;
  double drop = 0, corrupt = 0;
  std::chrono::milliseconds delay{0};
  bool silent = false, hung = false;
  SteadyClock::time_point watchdog_deadline{}, next_report{};
  std::atomic<bool> stop{false};
  std::thread thread;

  void send(const std::vector<std::uint8_t>& payload) {
    if (s.direct_mode) {
      out.emplace_back(SteadyClock::now() + delay, encode_packet(payload));
      return;
    }
    // ASCII mode: the same messages as text (error reports have no known ASCII form).
    std::string text;
    if (payload[0] == op::kStatusData) {
      if (auto r = parse_status(payload)) text = format_ascii_status(*r);
    } else if (payload[0] == op::kWatchdog) {
      text = "%WDT motors stopped\r\n";
    } else if (payload[0] == op::kBatteryVoltage && payload.size() == 5) {
      char buf[32];
      std::snprintf(buf, sizeof buf, "BV %04x\r\n", static_cast<unsigned>((payload[3] << 8) | payload[4]));
      text = buf;
    }
    if (!text.empty()) out.emplace_back(SteadyClock::now() + delay, std::vector<std::uint8_t>(text.begin(), text.end()));
  }

  void report() {
    StatusReport r;
    r.mask = s.status_mask | status_bit::kAlways;
    r.clock = clock;
    r.bumps = bumps;
    r.heading = static_cast<std::uint16_t>(std::lround(s.heading)) % 1024;
    r.trans_velocity = static_cast<std::uint16_t>(std::min(65535.0, std::round(std::abs(trans.v))));
    r.trans_status = trans.status(s.trans_limit);
    r.rot_velocity = static_cast<std::uint16_t>(std::min(65535.0, std::round(std::abs(rot.v))));
    r.rot_status = rot.status(s.rot_limit);
    r.x = static_cast<std::uint16_t>(32768 + std::lround(s.trans_position / 273.0));
    r.y = 32768;
    // Only the fields the host asked for (and that this emulator knows).
    r.mask &= status_bit::kKnown;
    send(build_status(r));
    ++s.reports_sent;
  }

  void command(std::uint8_t opcode, std::uint32_t p) {
    const auto now = SteadyClock::now();
    switch (opcode) {
      case op::kTransVel: s.trans_limit = p & 0xFFFF; break;
      case op::kTransAccel: s.trans_accel = p & 0xFFFF; break;
      case op::kTransHalt: trans.mode = Mode::kHalt; break;
      case op::kTransLimp: trans.mode = Mode::kLimp; break;
      case op::kTransVelPos: trans.mode = Mode::kPositive; ++s.motion_commands; break;
      case op::kTransVelNeg: trans.mode = Mode::kNegative; ++s.motion_commands; break;
      case op::kRotVel: s.rot_limit = p & 0xFFFF; break;
      case op::kRotAccel: s.rot_accel = p & 0xFFFF; break;
      case op::kRotHalt: rot.mode = Mode::kHalt; break;
      case op::kRotLimp: rot.mode = Mode::kLimp; break;
      case op::kRotVelPos: rot.mode = Mode::kPositive; ++s.motion_commands; break;
      case op::kRotVelNeg: rot.mode = Mode::kNegative; ++s.motion_commands; break;
      case op::kKill: trans.mode = rot.mode = Mode::kLimp; break;
      case op::kStatusData: s.status_mask = p; break;
      case op::kStatusPeriod:
        s.status_period = p & 0xFFFF;
        next_report = now;
        break;
      case op::kWatchdog:
        s.watchdog_ticks = p & 0xFFFF;
        ++s.watchdog_rearms;
        watchdog_deadline = now + std::chrono::microseconds(static_cast<long>(s.watchdog_ticks * 1e6 / 256.0));
        break;
      case op::kErrorAck: ++s.acks; break;
      case op::kGetOneReport: report(); break;
      case op::kBatteryVoltage: {
        const auto v = static_cast<std::uint32_t>(std::lround(options.battery_v * 10));
        send({op::kBatteryVoltage, static_cast<std::uint8_t>(v >> 24), static_cast<std::uint8_t>(v >> 16),
              static_cast<std::uint8_t>(v >> 8), static_cast<std::uint8_t>(v)});
        break;
      }
      case 0x09: s.direct_mode = false; break;  // leave direct mode
      default: break;
    }
  }

  void input(const std::uint8_t* data, long n) {
    if (!s.direct_mode) {
      for (long i = 0; i < n; ++i) {
        const char c = static_cast<char>(data[i]);
        if (c == '\r' || c == '\n') {
          if (ascii_line == "DM") {
            s.direct_mode = true;
            decoder = CommandDecoder{};
            // The rest of this read is binary.
            std::vector<CommandDecoder::Command> cmds;
            decoder.feed(data + i + 1, static_cast<std::size_t>(n - i - 1), cmds);
            for (const auto& c2 : cmds) command(c2.opcode, c2.param);
            ascii_line.clear();
            return;
          }
          // An ASCII command: "MN" or "MN hex".
          const auto space = ascii_line.find(' ');
          if (auto opcode = ascii_opcode(ascii_line.substr(0, space))) {
            std::uint32_t param = 0;
            if (space != std::string::npos) param = static_cast<std::uint32_t>(std::strtoul(ascii_line.c_str() + space + 1, nullptr, 16));
            command(*opcode, param);
          }
          ascii_line.clear();
        } else if (ascii_line.size() < 64) {
          ascii_line.push_back(c);
        }
      }
      return;
    }
    std::vector<CommandDecoder::Command> cmds;
    const auto bad = decoder.bad_checksums();
    decoder.feed(data, static_cast<std::size_t>(n), cmds);
    if (decoder.bad_checksums() != bad) {
      s.bad_commands = decoder.bad_checksums();
      send({op::kResync});
    }
    for (const auto& c : cmds) command(c.opcode, c.param);
  }

  void tick(double dt) {
    const auto now = SteadyClock::now();
    trans.step(s.trans_limit, s.trans_accel, dt);
    rot.step(s.rot_limit, s.rot_accel, dt);
    s.trans_velocity = trans.v;
    s.rot_velocity = rot.v;
    s.trans_position += trans.v * dt;
    s.heading = std::fmod(s.heading + rot.v * dt + 1024.0, 1024.0);
    clock_frac += dt * 256.0;
    const auto whole = static_cast<std::uint32_t>(clock_frac);
    clock += whole;
    clock_frac -= whole;
    if (s.watchdog_ticks > 0 && now >= watchdog_deadline) {
      fire_watchdog();
    }
    if (s.status_period > 0 && s.status_mask != 0 && now >= next_report) {
      report();
      next_report = now + std::chrono::microseconds(static_cast<long>(s.status_period * 1e6 / 256.0));
    }
  }

  void fire_watchdog() {
    trans.mode = rot.mode = Mode::kHalt;
    s.watchdog_ticks = 0;  // disarmed until the next WD
    ++s.watchdog_fired;
    send({op::kWatchdog});
  }

  void power_up() {
    s = EmulatorState{};
    trans = rot = Axis{};
    bumps = 0xFFFF;
    ascii_line.clear();
    decoder = CommandDecoder{};
    out.clear();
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
      std::vector<std::uint8_t> bytes;
      {
        std::lock_guard<std::mutex> lock(mutex);
        const auto now = SteadyClock::now();
        const double dt = std::chrono::duration<double>(now - last).count();
        last = now;
        if (hung) {
          out.clear();
        } else {
          if (n > 0) input(buf, n);
          tick(dt);
        }
        while (!out.empty() && out.front().first <= now) {
          if (!silent) {
            for (auto b : out.front().second) {
              if (drop > 0 && u(rng) < drop) continue;
              if (corrupt > 0 && u(rng) < corrupt) b = static_cast<std::uint8_t>(b ^ (1 << bit(rng)));
              bytes.push_back(b);
            }
          }
          out.pop_front();
        }
      }
      std::size_t done = 0;
      while (done < bytes.size() && !stop) {
        const ssize_t w = ::write(fd, bytes.data() + done, bytes.size() - done);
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
void Emulator::set_output_delay(std::chrono::milliseconds d) { std::lock_guard<std::mutex> l(impl_->mutex); impl_->delay = d; }
void Emulator::set_silent(bool on) { std::lock_guard<std::mutex> l(impl_->mutex); impl_->silent = on; }
void Emulator::set_hung(bool on) { std::lock_guard<std::mutex> l(impl_->mutex); impl_->hung = on; }
void Emulator::inject_watchdog() { std::lock_guard<std::mutex> l(impl_->mutex); impl_->fire_watchdog(); }
void Emulator::inject_error(std::uint8_t flags) { std::lock_guard<std::mutex> l(impl_->mutex); impl_->send({op::kError, flags}); }
void Emulator::set_bumps(std::uint16_t word) { std::lock_guard<std::mutex> l(impl_->mutex); impl_->bumps = word; }
void Emulator::power_cycle() { std::lock_guard<std::mutex> l(impl_->mutex); impl_->power_up(); }
EmulatorState Emulator::state() const {
  std::lock_guard<std::mutex> l(impl_->mutex);
  return impl_->s;
}

}  // namespace lineup::hal::rwi
