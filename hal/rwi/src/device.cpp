#include "lineup/hal/rwi/device.hpp"

#include <sys/eventfd.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <utility>

#include "lineup/hal/rwi/protocol.hpp"
#include "lineup/hal/serial/serial_port.hpp"

namespace lineup::hal::rwi {

namespace {

using Clock = std::chrono::steady_clock;
using serial::Millis;

Millis millis(double s) { return Millis(static_cast<long>(std::lround(std::max(0.0, s) * 1000.0))); }
std::uint32_t ticks(double s) { return static_cast<std::uint32_t>(std::clamp(std::lround(s * 256.0), 0L, 65535L)); }
std::uint32_t clamp16(double v) { return static_cast<std::uint32_t>(std::clamp(std::lround(std::abs(v)), 0L, 65535L)); }

}  // namespace

class Device::Link {
 public:
  explicit Link(bool ascii_mode) : ascii(ascii_mode) {}
  const bool ascii;
  serial::Port port;
  PacketDecoder decoder;
  AsciiParser ascii_parser;
  bool io_failed = false;
  bool send(std::uint8_t opcode, std::uint32_t param = 0) {
    if (io_failed) return false;
    if (ascii) {
      const std::string text = encode_ascii_command(opcode, param);
      if (opcode == op::kStatusData) ascii_parser.set_mask(param);
      if (text.empty()) return true;  // no ASCII form (e.g. the error acknowledgement)
      if (!port.write_all(text, Millis(500))) {
        io_failed = true;
        return false;
      }
      return true;
    }
    const auto c = encode_command(opcode, param);
    if (!port.write_all(c.data(), c.size(), Millis(500))) {
      io_failed = true;
      return false;
    }
    return true;
  }
  bool zeros() {
    if (ascii) return true;
    const std::uint8_t z[7] = {};
    if (!port.write_all(z, sizeof z, Millis(500))) io_failed = true;
    return !io_failed;
  }
  // Reads for up to `timeout` (ends early on the wake fd); appends complete packets.
  bool read(Millis timeout, int wake_fd, std::vector<std::vector<std::uint8_t>>& packets) {
    std::uint8_t buf[256];
    const long n = port.read_some(buf, sizeof buf, timeout, wake_fd);
    if (n < 0) {
      io_failed = true;
      return false;
    }
    if (ascii) {
      ascii_parser.feed(buf, static_cast<std::size_t>(n), packets);
    } else {
      decoder.feed(buf, static_cast<std::size_t>(n), packets);
    }
    return true;
  }
  std::uint64_t bad() const { return ascii ? ascii_parser.bad_lines() : decoder.bad_packets(); }
};

Device::Device(Config config) : config_(std::move(config)) {
  wake_fd_ = eventfd(0, EFD_NONBLOCK | EFD_CLOEXEC);
  thread_ = std::thread([this] { run(); });
}

Device::~Device() {
  stop_ = true;
  const std::uint64_t one = 1;
  [[maybe_unused]] auto w = ::write(wake_fd_, &one, sizeof one);
  if (thread_.joinable()) thread_.join();
  ::close(wake_fd_);
}

bool Device::set_velocity(double v_mps, double omega_radps) {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    if (!status_.connected) {
      ++status_.dropped_commands;
      return false;
    }
    pending_ = Velocity{std::isfinite(v_mps) ? v_mps : 0.0, std::isfinite(omega_radps) ? omega_radps : 0.0};
  }
  const std::uint64_t one = 1;
  [[maybe_unused]] auto w = ::write(wake_fd_, &one, sizeof one);
  return true;
}

Status Device::status() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return status_;
}

std::optional<Odometry> Device::odometry() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return odom_;
}

int Device::add_listener(std::function<void()> listener) {
  std::lock_guard<std::mutex> lock(mutex_);
  listeners_[next_listener_] = std::move(listener);
  return next_listener_++;
}

void Device::remove_listener(int id) {
  std::lock_guard<std::mutex> lock(mutex_);
  listeners_.erase(id);
}

void Device::fail(Link& link, const std::string& why) {
  if (!link.io_failed && link.port.is_open()) {
    link.send(op::kTransHalt);  // best effort: a base that still hears us stops now
    link.send(op::kRotHalt);
  }
  std::lock_guard<std::mutex> lock(mutex_);
  if (status_.connected) ++status_.link_failures;
  status_.connected = false;
  status_.motors_enabled = false;
  status_.fault = true;
  status_.last_error = why;
  if (pending_) {
    ++status_.dropped_commands;
    pending_.reset();
  }
}

void Device::run() {
  while (!stop_) {
    Link link(config_.ascii);
    if (!link.port.open(config_.device, config_.baud)) {
      fail(link, link.port.error());
    } else if (connect(link)) {
      serve(link);
    }
    if (stop_ && link.port.is_open() && !link.io_failed) {
      // Shutting down: halt both axes and stop the reports (the watchdog stays armed).
      link.send(op::kTransHalt);
      link.send(op::kRotHalt);
      link.send(op::kStatusPeriod, 0);
    }
    link.port.close();
    const auto until = Clock::now() + millis(config_.reconnect_s);
    while (!stop_ && Clock::now() < until) std::this_thread::sleep_for(Millis(10));
  }
  std::lock_guard<std::mutex> lock(mutex_);
  status_.connected = false;
}

bool Device::connect(Link& link) {
  if (config_.ascii) {
    // A lone CR ends any partial line.
    if (!link.port.write_all(std::string_view("\r"), Millis(500))) {
      fail(link, link.port.error());
      return false;
    }
    std::this_thread::sleep_for(Millis(100));
    link.port.flush_input();
  } else if (config_.enter_direct_mode) {
    if (!link.port.write_all(std::string_view("\rBE FFFF\rDM\r"), Millis(500))) {
      fail(link, link.port.error());
      return false;
    }
    std::this_thread::sleep_for(Millis(250));
    link.port.flush_input();
  }
  link.zeros();
  const double cm_per_m = 100.0;
  const double counts_per_rad = config_.rot_counts_per_rev / (2.0 * M_PI);
  std::uint32_t mask = status_bit::kAlways | status_bit::kClock | status_bit::kHeading | status_bit::kTransVelocity |
                       status_bit::kTransStatus | status_bit::kRotVelocity | status_bit::kRotStatus;
  if (config_.status_bumps) mask |= status_bit::kBumps;
  if (config_.ascii) mask &= kAsciiStatusFields | status_bit::kAlways;
  link.send(op::kJoystickDisable, 1);
  link.send(op::kTransAccel, clamp16(config_.trans_accel_mps2 * cm_per_m * config_.counts_per_cm));
  link.send(op::kRotAccel, clamp16(config_.rot_accel_radps2 * counts_per_rad));
  link.send(op::kTransVel, 0);
  link.send(op::kRotVel, 0);
  link.send(op::kTransHalt);
  link.send(op::kRotHalt);
  link.send(op::kStatusData, mask);
  link.send(op::kStatusPeriod, std::max<std::uint32_t>(1, ticks(config_.status_period_s)));
  link.send(op::kWatchdog, std::max<std::uint32_t>(1, ticks(config_.watchdog_s)));
  link.send(op::kBatteryVoltage);
  if (link.io_failed) {
    fail(link, link.port.error());
    return false;
  }
  // Up when the first report arrives.
  last_clock_.reset();
  last_heading_.reset();
  const auto deadline = Clock::now() + millis(config_.connect_timeout_s);
  while (!stop_ && Clock::now() < deadline) {
    std::vector<std::vector<std::uint8_t>> packets;
    if (!link.read(Millis(20), -1, packets)) break;
    bool up = false;
    for (const auto& p : packets) {
      if (p.empty()) continue;
      if (p[0] == op::kResync) {
        link.zeros();
        continue;
      }
      if (auto r = parse_status(p)) {
        (void)r;
        up = true;
      }
    }
    if (up) {
      {
        std::lock_guard<std::mutex> lock(mutex_);
        status_.connected = true;
        status_.fault = false;
        status_.error_flags = 0;
        ++status_.connects;
        pending_.reset();  // nothing from before the link came up
      }
      sent_ = {0, 0};
      sent_valid_ = true;
      for (const auto& p : packets) handle(link, p);
      return true;
    }
  }
  fail(link, link.io_failed ? link.port.error()
                            : "no status report within " + std::to_string(config_.connect_timeout_s) +
                                  " s of entering direct mode");
  return false;
}

void Device::serve(Link& link) {
  const auto rearm = millis(0.4 * config_.watchdog_s);
  const auto battery = millis(config_.battery_period_s);
  const double counts_per_mps = 100.0 * config_.counts_per_cm;
  const double counts_per_radps = config_.rot_counts_per_rev / (2.0 * M_PI);
  auto last_rearm = Clock::now();
  auto last_battery = Clock::now();
  auto last_report = Clock::now();
  std::uint64_t reports = status().reports;
  while (!stop_) {
    std::optional<Velocity> cmd;
    {
      std::lock_guard<std::mutex> lock(mutex_);
      cmd.swap(pending_);
    }
    if (cmd) {
      // Translation: speed magnitude, then the direction (or halt).
      const double tv = std::abs(cmd->v) * counts_per_mps;
      const std::uint32_t tv_counts = clamp16(tv);
      if (!sent_valid_ || cmd->v != sent_.v) {
        if (tv_counts == 0) {
          link.send(op::kTransHalt);
        } else {
          link.send(op::kTransVel, tv_counts);
          link.send(cmd->v > 0 ? op::kTransVelPos : op::kTransVelNeg);
        }
      }
      // Rotation: CCW positive in the HAL; the base's positive is clockwise by default.
      const std::uint32_t rv_counts = clamp16(std::abs(cmd->omega) * counts_per_radps);
      if (!sent_valid_ || cmd->omega != sent_.omega) {
        if (rv_counts == 0) {
          link.send(op::kRotHalt);
        } else {
          const bool base_positive = (cmd->omega > 0) != config_.rotate_positive_cw;
          link.send(op::kRotVel, rv_counts);
          link.send(base_positive ? op::kRotVelPos : op::kRotVelNeg);
        }
      }
      sent_ = *cmd;
      sent_valid_ = true;
      std::lock_guard<std::mutex> lock(mutex_);
      ++status_.commands_sent;
    }
    const auto now = Clock::now();
    if (now - last_rearm >= rearm) {
      link.send(op::kWatchdog, std::max<std::uint32_t>(1, ticks(config_.watchdog_s)));
      last_rearm = now;
    }
    if (now - last_battery >= battery) {
      link.send(op::kBatteryVoltage);
      last_battery = now;
    }
    std::vector<std::vector<std::uint8_t>> packets;
    link.read(Millis(20), wake_fd_, packets);
    std::uint64_t v;
    [[maybe_unused]] auto r = ::read(wake_fd_, &v, sizeof v);
    if (link.io_failed) return fail(link, link.port.error());
    for (const auto& p : packets) handle(link, p);
    {
      std::lock_guard<std::mutex> lock(mutex_);
      status_.bad_packets = link.bad();
      if (status_.reports != reports) {
        reports = status_.reports;
        last_report = Clock::now();
      }
    }
    if (Clock::now() - last_report > millis(config_.status_timeout_s)) {
      return fail(link, "no status report for " + std::to_string(config_.status_timeout_s) + " s");
    }
    if (link.io_failed) return fail(link, link.port.error());
  }
}

void Device::handle(Link& link, const std::vector<std::uint8_t>& p) {
  if (p.empty()) return;
  switch (p[0]) {
    case op::kResync: {
      link.zeros();
      std::lock_guard<std::mutex> lock(mutex_);
      ++status_.resyncs;
      return;
    }
    case op::kError: {
      link.send(op::kErrorAck);
      std::lock_guard<std::mutex> lock(mutex_);
      ++status_.error_reports;
      status_.error_flags = p.size() > 1 ? p.back() : 0;
      status_.fault = true;
      status_.last_error = "controller error report, flags 0x" + std::to_string(status_.error_flags);
      return;
    }
    case op::kWatchdog: {
      // The controller halted both axes. Only a command given from now on moves the base again.
      sent_ = {0, 0};
      std::lock_guard<std::mutex> lock(mutex_);
      ++status_.watchdog_fired;
      status_.last_error = "the controller's watchdog fired: base halted";
      pending_.reset();
      return;
    }
    case op::kBatteryVoltage: {
      if (p.size() != 5) return;
      const std::uint32_t raw = (std::uint32_t{p[1]} << 24) | (std::uint32_t{p[2]} << 16) | (std::uint32_t{p[3]} << 8) | p[4];
      std::lock_guard<std::mutex> lock(mutex_);
      status_.battery_v = raw * 0.1;
      return;
    }
    default:
      break;
  }
  const auto r = parse_status(p);
  if (!r) {
    std::lock_guard<std::mutex> lock(mutex_);
    ++status_.bad_reports;
    return;
  }
  const double rad_per_count = 2.0 * M_PI / config_.rot_counts_per_rev;
  const double rot_sign = config_.rotate_positive_cw ? -1.0 : 1.0;  // base counts -> CCW
  const double v_mps = ((r->trans_status & config_.direction_bit) != 0 ? -1.0 : 1.0) * r->trans_velocity /
                       (100.0 * config_.counts_per_cm);
  const double omega = rot_sign * ((r->rot_status & config_.direction_bit) != 0 ? -1.0 : 1.0) * r->rot_velocity *
                       rad_per_count;
  std::vector<std::function<void()>> listeners;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    ++status_.reports;
    Odometry o = odom_.value_or(Odometry{});
    if (last_clock_ && last_heading_) {
      const double dt = static_cast<std::uint32_t>(r->clock - *last_clock_) / 256.0;
      // Heading change from the heading counts (mod one turn), so that it does not drift.
      double dh = static_cast<double>(r->heading) - static_cast<double>(*last_heading_);
      const double turn = config_.rot_counts_per_rev;
      if (dh > turn / 2) dh -= turn;
      if (dh < -turn / 2) dh += turn;
      const double dtheta = rot_sign * dh * rad_per_count;
      if (dt > 0 && dt < 10.0) {
        const double ds = 0.5 * (o.v_mps + v_mps) * dt;
        const double mid = o.theta_rad + 0.5 * dtheta;
        o.x_m += ds * std::cos(mid);
        o.y_m += ds * std::sin(mid);
        o.distance_m += std::abs(ds);
      }
      o.theta_rad = std::remainder(o.theta_rad + dtheta, 2.0 * M_PI);
    }
    o.v_mps = v_mps;
    o.omega_radps = omega;
    o.clock = r->clock;
    odom_ = o;
    last_clock_ = r->clock;
    last_heading_ = r->heading;
    status_.motors_enabled = status_phase(r->trans_status) != kPhaseLimp && status_phase(r->rot_status) != kPhaseLimp;
    if ((r->mask & status_bit::kBumps) != 0) {
      status_.bumps_raw = r->bumps;
      status_.bumped.assign(static_cast<std::size_t>(config_.bump_panels), false);
      for (int i = 0; i < config_.bump_panels; ++i) {
        const bool bit = ((r->bumps >> i) & 1) != 0;
        status_.bumped[static_cast<std::size_t>(i)] = config_.bumps_active_low ? !bit : bit;
      }
    }
    for (const auto& [id, l] : listeners_) listeners.push_back(l);
  }
  for (const auto& l : listeners) l();
}

}  // namespace lineup::hal::rwi
