#include "lineup/hal/espeak/wav.hpp"

#include <cmath>
#include <cstring>
#include <fstream>
#include <stdexcept>

namespace lineup::hal::espeak {

namespace {

void put16(std::ostream& o, std::uint16_t v) {
  const char b[2] = {static_cast<char>(v & 0xff), static_cast<char>(v >> 8)};
  o.write(b, 2);
}
void put32(std::ostream& o, std::uint32_t v) {
  put16(o, static_cast<std::uint16_t>(v & 0xffff));
  put16(o, static_cast<std::uint16_t>(v >> 16));
}
std::uint32_t get(const unsigned char* p, int bytes) {
  std::uint32_t v = 0;
  for (int i = bytes - 1; i >= 0; --i) v = (v << 8) | p[i];
  return v;
}

}  // namespace

void write_wav(const std::string& path, const Wav& wav) {
  std::ofstream o(path, std::ios::binary);
  if (!o) throw std::runtime_error(path + ": cannot be written");
  const auto data_bytes = static_cast<std::uint32_t>(wav.samples.size() * 2);
  o.write("RIFF", 4);
  put32(o, 36 + data_bytes);
  o.write("WAVEfmt ", 8);
  put32(o, 16);  // PCM format chunk
  put16(o, 1);   // PCM
  put16(o, 1);   // mono
  put32(o, static_cast<std::uint32_t>(wav.sample_rate_hz));
  put32(o, static_cast<std::uint32_t>(wav.sample_rate_hz) * 2);  // bytes per second
  put16(o, 2);                                                  // block align
  put16(o, 16);                                                 // bits per sample
  o.write("data", 4);
  put32(o, data_bytes);
  for (auto s : wav.samples) put16(o, static_cast<std::uint16_t>(s));
  if (!o) throw std::runtime_error(path + ": write failed");
}

Wav read_wav(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw std::runtime_error(path + ": cannot be opened");
  std::vector<unsigned char> b((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  auto fail = [&](const std::string& why) -> Wav { throw std::runtime_error(path + ": " + why); };
  if (b.size() < 12 || std::memcmp(b.data(), "RIFF", 4) != 0 || std::memcmp(b.data() + 8, "WAVE", 4) != 0)
    return fail("not a RIFF WAVE file");
  Wav w;
  bool have_fmt = false;
  for (std::size_t at = 12; at + 8 <= b.size();) {
    const std::uint32_t size = get(&b[at + 4], 4);
    const std::size_t body = at + 8;
    if (body + size > b.size()) return fail("chunk runs past the end of the file");
    if (std::memcmp(&b[at], "fmt ", 4) == 0) {
      if (size < 16) return fail("short fmt chunk");
      if (get(&b[body], 2) != 1 || get(&b[body + 2], 2) != 1 || get(&b[body + 14], 2) != 16)
        return fail("expected 16-bit mono PCM");
      w.sample_rate_hz = static_cast<int>(get(&b[body + 4], 4));
      have_fmt = true;
    } else if (std::memcmp(&b[at], "data", 4) == 0) {
      if (!have_fmt) return fail("data chunk before the fmt chunk");
      w.samples.resize(size / 2);
      for (std::size_t i = 0; i < w.samples.size(); ++i)
        w.samples[i] = static_cast<std::int16_t>(get(&b[body + 2 * i], 2));
      return w;
    }
    at = body + size + (size & 1);
  }
  return fail("no data chunk");
}

double rms(const std::vector<std::int16_t>& samples) {
  if (samples.empty()) return 0.0;
  double sum = 0.0;
  for (auto s : samples) sum += (s / 32768.0) * (s / 32768.0);
  return std::sqrt(sum / static_cast<double>(samples.size()));
}

}  // namespace lineup::hal::espeak
