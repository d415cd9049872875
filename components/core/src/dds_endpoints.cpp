// Typed-erased writers and readers on Fast DDS, and the QoS presets.
#include <atomic>
#include <cstdlib>
#include <fastdds/dds/core/LoanableCollection.hpp>
#include <fastdds/dds/publisher/DataWriter.hpp>
#include <fastdds/dds/publisher/DataWriterListener.hpp>
#include <fastdds/dds/publisher/qos/DataWriterQos.hpp>
#include <fastdds/dds/subscriber/DataReader.hpp>
#include <fastdds/dds/subscriber/DataReaderListener.hpp>
#include <fastdds/dds/subscriber/SampleInfo.hpp>
#include <fastdds/dds/subscriber/qos/DataReaderQos.hpp>
#include <stdexcept>

#include "dds_impl.hpp"
#include "dds_qos.hpp"
#include "lineup/core/executor.hpp"
#include "lineup/core/qos.hpp"
#include "lineup/msg/type_info.hpp"

namespace lineup {

namespace dds = eprosima::fastdds::dds;
using eprosima::fastrtps::types::ReturnCode_t;

std::string_view to_string(QosPreset preset) {
  switch (preset) {
    case QosPreset::kSensor:
      return "sensor";
    case QosPreset::kState:
      return "state";
    case QosPreset::kCommand:
      return "command";
    case QosPreset::kEvent:
      return "event";
  }
  return "?";
}

std::optional<QosPreset> qos_preset_from_string(std::string_view name) {
  for (QosPreset p :
       {QosPreset::kSensor, QosPreset::kState, QosPreset::kCommand, QosPreset::kEvent}) {
    if (to_string(p) == name) return p;
  }
  return std::nullopt;
}

namespace detail {
Writer::~Writer() = default;
Reader::~Reader() = default;
TimerEntry::~TimerEntry() = default;
}  // namespace detail

namespace {

// LINEUP_DATA_SHARING=off turns data-sharing off (diagnosis, and the transport benchmark).
bool data_sharing_enabled() {
  static const bool enabled = [] {
    const char* v = std::getenv("LINEUP_DATA_SHARING");
    return v == nullptr || std::string_view(v) != "off";
  }();
  return enabled;
}

struct PresetPolicy {
  bool reliable;
  bool transient_local;
  int depth;
};

PresetPolicy policy_of(QosPreset preset) {
  switch (preset) {
    case QosPreset::kSensor:
      return {false, false, 4};
    case QosPreset::kState:
      return {true, true, 1};
    case QosPreset::kCommand:
      return {true, false, 4};
    case QosPreset::kEvent:
      return {true, false, 32};
  }
  return {true, false, 4};
}

template <class Qos>
void apply_common(Qos& q, const PresetPolicy& p, const msg::TypeInfo& type,
                  const std::string& shm_dir) {
  q.reliability().kind =
      p.reliable ? dds::RELIABLE_RELIABILITY_QOS : dds::BEST_EFFORT_RELIABILITY_QOS;
  q.durability().kind =
      p.transient_local ? dds::TRANSIENT_LOCAL_DURABILITY_QOS : dds::VOLATILE_DURABILITY_QOS;
  q.history().kind = dds::KEEP_LAST_HISTORY_QOS;
  q.history().depth = p.depth;
  q.resource_limits().max_instances = 1;
  q.resource_limits().max_samples_per_instance = p.depth;
  q.resource_limits().max_samples = p.depth;
  q.resource_limits().allocated_samples = p.depth;
  if (type.bounded && data_sharing_enabled()) {
    q.data_sharing().automatic(shm_dir);
  } else {
    q.data_sharing().off();
  }
}

}  // namespace

dds::DataWriterQos writer_qos(QosPreset preset, const msg::TypeInfo& type,
                              const std::string& shm_dir) {
  dds::DataWriterQos q = dds::DATAWRITER_QOS_DEFAULT;
  const PresetPolicy p = policy_of(preset);
  apply_common(q, p, type, shm_dir);
  q.resource_limits().extra_samples = 2;  // loans in flight beyond the history
  return q;
}

dds::DataReaderQos reader_qos(QosPreset preset, const msg::TypeInfo& type,
                              const std::string& shm_dir) {
  dds::DataReaderQos q = dds::DATAREADER_QOS_DEFAULT;
  apply_common(q, policy_of(preset), type, shm_dir);
  return q;
}

namespace {

class DdsWriter final : public detail::Writer {
 public:
  DdsWriter(Participant::Impl& p, std::string topic, const msg::TypeInfo& type, QosPreset qos)
      : p_(p), topic_name_(std::move(topic)), plain_(type.plain) {
    topic_ = p_.acquire_topic(topic_name_, type);
    writer_ = p_.publisher->create_datawriter(topic_, writer_qos(qos, type, p_.options.shm_dir));
    if (writer_ == nullptr) {
      p_.release_topic(topic_name_);
      throw std::runtime_error("Fast DDS refused a writer on topic '" + topic_name_ + "'");
    }
  }
  ~DdsWriter() override {
    p_.publisher->delete_datawriter(writer_);
    p_.release_topic(topic_name_);
  }
  bool write(const void* sample) override {
    const bool ok = writer_->write(const_cast<void*>(sample));
    if (ok) published_.fetch_add(1, std::memory_order_relaxed);
    return ok;
  }
  void* loan() override {
    if (!plain_) return nullptr;
    void* buffer = nullptr;
    return writer_->loan_sample(buffer) == ReturnCode_t::RETCODE_OK ? buffer : nullptr;
  }
  bool write_loan(void* sample) override {
    const bool ok = writer_->write(sample);
    if (ok) {
      published_.fetch_add(1, std::memory_order_relaxed);
    } else {
      writer_->discard_loan(sample);
    }
    return ok;
  }
  void discard_loan(void* sample) override { writer_->discard_loan(sample); }
  std::size_t matched() const override {
    dds::PublicationMatchedStatus status;
    writer_->get_publication_matched_status(status);
    return static_cast<std::size_t>(status.current_count);
  }
  const std::string& topic() const override { return topic_name_; }
  std::uint64_t published() const override { return published_.load(std::memory_order_relaxed); }

 private:
  Participant::Impl& p_;
  std::string topic_name_;
  bool plain_;
  dds::Topic* topic_ = nullptr;
  dds::DataWriter* writer_ = nullptr;
  std::atomic<std::uint64_t> published_{0};
};

// A collection the reader fills with loaned sample pointers (any type). It never owns buffers,
// so the base class's non-virtual destructor is harmless.
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wnon-virtual-dtor"
class LoanedSamples final : public dds::LoanableCollection {
 protected:
  void resize(size_type) override {}
};
#pragma GCC diagnostic pop

class DdsReader final : public detail::Reader,
                        public std::enable_shared_from_this<DdsReader>,
                        private dds::DataReaderListener {
 public:
  DdsReader(Participant::Impl& p, std::string topic, const msg::TypeInfo& type,
            std::function<void(const void*)> on_sample)
      : p_(p), topic_name_(std::move(topic)), plain_(type.plain), on_sample_(std::move(on_sample)) {
    topic_ = p_.acquire_topic(topic_name_, type);
  }
  // Second step of construction: the drain holds the reader alive while it runs, so a
  // callback may drop its own subscription.
  void start(Executor& executor, const msg::TypeInfo& type, QosPreset qos) {
    std::weak_ptr<DdsReader> weak = shared_from_this();
    source_ = executor.add_source([weak] {
      if (auto self = weak.lock()) self->drain();
    });
    dds::StatusMask mask = dds::StatusMask::data_available();
    mask << dds::StatusMask::sample_lost();
    reader_ = p_.subscriber->create_datareader(topic_, reader_qos(qos, type, p_.options.shm_dir),
                                               this, mask);
    if (reader_ == nullptr) {
      throw std::runtime_error("Fast DDS refused a reader on topic '" + topic_name_ + "'");
    }
    // Samples may arrive (and signal) while create_datareader() runs, before reader_ is set:
    // drains wait for this flag, and one signal now picks up whatever came early.
    ready_.store(true, std::memory_order_release);
    source_->signal();
  }
  ~DdsReader() override {
    if (source_) source_->cancel();
    if (reader_ != nullptr) {
      reader_->set_listener(nullptr);
      p_.subscriber->delete_datareader(reader_);
    }
    p_.release_topic(topic_name_);
  }
  std::size_t matched() const override {
    dds::SubscriptionMatchedStatus status;
    reader_->get_subscription_matched_status(status);
    return static_cast<std::size_t>(status.current_count);
  }
  const std::string& topic() const override { return topic_name_; }
  std::uint64_t received() const override { return received_.load(std::memory_order_relaxed); }
  std::uint64_t dropped() const override { return dropped_.load(std::memory_order_relaxed); }

 private:
  // Fast DDS threads: hand over, nothing else.
  void on_data_available(dds::DataReader*) override {
    if (source_) source_->signal();
  }
  void on_sample_lost(dds::DataReader*, const dds::SampleLostStatus& status) override {
    lost_.store(static_cast<std::uint64_t>(status.total_count), std::memory_order_relaxed);
    dropped_.store(lost_.load() + overwritten_.load(), std::memory_order_relaxed);
  }

  // Executor thread.
  void drain() {
    if (!ready_.load(std::memory_order_acquire)) return;
    LoanedSamples samples;
    dds::SampleInfoSeq infos;
    // One take usually empties the reader: a sample that arrives after it signals the source
    // again (the pending flag is cleared before this drain runs), so a second take that would
    // only answer NO_DATA is skipped unless the batch was full.
    constexpr std::int32_t kBatch = 16;
    while (reader_->take(samples, infos, kBatch) == ReturnCode_t::RETCODE_OK) {
      const auto taken = infos.length();
      for (dds::LoanableCollection::size_type i = 0; i < taken; ++i) {
        if (!infos[i].valid_data) continue;
        const void* sample = samples.buffer()[i];
        // A plain sample is loaned straight from the writer's shared-memory pool, and the
        // writer may reuse the slot once it is taken: check before and after the callback
        // (which reads it in between). Other types are deserialized into the reader's own
        // memory, where is_sample_valid() does not apply (it answers false).
        if (plain_ && !reader_->is_sample_valid(sample, &infos[i])) {
          count_overwritten();
          continue;
        }
        received_.fetch_add(1, std::memory_order_relaxed);
        on_sample_(sample);
        if (plain_ && !reader_->is_sample_valid(sample, &infos[i])) count_overwritten();
      }
      reader_->return_loan(samples, infos);
      if (taken < kBatch) break;
    }
  }
  void count_overwritten() {
    overwritten_.fetch_add(1, std::memory_order_relaxed);
    dropped_.store(lost_.load() + overwritten_.load(), std::memory_order_relaxed);
  }

  Participant::Impl& p_;
  std::string topic_name_;
  bool plain_;
  std::function<void(const void*)> on_sample_;
  dds::Topic* topic_ = nullptr;
  dds::DataReader* reader_ = nullptr;
  std::shared_ptr<Executor::Source> source_;
  std::atomic<bool> ready_{false};
  std::atomic<std::uint64_t> received_{0}, lost_{0}, overwritten_{0}, dropped_{0};
};

}  // namespace

std::shared_ptr<detail::Writer> Participant::make_writer(std::string_view topic,
                                                         const msg::TypeInfo& type, QosPreset qos) {
  return std::make_shared<DdsWriter>(*impl_, std::string(topic), type, qos);
}

std::shared_ptr<detail::Reader> Participant::make_reader(
    std::string_view topic, const msg::TypeInfo& type, QosPreset qos, Executor& executor,
    std::function<void(const void*)> on_sample) {
  auto reader = std::make_shared<DdsReader>(*impl_, std::string(topic), type, std::move(on_sample));
  reader->start(executor, type, qos);
  return reader;
}

}  // namespace lineup
