#pragma once
// hal::RangeRing: the 24-transducer sonar ring, and its geometry in the base frame.

#include <functional>
#include <optional>
#include <vector>

#include <lineup/core/clock.hpp>

#include "lineup/hal/export.hpp"

namespace lineup::hal {

struct RangeRingGeometry {
  std::vector<double> angle_rad;  // bearing of each transducer from the base's x axis, CCW
  double mount_radius_m = 0.31;
  double mount_height_m = 0.60;
  double beam_width_rad = 0.436;  // 25 degrees, full cone
  double range_min_m = 0.15;
  double range_max_m = 6.5;
  // Xavier: 24 transducers, transducer i at i * 15 degrees.
  static RangeRingGeometry xavier();
};

struct RangeRingReading {
  Nanos stamp{0};
  std::vector<double> ranges_m;  // per transducer; +inf: no echo within range_max_m
};

class LINEUP_HAL_EXPORT RangeRing {
 public:
  virtual ~RangeRing();
  virtual RangeRingGeometry geometry() const = 0;
  virtual std::optional<RangeRingReading> latest() const = 0;
  virtual void on_reading(std::function<void(const RangeRingReading&)> listener) = 0;
};

}  // namespace lineup::hal
