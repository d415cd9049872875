// The localizer component in the simulator: one in-process host with the simulator, the base
// driver (backend sim) and the localizer, on the simulated clock. A test-side driver follows a
// route from the lab through the corridor into the foyer on the TRUE pose (sim/ground_truth,
// for tests only) by sending base/cmd_vel; the localizer starts 0.5 m and 20 degrees off the
// true start. The observer compares nav/pose with sim/ground_truth at equal stamps.
#include <catch2/catch.hpp>
#include <lineup/core/host.hpp>
#include <lineup/topics.hpp>

#include <chrono>
#include <cmath>
#include <map>
#include <mutex>
#include <numbers>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include "support/eventually.hpp"
#include "support/observer.hpp"
#include "waypoint_driver.hpp"

using lineup::test::eventually;
using namespace std::chrono_literals;
namespace geom = lineup::geom;

namespace {

constexpr int kDomain = 160;
constexpr double kDeg = std::numbers::pi / 180.0;

lineup::HostConfig host_config(const std::string& localizer_params) {
  return lineup::parse_host_config(
      "host: {name: localizer_sim_test, domain: " + std::to_string(kDomain) +
          ", clock: sim}\n"
          "components:\n"
          "  - {name: simulator, library: simulator,\n"
          "     parameters: {scenario: '" LINEUP_TEST_SCENARIO_DIR "/lab_start.yaml', real_time_factor: 8.0,\n"
          "                  camera_rate_hz: 0}}\n"
          "  - {name: base, library: base_driver, parameters: {backend: sim}}\n"
          "  - {name: localizer, library: localizer, parameters: {" + localizer_params + "}}\n",
      "<test>");
}

struct Errors {
  double t_s, pos_m, head_rad;
  bool localized;
};

}  // namespace

TEST_CASE("in the simulator, nav/pose converges from a start 0.5 m and 20 degrees off and tracks the drive") {
  lineup::test::Observer obs(kDomain);
  std::mutex m;
  std::map<std::uint64_t, geom::Pose2> truth;  // by stamp
  geom::Pose2 latest_truth;
  bool have_truth = false;
  std::vector<Errors> errors;
  std::vector<std::uint64_t> pose_stamps;
  std::optional<lineup::msg::PoseEstimate> first_pose;
  int corrections = 0;
  auto gt_sub = obs.context.subscribe(lineup::topics::kSimGroundTruth, [&](const lineup::msg::GroundTruth& g) {
    std::lock_guard<std::mutex> lock(m);
    latest_truth = {g.robot_pose().x_m(), g.robot_pose().y_m(), g.robot_pose().theta_rad()};
    truth[g.header().stamp_ns()] = latest_truth;
    have_truth = true;
  });
  // Poses are matched with the truth of the same stamp after the run: a pose may arrive before
  // the truth sample of its simulator step does (more often the quieter the machine).
  std::vector<lineup::msg::PoseEstimate> poses;
  auto pose_sub = obs.context.subscribe(lineup::topics::kNavPose, [&](const lineup::msg::PoseEstimate& e) {
    std::lock_guard<std::mutex> lock(m);
    pose_stamps.push_back(e.header().stamp_ns());
    if (!first_pose) first_pose = e;
    poses.push_back(e);
  });
  std::optional<std::uint64_t> first_correction_ns;
  auto corr_sub = obs.context.subscribe(lineup::topics::kNavMapOdom, [&](const lineup::msg::PoseEstimate& e) {
    std::lock_guard<std::mutex> lock(m);
    ++corrections;
    if (!first_correction_ns || e.header().stamp_ns() < *first_correction_ns) first_correction_ns = e.header().stamp_ns();
  });
  auto cmd = obs.context.publisher(lineup::topics::kBaseCmdVel);

  // lab_home is (5, 11, 0 deg): the localizer is told (5.3, 11.4, 20 deg).
  lineup::Host host(host_config("initial_pose: [5.3, 11.4, 20.0], pose_rate_hz: 50"));
  host.start();
  for (const auto& s : host.status()) REQUIRE(s.state == lineup::ComponentState::kActive);

  lineup::test::WaypointDriver driver({{7.0, 10.5}, {9.6, 10.0}, {13.0, 10.0}, {16.6, 10.0}, {19.0, 10.8}});
  REQUIRE(eventually([&] {
    std::lock_guard<std::mutex> lock(m);
    return have_truth;
  }, 10s));
  const auto deadline = std::chrono::steady_clock::now() + 45s;
  auto last_sent = std::chrono::steady_clock::now() - 1s;
  while (!driver.done() && std::chrono::steady_clock::now() < deadline) {
    if (std::chrono::steady_clock::now() - last_sent >= 10ms) {
      last_sent = std::chrono::steady_clock::now();
      geom::Pose2 p;
      {
        std::lock_guard<std::mutex> lock(m);
        p = latest_truth;
      }
      const auto [v, w] = driver.command(p);
      lineup::msg::VelocityCommand c;
      c.v_mps(v);
      c.omega_radps(w);
      c.source(lineup::msg::VELOCITY_SOURCE_TELEOP);
      cmd.publish(c);
    }
    std::this_thread::sleep_for(1ms);
  }
  host.stop();
  REQUIRE(driver.done());  // the whole route was driven (within 45 s of wall time)

  std::lock_guard<std::mutex> lock(m);
  for (const auto& e : poses) {
    const auto it = truth.find(e.header().stamp_ns());
    if (it == truth.end()) continue;
    const auto& t = it->second;
    errors.push_back({static_cast<double>(e.header().stamp_ns()) * 1e-9,
                      std::hypot(e.pose().x_m() - t.x_m, e.pose().y_m() - t.y_m),
                      std::abs(geom::wrap_angle(e.pose().theta_rad() - t.theta_rad)), e.localized() == 1});
  }
  INFO("poses " << poses.size() << ", truths " << truth.size() << ", matched " << errors.size());
  REQUIRE(errors.size() > 200);
  // At the start (before the first update) the filter knows it is not localized, and it is about
  // 0.5 m off the true start, lab_home (5, 11): every pose stamped before the first correction.
  // (The observer may match the localizer's writer only after the first updates, 1 run in 4 on a
  // quiet machine, so there may be none; mcl_test checks the filter's own start.)
  REQUIRE(first_pose);
  REQUIRE(first_correction_ns);
  int before_update = 0;
  for (const auto& e : poses) {
    if (e.header().stamp_ns() >= *first_correction_ns) continue;
    ++before_update;
    CHECK(e.localized() == 0);
    CHECK(std::hypot(e.pose().x_m() - 5.0, e.pose().y_m() - 11.0) > 0.3);
  }
  INFO("poses before the first correction: " << before_update);
  // Convergence: within 15 s of simulated time (3 m of driving) the error is small and stays so.
  const double t0 = errors.front().t_s;
  double s2 = 0, h2 = 0, max_m = 0, max_rad = 0;
  int n = 0, localized = 0;
  for (const auto& e : errors) {
    if (e.t_s < t0 + 15.0) continue;
    s2 += e.pos_m * e.pos_m;
    h2 += e.head_rad * e.head_rad;
    max_m = std::max(max_m, e.pos_m);
    max_rad = std::max(max_rad, e.head_rad);
    localized += e.localized ? 1 : 0;
    ++n;
  }
  REQUIRE(n > 100);
  const double rms_m = std::sqrt(s2 / n);
  const double rms_deg = std::sqrt(h2 / n) / kDeg;
  WARN("position RMS " << rms_m << " m, max " << max_m << " m; heading RMS " << rms_deg << " deg, max " << max_rad / kDeg << " deg; localized " << localized << "/" << n << "; samples " << errors.size() << ", poses " << pose_stamps.size() << ", corrections " << corrections);
  CHECK(rms_m < 0.10);
  CHECK(max_m < 0.25);
  CHECK(rms_deg < 2.0);
  CHECK(max_rad / kDeg < 6.0);
  CHECK(localized > 0.9 * n);
  CHECK(errors.back().localized);
  // nav/pose follows the odometry between filter updates (50 Hz odometry), nav/map_odom the updates.
  CHECK(pose_stamps.size() > 5 * static_cast<std::size_t>(corrections));
  CHECK(corrections > 20);
}

TEST_CASE("a bad map file refuses to configure, naming the file") {
  lineup::Host host(host_config("map: /no/such/dir/floor.yaml"));
  CHECK_THROWS_WITH(host.start(), Catch::Contains("localizer") && Catch::Contains("/no/such/dir/floor.yaml"));
}

TEST_CASE("an unknown initial place refuses to configure, naming it") {
  lineup::Host host(host_config("initial_place: kitchen"));
  CHECK_THROWS_WITH(host.start(), Catch::Contains("initial_place") && Catch::Contains("kitchen"));
}
