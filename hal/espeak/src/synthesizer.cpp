// The worker thread is the only caller of libespeak-ng while its Synthesizer lives: it starts
// the library (once per process), selects the voice, and says the queued utterances in
// synchronous mode (samples come back through the synth callback and go to a WAV file), or
// synchronous mode with SPEAK_AUDIO (the library also plays them on the default audio device).
#include "lineup/hal/espeak/synthesizer.hpp"

#include <espeak-ng/espeak_ng.h>
#include <espeak-ng/speak_lib.h>

#include <atomic>
#include <condition_variable>
#include <deque>
#include <filesystem>
#include <future>
#include <mutex>
#include <stdexcept>
#include <thread>

#include "lineup/hal/espeak/wav.hpp"

namespace lineup::hal::espeak {

namespace {

std::atomic<bool> g_in_use{false};  // one Synthesizer per process: the library is global state
// Set by the worker that starts the library; read by later workers (each after the previous one
// was joined, so no two threads touch these or the library at once).
int g_started_mode = 0;
std::string g_data_path;

}  // namespace

struct Synthesizer::Impl {
  struct Item {
    std::uint32_t id = 0;
    std::string text;
  };

  Config config;
  Listener listener;
  int sample_rate_hz = 0;

  mutable std::mutex mutex;
  std::condition_variable wake;
  std::deque<Item> queue;
  bool stop = false;
  std::uint32_t current_id = 0;  // being said (0: none)
  std::atomic<bool> abort{false};
  std::atomic<bool> speaking{false};
  std::uint64_t said = 0;  // utterances started, for WAV names

  std::vector<std::int16_t> samples;  // worker only: the utterance being synthesised
  std::thread worker;

  static Impl* active;  // the callback has no user pointer outside events; one instance only

  static int on_samples(short* wav, int count, espeak_EVENT*) {
    Impl* self = active;
    if (!self) return 1;
    if (wav && count > 0) self->samples.insert(self->samples.end(), wav, wav + count);
    return self->abort.load() ? 1 : 0;
  }

  void emit(std::uint32_t id, SpeechEvent::Kind kind, std::string detail = {}) {
    if (listener) listener(SpeechEvent{Nanos{0}, id, kind, std::move(detail)});
  }

  // On the worker: throws what the constructor reports. The library is started once per process
  // and never terminated: espeak-ng 1.51 hangs when it is initialised again after
  // espeak_ng_Terminate (measured here), so later Synthesizers reuse it with their own voice and
  // parameters, and must ask for the same output.
  void start_library() {
    const int mode = config.output == Config::Output::kWav
                         ? ENOUTPUT_MODE_SYNCHRONOUS
                         : ENOUTPUT_MODE_SYNCHRONOUS | ENOUTPUT_MODE_SPEAK_AUDIO;
    if (g_started_mode == 0) {
      espeak_ng_InitializePath(config.data_path.empty() ? nullptr : config.data_path.c_str());
      espeak_ng_ERROR_CONTEXT context = nullptr;
      espeak_ng_STATUS s = espeak_ng_Initialize(&context);
      espeak_ng_ClearErrorContext(&context);
      if (s == ENS_OK) s = espeak_ng_InitializeOutput(static_cast<espeak_ng_OUTPUT_MODE>(mode), 0, nullptr);
      if (s != ENS_OK) {
        throw std::runtime_error("espeak-ng: the library did not start: " + message(s) +
                                 (config.data_path.empty() ? std::string(" (system voice data)")
                                                           : " (voice data in '" + config.data_path + "')"));
      }
      g_started_mode = mode;
      g_data_path = config.data_path;
    } else if (g_started_mode != mode || g_data_path != config.data_path) {
      throw std::runtime_error(
          "espeak-ng: already started in this process with other output or data path; it cannot be restarted");
    }
    sample_rate_hz = espeak_ng_GetSampleRate();
    if (const espeak_ng_STATUS s = espeak_ng_SetVoiceByName(config.voice.c_str()); s != ENS_OK) {
      throw std::runtime_error("espeak-ng: unknown voice '" + config.voice + "': " + message(s) +
                               " (`espeak-ng --voices` lists the installed ones, e.g. en-us)");
    }
    espeak_ng_SetParameter(espeakRATE, config.rate_wpm, 0);
    espeak_ng_SetParameter(espeakVOLUME, config.volume, 0);
    espeak_ng_SetParameter(espeakPITCH, config.pitch, 0);
    espeak_SetSynthCallback(&Impl::on_samples);
  }

  static std::string message(espeak_ng_STATUS s) {
    char text[512] = {0};
    espeak_ng_GetStatusCodeMessage(s, text, sizeof text);
    return text;
  }

  // Says one utterance; returns its last event (emitted by run() once speaking() is false).
  SpeechEvent say_one(const Item& item) {
    samples.clear();
    const auto n = said++;
    emit(item.id, SpeechEvent::Kind::kStarted);
    const espeak_ng_STATUS r = espeak_ng_Synthesize(item.text.c_str(), item.text.size() + 1, 0, POS_CHARACTER,
                                                    0, espeakCHARS_UTF8 | espeakENDPAUSE, nullptr, nullptr);
    const auto event = [&](SpeechEvent::Kind kind, std::string detail = {}) {
      return SpeechEvent{Nanos{0}, item.id, kind, std::move(detail)};
    };
    if (abort) return event(SpeechEvent::Kind::kCancelled);
    if (r != ENS_OK) return event(SpeechEvent::Kind::kFailed, "espeak-ng: synthesis failed: " + message(r));
    if (config.output != Config::Output::kWav) return event(SpeechEvent::Kind::kFinished);
    const auto path = (std::filesystem::path(config.wav_dir) /
                       ("speech_" + std::to_string(n) + "_" + std::to_string(item.id) + ".wav"))
                          .string();
    try {
      write_wav(path, Wav{sample_rate_hz, samples});
      return event(SpeechEvent::Kind::kFinished, path);
    } catch (const std::exception& e) {
      return event(SpeechEvent::Kind::kFailed, e.what());
    }
  }

  void run(std::promise<void>& ready) {
    try {
      start_library();
    } catch (...) {
      ready.set_exception(std::current_exception());
      return;
    }
    ready.set_value();
    for (;;) {
      Item item;
      {
        std::unique_lock<std::mutex> lock(mutex);
        wake.wait(lock, [&] { return stop || !queue.empty(); });
        if (stop) break;
        item = std::move(queue.front());
        queue.pop_front();
        current_id = item.id;
        abort = false;  // under the lock: a cancel() from now on stops this one
        speaking = true;
      }
      const SpeechEvent last = say_one(item);
      {
        std::lock_guard<std::mutex> lock(mutex);
        current_id = 0;
        speaking = false;
      }
      if (listener) listener(last);
    }
  }
};

Synthesizer::Impl* Synthesizer::Impl::active = nullptr;

Synthesizer::Synthesizer(Config config, Listener listener) : impl_(std::make_unique<Impl>()) {
  if (config.output == Config::Output::kWav && !std::filesystem::is_directory(config.wav_dir))
    throw std::runtime_error("espeak-ng: WAV directory '" + config.wav_dir + "' does not exist");
  if (config.rate_wpm < 80 || config.rate_wpm > 450)
    throw std::runtime_error("espeak-ng: rate " + std::to_string(config.rate_wpm) + " wpm outside 80..450");
  if (g_in_use.exchange(true))
    throw std::runtime_error("espeak-ng: another Synthesizer is alive in this process (the library is global)");
  impl_->config = std::move(config);
  impl_->listener = std::move(listener);
  Impl::active = impl_.get();
  std::promise<void> ready;
  auto started = ready.get_future();
  impl_->worker = std::thread([this, &ready] { impl_->run(ready); });
  try {
    started.get();
  } catch (...) {
    impl_->worker.join();
    Impl::active = nullptr;
    g_in_use = false;
    throw;
  }
}

Synthesizer::~Synthesizer() {
  {
    std::lock_guard<std::mutex> lock(impl_->mutex);
    impl_->stop = true;
    impl_->queue.clear();
    impl_->abort = true;
  }
  impl_->wake.notify_all();
  impl_->worker.join();
  Impl::active = nullptr;
  g_in_use = false;
}

void Synthesizer::say(const std::string& text, std::uint32_t id) {
  {
    std::lock_guard<std::mutex> lock(impl_->mutex);
    impl_->queue.push_back({id, text});
    impl_->emit(id, SpeechEvent::Kind::kQueued);  // under the lock: before the worker's kStarted
  }
  impl_->wake.notify_one();
}

void Synthesizer::cancel(std::uint32_t id) {
  std::lock_guard<std::mutex> lock(impl_->mutex);
  if (impl_->current_id != 0 && (id == 0 || impl_->current_id == id)) impl_->abort = true;  // worker emits
  for (auto it = impl_->queue.begin(); it != impl_->queue.end();) {
    if (id == 0 || it->id == id) {
      impl_->emit(it->id, SpeechEvent::Kind::kCancelled);
      it = impl_->queue.erase(it);
    } else {
      ++it;
    }
  }
}

bool Synthesizer::speaking() const { return impl_->speaking; }
int Synthesizer::sample_rate_hz() const { return impl_->sample_rate_hz; }
const Config& Synthesizer::config() const { return impl_->config; }

}  // namespace lineup::hal::espeak
