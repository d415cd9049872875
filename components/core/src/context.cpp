#include "lineup/core/context.hpp"

#include <spdlog/sinks/stdout_color_sinks.h>
#include <spdlog/spdlog.h>

#include <stdexcept>
#include <utility>

#include "lineup/core/component.hpp"
#include "lineup/core/executor.hpp"
#include "lineup/core/participant.hpp"

namespace lineup {

Component::~Component() = default;

struct Context::Impl {
  ContextOptions o;
  std::shared_ptr<spdlog::logger> logger;
};

namespace {
std::shared_ptr<spdlog::sinks::sink> shared_sink() {
  static auto sink = std::make_shared<spdlog::sinks::stderr_color_sink_mt>();
  return sink;
}
}  // namespace

Context::Context(ContextOptions options) : impl_(std::make_unique<Impl>()) {
  impl_->o = std::move(options);
  if (impl_->o.participant == nullptr || impl_->o.executor == nullptr ||
      impl_->o.clock == nullptr) {
    throw std::invalid_argument("Context needs a participant, an executor and a clock");
  }
  impl_->logger = std::make_shared<spdlog::logger>(impl_->o.name, shared_sink());
  impl_->logger->set_level(spdlog::get_level());
}

Context::~Context() = default;

const std::string& Context::name() const { return impl_->o.name; }
spdlog::logger& Context::log() const { return *impl_->logger; }
const Clock& Context::clock() const { return *impl_->o.clock; }
Nanos Context::now() const { return impl_->o.clock->now(); }
Parameters& Context::params() { return impl_->o.parameters; }

std::string Context::resolve(std::string_view topic) const {
  for (const auto& [from, to] : impl_->o.remaps) {
    if (from == topic) return to;
  }
  return std::string(topic);
}

std::shared_ptr<detail::Writer> Context::make_writer(std::string_view topic,
                                                     const msg::TypeInfo& type, QosPreset qos) {
  return impl_->o.participant->make_writer(resolve(topic), type, qos);
}

Subscription Context::make_subscription(std::string_view topic, const msg::TypeInfo& type,
                                        QosPreset qos, std::function<void(const void*)> on_sample) {
  return Subscription(impl_->o.participant->make_reader(resolve(topic), type, qos,
                                                        *impl_->o.executor, std::move(on_sample)));
}

Timer Context::timer(Nanos period, std::function<void()> callback) {
  return Timer(impl_->o.executor->add_timer(period, std::move(callback), false));
}

Timer Context::wall_timer(Nanos period, std::function<void()> callback) {
  return Timer(impl_->o.executor->add_timer(period, std::move(callback), true));
}

void Context::post(std::function<void()> fn) { impl_->o.executor->post(std::move(fn)); }

void Context::post_idle(std::function<void()> fn) { impl_->o.executor->post_idle(std::move(fn)); }

bool Context::others_quiescent(Nanos t) const {
  return Executor::all_quiescent(t, impl_->o.executor);
}

IdleWatch Context::watch_process_idle(std::function<void()> fn) {
  Executor* own = impl_->o.executor;
  auto alive = std::make_shared<std::atomic<bool>>(true);
  auto pending = std::make_shared<std::atomic<bool>>(false);
  auto callback = std::make_shared<std::function<void()>>(std::move(fn));
  const int id = Executor::add_idle_listener([own, alive, pending, callback](const Executor& idle) {
    if (&idle == own || !alive->load(std::memory_order_acquire)) return;
    // Only the last executor to go idle wakes the watcher: one wake-up per settled step instead of
    // one per executor that ran (each a context switch of the watcher's thread).
    if (Executor::others_active(own, &idle)) return;
    if (pending->exchange(true, std::memory_order_acq_rel)) return;  // one call pending is enough
    own->post_idle([alive, pending, callback] {
      pending->store(false, std::memory_order_release);
      if (alive->load(std::memory_order_acquire)) (*callback)();
    });
  });
  return IdleWatch(id, std::move(alive));
}

IdleWatch& IdleWatch::operator=(IdleWatch&& other) noexcept {
  if (this != &other) {
    reset();
    id_ = std::exchange(other.id_, -1);
    alive_ = std::move(other.alive_);
  }
  return *this;
}

void IdleWatch::reset() {
  if (id_ < 0) return;
  alive_->store(false, std::memory_order_release);
  Executor::remove_idle_listener(id_);
  id_ = -1;
  alive_.reset();
}

}  // namespace lineup
