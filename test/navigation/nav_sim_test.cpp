// Navigation in the simulator, one in-process host on the simulated clock: simulator +
// base_driver (sim) + drive_mux + localizer (MCL on odometry, sonar and laser against the map,
// told the start pose) + navigator. The test observer selects the navigator as the base's owner,
// sends goals from the lab through the corridor into the foyer, and checks against
// sim/ground_truth and base/bumpers that every run of the seeded batch arrives without a bump,
// that nav/pose stays close to the truth and localized; one run starts the localizer 0.5 m and
// 20 degrees off the true start.
#include <catch2/catch.hpp>
#include <lineup/core/header.hpp>
#include <lineup/core/host.hpp>
#include <lineup/geom/geometry.hpp>
#include <lineup/topics.hpp>

#include <chrono>
#include <iterator>
#include <algorithm>
#include <cmath>
#include <map>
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

// `localizer_start`: the localizer's start parameters (initial_place or initial_pose). The world
// runs in lockstep (it steps once every executor of the host is idle), as the errand trials do: the
// localizer and the navigator never fall behind simulated time, however loaded the machine (at a
// free-running real-time factor of 10 a busy machine made the localizer lose its flag).
lineup::HostConfig nav_host(const std::string& scenario,
                            const std::string& localizer_start = "initial_place: lab_home") {
  const std::string yaml =
      "host: {name: nav_sim_test, domain: " + std::to_string(kDomain) + ", clock: sim}\n"
      "components:\n"
      "  - {name: simulator, library: simulator,\n"
      "     parameters: {scenario: '" + scenario + "', real_time_factor: 0, lockstep: true, camera_rate_hz: 0}}\n"
      "  - {name: base, library: base_driver, parameters: {backend: sim}}\n"
      "  - {name: mux, library: drive_mux}\n"
      "  - {name: localizer, library: localizer, parameters: {" + localizer_start + "}}\n"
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
  // nav/pose against sim/ground_truth (nearest stamp), once the localizer first said localized.
  std::map<std::uint64_t, lineup::geom::Pose2> truth_by_stamp;
  bool localized_once = false;
  int pose_samples = 0, not_localized = 0;
  double err_sq = 0.0, err_max_m = 0.0, head_max_rad = 0.0;
  // The navigator's camera demands while a goal runs: how many, how many asked for pairs, and
  // where the robot was (ground truth) at each that did.
  int demands = 0, demands_asking = 0;
  std::vector<lineup::geom::Vec2> asked_at;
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
    w.truth_by_stamp[g.header().stamp_ns()] = w.truth;
    while (w.truth_by_stamp.size() > 2000) w.truth_by_stamp.erase(w.truth_by_stamp.begin());
  });
  lineup::Subscription bump_sub = obs.context.subscribe(topics::kBaseBumpers, [this](const msg::BumpPanels& b) {
    std::lock_guard<std::mutex> lock(w.m);
    for (int i = 0; i < b.count(); ++i) w.bumps += b.pressed()[i] ? 1 : 0;
  });
  lineup::Subscription pose_sub = obs.context.subscribe(topics::kNavPose, [this](const msg::PoseEstimate& e) {
    std::lock_guard<std::mutex> lock(w.m);
    w.have_pose = true;
    w.localized_once = w.localized_once || e.localized() == 1;
    // The ground truth nearest in time, within one simulator step (10 ms: < 2 mm and < 0.5 deg
    // of motion at the navigator's speed limits); the reader may miss samples under load.
    const std::uint64_t stamp = e.header().stamp_ns();
    const auto gap = [stamp](std::uint64_t t_ns) { return t_ns > stamp ? t_ns - stamp : stamp - t_ns; };
    auto it = w.truth_by_stamp.lower_bound(stamp);
    if (it != w.truth_by_stamp.begin() &&
        (it == w.truth_by_stamp.end() || gap(std::prev(it)->first) < gap(it->first))) {
      it = std::prev(it);
    }
    if (!w.localized_once || it == w.truth_by_stamp.end() || gap(it->first) > 10'000'000) return;
    const auto& t = it->second;
    const double err = std::hypot(e.pose().x_m() - t.x_m, e.pose().y_m() - t.y_m);
    ++w.pose_samples;
    w.not_localized += e.localized() == 1 ? 0 : 1;
    w.err_sq += err * err;
    w.err_max_m = std::max(w.err_max_m, err);
    w.head_max_rad = std::max(w.head_max_rad, std::abs(lineup::geom::wrap_angle(e.pose().theta_rad() - t.theta_rad)));
  });
  lineup::Subscription demand_sub =
      obs.context.subscribe(topics::kCameraStereoDemand, [this](const msg::CameraDemand& d) {
        std::lock_guard<std::mutex> lock(w.m);
        if (d.requester().to_string() != "navigator" || !w.have_status || w.status.state() > msg::NAV_STATE_ACTIVE) return;
        ++w.demands;
        if (d.rate_hz() > 0.0f) {
          ++w.demands_asking;
          w.asked_at.push_back({w.truth.x_m, w.truth.y_m});
        }
      });
  lineup::Publisher<msg::DriveSelect> select = obs.context.publisher(topics::kDriveSelect);
  lineup::Publisher<msg::NavGoal> goal_pub = obs.context.publisher(topics::kNavGoal);
  lineup::Host host;

  explicit Rig(const std::string& scenario, const std::string& localizer_start = "initial_place: lab_home")
      : host(nav_host(scenario, localizer_start)) {}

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

struct Localisation {
  int samples = 0, not_localized = 0;
  double rms_m = 0.0, max_m = 0.0, max_head_deg = 0.0;
  int demands = 0, demands_asking = 0;  // the navigator's camera demands while driving
  std::vector<lineup::geom::Vec2> asked_at;
};

// Runs one scenario through the legs; returns a failure description or "".
std::string run_batch_member(const std::string& scenario, const std::string& localizer_start,
                             std::vector<double>* times_s, Localisation* loc) {
  Rig rig(scenario, localizer_start);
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
    // Ground truth: within the goal tolerance (0.15 m) plus a localisation error.
    const double err = std::hypot(w.truth.x_m - leg.x_m, w.truth.y_m - leg.y_m);
    if (err > 0.3) return std::string("at the ") + leg.name + " the robot is " + std::to_string(err) + " m off";
    if (times_s) times_s->push_back(w.truth_t_s - start_t);
  }
  rig.host.stop();
  std::lock_guard<std::mutex> lock(w.m);
  loc->samples = w.pose_samples;
  loc->not_localized = w.not_localized;
  loc->rms_m = w.pose_samples ? std::sqrt(w.err_sq / w.pose_samples) : 0.0;
  loc->max_m = w.err_max_m;
  loc->max_head_deg = w.head_max_rad * 180.0 / M_PI;
  loc->demands = w.demands;
  loc->demands_asking = w.demands_asking;
  loc->asked_at = w.asked_at;
  return "";
}

}  // namespace

TEST_CASE("navigation in the simulator on the localizer: lab -> corridor -> foyer -> corridor, every seed, no bump") {
  struct Run {
    const char* scenario;
    const char* localizer_start;
  };
  // lab_home is (5, 11, 0 deg); nav_seed2's localizer is told (5.3, 11.4, 20 deg): 0.5 m, 20 deg off.
  for (const Run r : {Run{"nav_seed1.yaml", "initial_place: lab_home"},
                      Run{"nav_person_in_corridor.yaml", "initial_place: lab_home"},
                      Run{"nav_seed2.yaml", "initial_pose: [5.3, 11.4, 20.0]"}}) {
    std::vector<double> times;
    Localisation loc;
    const std::string failure =
        run_batch_member(std::string(LINEUP_TEST_SCENARIO_DIR "/") + r.scenario, r.localizer_start, &times, &loc);
    INFO("scenario " << r.scenario << ", localizer " << r.localizer_start);
    WARN(r.scenario << ": nav/pose vs ground truth RMS " << loc.rms_m << " m, max " << loc.max_m << " m, max heading "
                    << loc.max_head_deg << " deg; not localized in " << loc.not_localized << " of " << loc.samples
                    << " samples");
    CHECK(failure == "");
    CHECK(times.size() == 3);
    for (double t : times) CHECK(t > 0.0);
    // nav/pose samples with a ground truth within 10 ms: 130-380 seen in lockstep (fewer when the
    // observer's readers fall behind the world, which runs as fast as the host allows).
    CHECK(loc.samples > 50);
    CHECK(loc.rms_m < 0.10);
    CHECK(loc.max_m < 0.25);
    CHECK(loc.max_head_deg < 6.0);
    CHECK(loc.not_localized == 0);  // once localized, the flag stays (turns included)
    // The camera (people's personal-space costs) is asked for at each goal's start and where
    // someone may be near, not all the way through the empty lab and corridor.
    WARN(r.scenario << ": the navigator asked for pairs in " << loc.demands_asking << " of " << loc.demands
                    << " demands while driving");
    CHECK(loc.demands > 20);
    CHECK(loc.demands_asking >= 3);  // at least each goal's first look
    if (std::string(r.scenario) == "nav_person_in_corridor.yaml") {
      // ... on the way past the person standing in the corridor at (14.5, 10.55) (seen 159 of 244
      // demands: the corridor is straight, the person in sight most of the way).
      CHECK(std::any_of(loc.asked_at.begin(), loc.asked_at.end(), [](const lineup::geom::Vec2& p) {
        return std::hypot(p.x_m - 14.5, p.y_m - 10.55) < 3.0 && p.x_m < 14.0;
      }));
    } else {
      CHECK(loc.demands_asking < loc.demands / 4);  // at rest most of the way (12 and 24 of 244 seen)
    }
  }
}

TEST_CASE("navigation in the simulator: a goal inside a wall is refused and the robot stays put") {
  Rig rig(LINEUP_TEST_SCENARIO_DIR "/nav_seed3.yaml");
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
