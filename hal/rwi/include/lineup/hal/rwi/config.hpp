#pragma once
// The `rwi` backends' parameters (docs/hal/rwi_base.md), read from a component's parameters.
// Throws ConfigError naming the component and the key for a bad value.

#include <lineup/core/parameters.hpp>

#include "lineup/hal/rwi/device.hpp"

namespace lineup::hal::rwi {

Config load_config(Parameters& params);

}  // namespace lineup::hal::rwi
