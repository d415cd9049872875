// The local controller on synthetic obstacles: it respects the speed and acceleration limits,
// follows a path, stops for what blocks the way (and says so), and never comes closer to an
// obstacle than its radius.
#include <catch2/catch.hpp>
#include <lineup/nav/controller.hpp>

#include <cmath>

#include "kinematic_base.hpp"
#include "test_maps.hpp"

using namespace lineup::nav;
using lineup::nav::test::KinematicBase;

namespace {

std::vector<Vec2> straight(Vec2 a, Vec2 b, double step = 0.1) {
  std::vector<Vec2> out;
  const double len = lineup::geom::norm(b - a);
  const int n = static_cast<int>(std::ceil(len / step));
  for (int i = 0; i <= n; ++i) out.push_back(a + (static_cast<double>(i) / n) * (b - a));
  return out;
}

struct Run {
  double min_clearance_m = 1e9;
  double max_abs_v = 0.0, max_abs_w = 0.0, max_dv = 0.0, max_dw = 0.0;
  bool blocked = false;
  double blocked_at_s = -1.0;
};

// Drives the controller for `duration_s` at its period.
Run drive(LocalController& c, const Costmap& cm, KinematicBase& base, double duration_s) {
  Run run;
  double v = 0.0, w = 0.0;
  const double T = c.config().period_s;
  for (double t = 0.0; t < duration_s; t += T) {
    const auto out = c.compute(cm, base.pose, v, w);
    run.max_dv = std::max(run.max_dv, std::abs(out.v_mps - v));
    run.max_dw = std::max(run.max_dw, std::abs(out.omega_radps - w));
    run.max_abs_v = std::max(run.max_abs_v, std::abs(out.v_mps));
    run.max_abs_w = std::max(run.max_abs_w, std::abs(out.omega_radps));
    if (out.blocked && !run.blocked) run.blocked_at_s = t;
    run.blocked = run.blocked || out.blocked;
    v = out.v_mps;
    w = out.omega_radps;
    for (int k = 0; k < 10; ++k) base.step(v, w, T / 10);
    run.min_clearance_m = std::min(run.min_clearance_m, cm.clearance_m(lineup::geom::position(base.pose)));
  }
  return run;
}

}  // namespace

TEST_CASE("controller: follows a straight path within the speed and acceleration limits") {
  const auto m = lineup::nav::test::empty_room(8.0, 4.0);
  Costmap cm(m, {});
  ControllerConfig cfg;
  LocalController c(cfg);
  c.set_path(straight({1.0, 2.0}, {7.0, 2.0}));
  KinematicBase base;
  base.pose = {1.0, 2.0, 0.0};
  const Run run = drive(c, cm, base, 40.0);
  CHECK(base.pose.x_m == Approx(7.0).margin(0.1));
  CHECK(base.pose.y_m == Approx(2.0).margin(0.1));
  CHECK(run.max_abs_v <= cfg.max_v_mps + 1e-9);
  CHECK(run.max_abs_v > 0.19);  // and it does use the top speed
  CHECK(run.max_abs_w <= cfg.max_omega_radps + 1e-9);
  CHECK(run.max_dv <= cfg.accel_mps2 * cfg.period_s + 1e-9);
  CHECK(run.max_dw <= cfg.rot_accel_radps2 * cfg.period_s + 1e-9);
  CHECK_FALSE(run.blocked);
}

TEST_CASE("controller: a goal's lower speed limit holds") {
  const auto m = lineup::nav::test::empty_room(8.0, 4.0);
  Costmap cm(m, {});
  LocalController c({});
  c.set_path(straight({1.0, 2.0}, {7.0, 2.0}));
  KinematicBase base;
  base.pose = {1.0, 2.0, 0.0};
  double v = 0.0, w = 0.0;
  for (int i = 0; i < 100; ++i) {
    const auto out = c.compute(cm, base.pose, v, w, 0.1, 0.0);
    REQUIRE(out.v_mps <= 0.1 + 1e-9);
    v = out.v_mps;
    w = out.omega_radps;
    for (int k = 0; k < 10; ++k) base.step(v, w, 0.01);
  }
  CHECK(v == Approx(0.1).margin(0.011));
}

TEST_CASE("controller: turns on the spot toward a path behind it") {
  const auto m = lineup::nav::test::empty_room(8.0, 4.0);
  Costmap cm(m, {});
  LocalController c({});
  c.set_path(straight({4.0, 2.0}, {1.0, 2.0}));
  const Pose2 facing_away{4.0, 2.0, 0.0};
  const auto out = c.compute(cm, facing_away, 0.0, 0.0);
  CHECK(out.rotating);
  CHECK(out.v_mps == 0.0);
  CHECK(std::abs(out.omega_radps) > 0.0);
}

TEST_CASE("controller: stops for a wall of sensed points across the way, and reports blocked") {
  const auto m = lineup::nav::test::empty_room(8.0, 4.0);
  Costmap cm(m, {});
  std::vector<Vec2> wall;
  for (double y = 0.0; y <= 4.0; y += 0.05) wall.push_back({3.0, y});
  cm.add_points(wall, 0.0);
  ControllerConfig cfg;
  LocalController c(cfg);
  c.set_path(straight({1.0, 2.0}, {7.0, 2.0}));
  KinematicBase base;
  base.pose = {1.0, 2.0, 0.0};
  const Run run = drive(c, cm, base, 30.0);
  CHECK(run.blocked);
  CHECK(run.min_clearance_m > cm.config().robot_radius_m);
  CHECK(base.pose.x_m < 3.0 - cm.config().robot_radius_m);
  CHECK(base.pose.x_m > 2.0);  // it went as far as was safe
  CHECK(std::abs(base.v_mps) < 1e-6);
  CHECK(run.max_dv <= cfg.accel_mps2 * cfg.period_s + 1e-9);  // braking within the limits too
}

TEST_CASE("controller: passes a small obstacle beside the path without touching it") {
  const auto m = lineup::nav::test::empty_room(8.0, 4.0);
  Costmap cm(m, {});
  // A person's legs 0.3 m to the side of the path, half way.
  cm.add_points({{4.0, 2.3}, {4.1, 2.35}, {3.95, 2.4}}, 0.0);
  LocalController c({});
  c.set_path(straight({1.0, 2.0}, {7.0, 2.0}));
  KinematicBase base;
  base.pose = {1.0, 2.0, 0.0};
  const Run run = drive(c, cm, base, 45.0);
  CHECK(run.min_clearance_m > cm.config().robot_radius_m);
  CHECK(base.pose.x_m == Approx(7.0).margin(0.15));
}

TEST_CASE("controller: bad configuration is refused naming the field") {
  ControllerConfig cfg;
  cfg.max_v_mps = -1.0;
  CHECK_THROWS_WITH(LocalController(cfg), Catch::Contains("max_v_mps"));
  cfg = {};
  cfg.v_samples = 1;
  CHECK_THROWS_WITH(LocalController(cfg), Catch::Contains("v_samples"));
}
