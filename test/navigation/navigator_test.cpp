// The navigator's core (goal logic) with a kinematic base: goals are accepted and reached,
// bad goals are refused with a reason and the robot stays put, cancel and preempt, replanning
// around an obstacle that appears, giving up with a reason when the way stays blocked.
#include <catch2/catch.hpp>
#include <lineup/nav/navigator.hpp>

#include <cmath>

#include "kinematic_base.hpp"
#include "test_maps.hpp"

using namespace lineup::nav;
using lineup::nav::test::KinematicBase;

namespace {

struct Sim {
  Navigator nav;
  KinematicBase base;
  double t_s = 0.0;
  double min_clearance_m = 1e9;
  std::vector<Vec2> obstacles;  // sensed every tick (a test-side stand-in for the sonar)

  Sim(const lineup::map::OccupancyMap& m, Pose2 start) : nav(m, NavigatorConfig{}) { base.pose = start; }

  // Runs until the goal is no longer active or `limit_s` passes.
  void run(double limit_s) {
    const double T = nav.config().controller.period_s;
    const double end = t_s + limit_s;
    while (t_s < end && nav.active()) step(T);
  }
  void step(double T) {
    if (!obstacles.empty()) nav.add_obstacles(obstacles, t_s);
    const Command c = nav.tick(base.pose, t_s, false);
    for (int k = 0; k < 10; ++k) base.step(c.v_mps, c.omega_radps, T / 10);
    t_s += T;
    double d = nav.costmap().static_clearance_m(lineup::geom::position(base.pose));
    for (const auto& o : obstacles) d = std::min(d, lineup::geom::norm(o - lineup::geom::position(base.pose)));
    min_clearance_m = std::min(min_clearance_m, d);
  }
};

Goal goal(std::uint32_t id, double x, double y, double theta = 0.0) {
  Goal g;
  g.id = id;
  g.target_W = {x, y, theta};
  return g;
}

}  // namespace

TEST_CASE("navigator: reaches a goal through a door, at the goal heading") {
  Sim sim(lineup::nav::test::two_rooms(1.0), {1.0, 1.0, 0.0});
  const Status s = sim.nav.go(goal(7, 7.0, 3.0, M_PI / 2), sim.base.pose, 0.0);
  REQUIRE(s.state == GoalState::kAccepted);
  CHECK(s.goal_id == 7);
  CHECK(s.distance_remaining_m > 6.0);
  CHECK(s.eta_s > 0.0);
  sim.step(0.1);
  CHECK(sim.nav.status().state == GoalState::kActive);
  sim.run(120.0);
  REQUIRE(sim.nav.status().state == GoalState::kSucceeded);
  CHECK(std::hypot(sim.base.pose.x_m - 7.0, sim.base.pose.y_m - 3.0) <= sim.nav.config().xy_tolerance_m + 0.02);
  CHECK(std::abs(lineup::geom::wrap_angle(sim.base.pose.theta_rad - M_PI / 2)) <= sim.nav.config().yaw_tolerance_rad);
  CHECK(sim.min_clearance_m > 0.31);
  // Finished: the commands are zero.
  const Command c = sim.nav.tick(sim.base.pose, sim.t_s, false);
  CHECK(c.v_mps == 0.0);
  CHECK(c.omega_radps == 0.0);
}

TEST_CASE("navigator: bad goals are rejected with a reason and the robot stays put") {
  const auto m = lineup::nav::test::two_rooms(0.55);  // the door is too narrow
  struct Case {
    Goal g;
    const char* reason;
  };
  for (const Case& c : {Case{goal(1, 30.0, 1.0), "outside the map"}, Case{goal(2, 4.1, 0.5), "wall"},
                        Case{goal(3, 3.85, 0.5), "inflated"}, Case{goal(4, 7.0, 2.0), "unreachable"}}) {
    Sim sim(m, {1.0, 1.0, 0.0});
    const Status s = sim.nav.go(c.g, sim.base.pose, 0.0);
    INFO(s.reason);
    CHECK(s.state == GoalState::kRejected);
    CHECK(s.goal_id == c.g.id);
    CHECK_THAT(s.reason, Catch::Contains(c.reason));
    for (int i = 0; i < 20; ++i) sim.step(0.1);
    CHECK(sim.base.pose.x_m == 1.0);
    CHECK(sim.base.pose.y_m == 1.0);
  }
}

TEST_CASE("navigator: cancel stops the robot; a new goal preempts the old one") {
  Sim sim(lineup::nav::test::empty_room(8.0, 4.0), {1.0, 2.0, 0.0});
  REQUIRE(sim.nav.go(goal(1, 7.0, 2.0), sim.base.pose, 0.0).state == GoalState::kAccepted);
  for (int i = 0; i < 50; ++i) sim.step(0.1);
  CHECK(sim.nav.cancel(99).state == GoalState::kActive);  // not the current goal
  CHECK(sim.nav.cancel(1).state == GoalState::kCancelled);
  for (int i = 0; i < 20; ++i) sim.step(0.1);
  CHECK(sim.base.v_mps == Approx(0.0).margin(1e-9));

  REQUIRE(sim.nav.go(goal(2, 7.0, 2.0), sim.base.pose, sim.t_s).state == GoalState::kAccepted);
  for (int i = 0; i < 10; ++i) sim.step(0.1);
  const Status s3 = sim.nav.go(goal(3, 1.5, 3.0), sim.base.pose, sim.t_s);
  CHECK(s3.state == GoalState::kAccepted);
  CHECK(s3.goal_id == 3);
  sim.run(90.0);
  CHECK(sim.nav.status().state == GoalState::kSucceeded);
  CHECK(sim.nav.status().goal_id == 3);
  CHECK(std::hypot(sim.base.pose.x_m - 1.5, sim.base.pose.y_m - 3.0) < 0.2);
}

TEST_CASE("navigator: replans around an obstacle that blocks the planned path") {
  Sim sim(lineup::nav::test::empty_room(8.0, 6.0), {1.0, 3.0, 0.0});
  REQUIRE(sim.nav.go(goal(1, 7.0, 3.0), sim.base.pose, 0.0).state == GoalState::kAccepted);
  // A crate 1.2 m wide appears across the straight path.
  for (double y = 2.4; y <= 3.6; y += 0.05) sim.obstacles.push_back({4.0, y});
  sim.run(150.0);
  INFO(sim.nav.status().reason);
  CHECK(sim.nav.status().state == GoalState::kSucceeded);
  CHECK(sim.min_clearance_m > 0.31);
  CHECK(sim.nav.replans() >= 1);
}

TEST_CASE("navigator: gives up with a reason when the way stays blocked") {
  Sim sim(lineup::nav::test::two_rooms(1.0), {1.0, 2.0, 0.0});
  REQUIRE(sim.nav.go(goal(1, 7.0, 2.0), sim.base.pose, 0.0).state == GoalState::kAccepted);
  for (double y = 1.4; y <= 2.6; y += 0.05) sim.obstacles.push_back({4.1, y});  // someone in the door
  sim.run(200.0);
  CHECK(sim.nav.status().state == GoalState::kAborted);
  CHECK_THAT(sim.nav.status().reason, Catch::Contains("blocked"));
  CHECK(sim.min_clearance_m > 0.31);
  CHECK(std::abs(sim.base.v_mps) < 1e-6);
}

TEST_CASE("navigator: a pressed bump panel aborts the goal") {
  Sim sim(lineup::nav::test::empty_room(8.0, 4.0), {1.0, 2.0, 0.0});
  REQUIRE(sim.nav.go(goal(1, 7.0, 2.0), sim.base.pose, 0.0).state == GoalState::kAccepted);
  for (int i = 0; i < 10; ++i) sim.step(0.1);
  const Command c = sim.nav.tick(sim.base.pose, sim.t_s, true);
  CHECK(c.v_mps == 0.0);
  CHECK(sim.nav.status().state == GoalState::kAborted);
  CHECK_THAT(sim.nav.status().reason, Catch::Contains("bump"));
}

TEST_CASE("navigator: keeps out of a person's personal space where there is room") {
  Sim sim(lineup::nav::test::empty_room(8.0, 6.0), {1.0, 3.0, 0.0});
  // A person 0.5 m beside the straight line, facing it: the path should swing wide.
  const Vec2 person{4.0, 3.5};
  sim.nav.set_people({PersonObs{{person.x_m, person.y_m, -M_PI / 2}}});
  REQUIRE(sim.nav.go(goal(1, 7.0, 3.0), sim.base.pose, 0.0).state == GoalState::kAccepted);
  double closest = 1e9;
  while (sim.nav.active() && sim.t_s < 100.0) {
    sim.step(0.1);
    closest = std::min(closest, lineup::geom::norm(lineup::geom::position(sim.base.pose) - person));
  }
  CHECK(sim.nav.status().state == GoalState::kSucceeded);
  // The front radius of the (estimated) personal space, less one 5 cm cell of the grid.
  CHECK(closest > 0.65 - 0.05);
  CHECK(closest < 1.2);  // and it did pass by the person, not far round
}
