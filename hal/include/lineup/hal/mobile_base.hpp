#pragma once
// hal::MobileBase: a synchro-drive base (Xavier's RWI B24). Translation and rotation are
// commanded independently, in SI units. All calls, and the listener, run on the owning
// component's executor; a backend never blocks it (device I/O has its own thread and hands
// results over with Context::post).

#include <functional>
#include <optional>

#include <lineup/core/clock.hpp>

#include "lineup/hal/export.hpp"

namespace lineup::hal {

// Dead-reckoned pose in the odometry frame (the start pose), with the measured velocity.
struct BaseOdometry {
  Nanos stamp{0};  // on the component's clock (simulated time in simulation)
  double x_m = 0.0;
  double y_m = 0.0;
  double theta_rad = 0.0;
  double v_mps = 0.0;        // forward
  double omega_radps = 0.0;  // counter-clockwise
  double distance_m = 0.0;   // path length since start
};

struct BaseStatus {
  Nanos stamp{0};
  bool connected = false;       // the backend hears from the device
  bool motors_enabled = false;
  bool bumped = false;          // any bump panel pressed now
  double battery_v = 0.0;       // 0 when unknown
};

class LINEUP_HAL_EXPORT MobileBase {
 public:
  virtual ~MobileBase();
  // Velocity to hold until the next call. The device may clamp it to its own limits.
  virtual void set_velocity(double v_mps, double omega_radps) = 0;
  // Zero velocity now (the device decelerates at its own limits).
  virtual void stop() = 0;
  virtual std::optional<BaseOdometry> odometry() const = 0;
  virtual BaseStatus state() const = 0;
  // Called on the component's executor whenever new odometry arrives.
  virtual void on_odometry(std::function<void(const BaseOdometry&)> listener) = 0;
};

}  // namespace lineup::hal
