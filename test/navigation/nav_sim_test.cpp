// Navigation in the simulator, one in-process host on the simulated clock: simulator +
// base_driver (sim) + drive_mux + navigator + the test-side odometry pose stand-in (dead
// reckoning, not ground truth). The test observer selects the navigator as the base's owner,
// sends goals from the lab through the corridor into the foyer, and checks against
// sim/ground_truth and base/bumpers that every run of the seeded batch arrives without a bump.
#include <catch2/catch.hpp>
#include <lineup/core/header.hpp>
#include <lineup/core/host.hpp>
#include <lineup/map/occupancy_map.hpp>
#include <lineup/topics.hpp>

#include <chrono>
#include <cmath>
#include <mutex>
#include <string>
#include <thread>

#include "support/eventually.hpp"
#include "support/observer.hpp"

using lineup::test::eventually;
using namespace std::chrono_literals;
namespace msg = lineup::msg;
namespace topics = lineup::topics;

namespace {

constexpr int kDomain = 171;

lineup::HostConfig nav_host(const std::string& scenario, double rtf) {
  const auto places = lineup::map::load_places(LINEUP_TEST_MAP_DIR "/xavier_floor.places.yaml");
  const auto home = places.pose("lab_home");
  const std::string yaml =
      "host: {name: nav_sim_test, domain: " + std::to_string(kDomain) + ", clock: sim}\n"
      "components:\n"
      "  - {name: simulator, library: simulator,\n"
      "     parameters: {scenario: '" + scenario + "', real_time_factor: " + std::to_string(rtf) +
      ", camera_rate_hz: 0}}\n"
      "  - {name: base, library: base_driver, parameters: {backend: sim}}\n"
      "  - {name: mux, library: drive_mux}\n"
      "  - {name: pose, library: test_odom_pose_standin, parameters: {start_x_m: " + std::to_string(home.x_m) +
      ", start_y_m: " + std::to_string(home.y_m) + ", start_theta_deg: " + std::to_string(home.theta_rad * 180 / M_PI) +
      "}}\n"
      "  - {name: navigator, library: navigator}\n";
  return lineup::parse_host_config(yaml, "<nav_sim_test>");
}

struct Watch {
  std::mutex m;
  msg::NavStatus status;
  bool have_status = false;
  lineup::geom::Pose2 truth;
  bool have_truth = false;
  int bumps = 0;
  bool have_pose = false;
  double truth_t_s = 0.0;
};

// The test observer and the host under test: watches nav/status, sim/ground_truth,
// base/bumpers and nav/pose; selects the navigator as the base's owner; sends goals.
struct Rig {
  lineup::test::Observer obs{kDomain};
  Watch w;
  lineup::Subscription status_sub = obs.context.subscribe(topics::kNavStatus, [this](const msg::NavStatus& s) {
    std::lock_guard<std::mutex> lock(w.m);
    w.status = s;
    w.have_status = true;
  });
  lineup::Subscription truth_sub = obs.context.subscribe(topics::kSimGroundTruth, [this](const msg::GroundTruth& g) {
    std::lock_guard<std::mutex> lock(w.m);
    w.truth = {g.robot_pose().x_m(), g.robot_pose().y_m(), g.robot_pose().theta_rad()};
    w.truth_t_s = static_cast<double>(g.header().stamp_ns()) * 1e-9;
    w.have_truth = true;
  });
  lineup::Subscription bump_sub = obs.context.subscribe(topics::kBaseBumpers, [this](const msg::BumpPanels& b) {
    std::lock_guard<std::mutex> lock(w.m);
    for (int i = 0; i < b.count(); ++i) w.bumps += b.pressed()[i] ? 1 : 0;
  });
  lineup::Subscription pose_sub = obs.context.subscribe(topics::kNavPose, [this](const msg::PoseEstimate&) {
    std::lock_guard<std::mutex> lock(w.m);
    w.have_pose = true;
  });
  lineup::Publisher<msg::DriveSelect> select = obs.context.publisher(topics::kDriveSelect);
  lineup::Publisher<msg::NavGoal> goal_pub = obs.context.publisher(topics::kNavGoal);
  lineup::Host host;

  Rig(const std::string& scenario, double rtf) : host(nav_host(scenario, rtf)) {}

  // Starts the host, gives the navigator the base, waits for ground truth and a pose.
  std::string start() {
    host.start();
    for (const auto& s : host.status()) {
      if (s.state != lineup::ComponentState::kActive) return "component " + s.name + " not active";
    }
    msg::DriveSelect sel;
    sel.owner(msg::VELOCITY_SOURCE_NAVIGATOR);
    select.publish(sel);
    if (!eventually([&] {
          std::lock_guard<std::mutex> lock(w.m);
          return w.have_truth && w.have_pose;
        }, 20s)) {
      return "no ground truth or no pose";
    }
    return "";
  }

  // The goal topic is reliable, but the navigator's reader may still be matching: resend until
  // the navigator answers for this goal (a resend of the running goal is not a new goal).
  bool send_goal(std::uint32_t id, double x_m, double y_m, double theta_rad) {
    msg::NavGoal g;
    lineup::set_frame_id(g.header(), "map");
    g.target().x_m(x_m);
    g.target().y_m(y_m);
    g.target().theta_rad(theta_rad);
    g.goal_id(id);
    g.action(msg::NAV_ACTION_GO);
    return eventually([&] {
      {
        std::lock_guard<std::mutex> lock(w.m);
        if (w.have_status && w.status.goal_id() == id) return true;
      }
      goal_pub.publish(g);
      std::this_thread::sleep_for(50ms);
      return false;
    }, 10s);
  }
};

struct Leg {
  const char* name;
  double x_m, y_m, theta_deg;
};

// Runs one scenario through the legs; returns a failure description or "".
std::string run_batch_member(const std::string& scenario, double rtf, std::vector<double>* times_s) {
  Rig rig(scenario, rtf);
  Watch& w = rig.w;
  if (auto failed = rig.start(); !failed.empty()) return failed;

  const Leg legs[] = {{"corridor", 12.5, 10.0, 0.0}, {"foyer", 20.0, 12.0, 45.0}, {"back to the corridor", 13.0, 9.8, 180.0}};
  std::uint32_t id = 0;
  for (const Leg& leg : legs) {
    ++id;
    double start_t = 0.0;
    {
      std::lock_guard<std::mutex> lock(w.m);
      start_t = w.truth_t_s;
    }
    const bool answered = rig.send_goal(id, leg.x_m, leg.y_m, leg.theta_deg * M_PI / 180.0);
    if (!answered) return std::string("no status for goal to the ") + leg.name;
    const bool done = eventually([&] {
      std::lock_guard<std::mutex> lock(w.m);
      return w.status.goal_id() == id && w.status.state() >= msg::NAV_STATE_SUCCEEDED;
    }, 60s);
    std::lock_guard<std::mutex> lock(w.m);
    if (!done) return std::string("goal to the ") + leg.name + " not finished in time";
    if (w.status.state() != msg::NAV_STATE_SUCCEEDED) {
      return std::string("goal to the ") + leg.name + " ended in state " + std::to_string(w.status.state()) + ": " +
             w.status.reason().to_string();
    }
    if (w.bumps > 0) return std::string("bumped on the way to the ") + leg.name;
    // Ground truth: dead reckoning drifts a little; the robot is where it was sent within 0.4 m.
    const double err = std::hypot(w.truth.x_m - leg.x_m, w.truth.y_m - leg.y_m);
    if (err > 0.4) return std::string("at the ") + leg.name + " the robot is " + std::to_string(err) + " m off";
    if (times_s) times_s->push_back(w.truth_t_s - start_t);
  }
  rig.host.stop();
  return "";
}

}  // namespace

TEST_CASE("navigation in the simulator: lab -> corridor -> foyer -> corridor, every seed, no bump") {
  for (const char* s : {"nav_seed1.yaml", "nav_seed2.yaml", "nav_person_in_corridor.yaml"}) {
    std::vector<double> times;
    const std::string failure = run_batch_member(std::string(LINEUP_TEST_SCENARIO_DIR "/") + s, 10.0, &times);
    INFO("scenario " << s);
    CHECK(failure == "");
    for (double t : times) CHECK(t > 0.0);
  }
}

TEST_CASE("navigation in the simulator: a goal inside a wall is refused and the robot stays put") {
  Rig rig(LINEUP_TEST_SCENARIO_DIR "/nav_seed3.yaml", 10.0);
  Watch& w = rig.w;
  REQUIRE(rig.start() == "");
  lineup::geom::Pose2 before;
  double t_before = 0.0;
  {
    std::lock_guard<std::mutex> lock(w.m);
    before = w.truth;
    t_before = w.truth_t_s;
  }
  struct Bad {
    double x_m, y_m;
    const char* reason;
  };
  std::uint32_t id = 100;
  for (const Bad& b : {Bad{9.0, 7.0, "wall"}, Bad{40.0, 5.0, "outside the map"}}) {  // the lab's east wall; beyond the map
    ++id;
    REQUIRE(rig.send_goal(id, b.x_m, b.y_m, 0.0));
    std::lock_guard<std::mutex> lock(w.m);
    CHECK(w.status.state() == msg::NAV_STATE_REJECTED);
    CHECK_THAT(w.status.reason().to_string(), Catch::Contains(b.reason));
  }
  // Three simulated seconds later the robot has not moved.
  REQUIRE(eventually([&] {
    std::lock_guard<std::mutex> lock(w.m);
    return w.truth_t_s > t_before + 3.0;
  }, 20s));
  std::lock_guard<std::mutex> lock(w.m);
  CHECK(std::hypot(w.truth.x_m - before.x_m, w.truth.y_m - before.y_m) < 1e-3);
  CHECK(std::abs(w.truth.theta_rad - before.theta_rad) < 1e-3);
}
