#pragma once
// Symbol visibility of lineup_hal (the build hides symbols by default): one registry and one set
// of interface vtables per process, shared by every component plugin that opens a device.
#define LINEUP_HAL_EXPORT __attribute__((visibility("default")))
