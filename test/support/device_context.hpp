#pragma once
// One component's Context for tests without a host: a wall clock, an executor that dispatches
// on its own thread (posted work and timers run), a participant on `domain_id`, and the
// parameters given as YAML. Device backend tests build backends on it; Observer watches hosts
// with it.
#include <string>
#include <utility>

#include <lineup/core/context.hpp>
#include <lineup/core/executor.hpp>
#include <lineup/core/participant.hpp>

namespace lineup::test {

class DeviceContext {
 public:
  // shm_dir: the data-sharing directory (empty: $LINEUP_SHM_DIR or the default).
  DeviceContext(int domain_id, const std::string& name, const std::string& params_yaml, std::string shm_dir = {})
      : participant_([&] {
          ParticipantOptions o;
          o.domain_id = domain_id;
          o.shm_dir = std::move(shm_dir);
          o.name = name;
          return o;
        }()),
        executor_(name, clock_),
        context([&] {
          ContextOptions o;
          o.name = name;
          o.participant = &participant_;
          o.executor = &executor_;
          o.clock = &clock_;
          o.parameters = Parameters(name, params_yaml);
          return o;
        }()) {
    executor_.set_dispatching(true);
  }
  ~DeviceContext() { executor_.stop(); }
  DeviceContext(const DeviceContext&) = delete;
  DeviceContext& operator=(const DeviceContext&) = delete;

  Executor& executor() { return executor_; }

 private:
  WallClock clock_;
  Participant participant_;
  Executor executor_;

 public:
  Context context;  // declared last: built from the members above
};

}  // namespace lineup::test
