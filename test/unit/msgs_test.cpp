// Unit tests of the data contract (lineup_msgs): the generated registry against fastddsgen's
// type supports, plain layouts against CDR, and the JSON printer.

#include <catch2/catch.hpp>  // main() comes from test/unit/catch_main.cpp

#include <lineup/msg/base.hpp>
#include <lineup/msg/camera.hpp>
#include <lineup/msg/common.hpp>
#include <lineup/msg/cup.hpp>
#include <lineup/msg/errand.hpp>
#include <lineup/msg/head.hpp>
#include <lineup/msg/line.hpp>
#include <lineup/msg/nav.hpp>
#include <lineup/msg/people.hpp>
#include <lineup/msg/range.hpp>
#include <lineup/msg/sim.hpp>
#include <lineup/msg/speech.hpp>
#include <lineup/msg/system.hpp>
#include <lineup/msg/type_info.hpp>

#include <fastdds/dds/topic/TopicDataType.hpp>
#include <fastdds/rtps/common/SerializedPayload.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>
#include <memory>
#include <set>
#include <string>
#include <string_view>
#include <vector>

namespace msg = lineup::msg;
using eprosima::fastdds::dds::TopicDataType;
using eprosima::fastrtps::rtps::SerializedPayload_t;

namespace {

// A sample of a type known only by its TypeInfo.
struct Sample {
  explicit Sample(const msg::TypeInfo& t) : info(&t), data(t.create_sample()) {}
  ~Sample() { info->destroy_sample(data); }
  Sample(const Sample&) = delete;
  Sample& operator=(const Sample&) = delete;
  const msg::TypeInfo* info;
  void* data;
};

std::unique_ptr<TopicDataType> type_support(const msg::TypeInfo& t) {
  return std::unique_ptr<TopicDataType>(t.create_type_support());
}

void fill_pattern(void* p, std::size_t n, unsigned salt = 0) {
  auto* b = static_cast<unsigned char*>(p);
  for (std::size_t i = 0; i < n; ++i) b[i] = static_cast<unsigned char>((i * 131 + 7 + salt) & 0xff);
}

std::string to_json(const msg::TypeInfo& t, const void* sample) {
  std::string out;
  t.to_json(sample, out);
  return out;
}

// Minimal strict JSON syntax checker (RFC 8259 grammar; strings must be valid UTF-8).
class JsonChecker {
 public:
  explicit JsonChecker(std::string_view s) : s_(s) {}
  bool valid() {
    ws();
    if (!value()) return false;
    ws();
    return i_ == s_.size();
  }

 private:
  std::string_view s_;
  std::size_t i_ = 0;
  int depth_ = 0;

  char peek() const { return i_ < s_.size() ? s_[i_] : '\0'; }
  void ws() {
    while (i_ < s_.size() && (s_[i_] == ' ' || s_[i_] == '\t' || s_[i_] == '\n' || s_[i_] == '\r')) ++i_;
  }
  bool lit(std::string_view w) {
    if (s_.substr(i_, w.size()) != w) return false;
    i_ += w.size();
    return true;
  }
  bool value() {
    if (++depth_ > 64) return false;
    bool ok = false;
    switch (peek()) {
      case '{': ok = object(); break;
      case '[': ok = array(); break;
      case '"': ok = string(); break;
      case 't': ok = lit("true"); break;
      case 'f': ok = lit("false"); break;
      case 'n': ok = lit("null"); break;
      default: ok = number();
    }
    --depth_;
    return ok;
  }
  bool object() {
    ++i_;
    ws();
    if (peek() == '}') {
      ++i_;
      return true;
    }
    for (;;) {
      ws();
      if (!string()) return false;
      ws();
      if (peek() != ':') return false;
      ++i_;
      ws();
      if (!value()) return false;
      ws();
      if (peek() == ',') {
        ++i_;
        continue;
      }
      if (peek() == '}') {
        ++i_;
        return true;
      }
      return false;
    }
  }
  bool array() {
    ++i_;
    ws();
    if (peek() == ']') {
      ++i_;
      return true;
    }
    for (;;) {
      ws();
      if (!value()) return false;
      ws();
      if (peek() == ',') {
        ++i_;
        continue;
      }
      if (peek() == ']') {
        ++i_;
        return true;
      }
      return false;
    }
  }
  bool string() {
    if (peek() != '"') return false;
    ++i_;
    while (i_ < s_.size()) {
      const auto c = static_cast<unsigned char>(s_[i_]);
      if (c == '"') {
        ++i_;
        return true;
      }
      if (c < 0x20) return false;
      if (c == '\\') {
        ++i_;
        const char e = peek();
        if (e == 'u') {
          for (int k = 1; k <= 4; ++k)
            if (!std::isxdigit(static_cast<unsigned char>(i_ + k < s_.size() ? s_[i_ + k] : 'x'))) return false;
          i_ += 5;
        } else if (std::string_view("\"\\/bfnrt").find(e) != std::string_view::npos && e != '\0') {
          ++i_;
        } else {
          return false;
        }
        continue;
      }
      if (c < 0x80) {
        ++i_;
        continue;
      }
      std::size_t len = c >= 0xf0 ? 4 : c >= 0xe0 ? 3 : c >= 0xc2 ? 2 : 0;
      if (len == 0 || c > 0xf4 || i_ + len > s_.size()) return false;
      for (std::size_t k = 1; k < len; ++k)
        if ((static_cast<unsigned char>(s_[i_ + k]) & 0xc0) != 0x80) return false;
      i_ += len;
    }
    return false;
  }
  bool number() {
    const std::size_t start = i_;
    if (peek() == '-') ++i_;
    if (peek() == '0') {
      ++i_;
    } else if (std::isdigit(static_cast<unsigned char>(peek()))) {
      while (std::isdigit(static_cast<unsigned char>(peek()))) ++i_;
    } else {
      return false;
    }
    if (peek() == '.') {
      ++i_;
      if (!std::isdigit(static_cast<unsigned char>(peek()))) return false;
      while (std::isdigit(static_cast<unsigned char>(peek()))) ++i_;
    }
    if (peek() == 'e' || peek() == 'E') {
      ++i_;
      if (peek() == '+' || peek() == '-') ++i_;
      if (!std::isdigit(static_cast<unsigned char>(peek()))) return false;
      while (std::isdigit(static_cast<unsigned char>(peek()))) ++i_;
    }
    return i_ > start;
  }
};

bool valid_json(const std::string& s) { return JsonChecker(s).valid(); }

bool has_key(const std::string& json, std::string_view key) {
  return json.find("\"" + std::string(key) + "\":") != std::string::npos;
}

const std::set<std::string> k_plain_types = {
    "lineup::msg::BaseState",       "lineup::msg::BumpPanels",      "lineup::msg::CameraCalibration",
    "lineup::msg::Clock",           "lineup::msg::CupState",        "lineup::msg::GroundTruthPerson",
    "lineup::msg::Header",          "lineup::msg::LaserStripeScan", "lineup::msg::LineMember",
    "lineup::msg::MonoImage",       "lineup::msg::NavGoal",         "lineup::msg::Odometry",
    "lineup::msg::PanTiltCommand",  "lineup::msg::PanTiltState",    "lineup::msg::PersonDetection",
    "lineup::msg::Point3",          "lineup::msg::Pose2D",          "lineup::msg::PoseEstimate",
    "lineup::msg::SonarRing",       "lineup::msg::StereoFrame",     "lineup::msg::Twist2D",
    "lineup::msg::VelocityCommand", "lineup::msg::DriveSelect",     "lineup::msg::LineTask",
    "lineup::msg::CupCommand"};

const std::set<std::string> k_non_plain_types = {
    "lineup::msg::ComponentStatus", "lineup::msg::ErrandOrder", "lineup::msg::ErrandStatus",
    "lineup::msg::GroundTruth",     "lineup::msg::Heartbeat",   "lineup::msg::LineEstimate",
    "lineup::msg::NavStatus",       "lineup::msg::People",      "lineup::msg::SpeechRequest",
    "lineup::msg::SpeechStatus",    "lineup::msg::LineStatus",  "lineup::msg::CameraDemand"};

// Building blocks nested in messages; every other type is a message with a header.
const std::set<std::string> k_headerless_types = {
    "lineup::msg::Header",          "lineup::msg::Pose2D",          "lineup::msg::Twist2D",
    "lineup::msg::Point3",          "lineup::msg::Clock",           "lineup::msg::CameraCalibration",
    "lineup::msg::PersonDetection", "lineup::msg::LineMember",      "lineup::msg::GroundTruthPerson",
    "lineup::msg::ComponentStatus"};

}  // namespace

TEST_CASE("the registry lists every type of the contract, sorted and unique", "[msgs]") {
  const auto types = msg::all_types();
  REQUIRE(types.size() == k_plain_types.size() + k_non_plain_types.size());
  std::set<std::string> names;
  for (std::size_t i = 0; i < types.size(); ++i) {
    REQUIRE(types[i] != nullptr);
    names.emplace(types[i]->name);
    if (i > 0) CHECK(types[i - 1]->name < types[i]->name);
    CHECK(types[i]->name.substr(0, 13) == "lineup::msg::");
  }
  CHECK(names.size() == types.size());
  for (const auto& n : k_plain_types) CHECK(names.count(n) == 1);
  for (const auto& n : k_non_plain_types) CHECK(names.count(n) == 1);
}

TEST_CASE("type_info<T>() and find_type agree", "[msgs]") {
  CHECK(&msg::type_info<msg::Odometry>() == msg::find_type("lineup::msg::Odometry"));
  CHECK(&msg::type_info<msg::StereoFrame>() == msg::find_type("lineup::msg::StereoFrame"));
  CHECK(&msg::type_info<msg::Heartbeat>() == msg::find_type("lineup::msg::Heartbeat"));
  CHECK(msg::type_info<msg::StereoFrame>().size == sizeof(msg::StereoFrame));
  CHECK(msg::type_info<msg::People>().size == sizeof(msg::People));
  CHECK(msg::type_info<msg::Header>().name == "lineup::msg::Header");
  CHECK(msg::find_type("lineup::msg::NoSuchType") == nullptr);
  CHECK(msg::find_type("Odometry") == nullptr);
  CHECK(msg::find_type("") == nullptr);
  CHECK(msg::find_type("lineup::msg::odometry") == nullptr);
  for (const msg::TypeInfo* t : msg::all_types()) CHECK(msg::find_type(t->name) == t);
}

TEST_CASE("generator plain/bounded equal fastddsgen's is_plain()/is_bounded()", "[msgs]") {
  for (const msg::TypeInfo* t : msg::all_types()) {
    INFO(t->name);
    const auto ts = type_support(*t);
    REQUIRE(ts != nullptr);
    CHECK(std::string_view(ts->getName()) == t->name);
    CHECK(ts->is_plain() == t->plain);
    CHECK(ts->is_bounded() == t->bounded);
    CHECK(t->bounded);  // every type may use data-sharing
    CHECK(t->plain == (k_plain_types.count(std::string(t->name)) == 1));
  }
  for (const char* n : {"lineup::msg::StereoFrame", "lineup::msg::MonoImage", "lineup::msg::Header",
                        "lineup::msg::CameraCalibration"}) {
    INFO(n);
    REQUIRE(msg::find_type(n) != nullptr);
    CHECK(msg::find_type(n)->plain);
    CHECK(type_support(*msg::find_type(n))->is_plain());
  }
}

TEST_CASE("sizes of the plain types", "[msgs]") {
  CHECK(sizeof(msg::Header) == 48);
  CHECK(sizeof(msg::CameraCalibration) == 304);
  CHECK(sizeof(msg::MonoImage) == 307280);
  CHECK(sizeof(msg::StereoFrame) == 615088);
  for (const msg::TypeInfo* t : msg::all_types()) {
    if (!t->plain) continue;
    INFO(t->name);
    CHECK(t->size % 8 == 0);
    const auto ts = type_support(*t);
    CHECK(ts->m_typeSize == t->size + 4);  // 4 = encapsulation
    Sample s(*t);
    CHECK(ts->getSerializedSizeProvider(s.data)() == t->size + 4);
  }
}

TEST_CASE("plain types: CDR bytes are the C++ bytes, and a CDR round trip is lossless", "[msgs]") {
  unsigned salt = 0;
  for (const msg::TypeInfo* t : msg::all_types()) {
    if (!t->plain) continue;
    INFO(t->name);
    const auto ts = type_support(*t);
    Sample in(*t);
    Sample out(*t);
    fill_pattern(in.data, t->size, salt++);
    std::memset(out.data, 0, t->size);

    SerializedPayload_t payload(ts->m_typeSize);
    REQUIRE(ts->serialize(in.data, &payload));
    REQUIRE(payload.length == t->size + 4);
    // Little-endian CDR of a padding-free type is its memory image: what a loan hands over.
    CHECK(std::memcmp(payload.data + 4, in.data, t->size) == 0);

    REQUIRE(ts->deserialize(&payload, out.data));
    CHECK(std::memcmp(in.data, out.data, t->size) == 0);

    // The printer copes with arbitrary bytes (NaN, invalid UTF-8 in char arrays).
    CHECK(valid_json(to_json(*t, in.data)));
  }
}

TEST_CASE("non-plain types: default and filled samples round-trip through CDR", "[msgs]") {
  for (const msg::TypeInfo* t : msg::all_types()) {
    if (t->plain) continue;
    INFO(t->name);
    const auto ts = type_support(*t);
    Sample in(*t);
    Sample out(*t);
    SerializedPayload_t payload(ts->m_typeSize);
    REQUIRE(ts->getSerializedSizeProvider(in.data)() <= ts->m_typeSize);
    REQUIRE(ts->serialize(in.data, &payload));
    REQUIRE(ts->deserialize(&payload, out.data));
    CHECK(to_json(*t, in.data) == to_json(*t, out.data));
  }

  msg::People people;
  people.header().stamp_ns(123456789);
  people.processing_time_s(0.25f);
  for (int i = 0; i < 32; ++i) {  // the bound
    msg::PersonDetection d;
    d.id(static_cast<std::uint32_t>(i + 1));
    d.position().x_m(1.0 + i);
    d.facing(msg::PERSON_FACING_BACK);
    people.people().push_back(d);
  }
  const auto ts = type_support(msg::type_info<msg::People>());
  SerializedPayload_t payload(ts->m_typeSize);
  REQUIRE(ts->getSerializedSizeProvider(&people)() <= ts->m_typeSize);
  REQUIRE(ts->serialize(&people, &payload));
  msg::People back;
  REQUIRE(ts->deserialize(&payload, &back));
  CHECK(back == people);

  msg::Heartbeat hb;
  hb.host_name("xavier-1");
  for (int i = 0; i < 64; ++i) {
    msg::ComponentStatus c;
    c.name(std::string(64, 'n'));
    c.type_name(std::string(128, 't'));
    c.error(std::string(256, 'e'));
    c.state(msg::COMPONENT_STATE_ERROR);
    hb.components().push_back(c);
  }
  const auto hts = type_support(msg::type_info<msg::Heartbeat>());
  SerializedPayload_t hpayload(hts->m_typeSize);
  REQUIRE(hts->getSerializedSizeProvider(&hb)() <= hts->m_typeSize);
  REQUIRE(hts->serialize(&hb, &hpayload));
  msg::Heartbeat hb_back;
  REQUIRE(hts->deserialize(&hpayload, &hb_back));
  CHECK(hb_back == hb);
}

TEST_CASE("to_json of a default sample of every type is JSON naming its members", "[msgs]") {
  for (const msg::TypeInfo* t : msg::all_types()) {
    INFO(t->name);
    Sample s(*t);
    const std::string j = to_json(*t, s.data);
    INFO(j.substr(0, 300));
    REQUIRE(!j.empty());
    CHECK(j.front() == '{');
    CHECK(j.back() == '}');
    CHECK(valid_json(j));
    CHECK(j.find('\n') == std::string::npos);
    if (k_headerless_types.count(std::string(t->name)) == 0) {
      CHECK(has_key(j, "header"));  // every top-level message carries a header
      CHECK(has_key(j, "stamp_ns"));
      CHECK(has_key(j, "frame_id"));
    }
  }

  const auto json_of = [](const msg::TypeInfo& t) {
    Sample s(t);
    return to_json(t, s.data);
  };
  const std::string odo = json_of(msg::type_info<msg::Odometry>());
  for (const char* k : {"header", "pose", "twist", "pose_covariance", "twist_covariance", "x_m", "y_m", "theta_rad",
                        "vx_mps", "vy_mps", "omega_radps"})
    CHECK(has_key(odo, k));
  const std::string vc = json_of(msg::type_info<msg::VelocityCommand>());
  for (const char* k : {"v_mps", "omega_radps", "timeout_ms", "source"}) CHECK(has_key(vc, k));
  const std::string sonar = json_of(msg::type_info<msg::SonarRing>());
  for (const char* k : {"range_m", "angle_rad", "mount_radius_m", "beam_width_rad", "range_min_m", "range_max_m"})
    CHECK(has_key(sonar, k));
  const std::string stereo = json_of(msg::type_info<msg::StereoFrame>());
  for (const char* k : {"left_calibration", "right_calibration", "K", "D", "R", "P", "baseline_m", "left_width",
                        "left_height", "left_step", "left", "right"})
    CHECK(has_key(stereo, k));
  CHECK(stereo.find("\"left\":{\"length\":307200,\"first\":[0,0,0,0,0,0,0,0]}") != std::string::npos);
  const std::string people = json_of(msg::type_info<msg::People>());
  CHECK(people.find("\"people\":[]") != std::string::npos);
  const std::string line = json_of(msg::type_info<msg::LineEstimate>());
  for (const char* k : {"members", "end_of_line", "direction_rad", "point_of_service", "valid", "confidence"})
    CHECK(has_key(line, k));
  const std::string speech = json_of(msg::type_info<msg::SpeechRequest>());
  for (const char* k : {"request_id", "action", "priority", "text"}) CHECK(has_key(speech, k));
  const std::string status = json_of(msg::type_info<msg::ComponentStatus>());
  CHECK(status == R"({"name":"","type_name":"","state":0,"error":""})");
  const std::string gt = json_of(msg::type_info<msg::GroundTruth>());
  CHECK(has_key(gt, "people"));
  CHECK(has_key(gt, "robot_pose"));
}

TEST_CASE("to_json formatting", "[msgs]") {
  SECTION("numbers, char arrays, nested structs, in IDL order") {
    msg::Header h;
    h.stamp_ns(18446744073709551615ULL);
    h.seq(7);
    std::memcpy(h.frame_id().data(), "base", 5);
    std::string out;
    msg::type_info<msg::Header>().to_json(&h, out);
    CHECK(out == R"({"stamp_ns":18446744073709551615,"seq":7,"frame_id":"base"})");

    msg::Pose2D p;
    p.x_m(1.5);
    p.y_m(-0.25);
    p.theta_rad(std::numeric_limits<double>::quiet_NaN());
    out.clear();
    msg::type_info<msg::Pose2D>().to_json(&p, out);
    CHECK(out == R"({"x_m":1.5,"y_m":-0.25,"theta_rad":null})");
  }
  SECTION("a full char array has no terminator") {
    msg::Header h;
    h.frame_id().fill('a');
    std::string out;
    msg::type_info<msg::Header>().to_json(&h, out);
    CHECK(out == R"({"stamp_ns":0,"seq":0,"frame_id":")" + std::string(32, 'a') + "\"}");
  }
  SECTION("infinities are null, octets are numbers, arrays <= 64 elements are printed in full") {
    msg::SonarRing s;
    s.range_m().fill(std::numeric_limits<float>::infinity());
    s.range_m()[0] = 0.5f;
    std::string out;
    msg::type_info<msg::SonarRing>().to_json(&s, out);
    CHECK(out.find("\"range_m\":[0.5,null,null,") != std::string::npos);
    CHECK(valid_json(out));

    msg::BumpPanels b;
    b.pressed()[1] = 1;
    b.count(12);
    out.clear();
    msg::type_info<msg::BumpPanels>().to_json(&b, out);
    CHECK(out.find("\"pressed\":[0,1,0,0,0,0,0,0,0,0,0,0],\"count\":12,\"reserved\":[0,0,0]}") != std::string::npos);
  }
  SECTION("arrays longer than 64 are summarised") {
    msg::LaserStripeScan scan;
    for (std::size_t i = 0; i < scan.ranges_m().size(); ++i) scan.ranges_m()[i] = static_cast<float>(i);
    std::string out;
    msg::type_info<msg::LaserStripeScan>().to_json(&scan, out);
    CHECK(out.find("\"ranges_m\":{\"length\":256,\"first\":[0,1,2,3,4,5,6,7]}") != std::string::npos);
  }
  SECTION("strings are escaped, sequences are arrays of objects") {
    msg::SpeechRequest r;
    r.text("One \"coffee\", please\\\n\x01 caf\xc3\xa9 \xff");
    r.action(msg::SPEECH_ACTION_SAY);
    std::string out;
    msg::type_info<msg::SpeechRequest>().to_json(&r, out);
    CHECK(out.find(R"("text":"One \"coffee\", please\\\n\u0001 café )"
                   "\xef\xbf\xbd\"") != std::string::npos);
    CHECK(out.find("\"action\":1") != std::string::npos);
    CHECK(valid_json(out));

    msg::LineEstimate line;
    msg::LineMember m;
    m.person_id(4);
    m.index(0);
    line.members().push_back(m);
    line.members().push_back(m);
    out.clear();
    msg::type_info<msg::LineEstimate>().to_json(&line, out);
    CHECK(out.find("\"members\":[{\"pose\":{\"x_m\":0,\"y_m\":0,\"theta_rad\":0},") != std::string::npos);
    CHECK(valid_json(out));
  }
  SECTION("to_json appends") {
    std::string out = "x";
    msg::Point3 p;
    msg::type_info<msg::Point3>().to_json(&p, out);
    CHECK(out == R"(x{"x_m":0,"y_m":0,"z_m":0})");
  }
}

TEST_CASE("the contract's constants", "[msgs]") {
  STATIC_REQUIRE(msg::SPEECH_STATE_QUEUED == 1);
  STATIC_REQUIRE(msg::SPEECH_STATE_FAILED == 5);
  STATIC_REQUIRE(msg::SPEECH_ACTION_SAY == 1);
  STATIC_REQUIRE(msg::VELOCITY_SOURCE_SAFETY == 5);
  STATIC_REQUIRE(msg::ERRAND_PHASE_IDLE == 0);
  STATIC_REQUIRE(msg::ERRAND_PHASE_FAILED == 8);
  STATIC_REQUIRE(msg::NAV_STATE_CANCELLED == 6);
  STATIC_REQUIRE(msg::COMPONENT_STATE_ERROR == 5);
  STATIC_REQUIRE(msg::PERSON_FACING_FRONT == 1);
  STATIC_REQUIRE(msg::IMAGE_ENCODING_MONO8 == 1);
  STATIC_REQUIRE(std::is_same_v<decltype(msg::NAV_ACTION_GO), const std::uint8_t>);
}
