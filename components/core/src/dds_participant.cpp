// The only place (with dds_endpoints.cpp) that talks to Fast DDS.
#include <dirent.h>
#include <fcntl.h>
#include <sys/file.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cstdlib>
#include <fastdds/dds/domain/DomainParticipant.hpp>
#include <fastdds/dds/domain/DomainParticipantFactory.hpp>
#include <fastdds/dds/domain/DomainParticipantListener.hpp>
#include <fastdds/dds/publisher/Publisher.hpp>
#include <fastdds/dds/subscriber/Subscriber.hpp>
#include <fastdds/dds/topic/TypeSupport.hpp>
#include <filesystem>
#include <map>
#include <mutex>
#include <set>
#include <sstream>
#include <stdexcept>

#include "dds_impl.hpp"
#include "lineup/core/participant.hpp"
#include "lineup/msg/type_info.hpp"

namespace lineup {

namespace dds = eprosima::fastdds::dds;
using eprosima::fastrtps::types::ReturnCode_t;

namespace {

std::string env_or(const char* name, const std::string& fallback) {
  const char* v = std::getenv(name);
  return (v != nullptr && *v != '\0') ? std::string(v) : fallback;
}

std::string executable_dir() {
  std::error_code ec;
  auto exe = std::filesystem::read_symlink("/proc/self/exe", ec);
  return ec ? std::string() : exe.parent_path().string();
}

// Profiles files are loaded once per process (Fast DDS keeps them globally).
std::mutex g_profiles_mutex;
std::set<std::string> g_loaded_profiles;

void load_profiles_once(const std::string& file) {
  std::lock_guard<std::mutex> lock(g_profiles_mutex);
  if (g_loaded_profiles.count(file) != 0) return;
  if (!std::filesystem::exists(file)) {
    throw std::runtime_error("DDS profiles file '" + file + "' does not exist");
  }
  if (dds::DomainParticipantFactory::get_instance()->load_XML_profiles_file(file) !=
      ReturnCode_t::RETCODE_OK) {
    throw std::runtime_error("DDS profiles file '" + file + "' could not be parsed");
  }
  g_loaded_profiles.insert(file);
}

}  // namespace

std::string default_profiles_file() {
  if (const char* env = std::getenv("LINEUP_DDS_PROFILES"); env != nullptr && *env != '\0') {
    return env;
  }
  // Installed layout: <prefix>/bin/tool and <prefix>/share/lineup/config/dds/lineup.xml; the
  // same relative path from <prefix>/lib/lineup/components for plugins is not needed: only
  // executables create participants.
  const std::string exe_dir = executable_dir();
  for (const char* rel : {"/../share/lineup/config/dds/lineup.xml"}) {
    std::string candidate = exe_dir + rel;
    if (std::filesystem::exists(candidate)) return std::filesystem::weakly_canonical(candidate);
  }
  return LINEUP_SOURCE_PROFILES_FILE;  // build-tree runs
}

// ---------------------------------------------------------------------------------------------
// Discovery observer (for tools).

class GraphListener final : public dds::DomainParticipantListener {
 public:
  void on_participant_discovery(
      dds::DomainParticipant*, eprosima::fastrtps::rtps::ParticipantDiscoveryInfo&& info) override {
    using S = eprosima::fastrtps::rtps::ParticipantDiscoveryInfo;
    std::lock_guard<std::mutex> lock(mutex_);
    std::ostringstream guid;
    guid << info.info.m_guid.guidPrefix;
    if (info.status == S::DISCOVERED_PARTICIPANT) {
      participants_[guid.str()] = info.info.m_participantName.to_string();
    } else if (info.status == S::REMOVED_PARTICIPANT || info.status == S::DROPPED_PARTICIPANT) {
      participants_.erase(guid.str());
      for (auto it = endpoints_.begin(); it != endpoints_.end();) {
        it = (it->first.rfind(guid.str(), 0) == 0) ? endpoints_.erase(it) : std::next(it);
      }
    }
  }
  void on_publisher_discovery(dds::DomainParticipant*,
                              eprosima::fastrtps::rtps::WriterDiscoveryInfo&& info) override {
    using S = eprosima::fastrtps::rtps::WriterDiscoveryInfo;
    update(info.info, true,
           info.status == S::DISCOVERED_WRITER || info.status == S::CHANGED_QOS_WRITER);
  }
  void on_subscriber_discovery(dds::DomainParticipant*,
                               eprosima::fastrtps::rtps::ReaderDiscoveryInfo&& info) override {
    using S = eprosima::fastrtps::rtps::ReaderDiscoveryInfo;
    update(info.info, false,
           info.status == S::DISCOVERED_READER || info.status == S::CHANGED_QOS_READER);
  }

  std::vector<EndpointInfo> endpoints() const {
    std::lock_guard<std::mutex> lock(mutex_);
    std::vector<EndpointInfo> out;
    for (const auto& [guid, e] : endpoints_) {
      EndpointInfo copy = e;
      auto p = participants_.find(guid.substr(0, guid.find('|')));
      if (p != participants_.end()) copy.participant = p->second;
      out.push_back(std::move(copy));
    }
    return out;
  }
  std::vector<std::string> participants() const {
    std::lock_guard<std::mutex> lock(mutex_);
    std::vector<std::string> out;
    for (const auto& [guid, name] : participants_) out.push_back(name);
    return out;
  }

 private:
  // ProxyData: the writer's or reader's discovery data (same accessors for both).
  template <class ProxyData>
  void update(const ProxyData& d, bool writer, bool present) {
    std::ostringstream key;
    key << d.guid().guidPrefix << '|' << d.guid().entityId;
    std::lock_guard<std::mutex> lock(mutex_);
    if (!present) {
      endpoints_.erase(key.str());
      return;
    }
    EndpointInfo& e = endpoints_[key.str()];
    e.topic = d.topicName().to_string();
    e.type = d.typeName().to_string();
    e.writer = writer;
    e.reliable = d.m_qos.m_reliability.kind == dds::RELIABLE_RELIABILITY_QOS;
    e.transient_local = d.m_qos.m_durability.kind != dds::VOLATILE_DURABILITY_QOS;
  }

  mutable std::mutex mutex_;
  std::map<std::string, std::string> participants_;  // guid prefix -> name
  std::map<std::string, EndpointInfo> endpoints_;    // "prefix|entity" -> endpoint
};

// ---------------------------------------------------------------------------------------------
// The data-sharing directory: private to the project, wiped when nobody uses it.

ShmDirectory::ShmDirectory(std::string path) : path_(std::move(path)) {
  std::error_code ec;
  std::filesystem::create_directories(path_, ec);
  if (ec)
    throw std::runtime_error("cannot create data-sharing directory '" + path_ +
                             "': " + ec.message());
  lock_fd_ = ::open((path_ + "/.lock").c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0600);
  if (lock_fd_ < 0) throw std::runtime_error("cannot open lock file in '" + path_ + "'");
  if (::flock(lock_fd_, LOCK_EX | LOCK_NB) == 0) {
    wipe_pools();  // nobody else alive: what is here was left by a crash
  }
  ::flock(lock_fd_, LOCK_SH);
}

ShmDirectory::~ShmDirectory() {
  if (lock_fd_ < 0) return;
  // The last user out removes whatever is left, and the directory itself.
  if (::flock(lock_fd_, LOCK_EX | LOCK_NB) == 0) {
    wipe_pools();
    ::unlink((path_ + "/.lock").c_str());
    ::close(lock_fd_);
    ::rmdir(path_.c_str());
    return;
  }
  ::close(lock_fd_);
}

void ShmDirectory::wipe_pools() {
  std::error_code ec;
  for (const auto& entry : std::filesystem::directory_iterator(path_, ec)) {
    const std::string name = entry.path().filename().string();
    if (name.rfind("fast_datasharing_", 0) == 0) std::filesystem::remove(entry.path(), ec);
  }
}

// ---------------------------------------------------------------------------------------------

Participant::Impl::Impl(const ParticipantOptions& o) : options(o) {
  if (options.profile.empty()) options.profile = env_or("LINEUP_DDS_PROFILE", "lineup_loopback");
  profiles_file = options.profiles_file.empty() ? default_profiles_file() : options.profiles_file;
  options.profiles_file = profiles_file;
  if (options.domain_id < 0 || options.domain_id > 232) {
    throw std::runtime_error("DDS domain id " + std::to_string(options.domain_id) +
                             " is out of range 0..232");
  }
  if (options.shm_dir.empty()) {
    options.shm_dir = env_or("LINEUP_SHM_DIR", "/dev/shm/lineup_" + std::to_string(::getuid()));
  }
  shm = std::make_unique<ShmDirectory>(options.shm_dir);

  load_profiles_once(profiles_file);
  auto* factory = dds::DomainParticipantFactory::get_instance();
  dds::DomainParticipantQos qos;
  if (factory->get_participant_qos_from_profile(options.profile, qos) != ReturnCode_t::RETCODE_OK) {
    throw std::runtime_error("unknown DDS participant profile '" + options.profile + "' (not in " +
                             profiles_file + ")");
  }
  qos.name(options.name);
  if (options.observe_graph) graph = std::make_unique<GraphListener>();
  participant =
      factory->create_participant(options.domain_id, qos, graph.get(), dds::StatusMask::none());
  if (participant == nullptr) {
    throw std::runtime_error("Fast DDS refused to create a participant with profile '" +
                             options.profile + "' on domain " + std::to_string(options.domain_id));
  }
  publisher = participant->create_publisher(dds::PUBLISHER_QOS_DEFAULT);
  subscriber = participant->create_subscriber(dds::SUBSCRIBER_QOS_DEFAULT);
  if (publisher == nullptr || subscriber == nullptr) {
    throw std::runtime_error("Fast DDS refused to create a publisher or subscriber");
  }
}

Participant::Impl::~Impl() {
  if (participant != nullptr) {
    participant->delete_contained_entities();
    dds::DomainParticipantFactory::get_instance()->delete_participant(participant);
  }
}

dds::Topic* Participant::Impl::acquire_topic(const std::string& name, const msg::TypeInfo& type) {
  std::lock_guard<std::mutex> lock(mutex);
  auto it = topics.find(name);
  if (it != topics.end()) {
    if (it->second.type != type.name) {
      throw std::runtime_error("topic '" + name + "' has type " + it->second.type +
                               " here; cannot use it with type " + std::string(type.name));
    }
    ++it->second.users;
    return it->second.topic;
  }
  const std::string type_name(type.name);
  if (types.count(type_name) == 0) {
    dds::TypeSupport support(type.create_type_support());
    if (support.register_type(participant) != ReturnCode_t::RETCODE_OK) {
      throw std::runtime_error("cannot register type " + type_name);
    }
    types.emplace(type_name, support);
  }
  dds::Topic* topic = participant->create_topic(name, type_name, dds::TOPIC_QOS_DEFAULT);
  if (topic == nullptr) {
    throw std::runtime_error("Fast DDS refused topic '" + name + "' of type " + type_name);
  }
  topics[name] = TopicEntry{topic, type_name, 1};
  return topic;
}

void Participant::Impl::release_topic(const std::string& name) {
  std::lock_guard<std::mutex> lock(mutex);
  auto it = topics.find(name);
  if (it == topics.end()) return;
  if (--it->second.users == 0) {
    participant->delete_topic(it->second.topic);
    topics.erase(it);
  }
}

Participant::Participant(const ParticipantOptions& options)
    : impl_(std::make_unique<Impl>(options)) {}
Participant::~Participant() = default;
const ParticipantOptions& Participant::options() const { return impl_->options; }
const std::string& Participant::profiles_file() const { return impl_->profiles_file; }
const std::string& Participant::shm_dir() const { return impl_->options.shm_dir; }

std::vector<EndpointInfo> Participant::discovered_endpoints() const {
  return impl_->graph ? impl_->graph->endpoints() : std::vector<EndpointInfo>{};
}
std::vector<std::string> Participant::discovered_participants() const {
  return impl_->graph ? impl_->graph->participants() : std::vector<std::string>{};
}

}  // namespace lineup
