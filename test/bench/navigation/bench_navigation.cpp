// Navigation benchmark (issue 5): planning time on the floor plan, time to goal against the
// straight-line lower bound (distance / max speed), success rate over a seeded batch, and the
// pose error against ground truth. The navigator's core (lineup::navigation) drives the
// simulator's World in process (no DDS), at the navigator's control period in simulated time,
// with the sonar ring and the laser stripe as obstacle input. The pose is dead reckoning from
// the known start (the localiser is not in this tree yet): its error is printed as that, not as
// localisation error.
//
//   lineup_bench_navigation [--runs N] [--seed S] [--quick] [--verbose]
#include <CLI/CLI.hpp>
#include <lineup/nav/navigator.hpp>
#include <lineup/sim/scenario.hpp>
#include <lineup/sim/sensors.hpp>
#include <lineup/sim/world.hpp>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <numeric>
#include <vector>

namespace nav = lineup::nav;
namespace sim = lineup::sim;
namespace geom = lineup::geom;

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
  bool bumped = false;
  double pose_err_sq_sum = 0.0;
  std::size_t pose_err_n = 0;
};

RunResult run(sim::Scenario scenario, const std::vector<Leg>& legs, bool verbose) {
  sim::World world(scenario);
  nav::NavigatorConfig cfg;
  nav::Navigator navigator(world.map(), cfg);
  const geom::Pose2 start = world.robot_state().pose;  // the known start pose
  const auto sonar_poses = sim::sonar_geometry(world.sonar_params());
  const double period_s = cfg.controller.period_s;
  const int steps_per_tick = static_cast<int>(std::lround(period_s / scenario.step_s));
  RunResult result;
  std::uint32_t id = 0;
  for (const Leg& leg : legs) {
    LegResult lr;
    const geom::Pose2 truth0 = world.robot_state().pose;
    lr.lower_bound_s = geom::norm(geom::position(leg.target) - geom::position(truth0)) / cfg.controller.max_v_mps;
    const double t0 = world.time_s();
    nav::Goal goal;
    goal.id = ++id;
    goal.target_W = leg.target;
    const auto pose = [&] { return geom::compose(start, world.odometry().pose); };
    const nav::Status s = navigator.go(goal, pose(), world.time_s());
    if (s.state != nav::GoalState::kAccepted) {
      lr.why = "rejected: " + s.reason;
      result.legs.push_back(lr);
      return result;
    }
    lr.path_m = s.distance_remaining_m;
    int tick = 0;
    while (navigator.active() && !world.time_up()) {
      // Sensors at 10 Hz (every tick here, as the navigator's period is 0.1 s).
      const geom::Pose2 X = pose();
      std::vector<geom::Vec2> pts;
      const auto sonar = world.sense_sonar();
      for (std::size_t i = 0; i < sonar.ranges_m.size() && i < sonar_poses.size(); ++i) {
        const double r = sonar.ranges_m[i];
        if (!std::isfinite(r) || r > 2.5) continue;
        const auto& S = sonar_poses[i];
        pts.push_back(geom::to_world(X, geom::Vec2{S.x_m, S.y_m} + r * geom::unit(S.theta_rad)));
      }
      const auto laser = world.sense_laser();
      const auto& lp = world.laser_params();
      for (std::size_t i = 0; i < laser.ranges_m.size(); ++i) {
        const double r = laser.ranges_m[i];
        if (!std::isfinite(r) || r > 2.5) continue;
        const double a = sim::laser_ray_bearing_rad(lp, static_cast<int>(i));
        pts.push_back(geom::to_world(X, lp.mount_R + r * geom::unit(a)));
      }
      navigator.add_obstacles(pts, world.time_s());
      const nav::Command c = navigator.tick(X, world.time_s(), world.bump_bits() != 0);
      world.command_velocity(c.v_mps, c.omega_radps);
      for (int k = 0; k < steps_per_tick; ++k) {
        world.step();
        if (world.bump_bits() != 0) result.bumped = true;
      }
      const geom::Pose2 truth = world.robot_state().pose;
      const geom::Pose2 est = pose();
      result.pose_err_sq_sum += std::pow(est.x_m - truth.x_m, 2) + std::pow(est.y_m - truth.y_m, 2);
      ++result.pose_err_n;
      ++tick;
      if (verbose && tick % 100 == 0) {
        std::printf("  t %7.1f s  truth (%.2f, %.2f, %.2f)  estimate (%.2f, %.2f, %.2f)  %s  remaining %.1f m  "
                    "points %zu  replans %zu\n",
                    world.time_s(), truth.x_m, truth.y_m, truth.theta_rad, est.x_m, est.y_m, est.theta_rad,
                    nav::to_string(navigator.status().state), navigator.status().distance_remaining_m,
                    navigator.costmap().point_count(), navigator.replans());
      }
    }
    lr.time_s = world.time_s() - t0;
    lr.ok = navigator.status().state == nav::GoalState::kSucceeded && !result.bumped;
    if (!lr.ok) lr.why = std::string(nav::to_string(navigator.status().state)) + ": " + navigator.status().reason;
    result.legs.push_back(lr);
    if (!lr.ok) return result;
  }
  return result;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"Navigation benchmark: planning time, time to goal vs the straight-line bound, success rate"};
  int runs = 5;
  std::uint64_t seed = 1;
  bool quick = false;
  bool verbose = false;
  app.add_option("--runs", runs, "seeded runs of the route")->check(CLI::Range(1, 1000));
  app.add_option("--seed", seed, "seed of the first run (then seed+1, ...)");
  app.add_flag("--quick", quick, "smoke run: one run of one short leg, few planning repeats");
  app.add_flag("--verbose", verbose, "print the robot's state every 10 s of simulated time");
  CLI11_PARSE(app, argc, argv);
  if (quick) runs = 1;

  const std::string scenario_file = LINEUP_BENCH_SCENARIO;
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
  int successes = 0;
  std::vector<double> ratios;
  double err_sq = 0.0;
  std::size_t err_n = 0;
  for (int k = 0; k < runs; ++k) {
    sim::Scenario s = base;
    s.seed = seed + static_cast<std::uint64_t>(k);
    const RunResult r = run(s, legs, verbose);
    bool ok = r.legs.size() == legs.size() && !r.bumped;
    for (std::size_t i = 0; i < r.legs.size(); ++i) {
      const auto& l = r.legs[i];
      ok = ok && l.ok;
      std::printf("seed %llu  %-26s %s  time %6.1f s  bound %6.1f s  ratio %.2f  path %.1f m%s%s\n",
                  static_cast<unsigned long long>(s.seed), legs[i].name, l.ok ? "ok  " : "FAIL", l.time_s,
                  l.lower_bound_s, l.lower_bound_s > 0 ? l.time_s / l.lower_bound_s : 0.0, l.path_m,
                  l.why.empty() ? "" : "  ", l.why.c_str());
      if (l.ok) ratios.push_back(l.time_s / l.lower_bound_s);
    }
    if (r.bumped) std::printf("seed %llu  BUMPED\n", static_cast<unsigned long long>(s.seed));
    successes += ok ? 1 : 0;
    err_sq += r.pose_err_sq_sum;
    err_n += r.pose_err_n;
  }
  const double mean_ratio = ratios.empty() ? 0.0 : std::accumulate(ratios.begin(), ratios.end(), 0.0) / ratios.size();
  std::printf("success %d / %d runs (%zu legs each, no bump)\n", successes, runs, legs.size());
  std::printf("time to goal / straight-line bound (distance / %.2f m/s): mean %.2f over %zu legs\n",
              nav::ControllerConfig{}.max_v_mps, mean_ratio, ratios.size());
  std::printf("localisation error RMS: n/a (no localiser in this tree); dead-reckoning pose (the stand-in) "
              "error RMS vs ground truth %.3f m\n",
              err_n ? std::sqrt(err_sq / err_n) : 0.0);
  return successes == runs ? 0 : 2;
}
