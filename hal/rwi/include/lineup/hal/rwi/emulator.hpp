#pragma once
// rwi::Emulator: an RWI base controller behind a pseudo-terminal (docs/hal/rwi_base.md). The
// ASCII command language at power-up (commands, "%PSR" status reports, "%WDT" messages) until
// "DM"; then binary direct mode: 6-byte commands with checksums, packets
// with stuffing and checksums, status reports per the requested fields and period, the
// controller's watchdog (halts both axes and reports 0x16 on expiry). Two axes with trapezoidal
// ramps: translation (counts/s) and rotation (heading counts, 1024 a turn, clockwise positive).
// Fault injection: dropped and corrupted output bytes, delayed output, silence, a hung unit,
// spontaneous watchdog and error messages, bumps, and a power cycle.

#include <chrono>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

namespace lineup::hal::rwi {

struct EmulatorOptions {
  std::uint32_t seed = 1;
  double battery_v = 24.5;
};

struct EmulatorState {
  bool direct_mode = false;
  double trans_velocity = 0;   // counts/s, signed (forward > 0)
  double rot_velocity = 0;     // heading counts/s, signed (clockwise > 0)
  double trans_position = 0;   // counts
  double heading = 0;          // counts, 0..1024
  std::uint32_t trans_limit = 0, rot_limit = 0;  // TV / RV
  std::uint32_t trans_accel = 0, rot_accel = 0;  // TA / RA
  std::uint32_t watchdog_ticks = 0;
  std::uint32_t status_mask = 0, status_period = 0;
  std::uint64_t motion_commands = 0;  // T+ T- R+ R- received
  std::uint64_t watchdog_rearms = 0, watchdog_fired = 0, acks = 0, bad_commands = 0;
  std::uint64_t reports_sent = 0;
};

class Emulator {
 public:
  explicit Emulator(EmulatorOptions options = {});
  ~Emulator();
  Emulator(const Emulator&) = delete;
  Emulator& operator=(const Emulator&) = delete;

  const std::string& path() const;
  void set_drop_rate(double p);
  void set_corrupt_rate(double p);
  void set_output_delay(std::chrono::milliseconds d);
  void set_silent(bool on);       // obeys commands, sends nothing
  void set_hung(bool on);         // ignores everything, sends nothing, axes keep their speed
  void inject_watchdog();         // as if the watchdog expired now
  void inject_error(std::uint8_t flags);
  void set_bumps(std::uint16_t word);  // the raw bump switch word (FFFF = none pressed)
  void power_cycle();             // back to ASCII mode, axes halted, everything off

  EmulatorState state() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace lineup::hal::rwi
