#pragma once
// One executor thread per component: every callback of the component (lifecycle transitions,
// samples, timers) runs here, one at a time. Fast DDS listener threads only signal a source.

#include <chrono>
#include <functional>
#include <memory>
#include <string>

#include "lineup/core/clock.hpp"
#include "lineup/core/endpoints.hpp"
#include "lineup/core/export.hpp"

namespace lineup {

class LINEUP_EXPORT Executor {
 public:
  // Something to drain when signalled (a reader). signal() is cheap, thread-safe and coalesces:
  // many signals before the drain runs give one drain.
  class Source {
   public:
    virtual ~Source() = default;
    virtual void signal() = 0;
    virtual void cancel() = 0;  // no drain after this returns (unless one is running now)
  };

  Executor(std::string name, const Clock& clock);
  ~Executor();  // stops the thread; pending work is dropped
  Executor(const Executor&) = delete;
  Executor& operator=(const Executor&) = delete;

  const std::string& name() const;

  // Runs fn on the executor thread, also while dispatching is off.
  void post(std::function<void()> fn);
  // Runs fn on the executor thread and waits; rethrows what fn throws. Throws
  // std::runtime_error if fn does not finish within `timeout`. Runs fn inline when called
  // from the executor thread itself.
  void run_sync(const std::function<void()>& fn, std::chrono::milliseconds timeout);

  std::shared_ptr<Source> add_source(std::function<void()> drain);
  // A periodic timer on the executor's clock (or on the wall clock when `wall` is true).
  std::shared_ptr<detail::TimerEntry> add_timer(Nanos period, std::function<void()> fn,
                                                bool wall = false);

  // While off, sources and timers wait (timers do not fire; signalled sources stay pending).
  void set_dispatching(bool on);
  // Called on the executor thread when a sample or timer callback throws; dispatching is
  // switched off before the handler runs.
  void set_error_handler(std::function<void(const std::string& what)> handler);

  bool in_executor_thread() const;
  void stop();

 private:
  struct Impl;
  std::shared_ptr<Impl> impl_;
};

}  // namespace lineup
