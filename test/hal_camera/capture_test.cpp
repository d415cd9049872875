// Capture threads over frame sources (fakes here: there is no camera), the read-back check of
// camera settings, and the V4L2 source's refusal of a missing or unusable device.
#include <catch2/catch.hpp>

#include <atomic>
#include <condition_variable>
#include <filesystem>
#include <fstream>
#include <mutex>

#include "lineup/hal/camera/capture.hpp"
#include "lineup/hal/camera/pairing.hpp"
#include "support/eventually.hpp"

using namespace lineup::hal::camera;
using lineup::Nanos;
using lineup::test::eventually;
using namespace std::chrono_literals;

namespace {

// A camera that delivers a frame every `period`, or stalls (no frame) while `stalled` is set;
// its device rounds the gain to an integer and ignores exposure.
class FakeSource final : public FrameSource {
 public:
  FakeSource(std::string name, std::chrono::milliseconds period, std::shared_ptr<std::atomic<bool>> stalled)
      : name_(std::move(name)), period_(period), stalled_(std::move(stalled)) {}
  std::optional<lineup::hal::MonoFrame> grab(std::chrono::milliseconds timeout) override {
    if (*stalled_) {
      std::this_thread::sleep_for(timeout);  // as a V4L2 device that sends nothing
      return std::nullopt;
    }
    if (fail_after_ >= 0 && grabbed_ >= fail_after_) throw std::runtime_error("device unplugged");
    std::this_thread::sleep_for(period_);
    ++grabbed_;
    lineup::hal::MonoFrame f;
    f.width = 4;
    f.height = 2;
    f.step = 4;
    f.data.assign(8, static_cast<std::uint8_t>(grabbed_));
    return f;
  }
  std::vector<std::string> apply(const lineup::hal::CameraSettings& s) override {
    return mismatches(name_, {{"exposure", s.exposure_s * 1e4, 100.0, 1.0}, {"gain", s.gain_db, std::round(s.gain_db), 0.01}});
  }
  std::string name() const override { return name_; }
  int fail_after_ = -1;

 private:
  std::string name_;
  std::chrono::milliseconds period_;
  std::shared_ptr<std::atomic<bool>> stalled_;
  int grabbed_ = 0;
};

struct Collected {
  std::mutex m;
  std::vector<lineup::hal::MonoFrame> frames;
  std::vector<std::string> warnings;
  std::size_t count() {
    std::lock_guard<std::mutex> lock(m);
    return frames.size();
  }
};

Nanos steady_now() { return std::chrono::duration_cast<Nanos>(std::chrono::steady_clock::now().time_since_epoch()); }

}  // namespace

TEST_CASE("mismatches reports each setting the device did not take, with both values") {
  const auto m = mismatches("/dev/video0", {{"width_px", 640, 640, 0}, {"fps", 30, 15, 0.5}, {"gain", 6, NAN, 1}});
  REQUIRE(m.size() == 2);
  CHECK(m[0] == "/dev/video0: fps requested 30, device reports 15");
  CHECK_THAT(m[1], Catch::StartsWith("/dev/video0: gain requested 6, device reports nan"));
}

TEST_CASE("a capture thread stamps, numbers and hands over frames, and applies settings on its thread") {
  auto stalled = std::make_shared<std::atomic<bool>>(false);
  Collected c;
  CaptureThread t(std::make_unique<FakeSource>("cam", 5ms, stalled), steady_now,
                  [&](lineup::hal::MonoFrame&& f) {
                    std::lock_guard<std::mutex> lock(c.m);
                    c.frames.push_back(std::move(f));
                  },
                  [&](const std::string& w) {
                    std::lock_guard<std::mutex> lock(c.m);
                    c.warnings.push_back(w);
                  },
                  50ms);
  t.apply({0.01, 2.5});
  REQUIRE(eventually([&] { return c.count() >= 5; }));
  std::lock_guard<std::mutex> lock(c.m);
  for (std::size_t i = 1; i < c.frames.size(); ++i) {
    CHECK(c.frames[i].seq == c.frames[i - 1].seq + 1);
    CHECK(c.frames[i].capture_stamp > c.frames[i - 1].capture_stamp);
  }
  CHECK(c.frames.back().settings.gain_db == 2.5);
  // Exposure took (100 units = 10 ms); the gain was rounded to 3 by the device: one warning.
  REQUIRE(c.warnings.size() == 1);
  CHECK(c.warnings[0] == "cam: gain requested 2.5, device reports 3");
}

TEST_CASE("a stalled camera does not hold up the other one, and the pair resumes when it recovers") {
  auto left_stalled = std::make_shared<std::atomic<bool>>(false);
  auto right_stalled = std::make_shared<std::atomic<bool>>(true);
  StereoAssembler assembler(100ms);
  std::mutex m;
  std::size_t pairs = 0, right_frames = 0;
  auto sink = [&](bool left_side) {
    return [&, left_side](lineup::hal::MonoFrame&& f) {
      if (!left_side) {
        std::lock_guard<std::mutex> lock(m);
        ++right_frames;
      }
      const auto p = assembler.push(left_side, std::move(f));
      std::lock_guard<std::mutex> lock(m);
      pairs += p.size();
    };
  };
  auto left = std::make_unique<CaptureThread>(std::make_unique<FakeSource>("left", 10ms, left_stalled), steady_now,
                                              sink(true), nullptr, 20ms);
  auto right = std::make_unique<CaptureThread>(std::make_unique<FakeSource>("right", 10ms, right_stalled), steady_now,
                                               sink(false), nullptr, 20ms);
  // The right camera sends nothing; the left one keeps capturing at its rate.
  REQUIRE(eventually([&] { return left->stats().frames >= 20; }));
  CHECK(right->stats().frames == 0);
  CHECK(right->stats().timeouts > 0);
  {
    std::lock_guard<std::mutex> lock(m);
    CHECK(pairs == 0);
  }
  CHECK(assembler.stats().dropped_left > 0);  // the waiting queue is bounded
  *right_stalled = false;
  REQUIRE(eventually([&] {
    std::lock_guard<std::mutex> lock(m);
    return pairs >= 5;
  }));
  // Both destroyed promptly though one of them might be polling.
  left.reset();
  right.reset();
}

TEST_CASE("a capture thread reports a failed device and ends") {
  auto stalled = std::make_shared<std::atomic<bool>>(false);
  auto source = std::make_unique<FakeSource>("cam", 1ms, stalled);
  source->fail_after_ = 3;
  std::mutex m;
  std::vector<std::string> warnings;
  CaptureThread t(std::move(source), steady_now, nullptr,
                  [&](const std::string& w) {
                    std::lock_guard<std::mutex> lock(m);
                    warnings.push_back(w);
                  });
  REQUIRE(eventually([&] { return t.stats().failed; }));
  CHECK(t.stats().frames == 3);
  std::lock_guard<std::mutex> lock(m);
  REQUIRE(warnings.size() == 1);
  CHECK(warnings[0] == "cam: capture stopped: device unplugged");
}

TEST_CASE("opening a missing or unusable V4L2 device fails with a clear error") {
  std::vector<std::string> warnings;
  V4l2Config c;
  c.device = "/dev/video_lineup_missing_77";
  REQUIRE_THROWS_WITH(open_v4l2(c, warnings),
                      Catch::Contains("'/dev/video_lineup_missing_77' does not exist"));
  const auto file = std::filesystem::temp_directory_path() / ("lineup_not_a_camera_" + std::to_string(::getpid()));
  std::ofstream(file) << "not a camera";
  c.device = file.string();
  REQUIRE_THROWS_WITH(open_v4l2(c, warnings), Catch::Contains("cannot be opened by OpenCV's V4L2 backend"));
  std::filesystem::remove(file);
}
