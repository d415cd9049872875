#pragma once
// ptu::Device: a Directed Perception pan-tilt unit on a serial line, driven from its own I/O
// thread (no DDS; the `ptu` PanTilt backend is a thin adapter over it). Calls from other
// threads never block on the port: commands go into a one-slot mailbox (the newest target wins)
// and state() returns the last snapshot.
//
// Start-up, and again after every link failure: open the port, send a lone delimiter and drain,
// set terse feedback (FT), echo off (ED), independent speed control (CI), immediate mode (I),
// soft limits on (LE), then query resolution (PR/TR), position limits (PN/PX/TN/TX) and speed
// limits (PL/PU/TL/TU). If a query fails the unit is reset (R, wait for its homing report) and
// initialised once more. Positions are checked against the queried limits before sending.
// A reply timeout, a run of garbage, or a write error closes the port; the thread reopens it
// after reconnect_s and initialises again. Targets that arrive while the link is down, or that
// were pending when it failed, are dropped: nothing stale is sent after reconnecting.

#include <atomic>
#include <cstdint>
#include <mutex>
#include <optional>
#include <string>
#include <thread>

#include "lineup/hal/ptu/protocol.hpp"

namespace lineup::hal::ptu {

struct Config {
  std::string device;            // e.g. /dev/ttyS1
  int baud = 9600;               // factory default 9600 8N1
  double reply_timeout_s = 0.5;  // per command
  double reset_timeout_s = 30.0; // the homing after R
  double poll_rate_hz = 10.0;    // position queries while idle
  double reconnect_s = 1.0;      // wait before reopening after a failure
  int pan_sign = 1;              // +1: the unit's positive pan is CCW seen from above [unverified]
  int tilt_sign = 1;             // +1: the unit's positive tilt looks down [unverified]
};

struct AxisLimits {
  long min_pos = 0, max_pos = 0;      // positions (encoder steps)
  long min_speed = 0, max_speed = 0;  // positions/s
  double rad_per_pos = 0.0;           // from PR / TR (arc-seconds per position)
};

struct Status {
  bool connected = false;    // initialised and answering
  bool calibrated = false;   // limits and resolution known from the unit
  bool moving = false;
  bool halted = false;
  bool fault = false;        // the last command was refused, or the link failed
  double pan_rad = 0.0, tilt_rad = 0.0;
  double pan_speed_radps = 0.0, tilt_speed_radps = 0.0;
  AxisLimits pan, tilt;
  std::string last_error;
  std::uint64_t limit_reports = 0;    // asynchronous !P / !T
  std::uint64_t refused = 0;          // "!" replies to commands
  std::uint64_t timeouts = 0;
  std::uint64_t junk_lines = 0;
  std::uint64_t link_failures = 0;
  std::uint64_t connects = 0;         // successful initialisations
  std::uint64_t resets = 0;
  std::uint64_t dropped_commands = 0; // targets dropped because the link was down
  std::uint64_t moves_sent = 0;
};

class Device {
 public:
  explicit Device(Config config);
  ~Device();  // stops the thread and closes the port
  Device(const Device&) = delete;
  Device& operator=(const Device&) = delete;

  // Angles in the HAL's frame (pan CCW > 0, tilt > 0 down), radians; speeds rad/s, <= 0 = the
  // unit's maximum. Clamped to the unit's limits. False (and counted) when not connected.
  bool set_target(double pan_rad, double tilt_rad, double pan_speed_radps, double tilt_speed_radps);
  // Stops both axes where they are (commands the present positions).
  bool halt();
  Status status() const;
  const Config& config() const { return config_; }

 private:
  struct Target {
    double pan_rad, tilt_rad, pan_speed, tilt_speed;
    bool halt;
  };
  class Link;
  void run();
  bool initialise(Link& link);
  bool serve(Link& link);
  void fail(const std::string& why);

  Config config_;
  mutable std::mutex mutex_;
  Status status_;
  std::optional<Target> pending_;
  std::atomic<bool> stop_{false};
  int wake_fd_ = -1;
  std::thread thread_;
};

}  // namespace lineup::hal::ptu
