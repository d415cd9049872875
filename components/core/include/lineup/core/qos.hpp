#pragma once
#include <optional>
#include <string_view>

namespace lineup {

// Named QoS presets. Every topic uses one of these; nothing sets QoS ad hoc.
//   kSensor  : best effort, volatile, keep last 4. Streams where the newest sample matters.
//   kState   : reliable, transient local, keep last 1 ("latched"): late joiners get the last one.
//   kCommand : reliable, volatile, keep last 4. Commands to actuators.
//   kEvent   : reliable, volatile, keep last 32. Discrete events that must not be lost.
// All presets use data-sharing (zero-copy between processes on one host) when the type allows.
enum class QosPreset { kSensor, kState, kCommand, kEvent };

std::string_view to_string(QosPreset preset);
std::optional<QosPreset> qos_preset_from_string(std::string_view name);

}  // namespace lineup
