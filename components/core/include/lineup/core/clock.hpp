#pragma once
#include <atomic>
#include <chrono>
#include <functional>
#include <mutex>
#include <vector>

#include "lineup/core/export.hpp"

namespace lineup {

// Time since the clock's epoch: the Unix epoch for the wall clock, the scenario start for the
// simulated clock. Stamps in samples are this value in nanoseconds.
using Nanos = std::chrono::nanoseconds;

class LINEUP_EXPORT Clock {
 public:
  virtual ~Clock() = default;
  virtual Nanos now() const = 0;
  virtual bool simulated() const = 0;

  // Called (from any thread) whenever simulated time moves; executors use it to wake up.
  // The wall clock never calls it: executors sleep on their own deadlines.
  using Listener = std::function<void()>;
  int add_listener(Listener listener);
  void remove_listener(int id);

 protected:
  void notify_listeners();

 private:
  std::mutex mutex_;
  int next_id_ = 0;
  std::vector<std::pair<int, Listener>> listeners_;
};

class LINEUP_EXPORT WallClock final : public Clock {
 public:
  Nanos now() const override;
  bool simulated() const override { return false; }
};

// Time set from outside (the host feeds it from the clock topic). Never goes backwards.
class LINEUP_EXPORT SimClock final : public Clock {
 public:
  Nanos now() const override { return Nanos(now_ns_.load(std::memory_order_acquire)); }
  bool simulated() const override { return true; }
  // Returns false (and keeps the old time) when t is earlier than the current time.
  bool set(Nanos t);

 private:
  std::atomic<long long> now_ns_{0};
};

}  // namespace lineup
