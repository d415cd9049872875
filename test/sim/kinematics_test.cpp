// Synchro-drive kinematics, odometry and bump panels against analytic cases.
#include <catch2/catch.hpp>

#include <cmath>
#include <numbers>

#include "lineup/sim/robot.hpp"
#include "sim_test_support.hpp"

using namespace lineup::sim;

namespace {

constexpr double kDt = 0.01;

RobotParams params() {
  RobotParams p;
  p.limits = {0.20, 0.8, 0.3, 1.5};
  return p;
}

void run(SynchroDrive& d, int steps) {
  for (int i = 0; i < steps; ++i) d.commit(d.propose(kDt), kDt);
}

}  // namespace

TEST_CASE("straight line: ramp to top speed, then constant speed", "[kinematics]") {
  const Pose2 start{1.0, 2.0, 0.5};
  SynchroDrive d(params(), start, Rng(1));
  d.command(0.2, 0.0);
  run(d, 1000);  // 10 s
  // Distance = v T - v^2 / (2 a): 2.0 - 0.04 / 0.6.
  const double expected = 0.2 * 10.0 - 0.2 * 0.2 / (2.0 * 0.3);
  const Vec2 moved = to_body(start, position(d.pose()));
  CHECK(moved.x_m == Approx(expected).margin(1e-5));
  CHECK(moved.y_m == Approx(0.0).margin(1e-12));
  CHECK(d.pose().theta_rad == Approx(0.5).margin(1e-12));
  CHECK(d.v_mps() == 0.2);
}

TEST_CASE("pure rotation turns in place", "[kinematics]") {
  const Pose2 start{3.0, -1.0, 0.0};
  SynchroDrive d(params(), start, Rng(1));
  d.command(0.0, 0.5);
  run(d, 200);  // 2 s
  const double expected = 0.5 * 2.0 - 0.5 * 0.5 / (2.0 * 1.5);
  // The discrete ramp ends inside a step (0.5 / 0.015 = 33.3 steps): up to ~dt * dv / 2 off.
  CHECK(d.pose().theta_rad == Approx(expected).margin(5e-5));
  CHECK(d.pose().x_m == 3.0);
  CHECK(d.pose().y_m == -1.0);
}

TEST_CASE("acceleration ramp times", "[kinematics]") {
  SynchroDrive d(params(), {}, Rng(1));
  d.command(0.2, 0.8);
  // Translation: 0.2 / 0.3 = 0.667 s; rotation: 0.8 / 1.5 = 0.533 s.
  int v_steps = 0;
  int w_steps = 0;
  for (int i = 1; i <= 100; ++i) {
    run(d, 1);
    if (v_steps == 0 && d.v_mps() >= 0.2) v_steps = i;
    if (w_steps == 0 && d.omega_rad_s() >= 0.8) w_steps = i;
  }
  CHECK(v_steps == 67);
  CHECK(w_steps == 54);
  // And down again.
  d.command(0.0, 0.0);
  int stop_steps = 0;
  for (int i = 1; i <= 100 && stop_steps == 0; ++i) {
    run(d, 1);
    if (d.v_mps() == 0.0) stop_steps = i;
  }
  CHECK(stop_steps == 67);
}

TEST_CASE("commands are clamped to the speed limits", "[kinematics]") {
  SynchroDrive d(params(), {}, Rng(1));
  d.command(1.0, 5.0);
  CHECK(d.commanded_v_mps() == 0.2);
  CHECK(d.commanded_omega_rad_s() == 0.8);
  run(d, 500);
  CHECK(d.v_mps() == 0.2);
  CHECK(d.omega_rad_s() == 0.8);
  d.command(-1.0, -5.0);
  run(d, 500);
  CHECK(d.v_mps() == -0.2);
  CHECK(d.omega_rad_s() == -0.8);
  d.command(std::nan(""), 0.0);
  CHECK(d.commanded_v_mps() == 0.0);
}

TEST_CASE("constant v and omega follow a circle of radius v / omega", "[kinematics]") {
  RobotParams p = params();
  p.limits.acceleration_mps2 = 1e6;
  p.limits.rotation_acceleration_rad_s2 = 1e6;
  SynchroDrive d(p, {}, Rng(1));
  d.command(0.2, 0.4);
  run(d, 1);  // the first step ramps (mean of 0 and full speed)
  const Pose2 after_ramp = d.pose();
  run(d, 700);
  // Centre of the circle: 0.5 m to the left of the pose after the ramp.
  const Vec2 centre = to_world(after_ramp, {0.0, 0.5});
  CHECK(norm(position(d.pose()) - centre) == Approx(0.5).margin(1e-9));
  CHECK(wrap_angle(d.pose().theta_rad - after_ramp.theta_rad - 0.4 * 7.0) == Approx(0.0).margin(1e-9));
}

TEST_CASE("odometry without noise is exact, in the start frame", "[kinematics][odometry]") {
  const Pose2 start{5.0, 4.0, 1.2};
  SynchroDrive d(params(), start, Rng(7));
  const double cmds[][2] = {{0.2, 0.0}, {0.1, 0.5}, {-0.15, -0.3}, {0.0, 0.8}, {0.2, -0.2}};
  for (const auto& c : cmds) {
    d.command(c[0], c[1]);
    run(d, 300);
  }
  const Pose2 from_odom = compose(start, d.odometry().pose);
  CHECK(from_odom.x_m == Approx(d.pose().x_m).margin(1e-9));
  CHECK(from_odom.y_m == Approx(d.pose().y_m).margin(1e-9));
  CHECK(wrap_angle(from_odom.theta_rad - d.pose().theta_rad) == Approx(0.0).margin(1e-9));
  CHECK(d.odometry().distance_m > 0.5);
}

TEST_CASE("odometry noise statistics match the model", "[kinematics][odometry]") {
  RobotParams p = params();
  p.odometry = OdometryNoise::typical();  // k_d 0.01 m/sqrt(m), scale 0.005, drift 0.005 rad/sqrt(m)
  constexpr int kRuns = 300;
  double sum_d = 0.0, sum_d2 = 0.0, sum_h = 0.0, sum_h2 = 0.0;
  for (int run_i = 0; run_i < kRuns; ++run_i) {
    SynchroDrive d(p, {}, Rng::stream(99, static_cast<std::uint64_t>(run_i)));
    d.command(0.2, 0.0);
    // 1 m exactly: ramp, cruise, and stop with enough steps.
    while (d.pose().x_m < 1.0 - 0.2 * 0.2 / (2 * 0.3) - 1e-9) run(d, 1);
    d.command(0.0, 0.0);
    run(d, 100);
    const double true_d = d.pose().x_m;
    const double err_d = d.odometry().distance_m - true_d;
    const double err_h = d.odometry().pose.theta_rad;
    sum_d += err_d;
    sum_d2 += err_d * err_d;
    sum_h += err_h;
    sum_h2 += err_h * err_h;
  }
  const double mean_d = sum_d / kRuns;
  const double sd_d = std::sqrt(sum_d2 / kRuns - mean_d * mean_d);
  const double mean_h = sum_h / kRuns;
  const double sd_h = std::sqrt(sum_h2 / kRuns - mean_h * mean_h);
  // Distance: sqrt(0.01^2 * 1 m + 0.005^2) = 0.0112 m; heading: 0.005 rad. +-25 % for 300 runs.
  CHECK(std::abs(mean_d) < 0.003);
  CHECK(sd_d == Approx(0.0112).epsilon(0.25));
  CHECK(std::abs(mean_h) < 0.0015);
  CHECK(sd_h == Approx(0.005).epsilon(0.25));
}

TEST_CASE("bump panels: eight sectors, panel 0 at the front, counter-clockwise", "[kinematics][bump]") {
  constexpr double kDeg = std::numbers::pi / 180.0;
  CHECK(bump_panel_of(0.0, 8) == 0);
  CHECK(bump_panel_of(22.4 * kDeg, 8) == 0);
  CHECK(bump_panel_of(22.6 * kDeg, 8) == 1);
  CHECK(bump_panel_of(90 * kDeg, 8) == 2);
  CHECK(bump_panel_of(180 * kDeg, 8) == 4);
  CHECK(bump_panel_of(-180 * kDeg, 8) == 4);
  CHECK(bump_panel_of(-90 * kDeg, 8) == 6);
  CHECK(bump_panel_of(-22.6 * kDeg, 8) == 7);
  CHECK(bump_panel_of(-22.4 * kDeg, 8) == 0);
  const Pose2 robot{1.0, 1.0, 0.5 * std::numbers::pi};  // facing +y
  CHECK(bump_bits(robot, {{1.0, 1.31}}, 8) == 0x01u);
  CHECK(bump_bits(robot, {{0.69, 1.0}, {1.0, 0.69}}, 8) == ((1u << 2) | (1u << 4)));
}

TEST_CASE("driving into a wall stops the robot and presses the front panel", "[kinematics][bump]") {
  using lineup::sim::test::box_scenario;
  Scenario s = box_scenario(6.0, 4.0, {3.0, 2.0, 0.0});
  s.line.count = 0;
  World w(s);
  w.command_velocity(0.2, 0.0);
  lineup::sim::test::run_for(w, 20.0);
  // The east wall's face is at x = 6: the robot stops within one step's travel of touching it.
  CHECK(w.robot().pose().x_m <= 6.0 - 0.31);
  CHECK(w.robot().pose().x_m > 6.0 - 0.31 - 0.005);
  CHECK(w.robot().v_mps() == 0.0);
  CHECK(w.bump_bits() == 0x01u);
  const Odometry odo = w.odometry();
  CHECK(odo.pose.x_m == Approx(w.robot().pose().x_m - 3.0).margin(1e-9));
  // Backing off releases the panel.
  w.command_velocity(-0.1, 0.0);
  lineup::sim::test::run_for(w, 1.0);
  CHECK(w.bump_bits() == 0u);
  CHECK(w.robot().v_mps() < 0.0);
}

TEST_CASE("a diagonal approach to a wall presses the front-right panel", "[kinematics][bump]") {
  Scenario s = lineup::sim::test::box_scenario(6.0, 4.0, {3.0, 2.0, -0.25 * std::numbers::pi});
  World w(s);
  w.command_velocity(0.2, 0.0);  // toward the south wall (y = 0) at 45 degrees
  lineup::sim::test::run_for(w, 20.0);
  CHECK(w.robot().pose().y_m == Approx(0.31).margin(0.005));
  CHECK(w.bump_bits() == (1u << 7));  // contact at bearing -45 degrees
}

TEST_CASE("backing into a person presses the back panel", "[kinematics][bump]") {
  Scenario s = lineup::sim::test::box_scenario(8.0, 4.0, {4.0, 2.0, 0.0});
  s.people.push_back({{2.8, 2.0, 0.0}, {}});
  World w(s);
  w.command_velocity(-0.2, 0.0);
  lineup::sim::test::run_for(w, 10.0);
  CHECK(w.bump_bits() == (1u << 4));
  CHECK(w.robot().v_mps() == 0.0);
  const Person& p = w.people().back();
  CHECK(w.robot().pose().x_m - p.pose.x_m > 0.31);
  CHECK(w.robot().pose().x_m - p.pose.x_m < 0.31 + 0.5 * p.body.chest_depth_m + 0.005);
}
