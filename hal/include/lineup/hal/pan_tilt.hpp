#pragma once
// hal::PanTilt: the Directed Perception pan-tilt head. Pan about z (CCW > 0, 0 = ahead), tilt
// about y (> 0 looks down).

#include "lineup/core/clock.hpp"
#include "lineup/hal/export.hpp"

namespace lineup::hal {

struct PanTiltLimits {
  double pan_min_rad = -2.7;
  double pan_max_rad = 2.7;
  double tilt_min_rad = -0.8;   // up
  double tilt_max_rad = 0.5;    // down
  double pan_speed_max_radps = 1.5;
  double tilt_speed_max_radps = 1.5;
};

struct PanTiltStatus {
  Nanos stamp{0};
  double pan_rad = 0.0;
  double tilt_rad = 0.0;
  double pan_speed_radps = 0.0;  // current angular speed (signed)
  double tilt_speed_radps = 0.0;
  bool moving = false;
  bool halted = false;
  bool calibrated = false;
  bool fault = false;
};

class LINEUP_HAL_EXPORT PanTilt {
 public:
  virtual ~PanTilt();
  virtual PanTiltLimits limits() const = 0;
  // Moves to the target, clamped to the limits; speeds <= 0 mean the maximum speed.
  virtual void set_target(double pan_rad, double tilt_rad, double pan_speed_radps,
                          double tilt_speed_radps) = 0;
  // Stops both axes where they are now.
  virtual void halt() = 0;
  virtual PanTiltStatus state() const = 0;
};

}  // namespace lineup::hal
