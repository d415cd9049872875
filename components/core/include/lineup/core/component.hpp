#pragma once
// The base of every component, and the one-line registration that makes a shared library a
// loadable component:
//
//   class Talker final : public lineup::Component { ... };
//   LINEUP_REGISTER_COMPONENT(demo::Talker)   // once, in the component's .cpp
//
// Lifecycle, sequenced by the host on the component's executor thread:
//   unconfigured --configure--> inactive --activate--> active --deactivate--> inactive
//   inactive --cleanup--> unconfigured
// While inactive, the component's timers do not fire and its subscriptions hold their samples.
// Throwing from any transition (or callback) puts the component in the error state; the host
// reports the component's name and the message.

#include <cstdint>

#include "lineup/core/context.hpp"
#include "lineup/core/export.hpp"
#include "lineup/core/version.hpp"

namespace lineup {

class LINEUP_EXPORT Component {
 public:
  virtual ~Component();
  // Declare parameters, make publishers, subscriptions and timers, open and check devices.
  virtual void on_configure(Context& context) = 0;
  virtual void on_activate() {}
  virtual void on_deactivate() {}
  // Release what configure made (the host destroys the component afterwards anyway).
  virtual void on_cleanup() {}
};

// Bumped whenever Component, Context or the entry below change incompatibly.
inline constexpr std::uint32_t kComponentAbiVersion = 1;

extern "C" {
struct LineupComponentEntry {
  std::uint32_t abi_version;  // first member, never moves: the host reads it before anything
  const char* type_name;
  const char* sdk_version;
  Component* (*create)();
  void (*destroy)(Component*);
};
}

}  // namespace lineup

#define LINEUP_COMPONENT_ENTRY_SYMBOL "lineup_component_entry"

// Registers `Type` as this library's component with an explicit ABI version (tests use it to
// build a mismatching plugin). Use LINEUP_REGISTER_COMPONENT.
#define LINEUP_REGISTER_COMPONENT_WITH_ABI(Type, abi)                                          \
  extern "C" LINEUP_EXPORT const ::lineup::LineupComponentEntry* lineup_component_entry() {    \
    static const ::lineup::LineupComponentEntry entry{                                         \
        (abi), #Type, LINEUP_SDK_VERSION, []() -> ::lineup::Component* { return new Type(); }, \
        [](::lineup::Component* c) { delete c; }};                                             \
    return &entry;                                                                             \
  }

#define LINEUP_REGISTER_COMPONENT(Type) \
  LINEUP_REGISTER_COMPONENT_WITH_ABI(Type, ::lineup::kComponentAbiVersion)
