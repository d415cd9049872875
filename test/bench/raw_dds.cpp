#include "raw_dds.hpp"

#include <fastdds/dds/domain/DomainParticipantFactory.hpp>
#include <fastdds/dds/domain/qos/DomainParticipantQos.hpp>
#include <utility>

namespace lineup::bench {

namespace dds = eprosima::fastdds::dds;
using eprosima::fastrtps::types::ReturnCode_t;

RawParticipant::RawParticipant(int domain, const std::string& name, const std::string& profiles_file,
                               const std::string& profile, std::string shm_dir)
    : shm_dir_(std::move(shm_dir)) {
  auto* factory = dds::DomainParticipantFactory::get_instance();
  // The SDK may have loaded the file already; loading it again is harmless.
  if (factory->load_XML_profiles_file(profiles_file) != ReturnCode_t::RETCODE_OK) {
    throw std::runtime_error("cannot load DDS profiles file '" + profiles_file + "'");
  }
  dds::DomainParticipantQos qos;
  if (factory->get_participant_qos_from_profile(profile, qos) != ReturnCode_t::RETCODE_OK) {
    throw std::runtime_error("no participant profile '" + profile + "' in " + profiles_file);
  }
  qos.name(name);
  participant_ = factory->create_participant(domain, qos, nullptr, dds::StatusMask::none());
  if (participant_ == nullptr) throw std::runtime_error("Fast DDS refused the raw participant");
  publisher_ = participant_->create_publisher(dds::PUBLISHER_QOS_DEFAULT);
  subscriber_ = participant_->create_subscriber(dds::SUBSCRIBER_QOS_DEFAULT);
  if (publisher_ == nullptr || subscriber_ == nullptr) {
    participant_->delete_contained_entities();
    factory->delete_participant(participant_);
    throw std::runtime_error("Fast DDS refused the raw publisher or subscriber");
  }
}

RawParticipant::~RawParticipant() {
  participant_->delete_contained_entities();
  dds::DomainParticipantFactory::get_instance()->delete_participant(participant_);
}

dds::Topic* RawParticipant::topic(const std::string& name, const msg::TypeInfo& type) {
  if (auto it = topics_.find(name); it != topics_.end()) return it->second;
  const std::string type_name(type.name);
  if (types_.count(type_name) == 0) {
    dds::TypeSupport support(type.create_type_support());
    if (support.register_type(participant_) != ReturnCode_t::RETCODE_OK) {
      throw std::runtime_error("cannot register type " + type_name);
    }
    types_.emplace(type_name, support);
  }
  dds::Topic* topic = participant_->create_topic(name, type_name, dds::TOPIC_QOS_DEFAULT);
  if (topic == nullptr) throw std::runtime_error("Fast DDS refused topic '" + name + "'");
  topics_[name] = topic;
  return topic;
}

}  // namespace lineup::bench
