// The `espeak` Speech backend: a thin adapter from hal::Speech to espeak::Synthesizer,
// registered by name when liblineup_hal_espeak is loaded. say() and cancel() only touch the
// synthesizer's queue; its events, raised on the worker thread, are posted to the component's
// executor and stamped there.
#include <atomic>
#include <memory>

#include <lineup/core/context.hpp>
#include <lineup/hal/registry.hpp>
#include <spdlog/spdlog.h>

#include "lineup/hal/espeak/synthesizer.hpp"

namespace lineup::hal::espeak {

namespace {

Config load_config(Parameters& p) {
  Config c;
  c.voice = p.get<std::string>("espeak_voice", c.voice, "espeak-ng voice name (espeak-ng --voices)");
  c.rate_wpm = p.get_in_range<int>("espeak_rate_wpm", c.rate_wpm, 80, 450, "speaking rate, words per minute");
  c.volume = p.get_in_range<int>("espeak_volume", c.volume, 0, 200, "volume, 100 = normal");
  c.pitch = p.get_in_range<int>("espeak_pitch", c.pitch, 0, 100, "pitch, 50 = normal");
  const auto output = p.get<std::string>("espeak_output", "audio", "`audio` (the default sound device) or `wav`");
  if (output == "wav") {
    c.output = Config::Output::kWav;
  } else if (output != "audio") {
    p.fail("espeak_output", "must be `audio` or `wav`, not '" + output + "'");
  }
  c.wav_dir = p.get<std::string>("espeak_wav_dir", "", "espeak_output wav: directory for speech_<n>_<id>.wav");
  if (c.output == Config::Output::kWav && c.wav_dir.empty())
    p.fail("espeak_wav_dir", "is required with espeak_output: wav");
  c.data_path = p.get<std::string>("espeak_data_path", "", "directory holding espeak-ng-data; empty: the system's");
  return c;
}

class EspeakSpeech final : public Speech {
 public:
  explicit EspeakSpeech(Context& ctx) : ctx_(ctx) {
    auto config = load_config(ctx.params());
    std::weak_ptr<Shared> weak = shared_;
    Context* c = &ctx;
    try {
      synth_ = std::make_unique<Synthesizer>(config, [weak, c](const SpeechEvent& e) {
        c->post([weak, ev = SpeechEvent(e)]() mutable {
          auto s = weak.lock();
          if (!s || !s->listener) return;
          ev.stamp = s->ctx->now();
          s->listener(ev);
        });
      });
    } catch (const std::exception& e) {
      throw ConfigError("component '" + ctx.name() + "': " + e.what());
    }
    shared_->ctx = &ctx;
    ctx.log().info("espeak: voice {}, {} wpm, {} Hz, to {}", config.voice, config.rate_wpm,
                   synth_->sample_rate_hz(), config.output == Config::Output::kWav ? config.wav_dir : "the audio device");
  }
  ~EspeakSpeech() override {
    synth_.reset();   // no more events from the worker
    shared_.reset();  // events already posted find nobody
  }
  void say(const std::string& text, std::uint32_t id) override { synth_->say(text, id); }
  void cancel(std::uint32_t id) override { synth_->cancel(id); }
  bool speaking() const override { return synth_->speaking(); }
  void on_event(std::function<void(const SpeechEvent&)> listener) override {
    shared_->listener = std::move(listener);
  }

 private:
  // What posted events reach; they hold it weakly, so those still queued when the backend goes
  // are dropped.
  struct Shared {
    Context* ctx = nullptr;
    std::function<void(const SpeechEvent&)> listener;
  };
  Context& ctx_;
  std::shared_ptr<Shared> shared_ = std::make_shared<Shared>();
  std::unique_ptr<Synthesizer> synth_;
};

const bool registered = [] {
  Registry<Speech>::instance().add("espeak", [](Context& ctx) { return std::make_unique<EspeakSpeech>(ctx); });
  return true;
}();

}  // namespace

}  // namespace lineup::hal::espeak
