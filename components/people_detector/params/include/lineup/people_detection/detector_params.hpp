#pragma once
// The people detector's parameters, declared once for the component (deployment YAML) and for
// `lineup detect --params FILE` (a YAML map with the same keys). Keys, units and defaults are in
// docs/components/people_detector.md; they are DetectorConfig's fields (detector.hpp) with the
// `disparity.` prefix dropped. Degrees appear only here, converted to radians at load.

#include <string>

#include "lineup/people_detection/detector.hpp"
#include "lineup/people_detection/head_mount.hpp"
#include "lineup/people_detection/tracker.hpp"

namespace lineup {
class Parameters;
}

namespace lineup::people_detection {

// Declares and reads every DetectorConfig field; throws lineup::ConfigError naming the key for
// a wrong type, a value out of range or an inconsistent combination.
DetectorConfig detector_config_from(Parameters& params);

// A YAML file of the component's parameters (a deployment's parameter map can be reused: the
// head mount's and the tracker's keys are accepted too): `lineup detect --params FILE` and the
// detection benchmarks' --params. Empty path: the defaults. Throws std::runtime_error when the
// file cannot be read, lineup::ConfigError naming the file and key for a bad or unknown key.
DetectorConfig detector_config_from_file(const std::string& path);

// The head's geometry on the robot (pan_axis_x_m, ..., camera_up_m).
HeadMount head_mount_from(Parameters& params);

// track_gate_m, track_max_missed.
TrackerConfig tracker_config_from(Parameters& params);

}  // namespace lineup::people_detection
