#pragma once
// A participant of a test's own that watches hosts from outside: a wall clock, an executor
// (dispatching) and a Context to subscribe and publish with.
#include <string>
#include <utility>

#include "support/device_context.hpp"

namespace lineup::test {

class Observer : public DeviceContext {
 public:
  // shm_dir: the data-sharing directory (empty: $LINEUP_SHM_DIR or the default); it must be the
  // one of the hosts watched for zero-copy samples to be shared.
  explicit Observer(int domain_id, std::string shm_dir = {})
      : DeviceContext(domain_id, "observer", "", std::move(shm_dir)) {}
};

}  // namespace lineup::test
