#include "lineup/core/executor.hpp"

#include <pthread.h>

#include <atomic>
#include <climits>
#include <condition_variable>
#include <deque>
#include <exception>
#include <future>
#include <mutex>
#include <stdexcept>
#include <thread>
#include <vector>

namespace lineup {

namespace {
using SteadyClock = std::chrono::steady_clock;

// Idle listeners of the process (lockstep simulation). `count` lets executors skip the lock
// when nobody listens.
struct IdleListeners {
  std::mutex mutex;
  int next_id = 0;
  std::vector<std::pair<int, std::function<void(const Executor&)>>> listeners;
  std::atomic<int> count{0};
};
IdleListeners& idle_listeners() {
  static auto* l = new IdleListeners();  // never destroyed: executors may stop during exit
  return *l;
}
}  // namespace

struct Executor::Impl : std::enable_shared_from_this<Executor::Impl> {
  struct SourceImpl;
  struct TimerImpl;

  Impl(std::string n, const Clock& c) : name(std::move(n)), clock(c) {}

  std::string name;
  const Clock& clock;
  Executor* owner = nullptr;  // for idle listeners
  mutable std::mutex mutex;
  std::condition_variable cv;
  bool running = true;
  bool dispatching = false;
  bool woken = false;
  bool busy = false;            // a callback is running
  bool started = false;         // dispatching was switched on at least once
  bool idle_announced = false;  // idle listeners were told since the last callback
  // Had work since it last told the idle listeners (read without its lock by others_active).
  std::atomic<bool> active{true};
  std::deque<std::function<void()>> tasks;
  std::deque<std::function<void()>> idle_tasks;
  std::deque<std::shared_ptr<SourceImpl>> ready;
  std::vector<std::shared_ptr<TimerImpl>> timers;
  std::function<void(const std::string&)> on_error;
  std::thread thread;
  int clock_listener = -1;
  // The earliest simulated-clock timer deadline (ns) while the loop sleeps: the clock listener
  // wakes this executor only when simulated time reaches it, not at every step of the world.
  // LLONG_MIN while the loop is awake (wake at any tick), LLONG_MAX with no clock timer.
  std::atomic<long long> clock_due_ns{LLONG_MIN};

  // The executors of this process, for lockstep quiescence queries.
  static std::mutex& registry_mutex() {
    static auto* m = new std::mutex();
    return *m;
  }
  static std::vector<Impl*>& registry() {
    static auto* r = new std::vector<Impl*>();
    return *r;
  }
  bool quiescent_locked(Nanos t) const;

  void wake() {
    {
      std::lock_guard<std::mutex> lock(mutex);
      woken = true;
    }
    cv.notify_one();
  }
  void loop();
  void report(const std::string& what) {
    // Called on the executor thread with the mutex released.
    {
      std::lock_guard<std::mutex> lock(mutex);
      dispatching = false;
    }
    if (on_error) on_error(what);
  }
};

struct Executor::Impl::SourceImpl final : Executor::Source {
  SourceImpl(std::weak_ptr<Impl> e, std::function<void()> d)
      : executor(std::move(e)), drain(std::move(d)) {}
  void signal() override {
    if (pending.exchange(true, std::memory_order_acq_rel)) return;  // already queued
    auto e = executor.lock();
    if (!e) return;
    {
      std::lock_guard<std::mutex> lock(e->mutex);
      if (!e->running) return;
      e->ready.push_back(std::static_pointer_cast<SourceImpl>(shared_from_this_()));
    }
    e->cv.notify_one();
  }
  void cancel() override {
    std::lock_guard<std::recursive_mutex> lock(run_mutex);  // waits for a drain in progress
    cancelled = true;
  }
  void run() {
    pending.store(false, std::memory_order_release);
    std::lock_guard<std::recursive_mutex> lock(run_mutex);
    if (!cancelled) drain();
  }
  std::shared_ptr<Source> shared_from_this_() { return self.lock(); }

  std::weak_ptr<Impl> executor;
  std::weak_ptr<SourceImpl> self;
  std::function<void()> drain;
  std::atomic<bool> pending{false};
  std::recursive_mutex run_mutex;  // recursive: a callback may cancel its own source
  bool cancelled = false;
};

struct Executor::Impl::TimerImpl final : detail::TimerEntry {
  void cancel() override {
    auto e = executor.lock();
    if (!e) {
      cancelled = true;
      return;
    }
    std::lock_guard<std::mutex> lock(e->mutex);
    cancelled = true;
    std::erase_if(e->timers, [this](const auto& t) { return t.get() == this; });
  }
  std::weak_ptr<Impl> executor;
  Nanos period{0};
  bool wall = false;
  // Next deadline: steady-clock ns for wall timers, clock ns for clock timers.
  Nanos next{0};
  std::function<void()> fn;
  bool cancelled = false;
};

void Executor::Impl::loop() {
  std::unique_lock<std::mutex> lock(mutex);
  while (running) {
    if (!tasks.empty()) {
      auto task = std::move(tasks.front());
      tasks.pop_front();
      busy = true;
      idle_announced = false;
      active.store(true);
      lock.unlock();
      task();  // tasks report their own errors (run_sync) or must not throw (post)
      lock.lock();
      busy = false;
      continue;
    }
    if (dispatching && !ready.empty()) {
      auto source = std::move(ready.front());
      ready.pop_front();
      busy = true;
      idle_announced = false;
      active.store(true);
      lock.unlock();
      try {
        source->run();
      } catch (const std::exception& e) {
        report(std::string("callback on a subscription threw: ") + e.what());
      } catch (...) {
        report("callback on a subscription threw a non-standard exception");
      }
      lock.lock();
      busy = false;
      continue;
    }
    // Timers: the earliest due one runs; otherwise sleep until the earliest wall deadline.
    const Nanos steady_now =
        std::chrono::duration_cast<Nanos>(SteadyClock::now().time_since_epoch());
    const Nanos clock_now = clock.now();
    std::shared_ptr<TimerImpl> due;
    Nanos earliest_wall = Nanos::max();
    bool has_clock_timer = false;
    Nanos earliest_clock = Nanos::max();
    if (dispatching) {
      for (const auto& t : timers) {
        const Nanos now = t->wall ? steady_now : clock_now;
        if (t->next <= now) {
          if (!due) due = t;
        } else if (t->wall || !clock.simulated()) {
          // Clock timers on the wall clock: convert the deadline to the steady clock.
          const Nanos wait = t->next - now;
          earliest_wall = std::min(earliest_wall, steady_now + wait);
        } else {
          has_clock_timer = true;
          earliest_clock = std::min(earliest_clock, t->next);
        }
      }
    }
    if (due) {
      const Nanos now = due->wall ? steady_now : clock_now;
      due->next += due->period;
      if (due->next <= now) due->next = now + due->period;  // missed periods are skipped
      auto fn = due->fn;
      busy = true;
      idle_announced = false;
      active.store(true);
      lock.unlock();
      try {
        fn();
      } catch (const std::exception& e) {
        report(std::string("timer callback threw: ") + e.what());
      } catch (...) {
        report("timer callback threw a non-standard exception");
      }
      lock.lock();
      busy = false;
      continue;
    }
    if (!idle_tasks.empty()) {
      auto task = std::move(idle_tasks.front());
      idle_tasks.pop_front();
      busy = true;
      idle_announced = false;
      active.store(true);
      lock.unlock();
      task();  // must not throw (as post)
      lock.lock();
      busy = false;
      continue;
    }
    if (!idle_announced && idle_listeners().count.load(std::memory_order_acquire) > 0) {
      idle_announced = true;
      active.store(false);  // before the listeners look at the others (others_active)
      lock.unlock();
      {
        auto& l = idle_listeners();
        std::lock_guard<std::mutex> listeners_lock(l.mutex);
        for (const auto& [id, listener] : l.listeners) listener(*owner);
      }
      lock.lock();
      continue;  // a listener may have posted work here
    }
    active.store(false);  // also when nobody listens (announced nothing): it has no work
    woken = false;
    // Tell the clock listener when to wake us, then look at the clock once more: a tick between
    // the scan above and this store would otherwise be missed (the listener fences likewise).
    clock_due_ns.store(has_clock_timer ? earliest_clock.count() : LLONG_MAX, std::memory_order_relaxed);
    std::atomic_thread_fence(std::memory_order_seq_cst);
    if (has_clock_timer && clock.now() >= earliest_clock) {
      clock_due_ns.store(LLONG_MIN, std::memory_order_relaxed);
      continue;
    }
    auto pred = [&] {
      return !running || woken || !tasks.empty() || !idle_tasks.empty() ||
             (dispatching && !ready.empty());
    };
    if (earliest_wall != Nanos::max()) {
      cv.wait_until(
          lock,
          SteadyClock::time_point(std::chrono::duration_cast<SteadyClock::duration>(earliest_wall)),
          pred);
    } else if (has_clock_timer) {
      // Simulated time wakes us through the clock listener; the cap is only a safety net.
      cv.wait_for(lock, std::chrono::milliseconds(200), pred);
    } else {
      cv.wait(lock, pred);
    }
    clock_due_ns.store(LLONG_MIN, std::memory_order_relaxed);
  }
}

Executor::Executor(std::string name, const Clock& clock)
    : impl_(std::make_shared<Impl>(std::move(name), clock)) {
  std::weak_ptr<Impl> weak = impl_;
  impl_->clock_listener = const_cast<Clock&>(clock).add_listener([weak] {
    auto e = weak.lock();
    if (!e) return;
    std::atomic_thread_fence(std::memory_order_seq_cst);  // pairs with the loop's fence
    if (e->clock.now().count() >= e->clock_due_ns.load(std::memory_order_relaxed)) e->wake();
  });
  impl_->owner = this;
  {
    std::lock_guard<std::mutex> lock(Impl::registry_mutex());
    Impl::registry().push_back(impl_.get());
  }
  impl_->thread = std::thread([impl = impl_] { impl->loop(); });
  std::string thread_name = impl_->name.substr(0, 15);
  pthread_setname_np(impl_->thread.native_handle(), thread_name.c_str());
}

Executor::~Executor() { stop(); }

const std::string& Executor::name() const { return impl_->name; }

void Executor::stop() {
  {
    std::lock_guard<std::mutex> lock(Impl::registry_mutex());
    std::erase(Impl::registry(), impl_.get());
  }
  {
    std::lock_guard<std::mutex> lock(impl_->mutex);
    if (!impl_->running && !impl_->thread.joinable()) return;
    impl_->running = false;
  }
  impl_->cv.notify_all();
  if (impl_->thread.joinable()) {
    if (impl_->thread.get_id() == std::this_thread::get_id()) {
      impl_->thread.detach();
    } else {
      impl_->thread.join();
    }
  }
  if (impl_->clock_listener >= 0) {
    const_cast<Clock&>(impl_->clock).remove_listener(impl_->clock_listener);
    impl_->clock_listener = -1;
  }
  std::lock_guard<std::mutex> lock(impl_->mutex);
  impl_->tasks.clear();
  impl_->idle_tasks.clear();
  impl_->ready.clear();
  impl_->timers.clear();
}

void Executor::post(std::function<void()> fn) {
  {
    std::lock_guard<std::mutex> lock(impl_->mutex);
    if (!impl_->running) return;
    impl_->tasks.push_back(std::move(fn));
  }
  impl_->cv.notify_one();
}

void Executor::post_idle(std::function<void()> fn) {
  {
    std::lock_guard<std::mutex> lock(impl_->mutex);
    if (!impl_->running) return;
    impl_->idle_tasks.push_back(std::move(fn));
  }
  impl_->cv.notify_one();
}

bool Executor::Impl::quiescent_locked(Nanos t) const {
  if (!running) return true;
  if (!started) return false;  // its component is still being set up
  if (busy || !tasks.empty() || !idle_tasks.empty()) return false;
  if (!dispatching) return true;
  if (!ready.empty()) return false;
  if (!clock.simulated()) return true;
  for (const auto& timer : timers) {
    if (!timer->wall && timer->next <= t) return false;
  }
  return true;
}

bool Executor::quiescent(Nanos t) const {
  std::lock_guard<std::mutex> lock(impl_->mutex);
  return impl_->quiescent_locked(t);
}

bool Executor::all_quiescent(Nanos t, const Executor* except) {
  // One atomic snapshot: every executor's lock is held at once (nothing else ever holds two),
  // so a sample handed from one executor to another between two looks cannot be missed.
  std::lock_guard<std::mutex> registry_lock(Impl::registry_mutex());
  std::vector<std::unique_lock<std::mutex>> locks;
  locks.reserve(Impl::registry().size());
  for (const Impl* e : Impl::registry()) locks.emplace_back(e->mutex);
  for (const Impl* e : Impl::registry()) {
    if (except != nullptr && e == except->impl_.get()) {
      // The caller is running (busy) and may have idle tasks queued; what matters is that
      // nothing else is waiting for it: a sample or task that arrived meanwhile.
      if (!e->tasks.empty() || (e->dispatching && !e->ready.empty())) return false;
      continue;
    }
    if (!e->quiescent_locked(t)) return false;
  }
  return true;
}

bool Executor::others_active(const Executor* a, const Executor* b) {
  std::lock_guard<std::mutex> registry_lock(Impl::registry_mutex());
  for (const Impl* e : Impl::registry()) {
    if ((a != nullptr && e == a->impl_.get()) || (b != nullptr && e == b->impl_.get())) continue;
    if (e->active.load()) return true;
  }
  return false;
}

int Executor::add_idle_listener(std::function<void(const Executor&)> listener) {
  auto& l = idle_listeners();
  std::lock_guard<std::mutex> lock(l.mutex);
  l.listeners.emplace_back(l.next_id, std::move(listener));
  l.count.store(static_cast<int>(l.listeners.size()), std::memory_order_release);
  return l.next_id++;
}

void Executor::remove_idle_listener(int id) {
  auto& l = idle_listeners();
  std::lock_guard<std::mutex> lock(l.mutex);
  std::erase_if(l.listeners, [id](const auto& e) { return e.first == id; });
  l.count.store(static_cast<int>(l.listeners.size()), std::memory_order_release);
}

bool Executor::in_executor_thread() const {
  return impl_->thread.get_id() == std::this_thread::get_id();
}

void Executor::run_sync(const std::function<void()>& fn, std::chrono::milliseconds timeout) {
  if (in_executor_thread()) {
    fn();
    return;
  }
  auto done = std::make_shared<std::promise<void>>();
  auto future = done->get_future();
  {
    std::lock_guard<std::mutex> lock(impl_->mutex);
    if (!impl_->running) throw std::runtime_error("executor '" + impl_->name + "' is stopped");
    impl_->tasks.push_back([fn, done] {
      try {
        fn();
        done->set_value();
      } catch (...) {
        done->set_exception(std::current_exception());
      }
    });
  }
  impl_->cv.notify_one();
  if (future.wait_for(timeout) != std::future_status::ready) {
    throw std::runtime_error("timed out after " + std::to_string(timeout.count()) + " ms");
  }
  future.get();
}

std::shared_ptr<Executor::Source> Executor::add_source(std::function<void()> drain) {
  auto source = std::make_shared<Impl::SourceImpl>(impl_, std::move(drain));
  source->self = source;
  return source;
}

std::shared_ptr<detail::TimerEntry> Executor::add_timer(Nanos period, std::function<void()> fn,
                                                        bool wall) {
  if (period <= Nanos::zero()) throw std::invalid_argument("timer period must be positive");
  auto timer = std::make_shared<Impl::TimerImpl>();
  timer->executor = impl_;
  timer->period = period;
  timer->wall = wall;
  timer->fn = std::move(fn);
  const Nanos now = wall ? std::chrono::duration_cast<Nanos>(SteadyClock::now().time_since_epoch())
                         : impl_->clock.now();
  timer->next = now + period;
  {
    std::lock_guard<std::mutex> lock(impl_->mutex);
    impl_->timers.push_back(timer);
    impl_->woken = true;  // an idle executor must recompute its deadline
  }
  impl_->cv.notify_one();
  return timer;
}

void Executor::set_dispatching(bool on) {
  {
    std::lock_guard<std::mutex> lock(impl_->mutex);
    if (on && !impl_->dispatching) {
      // Timers start their period afresh when dispatching resumes.
      const Nanos steady_now =
          std::chrono::duration_cast<Nanos>(SteadyClock::now().time_since_epoch());
      const Nanos clock_now = impl_->clock.now();
      for (auto& t : impl_->timers) t->next = (t->wall ? steady_now : clock_now) + t->period;
    }
    impl_->dispatching = on;
    impl_->started = impl_->started || on;
    impl_->woken = true;  // timers may now be due
  }
  impl_->cv.notify_one();
}

void Executor::set_error_handler(std::function<void(const std::string&)> handler) {
  std::lock_guard<std::mutex> lock(impl_->mutex);
  impl_->on_error = std::move(handler);
}

}  // namespace lineup
