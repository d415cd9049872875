#pragma once
// What a component gets from its host: typed publishers and subscriptions made from topic
// specs, timers on the component's clock, typed parameters and a logger. Everything a
// component registers runs on the component's own executor thread, one callback at a time.

#include <atomic>
#include <functional>
#include <memory>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include <lineup/msg/type_info.hpp>

#include "lineup/core/clock.hpp"
#include "lineup/core/endpoints.hpp"
#include "lineup/core/export.hpp"
#include "lineup/core/parameters.hpp"
#include "lineup/core/topic.hpp"

namespace spdlog {
class logger;
}

namespace lineup {

class Participant;
class Executor;

struct ContextOptions {
  std::string name;  // instance name, unique in the host
  Participant* participant = nullptr;
  Executor* executor = nullptr;
  const Clock* clock = nullptr;
  Parameters parameters;
  std::vector<std::pair<std::string, std::string>> remaps;  // topic name -> new name
};

// Keeps a process-idle watch alive (Context::watch_process_idle); reset() or destruction ends it.
class LINEUP_EXPORT IdleWatch {
 public:
  IdleWatch() = default;
  IdleWatch(int id, std::shared_ptr<std::atomic<bool>> alive) : id_(id), alive_(std::move(alive)) {}
  IdleWatch(IdleWatch&& other) noexcept { *this = std::move(other); }
  IdleWatch& operator=(IdleWatch&& other) noexcept;
  ~IdleWatch() { reset(); }
  explicit operator bool() const { return id_ >= 0; }
  void reset();

 private:
  int id_ = -1;
  std::shared_ptr<std::atomic<bool>> alive_;
};

class LINEUP_EXPORT Context {
 public:
  explicit Context(ContextOptions options);
  ~Context();
  Context(const Context&) = delete;
  Context& operator=(const Context&) = delete;

  const std::string& name() const;
  spdlog::logger& log() const;
  const Clock& clock() const;
  Nanos now() const;
  Parameters& params();

  template <class T>
  T param(std::string_view key, const T& default_value, std::string_view description = {}) {
    return params().get<T>(key, default_value, description);
  }

  template <class T>
  Publisher<T> publisher(const Topic<T>& topic) {
    return Publisher<T>(make_writer(topic.name, msg::type_info<T>(), topic.qos));
  }

  // `callback(const T&)` runs on the component's executor. The reference is valid only during
  // the call: it may point into shared memory.
  template <class T, class F>
  Subscription subscribe(const Topic<T>& topic, F&& callback) {
    return make_subscription(topic.name, msg::type_info<T>(), topic.qos,
                             [cb = std::forward<F>(callback)](const void* sample) mutable {
                               cb(*static_cast<const T*>(sample));
                             });
  }

  // Periodic timer on the component's clock (simulated time in simulation).
  Timer timer(Nanos period, std::function<void()> callback);
  // Periodic timer on the wall clock, also in simulation (for device I/O and the simulator).
  Timer wall_timer(Nanos period, std::function<void()> callback);
  // Runs `fn` on the component's executor soon (e.g. a result handed over from an I/O thread).
  void post(std::function<void()> fn);
  // Runs `fn` on the component's executor once it has nothing else queued or due.
  void post_idle(std::function<void()> fn);

  // Lockstep simulation (the simulator's `lockstep` mode; docs/simulator.md). True when every
  // other executor of this process is quiescent at `t` (no callback running, nothing queued,
  // no timer on the simulated clock due at or before t) and nothing new is queued for this one.
  bool others_quiescent(Nanos t) const;
  // `fn` runs on this component's executor, after its own queued work, whenever another
  // executor of the process has run out of work and no executor but this one still has work
  // it has not finished (coalesced: at most one call pending).
  IdleWatch watch_process_idle(std::function<void()> fn);

  // The DDS topic name after this instance's remaps.
  std::string resolve(std::string_view topic) const;

  // Type-erased forms, for tools that know a type only by name.
  std::shared_ptr<detail::Writer> make_writer(std::string_view topic, const msg::TypeInfo& type,
                                              QosPreset qos);
  Subscription make_subscription(std::string_view topic, const msg::TypeInfo& type, QosPreset qos,
                                 std::function<void(const void*)> on_sample);

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace lineup
