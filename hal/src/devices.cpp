// Out-of-line destructors: one vtable per interface, in lineup_hal.
#include "lineup/hal/bumpers.hpp"
#include "lineup/hal/camera.hpp"
#include "lineup/hal/cup_detector.hpp"
#include "lineup/hal/laser_stripe.hpp"
#include "lineup/hal/mobile_base.hpp"
#include "lineup/hal/pan_tilt.hpp"
#include "lineup/hal/range_ring.hpp"
#include "lineup/hal/speech.hpp"

#include <numbers>

namespace lineup::hal {

MobileBase::~MobileBase() = default;
RangeRing::~RangeRing() = default;
LaserStripe::~LaserStripe() = default;
Bumpers::~Bumpers() = default;
PanTilt::~PanTilt() = default;
Speech::~Speech() = default;
Camera::~Camera() = default;
StereoCamera::~StereoCamera() = default;
CupDetector::~CupDetector() = default;

RangeRingGeometry RangeRingGeometry::xavier() {
  RangeRingGeometry g;
  for (int i = 0; i < 24; ++i) g.angle_rad.push_back(i * 2.0 * std::numbers::pi / 24.0);
  return g;
}

}  // namespace lineup::hal
