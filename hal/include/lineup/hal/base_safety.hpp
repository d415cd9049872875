#pragma once
// hal::BaseSafety: the base driver's safety layer, without middleware (plain time values, so it
// is tested in simulated time without DDS). Layer 2 of docs/components/base_driver.md:
//
//  * Speed limits: commands are clamped to +-max_v_mps and +-max_omega_radps.
//  * Acceleration limits: the output moves toward the command by at most accel * dt per update
//    (speeding up and commanded slowing down alike).
//  * Command watchdog: when no command arrived for `watchdog` (or the command's own shorter
//    timeout), the output drops to zero at once (stop: the base decelerates at its own limits)
//    and watchdog_tripped() is set until the next command.
//  * Bump stop: a bump panel becoming pressed drops the output to zero at once and latches;
//    commands are ignored until clear_bump(). Clearing while a panel is still pressed is allowed
//    (so that the robot can back away from what it touched); the latch re-arms on the next
//    press (a panel pressed after all were released).

#include "lineup/core/clock.hpp"
#include "lineup/hal/export.hpp"

namespace lineup::hal {

struct BaseLimits {
  double max_v_mps = 0.20;           // Xavier's top speed in the paper
  double max_omega_radps = 0.8;
  double accel_mps2 = 0.3;
  double rot_accel_radps2 = 1.5;
  Nanos watchdog{500'000'000};       // 0.5 s
};

class LINEUP_HAL_EXPORT BaseSafety {
 public:
  explicit BaseSafety(const BaseLimits& limits);

  // A velocity command received at `now`. `timeout` > 0 shortens the watchdog for this command
  // (it never lengthens it). Returns false when ignored because a bump is latched.
  bool command(double v_mps, double omega_radps, Nanos now, Nanos timeout = Nanos{0});
  // The bump panels' state: any panel pressed. A new press latches the bump stop.
  void bumpers(bool pressed);
  // Clears a latched bump stop.
  void clear_bump();
  bool bump_pressed() const { return bump_pressed_; }

  struct Output {
    double v_mps = 0.0;
    double omega_radps = 0.0;
    bool stopped = false;  // watchdog or bump stop: the caller should call MobileBase::stop()
  };
  // The velocity to send now. Call periodically (the driver's control rate).
  Output update(Nanos now);

  bool watchdog_tripped() const { return watchdog_tripped_; }
  bool bump_latched() const { return bump_latched_; }
  const BaseLimits& limits() const { return limits_; }
  double target_v_mps() const { return target_v_; }
  double target_omega_radps() const { return target_omega_; }

 private:
  BaseLimits limits_;
  double target_v_ = 0.0;
  double target_omega_ = 0.0;
  double out_v_ = 0.0;
  double out_omega_ = 0.0;
  bool have_command_ = false;
  Nanos last_command_{0};
  Nanos timeout_{0};
  bool have_update_ = false;
  Nanos last_update_{0};
  bool watchdog_tripped_ = false;
  bool bump_latched_ = false;
  bool bump_pressed_ = false;
};

}  // namespace lineup::hal
