// cup_camera and stereo_camera with `backend: replay` in one in-process host: recorded frames
// come out on cup/image and camera/stereo with advancing stamps, their recorded content, and
// (stereo) the calibration file's rectified model.
#include <catch2/catch.hpp>
#include <lineup/core/host.hpp>
#include <lineup/topics.hpp>

#include <opencv2/imgcodecs.hpp>

#include <filesystem>
#include <fstream>
#include <mutex>
#include <set>

#include "lineup/hal/camera/calibration_file.hpp"
#include "support/eventually.hpp"
#include "support/observer.hpp"
#include "support/temp_dir.hpp"

namespace fs = std::filesystem;
using lineup::test::eventually;
using namespace std::chrono_literals;

namespace {

constexpr int kDomain = 205;

lineup::hal::camera::StereoCalibrationFile identity_calibration(int w, int h) {
  lineup::hal::camera::StereoCalibrationFile c;
  c.image_width = w;
  c.image_height = h;
  c.K1 = c.K2 = {80, 0, 32, 0, 80, 24, 0, 0, 1};
  c.D1 = c.D2 = {0, 0, 0, 0, 0};
  c.R = c.R1 = c.R2 = {1, 0, 0, 0, 1, 0, 0, 0, 1};
  c.T = {-0.15, 0, 0};
  c.P1 = {80, 0, 32, 0, 0, 80, 24, 0, 0, 0, 1, 0};
  c.P2 = {80, 0, 32, -80 * 0.15, 0, 80, 24, 0, 0, 0, 1, 0};
  return c;
}

}  // namespace

TEST_CASE("cup_camera and stereo_camera publish replayed sequences") {
  const lineup::test::TempDir tmp("camera_components");
  const auto& dir = tmp.path();
  std::ofstream mono(dir / "cup.csv"), stereo(dir / "stereo.csv");
  for (int i = 0; i < 4; ++i) {
    const auto n = std::to_string(i);
    cv::imwrite((dir / ("cup" + n + ".png")).string(), cv::Mat(120, 160, CV_8UC1, cv::Scalar(10 * i + 5)));
    cv::imwrite((dir / ("l" + n + ".png")).string(), cv::Mat(48, 64, CV_8UC1, cv::Scalar(10 * i)));
    cv::imwrite((dir / ("r" + n + ".png")).string(), cv::Mat(48, 64, CV_8UC1, cv::Scalar(10 * i + 100)));
    mono << 1000000000LL + i * 100000000LL << ",cup" << n << ".png\n";
    stereo << 1000000000LL + i * 100000000LL << ",l" << n << ".png,r" << n << ".png\n";
  }
  mono.close();
  stereo.close();
  lineup::hal::camera::save_calibration_file((dir / "calib.yaml").string(), identity_calibration(64, 48));

  lineup::test::Observer obs(kDomain);
  std::mutex m;
  std::vector<lineup::msg::MonoImage> cup;
  std::vector<std::tuple<std::uint64_t, std::uint8_t, std::uint8_t, double, std::uint32_t>> pairs;
  auto s1 = obs.context.subscribe(lineup::topics::kCupImage, [&](const lineup::msg::MonoImage& im) {
    std::lock_guard<std::mutex> lock(m);
    cup.push_back(im);
  });
  auto s2 = obs.context.subscribe(lineup::topics::kCameraStereo, [&](const lineup::msg::StereoFrame& f) {
    std::lock_guard<std::mutex> lock(m);
    pairs.emplace_back(f.header().stamp_ns(), f.left()[0], f.right()[0], f.left_calibration().baseline_m(),
                       f.left_width());
  });
  lineup::Host host(lineup::parse_host_config(
      "host: {name: camera_replay, domain: " + std::to_string(kDomain) + "}\n"
      "components:\n"
      "  - {name: cup, library: cup_camera, parameters: {backend: replay, replay_loop: true, replay_speed: 4.0,\n"
      "     replay_path: '" + (dir / "cup.csv").string() + "'}}\n"
      "  - {name: stereo, library: stereo_camera, parameters: {backend: replay, replay_loop: true, replay_speed: 4.0,\n"
      "     replay_path: '" + (dir / "stereo.csv").string() + "', calibration_file: '" + (dir / "calib.yaml").string() +
          "'}}\n",
      "<test>"));
  host.start();
  for (const auto& s : host.status()) REQUIRE(s.state == lineup::ComponentState::kActive);
  REQUIRE(eventually([&] {
    std::lock_guard<std::mutex> lock(m);
    return cup.size() >= 6 && pairs.size() >= 6;
  }, 10000ms));
  host.stop();
  std::lock_guard<std::mutex> lock(m);
  std::set<int> values;
  for (std::size_t i = 0; i < cup.size(); ++i) {
    CHECK(cup[i].width() == 160);
    CHECK(cup[i].height() == 120);
    values.insert(cup[i].data()[0]);
    if (i > 0) CHECK(cup[i].header().stamp_ns() > cup[i - 1].header().stamp_ns());
  }
  for (int v : values) CHECK((v - 5) % 10 == 0);
  for (std::size_t i = 0; i < pairs.size(); ++i) {
    const auto& [stamp, l, r, baseline, width] = pairs[i];
    CHECK(r == l + 100);  // left and right of the same recorded pair
    CHECK(baseline == Approx(0.15));
    CHECK(width == 64);
    if (i > 0) CHECK(stamp > std::get<0>(pairs[i - 1]));  // looping keeps the stamps advancing
  }
}
