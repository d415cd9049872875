#pragma once
// The raw Fast DDS baseline of the transport benchmark: what an application without the SDK
// would write, with the SDK's QoS (lineup::writer_qos/reader_qos) and the same profile.
//   RawWriter          : DataWriter; write(&sample) or loan_sample() + write(buffer).
//   RawListenerReader  : takes in on_data_available, on the Fast DDS thread.
//   RawWaitSetReader   : an application thread waits on a WaitSet and takes (the SDK's threading).
// Both readers take loaned samples and check is_sample_valid() before and after use, as the
// SDK's reader does.
#include <atomic>
#include <cstdint>
#include <fastdds/dds/core/LoanableSequence.hpp>
#include <fastdds/dds/core/condition/GuardCondition.hpp>
#include <fastdds/dds/core/condition/StatusCondition.hpp>
#include <fastdds/dds/core/condition/WaitSet.hpp>
#include <fastdds/dds/domain/DomainParticipant.hpp>
#include <fastdds/dds/publisher/DataWriter.hpp>
#include <fastdds/dds/publisher/Publisher.hpp>
#include <fastdds/dds/subscriber/DataReader.hpp>
#include <fastdds/dds/subscriber/DataReaderListener.hpp>
#include <fastdds/dds/subscriber/SampleInfo.hpp>
#include <fastdds/dds/subscriber/Subscriber.hpp>
#include <fastdds/dds/topic/Topic.hpp>
#include <fastdds/dds/topic/TypeSupport.hpp>
#include <map>
#include <memory>
#include <stdexcept>
#include <string>
#include <thread>

#include <lineup/core/qos.hpp>
#include <lineup/msg/type_info.hpp>

#include "dds_qos.hpp"
#include "recorder.hpp"

namespace lineup::bench {

// A DomainParticipant from the project's profiles file, with one publisher and one subscriber.
class RawParticipant {
 public:
  RawParticipant(int domain, const std::string& name, const std::string& profiles_file,
                 const std::string& profile, std::string shm_dir);
  ~RawParticipant();
  RawParticipant(const RawParticipant&) = delete;
  RawParticipant& operator=(const RawParticipant&) = delete;

  eprosima::fastdds::dds::Topic* topic(const std::string& name, const msg::TypeInfo& type);
  eprosima::fastdds::dds::Publisher* publisher() const { return publisher_; }
  eprosima::fastdds::dds::Subscriber* subscriber() const { return subscriber_; }
  const std::string& shm_dir() const { return shm_dir_; }

 private:
  std::string shm_dir_;
  eprosima::fastdds::dds::DomainParticipant* participant_ = nullptr;
  eprosima::fastdds::dds::Publisher* publisher_ = nullptr;
  eprosima::fastdds::dds::Subscriber* subscriber_ = nullptr;
  std::map<std::string, eprosima::fastdds::dds::TypeSupport> types_;
  std::map<std::string, eprosima::fastdds::dds::Topic*> topics_;
};

// The take loop of both raw readers (the same shape as the SDK's DdsReader::drain).
template <class T>
void raw_drain(eprosima::fastdds::dds::DataReader* reader, Recorder& recorder) {
  namespace dds = eprosima::fastdds::dds;
  using eprosima::fastrtps::types::ReturnCode_t;
  dds::LoanableSequence<T> samples;
  dds::SampleInfoSeq infos;
  while (reader->take(samples, infos, 16) == ReturnCode_t::RETCODE_OK) {
    for (dds::LoanableCollection::size_type i = 0; i < infos.length(); ++i) {
      if (!infos[i].valid_data) continue;
      const T& sample = samples[i];
      if (!reader->is_sample_valid(&sample, &infos[i])) {
        recorder.count_invalid();
        continue;
      }
      recorder.on_sample(sample);
      if (!reader->is_sample_valid(&sample, &infos[i])) recorder.count_invalid();
    }
    reader->return_loan(samples, infos);
  }
}

template <class T>
class RawWriter {
 public:
  RawWriter(RawParticipant& p, const std::string& topic, QosPreset preset)
      : p_(p), sample_(std::make_unique<T>()) {
    const auto& type = msg::type_info<T>();
    writer_ = p_.publisher()->create_datawriter(p_.topic(topic, type), writer_qos(preset, type, p_.shm_dir()));
    if (writer_ == nullptr) throw std::runtime_error("Fast DDS refused a raw writer on '" + topic + "'");
  }
  ~RawWriter() { p_.publisher()->delete_datawriter(writer_); }
  RawWriter(const RawWriter&) = delete;
  RawWriter& operator=(const RawWriter&) = delete;

  std::size_t matched() const {
    eprosima::fastdds::dds::PublicationMatchedStatus status;
    writer_->get_publication_matched_status(status);
    return static_cast<std::size_t>(status.current_count);
  }
  // Stamps and writes one sample; with `loan`, in a buffer of the writer's pool.
  bool send(std::uint64_t seq, bool loan) {
    if (!loan) {
      stamp_sample(*sample_, seq);
      return writer_->write(sample_.get());
    }
    void* buffer = nullptr;
    if (writer_->loan_sample(buffer) != eprosima::fastrtps::types::ReturnCode_t::RETCODE_OK) return false;
    stamp_sample(*static_cast<T*>(buffer), seq);
    if (writer_->write(buffer)) return true;
    writer_->discard_loan(buffer);
    return false;
  }

 private:
  RawParticipant& p_;
  std::unique_ptr<T> sample_;
  eprosima::fastdds::dds::DataWriter* writer_ = nullptr;
};

class RawReaderBase {
 public:
  RawReaderBase(RawParticipant& p, Recorder& recorder) : p_(p), recorder_(recorder) {}
  virtual ~RawReaderBase() = default;
  RawReaderBase(const RawReaderBase&) = delete;
  RawReaderBase& operator=(const RawReaderBase&) = delete;
  std::size_t matched() const {
    eprosima::fastdds::dds::SubscriptionMatchedStatus status;
    reader_->get_subscription_matched_status(status);
    return static_cast<std::size_t>(status.current_count);
  }

 protected:
  void destroy() {
    if (reader_ != nullptr) {
      reader_->set_listener(nullptr);
      p_.subscriber()->delete_datareader(reader_);
      reader_ = nullptr;
    }
  }
  RawParticipant& p_;
  Recorder& recorder_;
  eprosima::fastdds::dds::DataReader* reader_ = nullptr;
};

template <class T>
class RawListenerReader final : public RawReaderBase, private eprosima::fastdds::dds::DataReaderListener {
 public:
  RawListenerReader(RawParticipant& p, const std::string& topic, QosPreset preset, Recorder& recorder)
      : RawReaderBase(p, recorder) {
    const auto& type = msg::type_info<T>();
    reader_ = p_.subscriber()->create_datareader(p_.topic(topic, type), reader_qos(preset, type, p_.shm_dir()),
                                                 this, eprosima::fastdds::dds::StatusMask::data_available());
    if (reader_ == nullptr) throw std::runtime_error("Fast DDS refused a raw reader on '" + topic + "'");
  }
  ~RawListenerReader() override { destroy(); }

 private:
  void on_data_available(eprosima::fastdds::dds::DataReader* reader) override { raw_drain<T>(reader, recorder_); }
};

template <class T>
class RawWaitSetReader final : public RawReaderBase {
 public:
  RawWaitSetReader(RawParticipant& p, const std::string& topic, QosPreset preset, Recorder& recorder)
      : RawReaderBase(p, recorder) {
    namespace dds = eprosima::fastdds::dds;
    const auto& type = msg::type_info<T>();
    // No listener: the data_available status goes to the StatusCondition only.
    reader_ = p_.subscriber()->create_datareader(p_.topic(topic, type), reader_qos(preset, type, p_.shm_dir()),
                                                 nullptr, dds::StatusMask::none());
    if (reader_ == nullptr) throw std::runtime_error("Fast DDS refused a raw reader on '" + topic + "'");
    reader_->get_statuscondition().set_enabled_statuses(dds::StatusMask::data_available());
    waitset_.attach_condition(reader_->get_statuscondition());
    waitset_.attach_condition(stop_);
    thread_ = std::thread([this] { loop(); });
  }
  ~RawWaitSetReader() override {
    stop_.set_trigger_value(true);
    thread_.join();
    waitset_.detach_condition(reader_->get_statuscondition());
    waitset_.detach_condition(stop_);
    destroy();
  }

 private:
  void loop() {
    eprosima::fastdds::dds::ConditionSeq active;
    for (;;) {
      const auto rc = waitset_.wait(active, eprosima::fastrtps::Duration_t(1, 0));
      if (stop_.get_trigger_value()) return;
      if (rc == eprosima::fastrtps::types::ReturnCode_t::RETCODE_OK) raw_drain<T>(reader_, recorder_);
    }
  }
  eprosima::fastdds::dds::WaitSet waitset_;
  eprosima::fastdds::dds::GuardCondition stop_;
  std::thread thread_;
};

}  // namespace lineup::bench
