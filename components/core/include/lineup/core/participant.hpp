#pragma once
// The process's one DDS participant, made from a named profile of the project's XML profiles.
// The default profile is loopback only (SHM + UDP on 127.0.0.1, unicast discovery, no
// multicast). The host, the tools and the tests all create their participant through this.

#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include "lineup/core/endpoints.hpp"
#include "lineup/core/export.hpp"
#include "lineup/core/qos.hpp"

namespace lineup {

namespace msg {
struct TypeInfo;
}

class Executor;

struct ParticipantOptions {
  int domain_id = 0;
  std::string name = "lineup";
  // Profile name in the profiles file. Empty: LINEUP_DDS_PROFILE from the environment, else
  // "lineup_loopback".
  std::string profile;
  // Empty: LINEUP_DDS_PROFILES from the environment, else the project's config/dds/lineup.xml
  // (installed beside the binaries, or in the source tree for build-tree runs).
  std::string profiles_file;
  // Directory for data-sharing pools. Empty: $LINEUP_SHM_DIR, else /dev/shm/lineup_<uid>. Stale
  // pools in it are removed when no other process uses the directory.
  std::string shm_dir;
  // Keep a table of discovered participants, writers and readers (for tools).
  bool observe_graph = false;
};

// One endpoint seen through discovery.
struct EndpointInfo {
  std::string topic;
  std::string type;
  std::string participant;  // the remote participant's name
  bool writer = false;
  bool reliable = false;
  bool transient_local = false;
};

class LINEUP_EXPORT Participant {
 public:
  // Throws std::runtime_error with a complete message (profile file, profile name, domain).
  explicit Participant(const ParticipantOptions& options);
  ~Participant();
  Participant(const Participant&) = delete;
  Participant& operator=(const Participant&) = delete;

  const ParticipantOptions& options() const;
  const std::string& profiles_file() const;
  const std::string& shm_dir() const;

  // Type-erased endpoints (Context wraps them in typed ones). Throws std::runtime_error when
  // the topic exists with another type or Fast DDS refuses the endpoint.
  std::shared_ptr<detail::Writer> make_writer(std::string_view topic, const msg::TypeInfo& type,
                                              QosPreset qos);
  // `on_sample` runs on `executor`, one sample at a time, never on a Fast DDS thread. The
  // pointer is valid only during the call (it may point into shared memory).
  std::shared_ptr<detail::Reader> make_reader(std::string_view topic, const msg::TypeInfo& type,
                                              QosPreset qos, Executor& executor,
                                              std::function<void(const void*)> on_sample);

  // Graph (needs observe_graph): every endpoint discovered so far, local ones excluded.
  std::vector<EndpointInfo> discovered_endpoints() const;
  std::vector<std::string> discovered_participants() const;

  struct Impl;
  Impl& impl() { return *impl_; }

 private:
  std::unique_ptr<Impl> impl_;
};

// The profiles file the project uses when nothing else is named (see ParticipantOptions).
LINEUP_EXPORT std::string default_profiles_file();

}  // namespace lineup
