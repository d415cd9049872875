#pragma once
// Internal to lineup_core: the Fast DDS objects behind Participant.
#include <fastdds/dds/domain/DomainParticipant.hpp>
#include <fastdds/dds/publisher/Publisher.hpp>
#include <fastdds/dds/subscriber/Subscriber.hpp>
#include <fastdds/dds/topic/Topic.hpp>
#include <fastdds/dds/topic/TypeSupport.hpp>
#include <map>
#include <memory>
#include <mutex>
#include <string>

#include "lineup/core/participant.hpp"

namespace lineup {

class GraphListener;

// A directory of the project's own for data-sharing pools. Every process using it holds a
// shared lock on <dir>/.lock; whoever gets it exclusively is alone and may wipe stale pools.
class ShmDirectory {
 public:
  explicit ShmDirectory(std::string path);
  ~ShmDirectory();
  ShmDirectory(const ShmDirectory&) = delete;
  ShmDirectory& operator=(const ShmDirectory&) = delete;
  const std::string& path() const { return path_; }

 private:
  void wipe_pools();
  std::string path_;
  int lock_fd_ = -1;
};

struct Participant::Impl {
  explicit Impl(const ParticipantOptions& options);
  ~Impl();

  eprosima::fastdds::dds::Topic* acquire_topic(const std::string& name, const msg::TypeInfo& type);
  void release_topic(const std::string& name);

  struct TopicEntry {
    eprosima::fastdds::dds::Topic* topic = nullptr;
    std::string type;
    int users = 0;
  };

  ParticipantOptions options;
  std::string profiles_file;
  std::unique_ptr<ShmDirectory> shm;
  std::unique_ptr<GraphListener> graph;
  eprosima::fastdds::dds::DomainParticipant* participant = nullptr;
  eprosima::fastdds::dds::Publisher* publisher = nullptr;
  eprosima::fastdds::dds::Subscriber* subscriber = nullptr;
  std::mutex mutex;
  std::map<std::string, eprosima::fastdds::dds::TypeSupport> types;
  std::map<std::string, TopicEntry> topics;
};

}  // namespace lineup
