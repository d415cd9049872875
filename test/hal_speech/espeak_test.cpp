// The espeak-ng Speech backend: the synthesizer says queued text to WAV files (no audio device
// needed) with queued/started/finished events, cancels, and refuses a bad voice by name; the
// speech component runs it in a host and reports speech/status.
#include <catch2/catch.hpp>
#include <lineup/core/host.hpp>
#include <lineup/topics.hpp>

#include <condition_variable>
#include <filesystem>
#include <mutex>
#include <optional>
#include <vector>

#include "lineup/hal/espeak/synthesizer.hpp"
#include "lineup/hal/espeak/wav.hpp"
#include "support/eventually.hpp"
#include "support/temp_dir.hpp"
#include "support/observer.hpp"

namespace fs = std::filesystem;
namespace espeak = lineup::hal::espeak;
using Kind = lineup::hal::SpeechEvent::Kind;
using lineup::test::eventually;
using lineup::test::TempDir;
using namespace std::chrono_literals;

namespace {

constexpr int kDomain = 230;

// Records the events; waits on them with deadlines.
struct Events {
  std::mutex m;
  std::condition_variable cv;
  std::vector<lineup::hal::SpeechEvent> all;
  void add(const lineup::hal::SpeechEvent& e) {
    std::lock_guard<std::mutex> lock(m);
    all.push_back(e);
    cv.notify_all();
  }
  std::optional<lineup::hal::SpeechEvent> wait(std::uint32_t id, Kind kind, std::chrono::seconds timeout = 20s) {
    std::unique_lock<std::mutex> lock(m);
    std::optional<lineup::hal::SpeechEvent> found;
    cv.wait_for(lock, timeout, [&] {
      for (const auto& e : all)
        if (e.id == id && e.kind == kind) found = e;
      return found.has_value();
    });
    return found;
  }
  std::vector<Kind> kinds(std::uint32_t id) {
    std::lock_guard<std::mutex> lock(m);
    std::vector<Kind> out;
    for (const auto& e : all)
      if (e.id == id) out.push_back(e.kind);
    return out;
  }
};

espeak::Config wav_config(const fs::path& dir) {
  espeak::Config c;
  c.output = espeak::Config::Output::kWav;
  c.wav_dir = dir.string();
  return c;
}

}  // namespace

TEST_CASE("espeak says queued text to WAV files whose speech lasts in proportion to the text") {
  TempDir dir("espeak");
  Events ev;
  espeak::Synthesizer synth(wav_config(dir.path()), [&](const auto& e) { ev.add(e); });
  CHECK(synth.sample_rate_hz() == 22050);
  synth.say("Coffee, please.", 1);
  synth.say("Could you please put a cup of coffee in my cup holder? I will pay at the counter, thank you very much.", 2);
  const auto short_done = ev.wait(1, Kind::kFinished);
  const auto long_done = ev.wait(2, Kind::kFinished);
  REQUIRE(short_done);
  REQUIRE(long_done);
  CHECK(ev.kinds(1) == std::vector<Kind>{Kind::kQueued, Kind::kStarted, Kind::kFinished});
  CHECK(ev.kinds(2) == std::vector<Kind>{Kind::kQueued, Kind::kStarted, Kind::kFinished});

  const auto a = espeak::read_wav(short_done->detail);
  const auto b = espeak::read_wav(long_done->detail);
  CHECK(a.sample_rate_hz == 22050);
  WARN("espeak: short " << a.duration_s() << " s, RMS " << espeak::rms(a.samples) << "; long " << b.duration_s()
                        << " s, RMS " << espeak::rms(b.samples));
  // Two words at 160 wpm with the end pause: 1.5 s measured; the long text has 10x the words
  // (6.5 s measured: pauses and the end pause do not scale).
  CHECK(a.duration_s() > 0.5);
  CHECK(a.duration_s() < 3.0);
  CHECK(b.duration_s() > 3.0 * a.duration_s());
  CHECK(b.duration_s() < 12.0 * a.duration_s());
  // Speech, not silence: RMS well above the 16-bit noise floor (silence is 0).
  CHECK(espeak::rms(a.samples) > 0.02);
  CHECK(espeak::rms(b.samples) > 0.02);
  CHECK(!synth.speaking());
}

TEST_CASE("espeak refuses an unknown voice by name and a missing WAV directory") {
  TempDir dir("espeak");
  auto c = wav_config(dir.path());
  c.voice = "xx-no-such-voice";
  REQUIRE_THROWS_WITH(espeak::Synthesizer(c, nullptr), Catch::Contains("unknown voice 'xx-no-such-voice'"));
  auto d = wav_config(dir.path() / "missing");
  REQUIRE_THROWS_WITH(espeak::Synthesizer(d, nullptr), Catch::Contains("does not exist"));
  // After a refusal the library can start again.
  espeak::Synthesizer ok(wav_config(dir.path()), nullptr);
  CHECK(ok.sample_rate_hz() == 22050);
  // One synthesizer per process: the library is global.
  REQUIRE_THROWS_WITH(espeak::Synthesizer(wav_config(dir.path()), nullptr), Catch::Contains("another Synthesizer"));
}

TEST_CASE("espeak cancel stops the utterance being said and drops the queued ones") {
  TempDir dir("espeak");
  Events ev;
  espeak::Synthesizer synth(wav_config(dir.path()), [&](const auto& e) { ev.add(e); });
  std::string long_text;
  for (int i = 0; i < 200; ++i) long_text += "This is sentence number " + std::to_string(i) + " of a very long speech. ";
  synth.say(long_text, 1);
  synth.say("Second.", 2);
  synth.say("Third.", 3);
  REQUIRE(ev.wait(1, Kind::kStarted));
  synth.cancel(3);
  CHECK(ev.kinds(3) == std::vector<Kind>{Kind::kQueued, Kind::kCancelled});
  synth.cancel(0);
  REQUIRE(ev.wait(1, Kind::kCancelled));
  CHECK(ev.kinds(1) == std::vector<Kind>{Kind::kQueued, Kind::kStarted, Kind::kCancelled});
  CHECK(ev.kinds(2) == std::vector<Kind>{Kind::kQueued, Kind::kCancelled});
  // It still speaks afterwards.
  synth.say("Fourth.", 4);
  REQUIRE(ev.wait(4, Kind::kFinished));
  CHECK(fs::exists(ev.wait(4, Kind::kFinished)->detail));
}

TEST_CASE("the speech component with backend espeak reports speech/status and writes the WAV") {
  TempDir dir("espeak");
  lineup::test::Observer obs(kDomain);
  std::mutex m;
  std::vector<lineup::msg::SpeechStatus> statuses;
  auto sub = obs.context.subscribe(lineup::topics::kSpeechStatus, [&](const lineup::msg::SpeechStatus& s) {
    std::lock_guard<std::mutex> lock(m);
    statuses.push_back(s);
  });
  auto req = obs.context.publisher(lineup::topics::kSpeechRequest);
  lineup::Host host(lineup::parse_host_config(
      "host: {name: espeak_test, domain: " + std::to_string(kDomain) + "}\n"
      "components:\n"
      "  - {name: speech, library: speech, parameters: {backend: espeak, espeak_output: wav, espeak_wav_dir: '" +
          dir.path().string() + "'}}\n",
      "<test>"));
  host.start();
  REQUIRE(host.status().at(0).state == lineup::ComponentState::kActive);
  // The "Hi." said (there may be several, all request 1) is still going: the last status of
  // request 1 is not FINISHED or CANCELLED. (Counting QUEUED against the ends instead waited
  // 20 s in vain once in a clean-clone ctest: with "Hi." flooded, as below before the 250 ms,
  // statuses were lost to the writer's history and some QUEUED never had its end.)
  auto host_speaking = [&] {
    std::lock_guard<std::mutex> lock(m);
    std::optional<std::uint8_t> last;
    for (const auto& s : statuses) {
      if (s.request_id() == 1) last = s.state();
    }
    return !last || (*last != lineup::msg::SPEECH_STATE_FINISHED && *last != lineup::msg::SPEECH_STATE_CANCELLED);
  };
  auto first = [&](std::uint32_t id, std::uint8_t state) -> std::optional<std::size_t> {
    std::lock_guard<std::mutex> lock(m);
    for (std::size_t i = 0; i < statuses.size(); ++i)
      if (statuses[i].request_id() == id && statuses[i].state() == state) return i;
    return std::nullopt;
  };
  auto say = [&](std::uint32_t id, const char* text) {
    lineup::msg::SpeechRequest r;
    r.request_id(id);
    r.action(lineup::msg::SPEECH_ACTION_SAY);
    r.text(text);
    req.publish(r);
  };
  // Until both directions have matched: "Hi." every 250 ms until a status comes back. (Sent at
  // every poll of eventually(), every 200 us, it queued hundreds of "Hi." before the first status
  // came back; their statuses then overflowed the status writer's history of 32 and a clean-clone
  // ctest lost request 7's QUEUED.)
  auto next_hi = std::chrono::steady_clock::now();
  REQUIRE(eventually([&] {
    if (first(1, lineup::msg::SPEECH_STATE_QUEUED)) return true;
    if (std::chrono::steady_clock::now() >= next_hi) {
      say(1, "Hi.");
      next_hi = std::chrono::steady_clock::now() + 250ms;
    }
    return false;
  }, 20000ms));
  REQUIRE(eventually([&] { return !host_speaking(); }, 20000ms));
  say(7, "Hello, I would like a coffee.");
  REQUIRE(eventually([&] { return first(7, lineup::msg::SPEECH_STATE_FINISHED).has_value(); }, 20000ms));
  host.stop();
  std::vector<std::uint8_t> states;
  std::string wav;
  for (const auto& s : statuses) {
    if (s.request_id() != 7) continue;
    states.push_back(s.state());
    wav = s.detail().to_string();
  }
  CHECK(states == std::vector<std::uint8_t>{lineup::msg::SPEECH_STATE_QUEUED, lineup::msg::SPEECH_STATE_STARTED,
                                            lineup::msg::SPEECH_STATE_FINISHED});
  CHECK(espeak::read_wav(wav).duration_s() > 1.0);
}

TEST_CASE("the speech component refuses espeak with a bad voice, naming it") {
  lineup::Host host(lineup::parse_host_config(
      "host: {name: espeak_bad, domain: " + std::to_string(kDomain + 1) + "}\n"
      "components:\n"
      "  - {name: speech, library: speech, parameters: {backend: espeak, espeak_voice: zz-none, espeak_output: wav,"
      " espeak_wav_dir: /tmp}}\n",
      "<test>"));
  REQUIRE_THROWS_WITH(host.start(), Catch::Contains("component 'speech'") && Catch::Contains("unknown voice 'zz-none'"));
}
