#include "lineup/hal/base_safety.hpp"

#include <algorithm>
#include <stdexcept>

namespace lineup::hal {

namespace {
double toward(double from, double to, double max_step) {
  return from + std::clamp(to - from, -max_step, max_step);
}
}  // namespace

BaseSafety::BaseSafety(const BaseLimits& limits) : limits_(limits) {
  if (limits.max_v_mps < 0 || limits.max_omega_radps < 0 || limits.accel_mps2 <= 0 ||
      limits.rot_accel_radps2 <= 0 || limits.watchdog <= Nanos{0}) {
    throw std::invalid_argument("BaseSafety: limits must be positive");
  }
}

bool BaseSafety::command(double v_mps, double omega_radps, Nanos now, Nanos timeout) {
  if (bump_latched_) return false;
  target_v_ = std::clamp(v_mps, -limits_.max_v_mps, limits_.max_v_mps);
  target_omega_ = std::clamp(omega_radps, -limits_.max_omega_radps, limits_.max_omega_radps);
  have_command_ = true;
  last_command_ = now;
  timeout_ = (timeout > Nanos{0}) ? std::min(timeout, limits_.watchdog) : limits_.watchdog;
  watchdog_tripped_ = false;
  return true;
}

void BaseSafety::bumpers(bool pressed) {
  const bool new_press = pressed && !bump_pressed_;
  bump_pressed_ = pressed;
  if (new_press && !bump_latched_) {
    bump_latched_ = true;
    target_v_ = target_omega_ = out_v_ = out_omega_ = 0.0;
    have_command_ = false;
  }
}

void BaseSafety::clear_bump() { bump_latched_ = false; }

BaseSafety::Output BaseSafety::update(Nanos now) {
  const double dt_s = have_update_ ? std::max(0.0, std::chrono::duration<double>(now - last_update_).count()) : 0.0;
  have_update_ = true;
  last_update_ = now;
  if (bump_latched_) {
    out_v_ = out_omega_ = 0.0;
    return {0.0, 0.0, true};
  }
  if (have_command_ && now - last_command_ >= timeout_) {
    have_command_ = false;
    watchdog_tripped_ = true;
    target_v_ = target_omega_ = 0.0;
  }
  if (!have_command_) {
    out_v_ = out_omega_ = 0.0;
    return {0.0, 0.0, true};
  }
  out_v_ = toward(out_v_, target_v_, limits_.accel_mps2 * dt_s);
  out_omega_ = toward(out_omega_, target_omega_, limits_.rot_accel_radps2 * dt_s);
  return {out_v_, out_omega_, false};
}

}  // namespace lineup::hal
