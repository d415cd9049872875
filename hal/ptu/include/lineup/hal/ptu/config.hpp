#pragma once
// The `ptu` backend's parameters (docs/hal/ptu.md), read from a component's parameters.
// Throws ConfigError naming the component and the key for a bad value.

#include <lineup/core/parameters.hpp>

#include "lineup/hal/ptu/device.hpp"

namespace lineup::hal::ptu {

Config load_config(Parameters& params);

}  // namespace lineup::hal::ptu
