// The simulated speech backend: utterances take base + per-character time, queue and cancel, and
// the backend does not wake its executor while it has nothing to say.
#include <atomic>
#include <catch2/catch.hpp>
#include <chrono>
#include <condition_variable>
#include <lineup/hal/registry.hpp>
#include <lineup/hal/speech.hpp>
#include <mutex>
#include <thread>
#include <vector>

#include "support/device_context.hpp"

namespace {

using Kind = lineup::hal::SpeechEvent::Kind;
using namespace std::chrono_literals;

constexpr int kDomain = 100;

struct Events {
  std::mutex m;
  std::condition_variable cv;
  std::vector<std::pair<std::uint32_t, Kind>> seen;
  bool wait_for(std::uint32_t id, Kind kind, std::chrono::milliseconds timeout) {
    std::unique_lock<std::mutex> lock(m);
    return cv.wait_for(lock, timeout, [&] {
      for (const auto& e : seen) {
        if (e.first == id && e.second == kind) return true;
      }
      return false;
    });
  }
  bool has(std::uint32_t id, Kind kind) {
    std::lock_guard<std::mutex> lock(m);
    for (const auto& e : seen) {
      if (e.first == id && e.second == kind) return true;
    }
    return false;
  }
};

struct Rig : lineup::test::DeviceContext {
  Rig()
      : lineup::test::DeviceContext(kDomain, "speech",
                                    "{sim_speech_base_s: 0.05, sim_speech_s_per_char: 0.01}") {
    executor().run_sync(
        [&] {
          speech = lineup::hal::open<lineup::hal::Speech>(context);
          speech->on_event([this](const lineup::hal::SpeechEvent& e) {
            {
              std::lock_guard<std::mutex> lock(events.m);
              events.seen.emplace_back(e.id, e.kind);
            }
            events.cv.notify_all();
          });
        },
        2000ms);
  }
  ~Rig() {
    executor().run_sync([&] { speech.reset(); }, 2000ms);
  }
  void say(const std::string& text, std::uint32_t id) {
    executor().run_sync([&] { speech->say(text, id); }, 2000ms);
  }
  void cancel(std::uint32_t id) {
    executor().run_sync([&] { speech->cancel(id); }, 2000ms);
  }
  std::unique_ptr<lineup::hal::Speech> speech;
  Events events;
};

// How often `e` runs out of work (each time it has woken for something) over `span`. A fixed
// window, not a wait for a condition: what is counted is how often something happens in it.
int wakes_over(const lineup::Executor& e, std::chrono::milliseconds span) {
  std::atomic<int> n{0};
  const int id = lineup::Executor::add_idle_listener([&](const lineup::Executor& x) {
    if (&x == &e) n.fetch_add(1);
  });
  std::this_thread::sleep_for(span);
  lineup::Executor::remove_idle_listener(id);
  return n.load();
}

}  // namespace

TEST_CASE("sim speech: an utterance lasts base + per character, a queue is said in order") {
  Rig r;
  REQUIRE(r.speech != nullptr);
  const auto t0 = std::chrono::steady_clock::now();
  r.say("0123456789", 1);  // 0.05 + 10 x 0.01 = 0.15 s
  r.say("ab", 2);          // then 0.07 s
  CHECK(r.events.has(1, Kind::kQueued));
  CHECK(r.events.has(1, Kind::kStarted));
  CHECK(r.events.has(2, Kind::kQueued));
  CHECK_FALSE(r.events.has(2, Kind::kStarted));
  REQUIRE(r.events.wait_for(1, Kind::kFinished, 3000ms));
  CHECK(std::chrono::steady_clock::now() - t0 >= 140ms);
  REQUIRE(r.events.wait_for(2, Kind::kFinished, 3000ms));
  CHECK(std::chrono::steady_clock::now() - t0 >= 210ms);
  std::lock_guard<std::mutex> lock(r.events.m);
  const std::vector<std::pair<std::uint32_t, Kind>> order = {
      {1, Kind::kQueued},   {1, Kind::kStarted}, {2, Kind::kQueued},
      {1, Kind::kFinished}, {2, Kind::kStarted}, {2, Kind::kFinished}};
  CHECK(r.events.seen == order);
}

TEST_CASE("sim speech: cancel ends the current utterance and drops the queued ones") {
  Rig r;
  r.say(std::string(100, 'x'), 7);  // 1.05 s
  r.say("later", 8);
  r.cancel(0);
  CHECK(r.events.has(7, Kind::kCancelled));
  CHECK(r.events.has(8, Kind::kCancelled));
  // Not finished even past the time it would have taken (1.05 s).
  CHECK_FALSE(r.events.wait_for(7, Kind::kFinished, 1300ms));
  CHECK_FALSE(r.events.has(8, Kind::kStarted));
  // Speaks again afterwards.
  r.say("again", 9);
  CHECK(r.events.wait_for(9, Kind::kFinished, 3000ms));
}

TEST_CASE("sim speech: silent, it does not wake its executor; speaking, it does") {
  Rig r;
  // A 20 ms tick would wake the executor about 25 times in 0.5 s.
  CHECK(wakes_over(r.executor(), 500ms) <= 2);
  r.say("a sentence of some length to be said", 3);  // 0.41 s
  CHECK(wakes_over(r.executor(), 300ms) >= 5);
  REQUIRE(r.events.wait_for(3, Kind::kFinished, 3000ms));
  CHECK(wakes_over(r.executor(), 500ms) <= 2);
}
