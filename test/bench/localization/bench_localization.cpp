// Localisation benchmark: the MCL library (lineup::localization) fed by the simulator's world
// (lineup::sim, no DDS) on seeded drives from the lab through the corridor to the foyer of
// xavier_floor, with three people in line at the counter and the default ("typical") odometry
// noise. Each run starts the filter `--offset-m` and `--offset-deg` off the true start pose (a
// seeded direction), as the issue requires recovering from. Prints per run and over the batch:
//   * localisation error against ground truth, sampled at 10 Hz from the pose the component
//     would publish (last correction composed with the newest odometry): RMS and max of the
//     position and heading error, after the convergence time;
//   * the convergence time: from the start until the error is below 0.15 m and 5 degrees and
//     stays so for 2 s; "outside" counts the later samples beyond those bounds (blips);
//   * wall time per filter update (mean, p95, max) on this machine.
//
//   lineup_bench_localization [--runs N] [--seed S] [--particles P] [--particles-localized P]
//                             [--offset-m M] [--offset-deg D] [--max-sim-s S] [--scenario F] [--quick]
#include <CLI/CLI.hpp>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <ctime>
#include <numbers>
#include <vector>

#include "lineup/geom/geometry.hpp"
#include "lineup/localizer/mcl.hpp"
#include "lineup/sim/scenario.hpp"
#include "lineup/sim/world.hpp"
#include "percentile.hpp"
#include "sim_scans.hpp"
#include "waypoint_driver.hpp"

namespace geom = lineup::geom;
namespace loc = lineup::localizer;
namespace sim = lineup::sim;
using lineup::bench::percentile;

namespace {

constexpr double kDeg = std::numbers::pi / 180.0;

struct RunResult {
  double converge_s = -1.0;  // < 0: never within bounds to the end
  double rms_m = 0, max_m = 0, rms_deg = 0, max_deg = 0;
  double final_m = 0, final_deg = 0;
  int outside = 0;  // samples after convergence outside (0.15 m, 5 deg)
  bool localized_at_end = false;
  bool route_done = false;
  std::vector<double> update_ms;
  std::vector<double> update_cpu_ms;
};

double thread_cpu_ms() {
  timespec ts{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) * 1e3 + static_cast<double>(ts.tv_nsec) * 1e-6;
}

RunResult run_once(const sim::Scenario& base, std::uint64_t seed, int particles, int particles_localized,
                   double offset_m, double offset_deg, double max_sim_s) {
  sim::Scenario sc = base;
  sc.seed = seed;
  sc.robot.start = sc.places.pose("lab_home");
  sc.time_limit_s = max_sim_s + 10.0;
  sim::World world(sc);

  const geom::Pose2 told = lineup::test::offset_start(world.robot_state().pose, offset_m, offset_deg * kDeg,
                                                      seed * 7919 + 1);

  loc::MclParams mp;
  mp.particles = particles;
  mp.particles_localized = std::min(particles, particles_localized);
  loc::Mcl mcl(world.map(), mp, seed);
  mcl.initialize(told, 0.6, 25.0 * kDeg, world.odometry().pose);
  lineup::test::WaypointDriver driver(lineup::test::lab_corridor_foyer_route());

  struct Sample {
    double t_s, pos_m, head_rad;
    bool localized;
  };
  std::vector<Sample> samples;
  RunResult out;
  const auto steps_per_scan = static_cast<int>(std::lround(0.1 / sc.step_s));
  for (int step = 1; world.time_s() < max_sim_s; ++step) {
    if (step % 5 == 0) {  // 20 Hz control on the true pose (the test-side driver)
      const auto [v, w] = driver.command(world.robot_state().pose);
      world.command_velocity(v, w);
      if (driver.done()) out.route_done = true;
    }
    world.step();
    if (step % steps_per_scan != 0) continue;
    // 10 Hz: sonar and laser at the same instant; the filter updates when it moved enough.
    const geom::Pose2 odom = world.odometry().pose;
    if (mcl.update_due(odom)) {
      const auto sonar = lineup::test::sonar_scan(world.sonar_params(), world.sense_sonar());
      const auto laser = lineup::test::laser_scan(world.laser_params(), world.sense_laser());
      const auto t0 = std::chrono::steady_clock::now();
      const double c0 = thread_cpu_ms();
      mcl.update(odom, &sonar, &laser);
      out.update_cpu_ms.push_back(thread_cpu_ms() - c0);
      out.update_ms.push_back(std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count());
    }
    const geom::Pose2 est = geom::compose(mcl.X_MO(), odom);
    const geom::Pose2 truth = world.robot_state().pose;
    samples.push_back({world.time_s(), std::hypot(est.x_m - truth.x_m, est.y_m - truth.y_m),
                       std::abs(geom::wrap_angle(est.theta_rad - truth.theta_rad)), mcl.estimate().localized});
    if (out.route_done && samples.size() > 1) break;
  }
  // Convergence: the first sample from which the error stays below (0.15 m, 5 deg) for 2 s.
  auto ok = [](const Sample& x) { return x.pos_m < 0.15 && x.head_rad < 5.0 * kDeg; };
  std::size_t first_ok = samples.size();
  for (std::size_t i = 0; i < samples.size() && first_ok == samples.size(); ++i) {
    std::size_t j = i;
    while (j < samples.size() && ok(samples[j]) && samples[j].t_s < samples[i].t_s + 2.0) ++j;
    if (j < samples.size() && samples[j].t_s >= samples[i].t_s + 2.0) first_ok = i;
  }
  if (first_ok < samples.size()) out.converge_s = samples[first_ok].t_s;
  for (std::size_t i = first_ok; i < samples.size(); ++i) out.outside += ok(samples[i]) ? 0 : 1;
  double s2 = 0, h2 = 0;
  std::size_t n = 0;
  const std::size_t from = std::min(first_ok, samples.size());
  for (std::size_t i = from; i < samples.size(); ++i) {
    s2 += samples[i].pos_m * samples[i].pos_m;
    h2 += samples[i].head_rad * samples[i].head_rad;
    out.max_m = std::max(out.max_m, samples[i].pos_m);
    out.max_deg = std::max(out.max_deg, samples[i].head_rad / kDeg);
    ++n;
  }
  if (n > 0) {
    out.rms_m = std::sqrt(s2 / n);
    out.rms_deg = std::sqrt(h2 / n) / kDeg;
  }
  if (!samples.empty()) {
    out.final_m = samples.back().pos_m;
    out.final_deg = samples.back().head_rad / kDeg;
    out.localized_at_end = samples.back().localized;
  }
  return out;
}


}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"lineup_bench_localization: MCL error against ground truth on seeded simulated drives"};
  int runs = 10;
  std::uint64_t seed = 1;
  int particles = loc::MclParams{}.particles;
  int particles_localized = loc::MclParams{}.particles_localized;
  double offset_m = 0.5, offset_deg = 20.0, max_sim_s = 150.0;
  bool quick = false;
  std::string scenario = std::string(LINEUP_SOURCE_CONFIG_DIR) + "/scenarios/line_of_3.yaml";
  app.add_option("--runs", runs, "seeded drives")->check(CLI::Range(1, 1000));
  app.add_option("--seed", seed, "first seed");
  app.add_option("--particles", particles, "particles while not localized")->check(CLI::Range(10, 100000));
  app.add_option("--particles-localized", particles_localized, "particles while localized")
      ->check(CLI::Range(10, 100000));
  app.add_option("--offset-m", offset_m, "start position offset, m")->check(CLI::Range(0.0, 2.0));
  app.add_option("--offset-deg", offset_deg, "start heading offset, degrees")->check(CLI::Range(0.0, 90.0));
  app.add_option("--max-sim-s", max_sim_s, "simulated seconds per drive at most")->check(CLI::Range(1.0, 3600.0));
  app.add_option("--scenario", scenario, "scenario (people, noise); the robot starts at lab_home");
  app.add_flag("--quick", quick, "one short drive: a smoke test (no claims)");
  CLI11_PARSE(app, argc, argv);
  if (quick) {
    runs = 1;
    max_sim_s = 20.0;
  }

  const sim::Scenario base = sim::load_scenario(scenario);
  std::printf("scenario %s, %d particles (%d while localized), start off by %.2f m and %.1f deg, route lab -> corridor -> foyer\n",
              scenario.c_str(), particles, std::min(particles, particles_localized), offset_m, offset_deg);
  std::printf("%6s %10s %8s %8s %9s %9s %8s %9s %8s %10s %6s\n", "seed", "converge_s", "rms_m", "max_m", "rms_deg",
              "max_deg", "final_m", "final_deg", "outside", "localized", "route");
  std::vector<double> all_ms, all_cpu_ms, conv;
  double s2 = 0, h2 = 0, worst_m = 0, worst_deg = 0;
  int never = 0, not_localized = 0;
  for (int r = 0; r < runs; ++r) {
    const auto res = run_once(base, seed + static_cast<std::uint64_t>(r), particles, particles_localized, offset_m,
                              offset_deg, max_sim_s);
    std::printf("%6llu %10.1f %8.3f %8.3f %9.2f %9.2f %8.3f %9.2f %8d %10s %6s\n",
                static_cast<unsigned long long>(seed + r), res.converge_s, res.rms_m, res.max_m, res.rms_deg,
                res.max_deg, res.final_m, res.final_deg, res.outside, res.localized_at_end ? "yes" : "no",
                res.route_done ? "done" : "part");
    all_ms.insert(all_ms.end(), res.update_ms.begin(), res.update_ms.end());
    all_cpu_ms.insert(all_cpu_ms.end(), res.update_cpu_ms.begin(), res.update_cpu_ms.end());
    if (res.converge_s < 0) {
      ++never;
    } else {
      conv.push_back(res.converge_s);
    }
    if (!res.localized_at_end) ++not_localized;
    s2 += res.rms_m * res.rms_m;
    h2 += res.rms_deg * res.rms_deg;
    worst_m = std::max(worst_m, res.max_m);
    worst_deg = std::max(worst_deg, res.max_deg);
  }
  auto mean = [](const std::vector<double>& v) {
    double m = 0;
    for (double x : v) m += x;
    return v.empty() ? 0.0 : m / static_cast<double>(v.size());
  };
  auto max_of = [](const std::vector<double>& v) { return v.empty() ? 0.0 : *std::max_element(v.begin(), v.end()); };
  std::printf("batch: %d runs; position error RMS %.3f m, max %.3f m; heading error RMS %.2f deg, max %.2f deg "
              "(after convergence)\n",
              runs, std::sqrt(s2 / runs), worst_m, std::sqrt(h2 / runs), worst_deg);
  std::printf("convergence from the offset start: median %.1f s, max %.1f s; never converged: %d; not localized at "
              "the end: %d\n",
              percentile(conv, 0.5), max_of(conv), never, not_localized);
  std::printf("update time: %zu updates; CPU (this thread) mean %.2f ms, p95 %.2f ms, max %.2f ms; wall mean %.2f ms, "
              "p95 %.2f ms, max %.2f ms (this machine, as loaded as it is)\n",
              all_ms.size(), mean(all_cpu_ms), percentile(all_cpu_ms, 0.95), max_of(all_cpu_ms), mean(all_ms),
              percentile(all_ms, 0.95), max_of(all_ms));
  return never > 0 && !quick ? 1 : 0;
}
