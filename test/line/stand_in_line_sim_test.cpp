// stand_in_line in the simulator, end to end over DDS in one in-process host on the simulated
// clock: simulator + base_driver + head_driver + stand_in_line, with two TEST-ONLY stand-ins that
// keep this test about stand_in_line alone: fake_people_detector (sim/ground_truth -> people/
// detections WITH noise; the errand trials run the real people_detector on rendered stereo) and
// dead_reckoning (nav/pose = known start pose + wheel odometry; the trials run the localizer).
// line/cmd_vel is remapped to base/cmd_vel (no drive_mux here). The observer sends START and
// judges against sim/ground_truth: the robot ends behind the last person who was in line when it
// joined, at a spacing inside that person's closest..farthest band. The scenarios
// (test/line/scenarios) are line_of_3 and late_joiner with the robot starting 4 m from the
// observation point, as the navigator would leave it, so that each run takes < 30 s.
#include <catch2/catch.hpp>
#include <lineup/core/context.hpp>
#include <lineup/core/header.hpp>
#include <lineup/core/host.hpp>
#include <lineup/line_model/line_model.hpp>
#include <lineup/topics.hpp>

#include <chrono>
#include <cmath>
#include <cstdlib>
#include <mutex>
#include <optional>
#include <set>
#include <string>
#include <thread>

#include "support/eventually.hpp"
#include "support/observer.hpp"

using lineup::test::eventually;
using namespace std::chrono_literals;
namespace msg = lineup::msg;
namespace line = lineup::line;

namespace {

int domain() {
  const char* d = std::getenv("LINEUP_DOMAIN");
  return d ? std::atoi(d) : 180;
}

lineup::HostConfig sim_host(const std::string& scenario, bool paper_mode) {
  const std::string d = std::to_string(domain());
  return lineup::parse_host_config(
      "host: {name: line_sim_test, domain: " + d + ", clock: sim}\n"
      "components:\n"
      "  - {name: simulator, library: simulator,\n"
      "     parameters: {scenario: '" LINEUP_TEST_SCENARIO_DIR "/" + scenario + ".yaml', real_time_factor: 5.0,\n"
      "                  camera_rate_hz: 0}}\n"
      "  - {name: base, library: base_driver, parameters: {backend: sim}}\n"
      "  - {name: head, library: head_driver, parameters: {backend: sim}}\n"
      "  - {name: detector, library: fake_people_detector, parameters: {seed: 5}}\n"
      "  - {name: pose, library: dead_reckoning, parameters: {start_x_m: 21.5, start_y_m: 12.0, start_theta_deg: 0}}\n"
      "  - {name: line, library: stand_in_line, parameters: {paper_mode: " + std::string(paper_mode ? "true" : "false") +
          "},\n"
      "     remap: {line/cmd_vel: base/cmd_vel}}\n",
      "<test>");
}

struct Run {
  std::mutex m;
  std::optional<msg::LineStatus> status;
  std::optional<msg::GroundTruth> truth;
  std::uint64_t clock_ns = 0;
  std::set<std::uint32_t> in_line_at_join;  // ids in line when the robot reported IN_LINE
  std::optional<std::uint64_t> joined_ns;
  std::optional<msg::GroundTruth> settled;  // ground truth when first standing still in line
  float joining_max_demand_hz = -1.0f;      // camera/stereo/demand while the status said JOINING
  float in_line_last_demand_hz = -1.0f;     // ... the last while it said IN_LINE
};

double along(const msg::Pose2D& pos, double x, double y) {
  return std::cos(pos.theta_rad()) * (x - pos.x_m()) + std::sin(pos.theta_rad()) * (y - pos.y_m());
}

void stand_in_line_on(const std::string& scenario) {
  lineup::test::Observer obs(domain());
  Run run;
  auto status_sub = obs.context.subscribe(lineup::topics::kLineStatus, [&](const msg::LineStatus& s) {
    std::lock_guard<std::mutex> lock(run.m);
    run.status = s;
    if (s.state() == msg::LINE_STATE_IN_LINE && !run.joined_ns && run.truth) {
      run.joined_ns = run.clock_ns;
      for (const auto& p : run.truth->people()) {
        if (p.in_line()) run.in_line_at_join.insert(p.id());
      }
    }
  });
  auto truth_sub = obs.context.subscribe(lineup::topics::kSimGroundTruth, [&](const msg::GroundTruth& g) {
    std::lock_guard<std::mutex> lock(run.m);
    run.truth = g;
    // The first moment it stands still in line, 3 s (simulated) after joining: judge that.
    if (!run.settled && run.status && run.status->state() == msg::LINE_STATE_IN_LINE && run.joined_ns &&
        g.header().stamp_ns() > *run.joined_ns + 3'000'000'000ULL && std::abs(g.robot_twist().vx_mps()) < 0.01 &&
        std::abs(g.robot_twist().omega_radps()) < 0.01) {
      run.settled = g;
    }
  });
  auto demand_sub = obs.context.subscribe(lineup::topics::kCameraStereoDemand, [&](const msg::CameraDemand& d) {
    std::lock_guard<std::mutex> lock(run.m);
    if (!run.status || d.requester().to_string() != "stand_in_line") return;
    if (run.status->state() == msg::LINE_STATE_JOINING) {
      run.joining_max_demand_hz = std::max(run.joining_max_demand_hz, d.rate_hz());
    } else if (run.status->state() == msg::LINE_STATE_IN_LINE && !run.settled) {
      run.in_line_last_demand_hz = d.rate_hz();
    }
  });
  auto clock_sub = obs.context.subscribe(lineup::topics::kClock, [&](const msg::Clock& c) {
    std::lock_guard<std::mutex> lock(run.m);
    run.clock_ns = std::max<std::uint64_t>(run.clock_ns, c.now_ns());
  });
  auto task_pub = obs.context.publisher(lineup::topics::kLineTask);

  lineup::Host host(sim_host(scenario, false));
  host.start();
  for (const auto& s : host.status()) REQUIRE(s.state == lineup::ComponentState::kActive);

  // START, repeated until the behaviour echoes the task (the first may beat discovery).
  msg::LineTask task;
  lineup::set_frame_id(task.header(), "map");
  task.task_id(7);
  task.action(msg::LINE_ACTION_START);
  task.point_of_service().x_m(25.6);
  task.point_of_service().y_m(14.0);
  task.point_of_service().theta_rad(M_PI);  // the line forms westward
  REQUIRE(eventually(
      [&] {
        {
          std::lock_guard<std::mutex> lock(run.m);
          if (run.status && run.status->task_id() == 7) return true;
        }
        task_pub.publish(task);
        std::this_thread::sleep_for(200ms);
        return false;
      },
      10s));

  // In line and standing still (or given up).
  const bool settled = eventually(
      [&] {
        std::lock_guard<std::mutex> lock(run.m);
        if (!run.status) return false;
        const auto st = run.status->state();
        return st == msg::LINE_STATE_FAILED || st == msg::LINE_STATE_CANCELLED || run.settled.has_value();
      },
      50s);
  host.stop();

  std::lock_guard<std::mutex> lock(run.m);
  REQUIRE(run.status);
  INFO("status " << int(run.status->state()) << ": " << run.status->detail().to_string() << " at t = "
                 << run.clock_ns * 1e-9 << " s");
  REQUIRE(settled);
  REQUIRE(run.settled);
  const auto& g = *run.settled;
  INFO("judged at t = " << g.header().stamp_ns() * 1e-9 << " s, joined at " << *run.joined_ns * 1e-9 << " s");
  const auto& pos = task.point_of_service();  // theta: the direction in which the line forms
  std::string who;
  for (const auto& p : g.people()) {
    who += "  person " + std::to_string(p.id()) + " at (" + std::to_string(p.pose().x_m()) + ", " +
           std::to_string(p.pose().y_m()) + ", " + std::to_string(p.pose().theta_rad()) + ")" +
           (p.in_line() ? " in line at " + std::to_string(p.line_index()) : std::string(" not in line")) + "\n";
  }
  INFO("ground truth:\n" << who);
  const auto& r = g.robot_pose();
  const double s_robot = along(pos, r.x_m(), r.y_m());
  INFO("robot at (" << r.x_m() << ", " << r.y_m() << "), " << s_robot << " m down the line");
  // The person directly ahead: the in-line person nearest the robot among those nearer the counter.
  const msg::GroundTruthPerson* front = nullptr;
  for (const auto& p : g.people()) {
    if (!p.in_line()) continue;
    const double s = along(pos, p.pose().x_m(), p.pose().y_m());
    if (s < s_robot && (!front || s > along(pos, front->pose().x_m(), front->pose().y_m()))) front = &p;
  }
  REQUIRE(front != nullptr);
  const line::PersonalSpace ps;  // the simulator spaces people with the same (default) model
  const line::Pose2 fp{front->pose().x_m(), front->pose().y_m(), front->pose().theta_rad()};
  const line::Pose2 rp{r.x_m(), r.y_m(), r.theta_rad()};
  const line::Spacing band = line::chain_spacing(ps, fp, rp);
  const double gap = std::hypot(fp.x_m - rp.x_m, fp.y_m - rp.y_m);
  INFO("behind person " << front->id() << " at " << gap << " m; band " << band.closest_m << " .. " << band.farthest_m);
  CHECK(gap >= band.closest_m);
  CHECK(gap <= band.farthest_m);
  // On the line's axis (it is straight here), facing the counter.
  CHECK(std::abs(r.y_m() - pos.y_m()) < 0.35);
  CHECK(std::cos(r.theta_rad() - std::atan2(fp.y_m - rp.y_m, fp.x_m - rp.x_m)) > 0.9);
  // Never cut in: everyone who was in line when the robot joined (and still is) is ahead of it.
  for (const auto& p : g.people()) {
    if (!p.in_line() || !run.in_line_at_join.count(p.id())) continue;
    INFO("person " << p.id() << " was in line when the robot joined");
    CHECK(along(pos, p.pose().x_m(), p.pose().y_m()) < s_robot);
  }
  CHECK_FALSE(run.in_line_at_join.empty());
  // The camera: every pair while joining, in_line_camera_rate_hz (2 Hz) once in line.
  CHECK(run.joining_max_demand_hz == 100.0f);
  CHECK(run.in_line_last_demand_hz == 1.25f);
}

}  // namespace

TEST_CASE("stand_in_line on line_of_3: ends behind the last person, inside the spacing band", "[sim][line_of_3]") {
  stand_in_line_on("line_of_3_near");
}

TEST_CASE("stand_in_line on late_joiner: behind the late joiner, never in their place", "[sim][late_joiner]") {
  stand_in_line_on("late_joiner_near");
}

TEST_CASE("stand_in_line refuses a bad personal-space file or setting, naming the key", "[config]") {
  auto host_with = [](const std::string& params) {
    return lineup::parse_host_config("host: {name: line_config_test, domain: " + std::to_string(domain()) +
                                         "}\ncomponents:\n  - {name: line, library: stand_in_line, parameters: {" +
                                         params + "}}\n",
                                     "<test>");
  };
  {
    lineup::Host host(host_with("personal_space_file: /no/such/personal_space.yaml"));
    CHECK_THROWS_WITH(host.start(), Catch::Contains("component 'line'") && Catch::Contains("personal_space_file") &&
                                        Catch::Contains("/no/such/personal_space.yaml: cannot open file"));
  }
  {
    lineup::Host host(host_with("join_fraction: 1.5"));
    CHECK_THROWS_WITH(host.start(), Catch::Contains("component 'line'") && Catch::Contains("join_fraction"));
  }
  {
    lineup::Host host(host_with("paper_mode: true, observe_side: -1"));
    host.start();
    for (const auto& s : host.status()) CHECK(s.state == lineup::ComponentState::kActive);
    host.stop();
  }
}
