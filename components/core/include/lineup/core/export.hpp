#pragma once
// Symbol visibility. The project builds with hidden visibility by default; the SDK's API and
// each plugin's entry point are exported explicitly.
#define LINEUP_EXPORT __attribute__((visibility("default")))
