#pragma once
// A participant of a test's own that watches hosts from outside: a wall clock, an executor
// (dispatching) and a Context to subscribe and publish with.
#include <string>

#include <lineup/core/context.hpp>
#include <lineup/core/executor.hpp>
#include <lineup/core/participant.hpp>

namespace lineup::test {

class Observer {
 public:
  // shm_dir: the data-sharing directory (empty: $LINEUP_SHM_DIR or the default); it must be the
  // one of the hosts watched for zero-copy samples to be shared.
  explicit Observer(int domain_id, std::string shm_dir = {})
      : participant_([domain_id, &shm_dir] {
          ParticipantOptions o;
          o.domain_id = domain_id;
          o.shm_dir = shm_dir;
          o.name = "observer";
          return o;
        }()),
        executor_("observer", clock_),
        context([this] {
          ContextOptions o;
          o.name = "observer";
          o.participant = &participant_;
          o.executor = &executor_;
          o.clock = &clock_;
          return o;
        }()) {
    executor_.set_dispatching(true);
  }
  ~Observer() { executor_.stop(); }
  Observer(const Observer&) = delete;
  Observer& operator=(const Observer&) = delete;

  Executor& executor() { return executor_; }

 private:
  WallClock clock_;
  Participant participant_;
  Executor executor_;

 public:
  Context context;  // declared last: built from the members above
};

}  // namespace lineup::test
