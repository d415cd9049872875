#pragma once
// hal::LaserStripe: the front laser light striper (30 degree field of view at leg height).

#include <functional>
#include <optional>
#include <vector>

#include <lineup/core/clock.hpp>

#include "lineup/hal/export.hpp"

namespace lineup::hal {

// Ray i has bearing angle_min_rad + i * angle_increment_rad from the base's x axis.
struct LaserStripeReading {
  Nanos stamp{0};
  double angle_min_rad = 0.0;
  double angle_increment_rad = 0.0;
  double range_min_m = 0.0;
  double range_max_m = 0.0;
  double mount_x_m = 0.0;       // forward offset from the base centre
  double mount_height_m = 0.0;  // stripe height above the floor
  std::vector<double> ranges_m; // +inf: no return
};

class LINEUP_HAL_EXPORT LaserStripe {
 public:
  virtual ~LaserStripe();
  virtual std::optional<LaserStripeReading> latest() const = 0;
  virtual void on_reading(std::function<void(const LaserStripeReading&)> listener) = 0;
};

}  // namespace lineup::hal
