// In-process host on the simulated clock with the simulator (cameras at 5 Hz, as fast as
// possible) and the stereo_camera driver (backend: sim): camera/stereo frames arrive with
// header stamps on the simulated camera ticks, a filled calibration, and images in which
// OpenCV StereoSGBM finds the depth of the person standing in front of the robot.
#include <catch2/catch.hpp>
#include <lineup/core/context.hpp>
#include <lineup/core/executor.hpp>
#include <lineup/core/header.hpp>
#include <lineup/core/host.hpp>
#include <lineup/core/participant.hpp>
#include <lineup/topics.hpp>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstring>
#include <mutex>
#include <optional>
#include <vector>

#include <opencv2/calib3d.hpp>
#include <opencv2/core.hpp>

#include "support/eventually.hpp"
#include "support/observer.hpp"

using lineup::test::eventually;
using namespace std::chrono_literals;

namespace {

constexpr int kDomain = 121;
constexpr std::uint64_t kCameraPeriodNs = 200'000'000;  // camera_rate_hz: 5

struct Observer : lineup::test::Observer {
  Observer() : lineup::test::Observer(kDomain) {}
};

// What the test keeps of a frame (copied out of the borrowed sample).
struct Received {
  std::uint64_t stamp_ns = 0;
  std::uint64_t seq = 0;
  lineup::msg::CameraCalibration left_cal, right_cal;
  std::uint32_t width = 0, height = 0, left_step = 0, right_step = 0;
  std::vector<std::uint8_t> left, right;
  std::string frame_id;
};

lineup::HostConfig camera_host(const std::string& real_time_factor = "0.0") {
  return lineup::parse_host_config(
      "host: {name: camera_sim_test, domain: " + std::to_string(kDomain) +
          ", clock: sim}\n"
          "components:\n"
          "  - {name: simulator, library: simulator,\n"
          "     parameters: {scenario: '" LINEUP_TEST_SCENARIO_DIR
          "/behind_line_of_3.yaml',\n"
          "                  real_time_factor: " +
          real_time_factor +
          ", camera_rate_hz: 5.0}}\n"
          "  - {name: stereo, library: stereo_camera, parameters: {backend: sim}}\n",
      "<test>");
}

}  // namespace

TEST_CASE(
    "simulated stereo frames on camera/stereo: simulated stamps, calibration, and depth by SGBM") {
  Observer obs;
  std::mutex m;
  std::vector<Received> frames;
  std::optional<lineup::msg::GroundTruth> truth;
  std::uint64_t clock_ns = 0;
  auto frame_sub =
      obs.context.subscribe(lineup::topics::kCameraStereo, [&](const lineup::msg::StereoFrame& f) {
        Received r;
        r.stamp_ns = f.header().stamp_ns();
        r.seq = f.header().seq();
        r.frame_id = std::string(lineup::frame_id(f.header()));
        r.left_cal = f.left_calibration();
        r.right_cal = f.right_calibration();
        r.width = f.left_width();
        r.height = f.left_height();
        r.left_step = f.left_step();
        r.right_step = f.right_step();
        const std::size_t n = static_cast<std::size_t>(r.left_step) * r.height;
        if (n <= f.left().size()) {
          r.left.assign(f.left().begin(), f.left().begin() + static_cast<std::ptrdiff_t>(n));
          r.right.assign(f.right().begin(), f.right().begin() + static_cast<std::ptrdiff_t>(n));
        }
        std::lock_guard<std::mutex> lock(m);
        frames.push_back(std::move(r));
      });
  auto truth_sub = obs.context.subscribe(lineup::topics::kSimGroundTruth,
                                         [&](const lineup::msg::GroundTruth& g) {
                                           std::lock_guard<std::mutex> lock(m);
                                           truth = g;
                                         });
  auto clock_sub = obs.context.subscribe(lineup::topics::kClock, [&](const lineup::msg::Clock& c) {
    std::lock_guard<std::mutex> lock(m);
    clock_ns = std::max<std::uint64_t>(clock_ns, c.now_ns());
  });

  lineup::Host host(camera_host());
  host.start();
  for (const auto& s : host.status()) REQUIRE(s.state == lineup::ComponentState::kActive);

  REQUIRE(eventually(
      [&] {
        std::lock_guard<std::mutex> lock(m);
        return frames.size() >= 8 && truth.has_value();
      },
      20s));
  host.stop();

  std::lock_guard<std::mutex> lock(m);
  // Stamps: on the camera ticks of simulated time, increasing, never ahead of the clock.
  for (std::size_t i = 0; i < frames.size(); ++i) {
    INFO("frame " << i << " stamp " << frames[i].stamp_ns);
    CHECK(frames[i].stamp_ns % kCameraPeriodNs == 0);
    CHECK(frames[i].stamp_ns <= clock_ns);
    if (i > 0) CHECK(frames[i].stamp_ns > frames[i - 1].stamp_ns);
    if (i > 0) CHECK(frames[i].seq > frames[i - 1].seq);  // the driver's own counter
  }
  CHECK(frames.back().stamp_ns >= 7 * kCameraPeriodNs);

  const Received& f = frames.back();
  CHECK(f.frame_id == "stereo_left");
  REQUIRE(f.width == 640);
  REQUIRE(f.height == 480);
  REQUIRE(f.left_step == 640);
  REQUIRE(f.right_step == 640);
  REQUIRE(f.left.size() == 640u * 480u);
  CHECK(f.left_cal.valid() == 1);
  CHECK(f.right_cal.valid() == 1);
  CHECK(f.left_cal.width() == 640);
  CHECK(f.left_cal.height() == 480);
  CHECK(f.left_cal.K()[0] == Approx(500.0));
  CHECK(f.left_cal.K()[4] == Approx(500.0));
  CHECK(f.left_cal.K()[2] == Approx(319.5));
  CHECK(f.left_cal.K()[5] == Approx(239.5));
  CHECK(f.left_cal.K()[8] == Approx(1.0));
  CHECK(f.left_cal.baseline_m() == Approx(0.12));
  CHECK(f.left_cal.P()[3] == Approx(0.0));
  CHECK(f.right_cal.P()[3] == Approx(-500.0 * 0.12));
  CHECK(f.left.size() == f.right.size());
  CHECK(f.left != f.right);

  // The nearest person ahead of the robot (ground truth, evaluation only).
  REQUIRE(truth.has_value());
  const auto& rp = truth->robot_pose();
  const double c = std::cos(rp.theta_rad()), s = std::sin(rp.theta_rad());
  double best_fwd = 1e9, best_lat = 0.0, best_half_depth = 0.0;
  for (const auto& p : truth->people()) {
    const double dx = p.pose().x_m() - rp.x_m(), dy = p.pose().y_m() - rp.y_m();
    const double fwd = c * dx + s * dy, lat = -s * dx + c * dy;
    if (fwd > 0.5 && std::abs(lat) < 0.3 * fwd && fwd < best_fwd) {
      best_fwd = fwd;
      best_lat = lat;
      best_half_depth = p.chest_b_m();
    }
  }
  REQUIRE(best_fwd < 10.0);
  INFO("nearest person " << best_fwd << " m ahead, " << best_lat << " m to the left");

  // Left optical centre: on the tilt axis (1.20 m up), baseline / 2 to the robot's left; the
  // head looks straight ahead. Project the chest centre at 1.10 m height.
  const double fx = f.left_cal.K()[0], cx = f.left_cal.K()[2], cy = f.left_cal.K()[5];
  const double baseline_m = f.left_cal.baseline_m();
  const double z_expect_m = best_fwd - best_half_depth;  // the chest surface facing the robot
  const double x_cam = -(best_lat - baseline_m / 2.0);
  const int u0 = static_cast<int>(std::lround(cx + fx * x_cam / best_fwd));
  const int v0 = static_cast<int>(std::lround(cy + fx * (1.20 - 1.10) / best_fwd));
  REQUIRE(u0 > 80);
  REQUIRE(u0 < 630);

  const cv::Mat left(480, 640, CV_8UC1, const_cast<std::uint8_t*>(f.left.data()));
  const cv::Mat right(480, 640, CV_8UC1, const_cast<std::uint8_t*>(f.right.data()));
  constexpr int kBlock = 7;
  auto sgbm = cv::StereoSGBM::create(0, 64, kBlock, 8 * kBlock * kBlock, 32 * kBlock * kBlock, 1,
                                     63, 10, 100, 2, cv::StereoSGBM::MODE_SGBM);
  cv::Mat disp16;
  sgbm->compute(left, right, disp16);
  std::vector<double> d_px;
  int window = 0;
  for (int v = v0 - 6; v <= v0 + 6; ++v) {
    for (int u = u0 - 6; u <= u0 + 6; ++u) {
      ++window;
      const short d = disp16.at<short>(v, u);
      if (d > 0) d_px.push_back(d / 16.0);
    }
  }
  INFO("window at (" << u0 << ", " << v0 << "): " << d_px.size() << " of " << window << " valid");
  REQUIRE(d_px.size() >= static_cast<std::size_t>(window) / 2);
  std::nth_element(d_px.begin(), d_px.begin() + static_cast<std::ptrdiff_t>(d_px.size() / 2),
                   d_px.end());
  const double z_stereo_m = fx * baseline_m / d_px[d_px.size() / 2];
  INFO("SGBM depth " << z_stereo_m << " m, expected " << z_expect_m << " m");
  CHECK(std::abs(z_stereo_m - z_expect_m) / z_expect_m < 0.04);
}

TEST_CASE("in scaled real time the pairs keep to the camera ticks") {
  Observer obs;
  std::mutex m;
  std::vector<std::uint64_t> stamps;
  std::uint64_t clock_ns = 0;
  auto frame_sub =
      obs.context.subscribe(lineup::topics::kCameraStereo, [&](const lineup::msg::StereoFrame& f) {
        std::lock_guard<std::mutex> lock(m);
        stamps.push_back(f.header().stamp_ns());
      });
  auto clock_sub = obs.context.subscribe(lineup::topics::kClock, [&](const lineup::msg::Clock& c) {
    std::lock_guard<std::mutex> lock(m);
    clock_ns = std::max<std::uint64_t>(clock_ns, c.now_ns());
  });
  lineup::Host host(camera_host("2.0"));
  const auto t0 = std::chrono::steady_clock::now();
  host.start();
  REQUIRE(eventually(
      [&] {
        std::lock_guard<std::mutex> lock(m);
        return stamps.size() >= 5;
      },
      10s));
  const double wall_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  host.stop();
  std::lock_guard<std::mutex> lock(m);
  for (std::size_t i = 0; i < stamps.size(); ++i) {
    INFO("frame " << i << " stamp " << stamps[i]);
    CHECK(stamps[i] % kCameraPeriodNs == 0);
    if (i > 0) CHECK(stamps[i] > stamps[i - 1]);
  }
  // The clock kept running past the frames (how fast it runs against the wall clock is a
  // benchmark figure, test/bench/sim, not a test: this machine is shared).
  INFO("simulated " << clock_ns * 1e-9 << " s in " << wall_s << " s wall");
  REQUIRE_FALSE(stamps.empty());
  CHECK(clock_ns >= stamps.back());
}
