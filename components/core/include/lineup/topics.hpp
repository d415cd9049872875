#pragma once
// The project's topics: name, IDL type and QoS preset, bound once. Components make their
// publishers and subscriptions from these specs only (remaps rename them per instance).
// Each component's header lists which of these it uses, with rates and units.

#include <lineup/msg/common.hpp>
#include <lineup/msg/system.hpp>

#include "lineup/core/topic.hpp"

namespace lineup::topics {

// Framework
inline constexpr Topic<msg::Heartbeat> kHeartbeat{"lineup/heartbeat", QosPreset::kState};
inline constexpr Topic<msg::Clock> kClock{"lineup/clock", QosPreset::kState};

}  // namespace lineup::topics
