#pragma once
// ptu::Emulator: a Directed Perception pan-tilt unit behind a pseudo-terminal, speaking the
// ASCII protocol (docs/hal/ptu.md), for tests and for running the stack without the head. Its
// own thread parses commands, replies and moves the axes at the commanded speeds (no
// acceleration). Fault injection: dropped and corrupted output bytes, delayed replies, a unit
// that stops answering (silent: hears but never replies; hung: hears nothing), spontaneous
// limit reports, and a power cycle (back to the power-up settings: echo on, verbose).

#include <chrono>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

namespace lineup::hal::ptu {

struct EmulatorOptions {
  double arcsec_per_pos = 185.1428;  // PTU-46-17.5 (manual example)
  long pan_min = -3090, pan_max = 3090;
  long tilt_min = -907, tilt_max = 604;
  long speed_min = 31, speed_max = 2902;  // positions/s
  long default_speed = 1000;
  double reset_s = 0.3;                   // homing time after R (the real unit takes seconds)
  std::uint32_t seed = 1;                 // fault injection's random numbers
};

struct EmulatorState {
  double pan = 0, tilt = 0;               // positions
  long pan_target = 0, tilt_target = 0;
  long pan_speed = 0, tilt_speed = 0;
  bool echo = true, terse = false, immediate = true, limits_enabled = true;
  bool resetting = false;
  std::uint64_t commands = 0;             // complete commands parsed
  std::uint64_t position_commands = 0;    // PP<n> / TP<n> / PO / TO accepted
  std::uint64_t resets = 0;
};

class Emulator {
 public:
  explicit Emulator(EmulatorOptions options = {});
  ~Emulator();
  Emulator(const Emulator&) = delete;
  Emulator& operator=(const Emulator&) = delete;

  // The device path a backend opens.
  const std::string& path() const;

  void set_drop_rate(double p);     // each output byte is lost with probability p
  void set_corrupt_rate(double p);  // each output byte has one bit flipped with probability p
  void set_reply_delay(std::chrono::milliseconds d);
  void set_silent(bool on);         // reads and obeys, never writes
  void set_hung(bool on);           // ignores all input and never writes
  void inject_limit(char axis);     // 'P' or 'T': a spontaneous "!P" / "!T" line
  void power_cycle();               // power-up state: echo on, verbose, at home, targets home
  void set_needs_reset(bool on);    // queries are refused until the next R (a lost calibration)

  EmulatorState state() const;
  // Commands as received (upper case, without delimiters), oldest first.
  std::vector<std::string> received() const;
  void clear_received();

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace lineup::hal::ptu
