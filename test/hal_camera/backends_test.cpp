// The camera backends through the registry, on a Context of their own: replay of a mono
// sequence and of raw stereo pairs (rectified with the calibration file), the calibration
// file's round trip and refusals, rectification, and the v4l2 backends' refusal of a missing
// device. There is no camera here: nothing opens a real device.
#include <catch2/catch.hpp>
#include <lineup/hal/registry.hpp>

#include <opencv2/imgcodecs.hpp>

#include <filesystem>
#include <fstream>
#include <mutex>

#include "lineup/hal/camera/calibration_file.hpp"
#include "lineup/hal/camera/replay.hpp"
#include "support/device_context.hpp"
#include "support/eventually.hpp"
#include "support/temp_dir.hpp"
#include "mono_frames.hpp"

namespace fs = std::filesystem;
namespace hal = lineup::hal;
using namespace lineup::hal::camera;
using lineup::test::eventually;
using lineup::test::frame_of;
using lineup::test::TempDir;
using namespace std::chrono_literals;

namespace {

constexpr int kDomain = 232;

struct DeviceContext : lineup::test::DeviceContext {
  explicit DeviceContext(const std::string& params_yaml) : lineup::test::DeviceContext(kDomain, "cam", params_yaml) {}
};

cv::Mat pattern(int w, int h, int seed) {
  cv::Mat m(h, w, CV_8UC1);
  for (int r = 0; r < h; ++r)
    for (int c = 0; c < w; ++c) m.at<std::uint8_t>(r, c) = static_cast<std::uint8_t>((r * 7 + c * 3 + seed * 50) & 0xff);
  return m;
}

// An ideal rectified pair: no distortion, no rotation; the rectified principal point shifted by
// `shift_px` in x from the raw one (so rectification moves the image by that much).
StereoCalibrationFile ideal(int w, int h, double baseline_m, double shift_px = 0.0) {
  StereoCalibrationFile c;
  c.image_width = w;
  c.image_height = h;
  const double f = 100.0, cx = 20.0, cy = 15.0;
  c.K1 = c.K2 = {f, 0, cx, 0, f, cy, 0, 0, 1};
  c.D1 = c.D2 = {0, 0, 0, 0, 0};
  c.R = c.R1 = c.R2 = {1, 0, 0, 0, 1, 0, 0, 0, 1};
  c.T = {-baseline_m, 0, 0};
  c.P1 = {f, 0, cx + shift_px, 0, 0, f, cy, 0, 0, 0, 1, 0};
  c.P2 = {f, 0, cx + shift_px, -f * baseline_m, 0, f, cy, 0, 0, 0, 1, 0};
  c.rms_px = 0.1;
  return c;
}

}  // namespace

TEST_CASE("the calibration file round-trips and rectification moves the image as P1 says") {
  TempDir dir("calib");
  const auto path = (dir.path() / "stereo.yaml").string();
  save_calibration_file(path, ideal(40, 30, 0.12, 5.0));
  const auto c = load_calibration_file(path);
  CHECK(c.image_width == 40);
  CHECK(c.P2[3] == Approx(-12.0));
  const auto k = rectified(c);
  CHECK(k.fx_px == 100.0);
  CHECK(k.cx_px == 25.0);
  CHECK(k.baseline_m == Approx(0.12));
  CHECK(k.valid);

  const Rectifier r(c);
  const cv::Mat raw = pattern(40, 30, 1);
  auto f = frame_of(raw);
  r.rectify(true, f);
  // Rectified pixel (x + 5, y) shows raw pixel (x, y).
  for (int y = 0; y < 30; ++y)
    for (int x = 0; x < 35; ++x) REQUIRE(f.data[static_cast<std::size_t>(y * 40 + x + 5)] == raw.at<std::uint8_t>(y, x));
  auto wrong = frame_of(pattern(20, 30, 1));
  CHECK_THROWS_WITH(r.rectify(false, wrong), Catch::Contains("not the calibration's 40x30"));
}

TEST_CASE("a bad calibration file is refused naming the file and the key") {
  TempDir dir("badcalib");
  const auto path = (dir.path() / "bad.yaml").string();
  CHECK_THROWS_WITH(load_calibration_file(path), Catch::Contains(path + ": no such file"));
  auto c = ideal(40, 30, 0.1);
  c.P2[3] = 10.0;  // right camera on the left
  save_calibration_file(path, c);
  CHECK_THROWS_WITH(load_calibration_file(path), Catch::Contains(path + ": key 'P2'"));
  c = ideal(40, 30, 0.1);
  c.K1 = {1, 2, 3};
  save_calibration_file(path, c);
  CHECK_THROWS_WITH(load_calibration_file(path), Catch::Contains("key 'K1': expected a 3x3 matrix"));
  std::ofstream(path) << "%YAML:1.0\nimage_width: 40\n";
  CHECK_THROWS_WITH(load_calibration_file(path), Catch::Contains("key 'image_height': missing"));
}

TEST_CASE("a replay index is checked line by line") {
  TempDir dir("index");
  cv::imwrite((dir.path() / "a.png").string(), pattern(8, 6, 0));
  auto index = [&](const std::string& text) {
    std::ofstream(dir.path() / "index.csv") << text;
    return dir.path().string();  // a directory means its index.csv
  };
  const auto ok = load_replay_index(index("stamp_ns,image\n# comment\n100,a.png\n200,a.png  # again\n"), 1);
  REQUIRE(ok.size() == 2);
  CHECK(ok[1].stamp == lineup::Nanos(200));
  CHECK(ok[0].files[0] == (dir.path() / "a.png").string());
  const auto csv = (dir.path() / "index.csv").string();
  CHECK_THROWS_WITH(load_replay_index(index("100,a.png\n100,a.png\n"), 1), Catch::Contains(csv + ":2: stamp_ns does not increase"));
  CHECK_THROWS_WITH(load_replay_index(index("100,b.png\n"), 1), Catch::Contains(":1: image '") && Catch::Contains("b.png' does not exist"));
  CHECK_THROWS_WITH(load_replay_index(index("100,a.png\n"), 2), Catch::Contains(":1: expected 3 columns (stamp_ns,left,right), found 2"));
  CHECK_THROWS_WITH(load_replay_index(index("t,image\nx1,a.png\n"), 1), Catch::Contains(":2: stamp_ns 'x1' is not an integer"));
  CHECK_THROWS_WITH(load_replay_index(index("# nothing\n"), 1), Catch::Contains(csv + ": no frames"));
}

TEST_CASE("the replay Camera plays a sequence in order with its recorded spacing") {
  TempDir dir("mono");
  std::ofstream idx(dir.path() / "index.csv");
  idx << "stamp_ns,image\n";
  for (int i = 0; i < 5; ++i) {
    const auto name = "f" + std::to_string(i) + ".png";
    cv::imwrite((dir.path() / name).string(), pattern(16, 12, i));
    idx << 1000000000 + i * 100000000LL << "," << name << "\n";  // 100 ms apart
  }
  idx.close();
  DeviceContext dc("{backend: replay, replay_path: '" + dir.path().string() + "', replay_speed: 4.0}");
  auto cam = hal::open<hal::Camera>(dc.context);
  std::mutex m;
  std::vector<hal::MonoFrame> got;
  cam->on_frame([&](const hal::MonoFrame& f) {
    std::lock_guard<std::mutex> lock(m);
    got.push_back(f);
  });
  cam->apply({0.02, 3.0});
  REQUIRE(eventually([&] {
    std::lock_guard<std::mutex> lock(m);
    return got.size() >= 4;  // the first may have come before the listener
  }, 5000ms));
  REQUIRE(eventually([&] { return cam->latest() && cam->latest()->seq == 4; }, 5000ms));
  std::lock_guard<std::mutex> lock(m);
  for (std::size_t i = 1; i < got.size(); ++i) {
    CHECK(got[i].seq == got[i - 1].seq + 1);
    CHECK(got[i].capture_stamp - got[i - 1].capture_stamp == 25ms);  // 100 ms at speed 4
    const cv::Mat expect = pattern(16, 12, static_cast<int>(got[i].seq));
    CHECK(std::equal(got[i].data.begin(), got[i].data.end(), expect.data));
  }
  CHECK(got.back().width == 16);
  CHECK(got.back().settings.gain_db == 3.0);
}

TEST_CASE("the replay StereoCamera plays raw pairs rectified with the calibration file") {
  TempDir dir("stereo");
  save_calibration_file((dir.path() / "stereo.yaml").string(), ideal(40, 30, 0.1));
  std::ofstream idx(dir.path() / "index.csv");
  for (int i = 0; i < 3; ++i) {
    cv::imwrite((dir.path() / ("l" + std::to_string(i) + ".png")).string(), pattern(40, 30, i));
    cv::imwrite((dir.path() / ("r" + std::to_string(i) + ".png")).string(), pattern(40, 30, i + 3));
    idx << (i + 1) * 50000000LL << ",l" << i << ".png,r" << i << ".png\n";
  }
  idx.close();
  DeviceContext dc("{backend: replay, replay_path: '" + (dir.path() / "index.csv").string() + "', calibration_file: '" +
                   (dir.path() / "stereo.yaml").string() + "', replay_speed: 2.0}");
  auto cam = hal::open<hal::StereoCamera>(dc.context);
  CHECK(cam->calibration().baseline_m == Approx(0.1));
  std::mutex m;
  std::vector<std::pair<std::uint64_t, bool>> got;  // seq, images as recorded
  cam->on_pair([&](const hal::StereoPairView& p) {
    const auto l = pattern(40, 30, static_cast<int>(p.seq)), r = pattern(40, 30, static_cast<int>(p.seq) + 3);
    const bool same = p.width == 40 && p.step == 40 && std::equal(p.left, p.left + 1200, l.data) &&
                      std::equal(p.right, p.right + 1200, r.data) && p.calibration.fx_px == 100.0;
    std::lock_guard<std::mutex> lock(m);
    got.emplace_back(p.seq, same);
  });
  REQUIRE(eventually([&] { return cam->pairs_received() == 3; }, 5000ms));
  std::lock_guard<std::mutex> lock(m);
  REQUIRE(!got.empty());
  for (const auto& [seq, same] : got) {
    INFO("pair " << seq);
    CHECK(same);  // the ideal calibration's rectification is the identity
  }
}

TEST_CASE("the v4l2 backends refuse a missing device, naming the key and the device") {
  {
    DeviceContext dc("{backend: v4l2, v4l2_device: /dev/video_lineup_missing_9}");
    REQUIRE_THROWS_AS(hal::open<hal::Camera>(dc.context), lineup::ConfigError);
  }
  {
    DeviceContext dc("{backend: v4l2, v4l2_device: /dev/video_lineup_missing_9}");
    REQUIRE_THROWS_WITH(hal::open<hal::Camera>(dc.context),
                        Catch::Contains("v4l2_device") && Catch::Contains("'/dev/video_lineup_missing_9' does not exist"));
  }
  TempDir dir("v4l2");
  const auto calib = (dir.path() / "stereo.yaml").string();
  save_calibration_file(calib, ideal(640, 480, 0.1));
  DeviceContext dc("{backend: v4l2, v4l2_left_device: /dev/video_lineup_missing_1, v4l2_right_device: "
                   "/dev/video_lineup_missing_2, calibration_file: '" + calib + "'}");
  REQUIRE_THROWS_WITH(hal::open<hal::StereoCamera>(dc.context),
                      Catch::Contains("v4l2_left_device") && Catch::Contains("missing_1' does not exist"));
  DeviceContext wrong("{backend: v4l2, v4l2_left_device: /dev/a, v4l2_right_device: /dev/b, v4l2_width: 320, "
                      "v4l2_height: 240, calibration_file: '" + calib + "'}");
  REQUIRE_THROWS_WITH(hal::open<hal::StereoCamera>(wrong.context), Catch::Contains("is for 640x480 images"));
}
