#include "lineup/core/clock.hpp"

#include <algorithm>

namespace lineup {

int Clock::add_listener(Listener listener) {
  std::lock_guard<std::mutex> lock(mutex_);
  listeners_.emplace_back(next_id_, std::move(listener));
  return next_id_++;
}

void Clock::remove_listener(int id) {
  std::lock_guard<std::mutex> lock(mutex_);
  std::erase_if(listeners_, [id](const auto& l) { return l.first == id; });
}

void Clock::notify_listeners() {
  std::lock_guard<std::mutex> lock(mutex_);
  for (const auto& [id, listener] : listeners_) listener();
}

Nanos WallClock::now() const {
  return std::chrono::duration_cast<Nanos>(std::chrono::system_clock::now().time_since_epoch());
}

bool SimClock::set(Nanos t) {
  long long current = now_ns_.load(std::memory_order_acquire);
  while (t.count() > current) {
    if (now_ns_.compare_exchange_weak(current, t.count(), std::memory_order_acq_rel)) {
      notify_listeners();
      return true;
    }
  }
  return t.count() == current;
}

}  // namespace lineup
