// Typed publishers and subscriptions through the SDK, in one process.
#include <catch2/catch.hpp>
#include <lineup/core/context.hpp>
#include <lineup/core/executor.hpp>
#include <lineup/core/header.hpp>
#include <lineup/core/participant.hpp>
#include <lineup/msg/camera.hpp>
#include <lineup/msg/speech.hpp>

#include <atomic>
#include <mutex>
#include <thread>

#include "support/eventually.hpp"

using lineup::test::eventually;
using namespace std::chrono_literals;

namespace {

constexpr int kDomain = 61;
constexpr lineup::Topic<lineup::msg::SpeechRequest> kChat{"test/chat", lineup::QosPreset::kEvent};
constexpr lineup::Topic<lineup::msg::SpeechRequest> kLatched{"test/latched", lineup::QosPreset::kState};
constexpr lineup::Topic<lineup::msg::StereoFrame> kFrames{"test/frames", lineup::QosPreset::kSensor};

lineup::Participant& participant() {
  static lineup::Participant p([] {
    lineup::ParticipantOptions o;
    o.domain_id = kDomain;
    o.name = "endpoints_test";
    return o;
  }());
  return p;
}

struct Node {
  lineup::WallClock clock;
  lineup::Executor executor;
  lineup::Context context;
  explicit Node(const std::string& name, std::vector<std::pair<std::string, std::string>> remaps = {})
      : executor(name, clock), context([&] {
          lineup::ContextOptions o;
          o.name = name;
          o.participant = &participant();
          o.executor = &executor;
          o.clock = &clock;
          o.remaps = std::move(remaps);
          return o;
        }()) {
    executor.set_dispatching(true);
  }
  ~Node() { executor.stop(); }
};

lineup::msg::SpeechRequest speech(std::uint32_t id, const std::string& text) {
  lineup::msg::SpeechRequest m;
  lineup::stamp(m.header(), 123ns, id, "base");
  m.request_id(id);
  m.text(text);
  return m;
}

}  // namespace

TEST_CASE("samples arrive intact on the subscriber's executor thread") {
  Node a("a"), b("b");
  std::mutex m;
  std::vector<std::string> texts;
  std::thread::id callback_thread;
  std::thread::id executor_thread;
  b.executor.run_sync([&] { executor_thread = std::this_thread::get_id(); }, 1s);
  auto sub = b.context.subscribe(kChat, [&](const lineup::msg::SpeechRequest& s) {
    std::lock_guard<std::mutex> lock(m);
    texts.push_back(s.text().to_string());
    callback_thread = std::this_thread::get_id();
    CHECK(lineup::frame_id(s.header()) == "base");
  });
  auto pub = a.context.publisher(kChat);
  REQUIRE(eventually([&] { return pub.matched() == 1; }));
  for (std::uint32_t i = 0; i < 10; ++i) REQUIRE(pub.publish(speech(i, "coffee " + std::to_string(i))));
  REQUIRE(eventually([&] {
    std::lock_guard<std::mutex> lock(m);
    return texts.size() == 10;
  }));
  std::lock_guard<std::mutex> lock(m);
  CHECK(texts.front() == "coffee 0");
  CHECK(texts.back() == "coffee 9");
  CHECK(callback_thread == executor_thread);
  CHECK(sub.received() == 10);
  CHECK(pub.published() == 10);
}

TEST_CASE("a state topic gives a late joiner the last sample only") {
  Node a("a");
  auto pub = a.context.publisher(kLatched);
  for (std::uint32_t i = 1; i <= 5; ++i) pub.publish(speech(i, "state " + std::to_string(i)));
  Node b("b");
  std::mutex m;
  std::vector<std::uint32_t> ids;
  auto sub = b.context.subscribe(kLatched, [&](const lineup::msg::SpeechRequest& s) {
    std::lock_guard<std::mutex> lock(m);
    ids.push_back(s.request_id());
  });
  REQUIRE(eventually([&] {
    std::lock_guard<std::mutex> lock(m);
    return !ids.empty();
  }));
  b.executor.run_sync([] {}, 1s);
  std::lock_guard<std::mutex> lock(m);
  CHECK(ids == std::vector<std::uint32_t>{5});
}

TEST_CASE("plain types are loaned, others are not") {
  Node a("a"), b("b");
  std::atomic<std::uint64_t> checksum{0}, seq{~0ULL};
  auto sub = b.context.subscribe(kFrames, [&](const lineup::msg::StereoFrame& f) {
    std::uint64_t sum = 0;
    for (auto v : f.left()) sum += v;
    for (auto v : f.right()) sum += 3U * v;
    checksum = sum;
    seq = f.header().seq();
  });
  auto pub = a.context.publisher(kFrames);
  REQUIRE(eventually([&] { return pub.matched() == 1; }));
  std::uint64_t expected = 0;
  {
    auto loan = pub.loan();
    REQUIRE(loan);
    lineup::stamp(loan->header(), 1s, 42, "stereo");
    for (std::size_t i = 0; i < loan->left().size(); ++i) {
      loan->left()[i] = static_cast<std::uint8_t>(i * 7);
      loan->right()[i] = static_cast<std::uint8_t>(i * 13 + 1);
      expected += static_cast<std::uint8_t>(i * 7) + 3U * static_cast<std::uint8_t>(i * 13 + 1);
    }
    REQUIRE(loan.publish());
    CHECK_FALSE(loan);
  }
  REQUIRE(eventually([&] { return seq.load() == 42; }));
  CHECK(checksum == expected);
  {
    auto unsent = pub.loan();  // dropped unpublished: the buffer goes back to the pool
    REQUIRE(unsent);
  }
  auto chat = a.context.publisher(kChat);
  CHECK_FALSE(chat.loan());  // SpeechRequest holds a string: not plain
}

TEST_CASE("subscriptions hold samples while their executor does not dispatch") {
  Node a("a"), b("b");
  b.executor.set_dispatching(false);
  std::atomic<int> got{0};
  auto sub = b.context.subscribe(kChat, [&](const lineup::msg::SpeechRequest&) { ++got; });
  auto pub = a.context.publisher(kChat);
  REQUIRE(eventually([&] { return pub.matched() == 1; }));
  pub.publish(speech(1, "held"));
  pub.publish(speech(2, "held"));
  b.executor.run_sync([] {}, 1s);
  CHECK(got == 0);
  b.executor.set_dispatching(true);
  REQUIRE(eventually([&] { return got.load() == 2; }));
}

TEST_CASE("remaps rename topics per instance") {
  Node a("a", {{"test/chat", "test/renamed"}});
  auto pub = a.context.publisher(kChat);
  CHECK(pub.topic() == "test/renamed");
  CHECK(a.context.resolve("test/other") == "test/other");
}

TEST_CASE("one topic, one type") {
  Node a("a");
  auto pub = a.context.publisher(kChat);
  constexpr lineup::Topic<lineup::msg::StereoFrame> kWrong{"test/chat", lineup::QosPreset::kSensor};
  CHECK_THROWS_WITH(a.context.publisher(kWrong), Catch::Contains("topic 'test/chat'") &&
                                                     Catch::Contains("lineup::msg::SpeechRequest"));
}

TEST_CASE("bad participant options are refused with a reason") {
  lineup::ParticipantOptions o;
  o.domain_id = kDomain;
  o.profile = "no_such_profile";
  CHECK_THROWS_WITH(lineup::Participant(o), Catch::Contains("unknown DDS participant profile 'no_such_profile'"));
  o.profile.clear();
  o.profiles_file = "/nonexistent/profiles.xml";
  CHECK_THROWS_WITH(lineup::Participant(o), Catch::Contains("does not exist"));
}
