// Navigation benchmark (issue 5): planning time on the floor plan, time to goal against the
// straight-line lower bound (distance / max speed), success and bumps per run over a seeded
// batch, and the localisation error against ground truth. The navigator's core
// (lineup::navigation) drives the simulator's World in process (no DDS) at the navigator's
// control period in simulated time, with the sonar ring and the laser stripe as obstacle input;
// the pose it gets is the localiser's (lineup::localization, MCL on odometry + sonar + laser
// against the map, as the localizer component runs it: updates after 0.1 m or 10 degrees, the
// pose between updates X_MO * X_OB), started from the known start pose or --offset-m /
// --offset-deg off it (in a seeded direction).
//
//   lineup_bench_navigation [--runs N] [--seed S] [--offset-m M] [--offset-deg D] [--scenario F]
//                           [--quick] [--verbose]
#include <CLI/CLI.hpp>
#include <lineup/nav/navigator.hpp>
#include <lineup/sim/scenario.hpp>
#include <lineup/sim/sensors.hpp>
#include <lineup/sim/world.hpp>
#include <lineup/localizer/mcl.hpp>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <numbers>
#include <numeric>
#include <string>
#include <vector>

#include "percentile.hpp"
#include "sim_scans.hpp"

namespace nav = lineup::nav;
namespace sim = lineup::sim;
using lineup::bench::percentile;
namespace geom = lineup::geom;
namespace loc = lineup::localizer;

namespace {

struct Leg {
  const char* name;
  geom::Pose2 target;
};

struct LegResult {
  bool ok = false;
  double time_s = 0.0, lower_bound_s = 0.0, path_m = 0.0;
  std::string why;
};

struct RunResult {
  std::vector<LegResult> legs;
  int bumps = 0;  // ticks with a bump panel pressed
  double pose_err_sq_sum = 0.0, pose_err_max_m = 0.0;
  double head_err_sq_sum = 0.0, head_err_max_rad = 0.0;
  std::size_t pose_err_n = 0;
  std::size_t not_localized_n = 0;  // samples not localized after the first localized one
  double localized_after_s = -1.0;  // the first localized estimate, s after the start
  std::vector<double> tick_ms;       // wall time of each navigator tick (control, and replanning)
};


constexpr double kDeg = std::numbers::pi / 180.0;

RunResult run(sim::Scenario scenario, const std::vector<Leg>& legs, double offset_m, double offset_deg, bool verbose) {
  sim::World world(scenario);
  nav::NavigatorConfig cfg;
  nav::Navigator navigator(world.map(), cfg);
  const auto sonar_poses = sim::sonar_geometry(world.sonar_params());
  const double period_s = cfg.controller.period_s;
  const int steps_per_tick = static_cast<int>(std::lround(period_s / scenario.step_s));

  // The localiser, told the start pose (offset in a seeded direction, if asked).
  const geom::Pose2 told =
      lineup::test::offset_start(world.robot_state().pose, offset_m, offset_deg * kDeg, scenario.seed * 7919 + 3);
  const loc::MclParams mp;
  loc::Mcl mcl(world.map(), mp, scenario.seed);
  mcl.initialize(told, 0.6, 25.0 * kDeg, world.odometry().pose);  // the component's initial spread
  const auto pose = [&] { return geom::compose(mcl.X_MO(), world.odometry().pose); };
  RunResult result;
  // Sonar and laser at 10 Hz (every tick, as the navigator's period is 0.1 s): the filter
  // updates when it moved enough; the navigator gets the points placed by the current pose.
  std::vector<geom::Vec2> pts;
  const auto sense = [&] {
    const auto sonar = world.sense_sonar();
    const auto laser = world.sense_laser();
    const geom::Pose2 odom = world.odometry().pose;
    if (mcl.update_due(odom)) {
      const auto ss = lineup::test::sonar_scan(world.sonar_params(), sonar);
      const auto ls = lineup::test::laser_scan(world.laser_params(), laser);
      mcl.update(odom, &ss, &ls);
    }
    const geom::Pose2 X = pose();
    pts.clear();
    for (std::size_t i = 0; i < sonar.ranges_m.size() && i < sonar_poses.size(); ++i) {
      const double r = sonar.ranges_m[i];
      if (!std::isfinite(r) || r > 2.5) continue;
      const auto& S = sonar_poses[i];
      pts.push_back(geom::to_world(X, geom::Vec2{S.x_m, S.y_m} + r * geom::unit(S.theta_rad)));
    }
    const auto& lp = world.laser_params();
    for (std::size_t i = 0; i < laser.ranges_m.size(); ++i) {
      const double r = laser.ranges_m[i];
      if (!std::isfinite(r) || r > 2.5) continue;
      const double b = sim::laser_ray_bearing_rad(lp, static_cast<int>(i));
      pts.push_back(geom::to_world(X, lp.mount_R + r * geom::unit(b)));
    }
    navigator.add_obstacles(pts, world.time_s());
  };
  const auto record = [&] {
    const geom::Pose2 truth = world.robot_state().pose;
    const geom::Pose2 est = pose();
    const double e2 = std::pow(est.x_m - truth.x_m, 2) + std::pow(est.y_m - truth.y_m, 2);
    const double eh = std::abs(geom::wrap_angle(est.theta_rad - truth.theta_rad));
    result.pose_err_sq_sum += e2;
    result.pose_err_max_m = std::max(result.pose_err_max_m, std::sqrt(e2));
    result.head_err_sq_sum += eh * eh;
    result.head_err_max_rad = std::max(result.head_err_max_rad, eh);
    if (result.localized_after_s < 0.0 && mcl.estimate().localized) result.localized_after_s = world.time_s();
    if (result.localized_after_s >= 0.0 && !mcl.estimate().localized) ++result.not_localized_n;
    ++result.pose_err_n;
  };
  // The first scans: the filter's first update (the navigator component, too, starts on the
  // first nav/pose, localized or not).
  sense();
  for (int k = 0; k < steps_per_tick; ++k) world.step();
  std::uint32_t id = 0;
  for (const Leg& leg : legs) {
    LegResult lr;
    const geom::Pose2 truth0 = world.robot_state().pose;
    lr.lower_bound_s = geom::norm(geom::position(leg.target) - geom::position(truth0)) / cfg.controller.max_v_mps;
    const double t0 = world.time_s();
    nav::Goal goal;
    goal.id = ++id;
    goal.target_W = leg.target;
    const nav::Status s = navigator.go(goal, pose(), world.time_s());
    if (s.state != nav::GoalState::kAccepted) {
      lr.why = "rejected: " + s.reason;
      result.legs.push_back(lr);
      return result;
    }
    lr.path_m = s.distance_remaining_m;
    int tick = 0;
    while (navigator.active() && !world.time_up()) {
      sense();
      const geom::Pose2 X = pose();
      const auto t_tick = std::chrono::steady_clock::now();
      const nav::Command c = navigator.tick(X, world.time_s(), world.bump_bits() != 0);
      result.tick_ms.push_back(
          std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t_tick).count());
      world.command_velocity(c.v_mps, c.omega_radps);
      for (int k = 0; k < steps_per_tick; ++k) {
        world.step();
        if (world.bump_bits() != 0) ++result.bumps;
      }
      record();
      ++tick;
      if (verbose && tick % 100 == 0) {
        const geom::Pose2 truth = world.robot_state().pose;
        const geom::Pose2 est = pose();
        std::printf("  t %7.1f s  truth (%.2f, %.2f, %.2f)  estimate (%.2f, %.2f, %.2f) %s  %s  remaining %.1f m  "
                    "points %zu  replans %zu\n",
                    world.time_s(), truth.x_m, truth.y_m, truth.theta_rad, est.x_m, est.y_m, est.theta_rad,
                    mcl.estimate().localized ? "localized" : mcl.estimate().reason.c_str(),
                    nav::to_string(navigator.status().state), navigator.status().distance_remaining_m,
                    navigator.costmap().point_count(), navigator.replans());
      }
    }
    lr.time_s = world.time_s() - t0;
    lr.ok = navigator.status().state == nav::GoalState::kSucceeded && result.bumps == 0;
    if (!lr.ok) lr.why = std::string(nav::to_string(navigator.status().state)) + ": " + navigator.status().reason;
    result.legs.push_back(lr);
    if (!lr.ok) return result;
  }
  return result;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"Navigation benchmark: planning time, localisation error, time to goal vs the straight-line bound, "
               "success and bumps per run"};
  int runs = 5;
  std::uint64_t seed = 1;
  double offset_m = 0.0, offset_deg = 0.0;
  bool quick = false;
  bool verbose = false;
  std::string scenario_file = LINEUP_BENCH_SCENARIO;
  app.add_option("--runs", runs, "seeded runs of the route")->check(CLI::Range(1, 1000));
  app.add_option("--seed", seed, "seed of the first run (then seed+1, ...)");
  app.add_option("--offset-m", offset_m, "the localiser's start pose this far off the truth, m")
      ->check(CLI::Range(0.0, 1.0));
  app.add_option("--offset-deg", offset_deg, "... and this far off in heading, degrees")->check(CLI::Range(0.0, 45.0));
  app.add_option("--scenario", scenario_file, "scenario (people, noise); the robot starts at its start pose");
  app.add_flag("--quick", quick, "smoke run: one run of one short leg, few planning repeats");
  app.add_flag("--verbose", verbose, "print the robot's state every 10 s of simulated time");
  CLI11_PARSE(app, argc, argv);
  if (quick) runs = 1;

  sim::Scenario base = sim::load_scenario(scenario_file);
  const auto& places = base.places;

  // Planning time on the floor plan: the lab's home to the point of service.
  {
    nav::Costmap cm(base.map, {});
    const auto a = places.pose("lab_home");
    const auto b = places.pose("point_of_service");
    std::vector<double> ms;
    nav::PlanResult r;
    for (int i = 0; i < (quick ? 2 : 20); ++i) {
      const auto t0 = std::chrono::steady_clock::now();
      r = nav::plan_path(cm, geom::position(a), geom::position(b));
      ms.push_back(std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count());
    }
    std::sort(ms.begin(), ms.end());
    if (!r.plan) {
      std::printf("planning failed: %s\n", r.reason.c_str());
      return 1;
    }
    std::printf("planning lab_home -> point_of_service on %s (%d x %d cells): median %.1f ms, max %.1f ms over %zu; "
                "path %.2f m (straight line %.2f m), %zu expansions\n",
                base.map.name.c_str(), base.map.width, base.map.height, ms[ms.size() / 2], ms.back(), ms.size(),
                r.plan->length_m, geom::norm(geom::position(b) - geom::position(a)), r.plan->expansions);
  }

  std::vector<Leg> legs = {{"lab -> corridor", {12.5, 10.0, 0.0}}};
  if (!quick) {
    legs.push_back({"corridor -> foyer", {20.0, 12.0, 0.0}});
    legs.push_back({"foyer -> line_approach", places.pose("line_approach")});
    legs.push_back({"line_approach -> lab_home", places.pose("lab_home")});
  }
  std::printf("scenario %s; localiser started %.2f m and %.1f deg off the true start\n", scenario_file.c_str(),
              offset_m, offset_deg);
  int successes = 0, bumped_runs = 0;
  std::vector<double> ratios;
  double err_sq = 0.0, head_sq = 0.0, err_max = 0.0, head_max = 0.0;
  std::size_t err_n = 0, not_localized_n = 0;
  std::vector<double> tick_ms;
  for (int k = 0; k < runs; ++k) {
    sim::Scenario s = base;
    s.seed = seed + static_cast<std::uint64_t>(k);
    const RunResult r = run(s, legs, offset_m, offset_deg, verbose);
    bool ok = r.legs.size() == legs.size() && r.bumps == 0;
    const auto sd = static_cast<unsigned long long>(s.seed);
    for (std::size_t i = 0; i < r.legs.size(); ++i) {
      const auto& l = r.legs[i];
      ok = ok && l.ok;
      std::printf("seed %llu  %-26s %s  time %6.1f s  bound %6.1f s  ratio %.2f  path %.1f m%s%s\n", sd,
                  legs[i].name, l.ok ? "ok  " : "FAIL", l.time_s, l.lower_bound_s,
                  l.lower_bound_s > 0 ? l.time_s / l.lower_bound_s : 0.0, l.path_m, l.why.empty() ? "" : "  ",
                  l.why.c_str());
      if (l.ok) ratios.push_back(l.time_s / l.lower_bound_s);
    }
    const double n = static_cast<double>(std::max<std::size_t>(1, r.pose_err_n));
    std::printf("seed %llu  run %s  bumps %d  localized after %.1f s  localisation RMS %.3f m (max %.3f m), "
                "%.2f deg (max %.2f deg)  then not localized in %zu of %zu samples\n",
                sd, ok ? "ok" : "FAILED", r.bumps, r.localized_after_s, std::sqrt(r.pose_err_sq_sum / n),
                r.pose_err_max_m, std::sqrt(r.head_err_sq_sum / n) / kDeg, r.head_err_max_rad / kDeg,
                r.not_localized_n, r.pose_err_n);
    successes += ok ? 1 : 0;
    bumped_runs += r.bumps > 0 ? 1 : 0;
    err_sq += r.pose_err_sq_sum;
    head_sq += r.head_err_sq_sum;
    err_max = std::max(err_max, r.pose_err_max_m);
    head_max = std::max(head_max, r.head_err_max_rad);
    err_n += r.pose_err_n;
    not_localized_n += r.not_localized_n;
    tick_ms.insert(tick_ms.end(), r.tick_ms.begin(), r.tick_ms.end());
  }
  const double mean_ratio = ratios.empty() ? 0.0 : std::accumulate(ratios.begin(), ratios.end(), 0.0) / ratios.size();
  const double max_ratio = ratios.empty() ? 0.0 : *std::max_element(ratios.begin(), ratios.end());
  std::printf("success %d / %d runs (%zu legs each), runs with a bump: %d\n", successes, runs, legs.size(), bumped_runs);
  std::printf("time to goal / straight-line bound (distance / %.2f m/s): mean %.2f, max %.2f over %zu legs\n",
              nav::ControllerConfig{}.max_v_mps, mean_ratio, max_ratio, ratios.size());
  const double n = static_cast<double>(std::max<std::size_t>(1, err_n));
  std::printf("localisation error vs ground truth while driving (10 Hz): RMS %.3f m, max %.3f m; heading RMS %.2f deg, "
              "max %.2f deg; once localized, not localized in %zu of %zu samples\n",
              std::sqrt(err_sq / n), err_max, std::sqrt(head_sq / n) / kDeg, head_max / kDeg, not_localized_n, err_n);
  std::printf("navigator tick (control, and the replanning due in it) wall time: %zu ticks, median %.2f ms, p99 %.2f ms, "
              "max %.1f ms (this machine, as loaded as it is)\n",
              tick_ms.size(), percentile(tick_ms, 0.5), percentile(tick_ms, 0.99),
              tick_ms.empty() ? 0.0 : *std::max_element(tick_ms.begin(), tick_ms.end()));
  return successes == runs ? 0 : 2;
}
