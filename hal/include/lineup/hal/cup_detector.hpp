#pragma once
// hal::CupDetector: is there a cup in the holder? The sim backend reads the simulator's answer;
// the camera-based detector (a change detector over the cup-holder Camera, as in the paper) is
// a later issue.

#include <functional>
#include <optional>

#include "lineup/core/clock.hpp"
#include "lineup/hal/export.hpp"

namespace lineup::hal {

struct CupReading {
  Nanos stamp{0};
  bool cup_present = false;
  double confidence = 0.0;    // 0..1 that a cup is present
  double change_score = 0.0;  // 0..1 against the empty-holder reference
};

class LINEUP_HAL_EXPORT CupDetector {
 public:
  virtual ~CupDetector();
  virtual std::optional<CupReading> latest() const = 0;
  virtual void on_reading(std::function<void(const CupReading&)> listener) = 0;
};

}  // namespace lineup::hal
