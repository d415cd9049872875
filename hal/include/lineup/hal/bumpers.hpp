#pragma once
// hal::Bumpers: the bump panels around the base.

#include <functional>
#include <optional>
#include <vector>

#include <lineup/core/clock.hpp>

#include "lineup/hal/export.hpp"

namespace lineup::hal {

struct BumpReading {
  Nanos stamp{0};
  std::vector<bool> pressed;      // per panel
  std::vector<double> angle_rad;  // centre bearing of each panel from the base's x axis, CCW
  std::vector<double> width_rad;  // angular width of each panel
  double mount_radius_m = 0.31;
  double mount_height_m = 0.10;
  bool any() const {
    for (bool p : pressed) {
      if (p) return true;
    }
    return false;
  }
};

class LINEUP_HAL_EXPORT Bumpers {
 public:
  virtual ~Bumpers();
  virtual std::optional<BumpReading> latest() const = 0;
  virtual void on_reading(std::function<void(const BumpReading&)> listener) = 0;
};

}  // namespace lineup::hal
