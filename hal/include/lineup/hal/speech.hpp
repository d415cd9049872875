#pragma once
// hal::Speech: text to speech with a queue. Requests are said one after the other in order;
// events report when each starts and finishes.

#include <cstdint>
#include <functional>
#include <string>

#include "lineup/core/clock.hpp"
#include "lineup/hal/export.hpp"

namespace lineup::hal {

struct SpeechEvent {
  enum class Kind { kQueued, kStarted, kFinished, kCancelled, kFailed };
  Nanos stamp{0};
  std::uint32_t id = 0;
  Kind kind = Kind::kQueued;
  std::string detail;
};

class LINEUP_HAL_EXPORT Speech {
 public:
  virtual ~Speech();
  // Queues `text` under `id` (non-zero); emits kQueued, later kStarted and kFinished.
  virtual void say(const std::string& text, std::uint32_t id) = 0;
  // Cancels request `id` (0: everything queued or speaking); emits kCancelled for each.
  virtual void cancel(std::uint32_t id) = 0;
  virtual bool speaking() const = 0;
  // Called on the component's executor for every event.
  virtual void on_event(std::function<void(const SpeechEvent&)> listener) = 0;
};

}  // namespace lineup::hal
