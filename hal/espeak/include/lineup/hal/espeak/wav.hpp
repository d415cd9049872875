#pragma once
// 16-bit mono PCM WAV files: written by the espeak backend, read back by its tests.

#include <cstdint>
#include <string>
#include <vector>

namespace lineup::hal::espeak {

struct Wav {
  int sample_rate_hz = 0;
  std::vector<std::int16_t> samples;  // mono
  double duration_s() const {
    return sample_rate_hz > 0 ? static_cast<double>(samples.size()) / sample_rate_hz : 0.0;
  }
};

// Throws std::runtime_error naming the file when it cannot be written.
void write_wav(const std::string& path, const Wav& wav);
// Reads a 16-bit mono PCM WAV; throws std::runtime_error naming the file and the problem.
Wav read_wav(const std::string& path);
// Root mean square of the samples, in full-scale units (0..1).
double rms(const std::vector<std::int16_t>& samples);

}  // namespace lineup::hal::espeak
