// Every plain type of the data contract travels zero-copy: a loaned sample written through
// data-sharing arrives byte-identical, both through a loaned take (the reader sees the
// writer's shared-memory pool) and through the copying take_next_sample.
//
// Raw Fast DDS on purpose (this tests the contract, not the framework): one SHM-only
// participant (no sockets) on domain $LINEUP_DOMAIN (default 91), data-sharing in a private
// directory ($LINEUP_TEST_SHM_DIR, default /dev/shm/lineup_test_<pid>) removed at the end.

#include <catch2/catch.hpp>  // main() comes from test/unit/catch_main.cpp

#include <lineup/msg/camera.hpp>
#include <lineup/msg/common.hpp>
#include <lineup/msg/type_info.hpp>

#include <fastdds/dds/core/LoanableCollection.hpp>
#include <fastdds/dds/core/LoanableSequence.hpp>
#include <fastdds/dds/core/condition/StatusCondition.hpp>
#include <fastdds/dds/core/condition/WaitSet.hpp>
#include <fastdds/dds/domain/DomainParticipant.hpp>
#include <fastdds/dds/domain/DomainParticipantFactory.hpp>
#include <fastdds/dds/publisher/DataWriter.hpp>
#include <fastdds/dds/publisher/Publisher.hpp>
#include <fastdds/dds/publisher/qos/DataWriterQos.hpp>
#include <fastdds/dds/subscriber/DataReader.hpp>
#include <fastdds/dds/subscriber/SampleInfo.hpp>
#include <fastdds/dds/subscriber/Subscriber.hpp>
#include <fastdds/dds/subscriber/qos/DataReaderQos.hpp>
#include <fastdds/dds/topic/Topic.hpp>
#include <fastdds/dds/topic/TypeSupport.hpp>

#include <unistd.h>

#include <chrono>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <functional>
#include <sstream>
#include <string>
#include <vector>

namespace fdds = eprosima::fastdds::dds;
namespace msg = lineup::msg;
using eprosima::fastrtps::types::ReturnCode_t;

namespace {

// The test's DDS domain (the test runner may assign one through LINEUP_DOMAIN).
fdds::DomainId_t test_domain() {
  const char* d = std::getenv("LINEUP_DOMAIN");
  return d != nullptr && *d != '\0' ? static_cast<fdds::DomainId_t>(std::strtoul(d, nullptr, 10)) : 91;
}
constexpr auto k_timeout = std::chrono::seconds(10);

// SHM only, sized for the 600 KB StereoFrame (fastdds-2.9 notes, 3a). Intra-process delivery
// OFF so that the reader in this process really reads the writer's data-sharing pool (with the
// default FULL, Fast DDS copies the payload inside write()).
constexpr const char* k_profiles = R"(<?xml version="1.0" encoding="UTF-8" ?>
<dds xmlns="http://www.eprosima.com/XMLSchemas/fastRTPS_Profiles">
  <library_settings><intraprocess_delivery>OFF</intraprocess_delivery></library_settings>
  <profiles>
    <transport_descriptors>
      <transport_descriptor>
        <transport_id>lineup_msgs_test_shm</transport_id>
        <type>SHM</type>
        <segment_size>16777216</segment_size>
        <maxMessageSize>1048576</maxMessageSize>
      </transport_descriptor>
    </transport_descriptors>
    <participant profile_name="lineup_msgs_test_shm_only">
      <rtps>
        <useBuiltinTransports>false</useBuiltinTransports>
        <userTransports><transport_id>lineup_msgs_test_shm</transport_id></userTransports>
      </rtps>
    </participant>
  </profiles>
</dds>
)";

// A loaned collection of untyped samples, for types known only by their TypeInfo. Only loans
// are supported (the reader never resizes a collection it lends into).
// (LoanableCollection has a non-virtual destructor by design; this class is never deleted
// through a base pointer.)
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wnon-virtual-dtor"
class UntypedLoanSeq final : public fdds::LoanableCollection {
 protected:
  void resize(size_type) override {}  // never called for loans: DataReader::take lends into an empty collection
};
#pragma GCC diagnostic pop

FASTDDS_CONST_SEQUENCE(StereoFrameSeq, msg::StereoFrame);
FASTDDS_CONST_SEQUENCE(HeaderSeq, msg::Header);

std::vector<unsigned char> pattern(std::size_t n, unsigned salt) {
  std::vector<unsigned char> b(n);
  for (std::size_t i = 0; i < n; ++i) b[i] = static_cast<unsigned char>((i * 131 + 7 + salt * 29) & 0xff);
  return b;
}

// Waits on `cond` (a status condition) until `done()` or the deadline.
bool wait_until(fdds::Condition& cond, const std::function<bool()>& done) {
  struct Attached {
    fdds::WaitSet ws;
    fdds::Condition& c;
    explicit Attached(fdds::Condition& cc) : c(cc) { ws.attach_condition(c); }
    ~Attached() { ws.detach_condition(c); }
  } attached(cond);
  const auto deadline = std::chrono::steady_clock::now() + k_timeout;
  while (!done()) {
    const auto left = deadline - std::chrono::steady_clock::now();
    if (left <= std::chrono::steady_clock::duration::zero()) return false;
    const auto ns = std::chrono::duration_cast<std::chrono::nanoseconds>(left).count();
    fdds::ConditionSeq active;
    attached.ws.wait(active, eprosima::fastrtps::Duration_t(static_cast<int32_t>(ns / 1000000000),
                                                            static_cast<uint32_t>(ns % 1000000000)));
  }
  return true;
}

// Whether p lies in a file mapping below `dir` (/proc/self/maps).
bool in_mapping_under(const void* p, const std::string& dir) {
  std::ifstream maps("/proc/self/maps");
  std::string line;
  const auto addr = reinterpret_cast<std::uintptr_t>(p);
  while (std::getline(maps, line)) {
    std::istringstream in(line);
    std::string range, perms, offset, dev, inode, path;
    in >> range >> perms >> offset >> dev >> inode >> path;
    const auto dash = range.find('-');
    const auto lo = std::stoull(range.substr(0, dash), nullptr, 16);
    const auto hi = std::stoull(range.substr(dash + 1), nullptr, 16);
    if (addr >= lo && addr < hi) return path.rfind(dir, 0) == 0;
  }
  return false;
}

// The private data-sharing directory, removed at the end whatever happens.
struct ShmDir {
  std::string path = default_path();
  static std::string default_path() {
    const char* d = std::getenv("LINEUP_TEST_SHM_DIR");  // set by the test runner
    return d != nullptr && *d != '\0' ? std::string(d) : "/dev/shm/lineup_test_" + std::to_string(::getpid());
  }
  ShmDir() {
    std::filesystem::remove_all(path);
    std::filesystem::create_directories(path);
  }
  ~ShmDir() {
    std::error_code ec;
    std::filesystem::remove_all(path, ec);
  }
};

struct Participant {
  fdds::DomainParticipant* p = nullptr;
  Participant() {
    auto* f = fdds::DomainParticipantFactory::get_instance();
    REQUIRE(f->load_XML_profiles_string(k_profiles, std::strlen(k_profiles)) == ReturnCode_t::RETCODE_OK);
    p = f->create_participant_with_profile(test_domain(), "lineup_msgs_test_shm_only");
    REQUIRE(p != nullptr);
  }
  ~Participant() {
    if (p == nullptr) return;
    p->delete_contained_entities();
    fdds::DomainParticipantFactory::get_instance()->delete_participant(p);
  }
};

// Writer and reader of one type on their own topic, both with data-sharing ON.
struct Endpoints {
  fdds::DomainParticipant* participant;
  fdds::Publisher* pub = nullptr;
  fdds::Subscriber* sub = nullptr;
  fdds::Topic* topic = nullptr;
  fdds::DataWriter* writer = nullptr;
  fdds::DataReader* reader = nullptr;

  Endpoints(fdds::DomainParticipant* p, const msg::TypeInfo& t, const std::string& shm_dir) : participant(p) {
    fdds::TypeSupport ts(t.create_type_support());
    REQUIRE(ts.register_type(p) == ReturnCode_t::RETCODE_OK);
    std::string topic_name = "lineup_msgs_test/" + std::string(t.name.substr(t.name.rfind(':') + 1));
    topic = p->create_topic(topic_name, ts.get_type_name(), fdds::TOPIC_QOS_DEFAULT);
    REQUIRE(topic != nullptr);
    pub = p->create_publisher(fdds::PUBLISHER_QOS_DEFAULT);
    sub = p->create_subscriber(fdds::SUBSCRIBER_QOS_DEFAULT);
    REQUIRE(pub != nullptr);
    REQUIRE(sub != nullptr);

    fdds::DataWriterQos wq = pub->get_default_datawriter_qos();
    wq.reliability().kind = fdds::RELIABLE_RELIABILITY_QOS;
    wq.durability().kind = fdds::VOLATILE_DURABILITY_QOS;
    wq.history().kind = fdds::KEEP_LAST_HISTORY_QOS;
    wq.history().depth = 2;
    wq.resource_limits().max_samples = 2;
    wq.resource_limits().max_instances = 1;
    wq.resource_limits().max_samples_per_instance = 2;
    wq.resource_limits().allocated_samples = 2;
    wq.resource_limits().extra_samples = 1;
    wq.data_sharing().on(shm_dir);
    writer = pub->create_datawriter(topic, wq, nullptr, fdds::StatusMask::none());
    REQUIRE(writer != nullptr);

    fdds::DataReaderQos rq = sub->get_default_datareader_qos();
    rq.reliability().kind = fdds::RELIABLE_RELIABILITY_QOS;
    rq.durability().kind = fdds::VOLATILE_DURABILITY_QOS;
    rq.history().kind = fdds::KEEP_LAST_HISTORY_QOS;
    rq.history().depth = 2;
    rq.resource_limits().max_samples = 2;
    rq.resource_limits().max_instances = 1;
    rq.resource_limits().max_samples_per_instance = 2;
    rq.resource_limits().allocated_samples = 2;
    rq.data_sharing().on(shm_dir);
    reader = sub->create_datareader(topic, rq, nullptr, fdds::StatusMask::none());
    REQUIRE(reader != nullptr);

    fdds::StatusCondition& wc = writer->get_statuscondition();
    wc.set_enabled_statuses(fdds::StatusMask::publication_matched());
    REQUIRE(wait_until(wc, [this] {
      fdds::PublicationMatchedStatus s;
      writer->get_publication_matched_status(s);
      return s.current_count >= 1;
    }));
    fdds::StatusCondition& rc = reader->get_statuscondition();
    rc.set_enabled_statuses(fdds::StatusMask::subscription_matched());
    REQUIRE(wait_until(rc, [this] {
      fdds::SubscriptionMatchedStatus s;
      reader->get_subscription_matched_status(s);
      return s.current_count >= 1;
    }));
    rc.set_enabled_statuses(fdds::StatusMask::data_available());
  }

  ~Endpoints() {
    if (reader != nullptr) sub->delete_datareader(reader);
    if (writer != nullptr) pub->delete_datawriter(writer);
    if (sub != nullptr) participant->delete_subscriber(sub);
    if (pub != nullptr) participant->delete_publisher(pub);
    if (topic != nullptr) participant->delete_topic(topic);
  }

  // Loans a sample from the writer, fills it with `bytes` and writes it.
  void write_loaned(const std::vector<unsigned char>& bytes) {
    void* sample = nullptr;
    REQUIRE(writer->loan_sample(sample) == ReturnCode_t::RETCODE_OK);
    REQUIRE(sample != nullptr);
    std::memcpy(sample, bytes.data(), bytes.size());
    REQUIRE(writer->write(sample));  // bool in Fast DDS 2.9; the loan is consumed
  }

  // Takes with `take` until it succeeds, waiting for data_available up to the deadline.
  bool take_when_available(const std::function<ReturnCode_t()>& take) {
    ReturnCode_t rc = ReturnCode_t::RETCODE_NO_DATA;
    const bool ok = wait_until(reader->get_statuscondition(), [&] {
      rc = take();
      return rc != ReturnCode_t::RETCODE_NO_DATA;
    });
    return ok && rc == ReturnCode_t::RETCODE_OK;
  }
};

bool has_datasharing_pool(const std::string& dir) {
  for (const auto& e : std::filesystem::directory_iterator(dir))
    if (e.path().filename().string().rfind("fast_datasharing_", 0) == 0) return true;
  return false;
}

template <class Seq, class T>
void typed_loaned_roundtrip(fdds::DomainParticipant* p, const std::string& dir, unsigned salt) {
  const msg::TypeInfo& t = msg::type_info<T>();
  Endpoints e(p, t, dir);
  const auto bytes = pattern(sizeof(T), salt);
  e.write_loaned(bytes);
  Seq data;
  fdds::SampleInfoSeq infos;
  REQUIRE(e.take_when_available([&] { return e.reader->take(data, infos, 1); }));
  REQUIRE(data.length() == 1);
  REQUIRE(infos[0].valid_data);
  const T& s = data[0];
  CHECK(std::memcmp(&s, bytes.data(), sizeof(T)) == 0);
  CHECK(e.reader->is_sample_valid(&s, &infos[0]));
  CHECK(in_mapping_under(&s, dir));
  CHECK(e.reader->return_loan(data, infos) == ReturnCode_t::RETCODE_OK);
}

}  // namespace

TEST_CASE("every plain type travels zero-copy through data-sharing", "[msgs][dds]") {
  ShmDir dir;
  Participant participant;

  unsigned salt = 1;
  std::size_t plain_count = 0;
  for (const msg::TypeInfo* t : msg::all_types()) {
    if (!t->plain) continue;
    ++plain_count;
    INFO(t->name);
    Endpoints e(participant.p, *t, dir.path);
    CHECK(has_datasharing_pool(dir.path));

    // 1. loaned write, loaned take: the reader sees the writer's pool.
    const auto first = pattern(t->size, salt++);
    e.write_loaned(first);
    UntypedLoanSeq data;
    fdds::SampleInfoSeq infos;
    REQUIRE(e.take_when_available([&] { return e.reader->take(data, infos, 1); }));
    REQUIRE(data.length() == 1);
    REQUIRE(infos.length() == 1);
    REQUIRE(infos[0].valid_data);
    REQUIRE_FALSE(data.has_ownership());
    const void* loaned = data.buffer()[0];
    CHECK(std::memcmp(loaned, first.data(), t->size) == 0);
    CHECK(e.reader->is_sample_valid(loaned, &infos[0]));  // read first, then validate
    CHECK(in_mapping_under(loaned, dir.path));
    CHECK(e.reader->return_loan(data, infos) == ReturnCode_t::RETCODE_OK);

    // 2. loaned write, copying take into a sample of our own.
    const auto second = pattern(t->size, salt++);
    e.write_loaned(second);
    void* copy = t->create_sample();
    fdds::SampleInfo info;
    const bool took = e.take_when_available([&] { return e.reader->take_next_sample(copy, &info); });
    CHECK(took);
    if (took) {
      CHECK(info.valid_data);
      CHECK(std::memcmp(copy, second.data(), t->size) == 0);
    }
    t->destroy_sample(copy);
  }
  CHECK(plain_count >= 4);

  // Typed loaned takes for the biggest and the smallest message type.
  typed_loaned_roundtrip<StereoFrameSeq, msg::StereoFrame>(participant.p, dir.path, 1000);
  typed_loaned_roundtrip<HeaderSeq, msg::Header>(participant.p, dir.path, 1001);
}
