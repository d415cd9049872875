#include "lineup/core/host.hpp"

#include <dlfcn.h>
#include <spdlog/spdlog.h>
#include <unistd.h>

#include <atomic>
#include <cstdlib>
#include <filesystem>
#include <mutex>
#include <sstream>

#include "lineup/core/component.hpp"
#include "lineup/core/executor.hpp"
#include "lineup/core/header.hpp"
#include "lineup/core/participant.hpp"
#include "lineup/topics.hpp"

namespace lineup {

const char* to_string(ComponentState state) {
  switch (state) {
    case ComponentState::kUnloaded:
      return "unloaded";
    case ComponentState::kUnconfigured:
      return "unconfigured";
    case ComponentState::kInactive:
      return "inactive";
    case ComponentState::kActive:
      return "active";
    case ComponentState::kFinalized:
      return "finalized";
    case ComponentState::kError:
      return "error";
  }
  return "?";
}

namespace {

std::string executable_dir() {
  std::error_code ec;
  auto exe = std::filesystem::read_symlink("/proc/self/exe", ec);
  return ec ? std::string() : exe.parent_path().string();
}

std::vector<std::string> search_dirs(const HostConfig& config) {
  std::vector<std::string> dirs = config.component_path;
  if (const char* env = std::getenv("LINEUP_COMPONENT_PATH"); env != nullptr) {
    std::stringstream ss(env);
    for (std::string d; std::getline(ss, d, ':');) {
      if (!d.empty()) dirs.push_back(d);
    }
  }
  dirs.push_back(executable_dir() + "/../lib/lineup/components");  // installed layout
  dirs.push_back(LINEUP_BUILD_COMPONENT_DIR);                      // build tree
  return dirs;
}

std::string find_library(const ComponentConfig& c, const HostConfig& config) {
  if (c.library.find('/') != std::string::npos) {
    if (!std::filesystem::exists(c.library)) {
      throw std::runtime_error("component '" + c.name + "': library '" + c.library +
                               "' does not exist");
    }
    return c.library;
  }
  std::string looked;
  for (const auto& dir : search_dirs(config)) {
    for (const std::string& file :
         {"liblineup_" + c.library + ".so", "lib" + c.library + ".so", c.library}) {
      const std::string path = dir + "/" + file;
      if (std::filesystem::is_regular_file(path))
        return std::filesystem::weakly_canonical(path).string();
    }
    looked += "\n  " + dir;
  }
  throw std::runtime_error("component '" + c.name + "': library '" + c.library +
                           "' not found; looked for liblineup_" + c.library + ".so in:" + looked);
}

// An open plugin library. dlclose()s when destroyed: destroy its component first.
class Plugin {
 public:
  Plugin(const std::string& instance, const std::string& path) : path_(path) {
    handle_ = ::dlopen(path.c_str(), RTLD_NOW | RTLD_LOCAL);
    if (handle_ == nullptr) {
      throw std::runtime_error("component '" + instance + "': cannot load '" + path +
                               "': " + ::dlerror());
    }
    using EntryFn = const LineupComponentEntry* (*)();
    auto fn = reinterpret_cast<EntryFn>(::dlsym(handle_, LINEUP_COMPONENT_ENTRY_SYMBOL));
    if (fn == nullptr) {
      ::dlclose(handle_);
      throw std::runtime_error("component '" + instance + "': '" + path +
                               "' has no " LINEUP_COMPONENT_ENTRY_SYMBOL
                               " entry point (is LINEUP_REGISTER_COMPONENT in its .cpp?)");
    }
    entry_ = fn();
    if (entry_ == nullptr || entry_->abi_version != kComponentAbiVersion) {
      const auto abi = entry_ ? entry_->abi_version : 0U;
      ::dlclose(handle_);
      throw std::runtime_error("component '" + instance + "': '" + path +
                               "' was built for component ABI " + std::to_string(abi) +
                               ", this host has ABI " + std::to_string(kComponentAbiVersion) +
                               ": rebuild it against this SDK");
    }
  }
  ~Plugin() { ::dlclose(handle_); }
  Plugin(const Plugin&) = delete;
  Plugin& operator=(const Plugin&) = delete;
  const LineupComponentEntry& entry() const { return *entry_; }

 private:
  std::string path_;
  void* handle_ = nullptr;
  const LineupComponentEntry* entry_ = nullptr;
};

}  // namespace

struct Host::Impl {
  struct Slot {
    ComponentConfig config;
    std::unique_ptr<Plugin> plugin;
    std::unique_ptr<Executor> executor;
    std::unique_ptr<Context> context;
    Component* component = nullptr;
    std::atomic<ComponentState> state{ComponentState::kUnloaded};
    mutable std::mutex error_mutex;
    std::string error;
    std::string type_name;

    void set_error(const std::string& what) {
      {
        std::lock_guard<std::mutex> lock(error_mutex);
        error = what;
      }
      state = ComponentState::kError;
    }
  };

  explicit Impl(HostConfig c) : config(std::move(c)) {}

  HostConfig config;
  std::unique_ptr<Clock> clock;
  std::unique_ptr<Participant> participant;
  std::unique_ptr<Executor> host_executor;
  std::vector<std::unique_ptr<Slot>> slots;
  Publisher<msg::Heartbeat> heartbeat_pub;
  Subscription clock_sub;
  Timer heartbeat_timer;
  std::uint64_t heartbeat_seq = 0;
  std::chrono::steady_clock::time_point started_at;
  bool started = false;

  std::chrono::milliseconds timeout() const {
    return std::chrono::milliseconds(static_cast<long>(config.transition_timeout_s * 1000.0));
  }

  void transition(Slot& s, const char* what, const std::function<void()>& fn) {
    try {
      s.executor->run_sync(fn, timeout());
    } catch (const std::exception& e) {
      const std::string message = "component '" + s.config.name + "' (" + s.type_name +
                                  ") failed to " + what + ": " + e.what();
      s.set_error(message);
      throw std::runtime_error(message);
    }
  }

  void load(const ComponentConfig& cc) {
    auto slot = std::make_unique<Slot>();
    slot->config = cc;
    slot->plugin = std::make_unique<Plugin>(cc.name, find_library(cc, config));
    slot->type_name = slot->plugin->entry().type_name;
    slot->executor = std::make_unique<Executor>(cc.name, *clock);
    Slot* raw = slot.get();
    slot->executor->set_error_handler([raw](const std::string& what) {
      spdlog::error("component '{}': {}; it stops dispatching", raw->config.name, what);
      raw->set_error(what);
    });
    ContextOptions o;
    o.name = cc.name;
    o.participant = participant.get();
    o.executor = slot->executor.get();
    o.clock = clock.get();
    o.parameters = Parameters(cc.name, cc.parameters_yaml);
    o.remaps = cc.remaps;
    slot->context = std::make_unique<Context>(std::move(o));
    const auto& entry = slot->plugin->entry();
    slot->executor->run_sync([&] { raw->component = entry.create(); }, timeout());
    if (slot->component == nullptr)
      throw std::runtime_error("component '" + cc.name + "': its factory returned null");
    slot->state = ComponentState::kUnconfigured;
    slots.push_back(std::move(slot));
  }

  void configure(Slot& s) {
    transition(s, "configure", [&] {
      s.component->on_configure(*s.context);
      s.context->params().check_all_declared();
    });
    s.state = ComponentState::kInactive;
  }

  void activate(Slot& s) {
    transition(s, "activate", [&] {
      s.component->on_activate();
      s.executor->set_dispatching(true);
    });
    s.state = ComponentState::kActive;
  }

  // Best effort, for shutdown: logs and goes on.
  void unload(Slot& s) {
    const ComponentState st = s.state;
    auto step = [&](const char* what, const std::function<void()>& fn) {
      try {
        s.executor->run_sync(fn, timeout());
      } catch (const std::exception& e) {
        spdlog::error("component '{}': {} failed: {}", s.config.name, what, e.what());
      }
    };
    if (s.component != nullptr) {
      step("deactivate", [&] {
        s.executor->set_dispatching(false);
        if (st == ComponentState::kActive) s.component->on_deactivate();
      });
      if (st == ComponentState::kActive || st == ComponentState::kInactive ||
          st == ComponentState::kError) {
        step("cleanup", [&] { s.component->on_cleanup(); });
      }
      step("destroy", [&] {
        s.plugin->entry().destroy(s.component);
        s.component = nullptr;
      });
    }
    s.executor->stop();
    s.context.reset();
    s.executor.reset();
    s.plugin.reset();
    if (s.state != ComponentState::kError) s.state = ComponentState::kFinalized;
  }

  void publish_heartbeat() {
    msg::Heartbeat hb;
    stamp(hb.header(), clock->now(), heartbeat_seq++, "");
    hb.host_name(config.name);
    hb.pid(static_cast<std::uint32_t>(::getpid()));
    hb.uptime_s(
        std::chrono::duration<double>(std::chrono::steady_clock::now() - started_at).count());
    for (const auto& s : slots) {
      msg::ComponentStatus cs;
      cs.name(s->config.name);
      cs.type_name(s->type_name);
      cs.state(static_cast<std::uint8_t>(s->state.load()));
      std::lock_guard<std::mutex> lock(s->error_mutex);
      cs.error(s->error.substr(0, 255));
      hb.components().push_back(std::move(cs));
    }
    heartbeat_pub.publish(hb);
  }
};

Host::Host(HostConfig config) : impl_(std::make_unique<Impl>(std::move(config))) {}
Host::~Host() { stop(); }

const HostConfig& Host::config() const { return impl_->config; }
Participant& Host::participant() { return *impl_->participant; }

void Host::start() {
  auto& m = *impl_;
  m.started = true;
  m.started_at = std::chrono::steady_clock::now();
  try {
    if (m.config.simulated_clock) {
      m.clock = std::make_unique<SimClock>();
    } else {
      m.clock = std::make_unique<WallClock>();
    }
    ParticipantOptions po;
    po.domain_id = m.config.domain_id;
    po.name = m.config.name;
    po.profile = m.config.dds_profile;
    po.profiles_file = m.config.dds_profiles_file;
    po.shm_dir = m.config.shm_dir;
    m.participant = std::make_unique<Participant>(po);

    m.host_executor = std::make_unique<Executor>("host", *m.clock);
    ContextOptions o;
    o.name = "host";
    o.participant = m.participant.get();
    o.executor = m.host_executor.get();
    o.clock = m.clock.get();
    Context host_context(std::move(o));
    m.heartbeat_pub = host_context.publisher(topics::kHeartbeat);
    if (m.config.simulated_clock) {
      auto* sim = static_cast<SimClock*>(m.clock.get());
      m.clock_sub = host_context.subscribe(topics::kClock, [sim](const msg::Clock& c) {
        sim->set(Nanos(static_cast<long long>(c.now_ns())));
      });
    }
    m.heartbeat_timer =
        host_context.wall_timer(std::chrono::duration_cast<Nanos>(
                                    std::chrono::duration<double>(m.config.heartbeat_period_s)),
                                [&m] { m.publish_heartbeat(); });
    m.host_executor->set_dispatching(true);

    for (const auto& cc : m.config.components) m.load(cc);
    m.host_executor->post([&m] { m.publish_heartbeat(); });
    for (auto& s : m.slots) m.configure(*s);
    for (auto& s : m.slots) m.activate(*s);
    m.host_executor->post([&m] { m.publish_heartbeat(); });
  } catch (...) {
    stop();
    throw;
  }
}

void Host::stop() {
  auto& m = *impl_;
  if (!m.started) return;
  m.started = false;
  for (auto it = m.slots.rbegin(); it != m.slots.rend(); ++it) m.unload(**it);
  if (m.host_executor) {
    // Last heartbeat shows every component finalized (or in error).
    try {
      m.host_executor->run_sync([&m] { m.publish_heartbeat(); }, std::chrono::seconds(2));
    } catch (const std::exception&) {
    }
    m.host_executor->stop();
  }
  m.heartbeat_timer.reset();
  m.clock_sub.reset();
  m.heartbeat_pub.reset();
  m.host_executor.reset();
  m.participant.reset();
}

std::vector<ComponentStatusInfo> Host::status() const {
  std::vector<ComponentStatusInfo> out;
  for (const auto& s : impl_->slots) {
    std::lock_guard<std::mutex> lock(s->error_mutex);
    out.push_back({s->config.name, s->type_name, s->state.load(), s->error});
  }
  return out;
}

}  // namespace lineup
