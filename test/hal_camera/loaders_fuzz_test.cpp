// Seeded random mutations of a good replay index, a good calibration file and a good WAV file:
// each loader either accepts the input or throws std::runtime_error naming the file; no crash,
// no hang. The seed is fixed so a failure repeats.
#include <catch2/catch.hpp>

#include <opencv2/imgcodecs.hpp>

#include <filesystem>
#include <fstream>
#include <iterator>
#include <random>
#include <sstream>

#include "lineup/hal/camera/calibration_file.hpp"
#include "lineup/hal/camera/replay.hpp"
#include "lineup/hal/espeak/wav.hpp"
#include "support/temp_dir.hpp"

namespace fs = std::filesystem;
using namespace lineup::hal::camera;

namespace {

std::mt19937 rng(20261214);
int uniform(int lo, int hi) { return std::uniform_int_distribution<int>(lo, hi)(rng); }

// 1..4 random edits: replace, insert or delete a byte (from `alphabet`), or cut the text.
std::string mutate(std::string s, const std::string& alphabet) {
  const int edits = uniform(1, 4);
  for (int e = 0; e < edits; ++e) {
    const auto at = static_cast<std::size_t>(uniform(0, static_cast<int>(s.size())));
    const char c = alphabet[static_cast<std::size_t>(uniform(0, static_cast<int>(alphabet.size()) - 1))];
    switch (uniform(0, 3)) {
      case 0: if (at < s.size()) s[at] = c; break;
      case 1: s.insert(s.begin() + static_cast<std::ptrdiff_t>(at), c); break;
      case 2: if (at < s.size()) s.erase(at, 1); break;
      default: s.resize(at); break;
    }
  }
  return s;
}

void write(const fs::path& p, const std::string& text) { std::ofstream(p, std::ios::binary) << text; }
std::string read(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
}

// Runs `load` on `path`: accepted, or refused with a message that names the file.
template <class F>
int accepted_or_named(const fs::path& path, F&& load) {
  try {
    load();
    return 1;
  } catch (const std::runtime_error& e) {
    INFO(e.what());
    REQUIRE(std::string(e.what()).find(path.filename().string()) != std::string::npos);
    return 0;
  }
}

}  // namespace

TEST_CASE("fuzz: replay indexes are loaded or refused naming the file") {
  lineup::test::TempDir dir("loader_fuzz");
  cv::imwrite((dir.path() / "a.png").string(), cv::Mat(4, 4, CV_8UC1, cv::Scalar(1)));
  cv::imwrite((dir.path() / "b.png").string(), cv::Mat(4, 4, CV_8UC1, cv::Scalar(2)));
  const std::string good = "stamp_ns,left,right\n# recorded\n100,a.png,b.png\n200,b.png,a.png\n300,a.png,a.png\n";
  const auto index = dir.path() / "index.csv";
  int ok = 0;
  for (int i = 0; i < 800; ++i) {
    write(index, mutate(good, "0123456789,#\n\r ab.png-x\t"));
    ok += accepted_or_named(index, [&] { load_replay_index(index.string(), 2); });
  }
  CHECK(ok > 0);      // some mutations are harmless (e.g. in the comment)
  CHECK(ok < 800);    // most are not
}

TEST_CASE("fuzz: calibration files are loaded or refused naming the file") {
  lineup::test::TempDir dir("loader_fuzz");
  StereoCalibrationFile c;
  c.image_width = 64;
  c.image_height = 48;
  c.K1 = c.K2 = {80, 0, 32, 0, 80, 24, 0, 0, 1};
  c.D1 = c.D2 = {0.01, -0.02, 0, 0, 0};
  c.R = c.R1 = c.R2 = {1, 0, 0, 0, 1, 0, 0, 0, 1};
  c.T = {-0.15, 0, 0};
  c.P1 = {80, 0, 32, 0, 0, 80, 24, 0, 0, 0, 1, 0};
  c.P2 = {80, 0, 32, -12, 0, 80, 24, 0, 0, 0, 1, 0};
  const auto path = dir.path() / "calib.yaml";
  save_calibration_file(path.string(), c);
  const std::string good = read(path);
  int ok = 0;
  for (int i = 0; i < 600; ++i) {
    write(path, mutate(good, "0123456789.-e:[]{},\n !%YAMLdtrows"));
    ok += accepted_or_named(path, [&] {
      const auto loaded = load_calibration_file(path.string());
      const Rectifier r(loaded);  // an accepted file must also build the maps
      (void)r;
    });
  }
  CHECK(ok > 0);
  CHECK(ok < 600);
}

TEST_CASE("fuzz: WAV files are read or refused naming the file") {
  lineup::test::TempDir dir("loader_fuzz");
  const auto path = dir.path() / "speech.wav";
  lineup::hal::espeak::Wav w;
  w.sample_rate_hz = 22050;
  for (int i = 0; i < 200; ++i) w.samples.push_back(static_cast<std::int16_t>(i * 97));
  lineup::hal::espeak::write_wav(path.string(), w);
  const std::string good = read(path);
  std::string alphabet;
  for (int b = 0; b < 256; ++b) alphabet.push_back(static_cast<char>(b));
  int ok = 0;
  for (int i = 0; i < 800; ++i) {
    std::string bytes = good;
    // Mostly the 44-byte header: that is where the parser decides.
    for (int e = uniform(1, 3); e > 0; --e) bytes[static_cast<std::size_t>(uniform(0, 47))] = alphabet[static_cast<std::size_t>(uniform(0, 255))];
    if (i % 10 == 0) bytes = mutate(bytes, alphabet);
    write(path, bytes);
    ok += accepted_or_named(path, [&] { lineup::hal::espeak::read_wav(path.string()); });
  }
  CHECK(ok > 0);
  CHECK(ok < 800);
}
