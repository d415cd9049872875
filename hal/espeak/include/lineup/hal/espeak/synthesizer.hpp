#pragma once
// espeak::Synthesizer: text to speech with libespeak-ng, owned by one worker thread. libespeak-ng
// keeps its state in globals and is not thread-safe (devices.md section 6.3), so only the worker
// calls into it, and only one Synthesizer may exist in a process at a time. Other threads queue
// utterances; the worker says them one after the other, to the audio device or to one WAV file
// per utterance. No DDS, no OpenCV: the `espeak` Speech backend (backend.cpp) adapts it.
//
// Events (kQueued, kStarted, kFinished, kCancelled, kFailed; `stamp` left 0) go to the listener
// given at construction: kQueued from the thread that calls say(), the others from the worker.
// The listener must not block and must not call back into the Synthesizer.

#include <cstdint>
#include <functional>
#include <memory>
#include <string>

#include "lineup/hal/speech.hpp"

namespace lineup::hal::espeak {

struct Config {
  enum class Output { kAudio, kWav };
  std::string voice = "en-us";  // espeak-ng voice name (`espeak-ng --voices`)
  int rate_wpm = 160;           // 80..450 words per minute
  int volume = 100;             // 0..200, 100 normal
  int pitch = 50;               // 0..100
  Output output = Output::kAudio;
  std::string wav_dir;    // Output::kWav: utterance <n> with request id <id> -> <wav_dir>/speech_<n>_<id>.wav
  std::string data_path;  // directory holding espeak-ng-data; empty: the system's
};

class Synthesizer {
 public:
  using Listener = std::function<void(const SpeechEvent&)>;

  // Starts the worker and initialises the library on it with `config`. Throws std::runtime_error
  // with the reason when the library cannot start, the voice is unknown (the message names it),
  // the WAV directory is missing, or another Synthesizer is alive in this process.
  Synthesizer(Config config, Listener listener);
  ~Synthesizer();  // drops the queue (no events), stops the utterance being said, joins the worker
  Synthesizer(const Synthesizer&) = delete;
  Synthesizer& operator=(const Synthesizer&) = delete;

  void say(const std::string& text, std::uint32_t id);
  // Cancels request `id` (0: all): queued ones at once, the one being said at the next audio
  // block (a few tens of ms). Emits kCancelled for each.
  void cancel(std::uint32_t id);
  bool speaking() const;
  int sample_rate_hz() const;  // of the voice data (22050 for espeak-ng's voices)
  const Config& config() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace lineup::hal::espeak
