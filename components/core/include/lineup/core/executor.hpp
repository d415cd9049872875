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
  // Runs fn on the executor thread once it has nothing else to do: no task, no signalled
  // source (while dispatching) and no due timer.
  void post_idle(std::function<void()> fn);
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

  // Lockstep simulation (docs/simulator.md). Every executor of the process is registered.
  // Quiescent at t: no callback running, nothing queued (tasks, idle tasks, signalled sources
  // while dispatching) and, while dispatching on a simulated clock, no clock timer due at or
  // before t. Wall timers are not counted. An executor that has never dispatched (its
  // component is still starting) is not quiescent; a stopped one, or one that stopped
  // dispatching (a component in error), is.
  bool quiescent(Nanos t) const;
  // All registered executors but `except` (may be null) are quiescent at t, and `except` has no
  // queued task or signalled source (it is the caller: running, so not idle). One atomic
  // snapshot of all executors.
  static bool all_quiescent(Nanos t, const Executor* except);
  // `listener(executor)` is called (on that executor's thread, with no lock held) whenever an
  // executor of the process runs out of work and is about to wait. It must not block.
  static int add_idle_listener(std::function<void(const Executor&)> listener);
  // Some registered executor but `a` and `b` (either may be null) has had work since it last
  // told the idle listeners, so it will tell them again: a listener that only cares about the
  // whole process going idle may wait for that call. Each executor marks itself inactive before
  // it calls the listeners, so of several going idle at once the last one sees none active.
  static bool others_active(const Executor* a, const Executor* b);
  static void remove_idle_listener(int id);

 private:
  struct Impl;
  std::shared_ptr<Impl> impl_;
};

}  // namespace lineup
