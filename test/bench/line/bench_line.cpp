// stand_in_line trials in the simulator's world, closed loop and without DDS: the behaviour
// (lineup::line::Behavior) drives the World's robot; it sees people through the TEST-ONLY fake
// detector (ground truth with noise, field of view, occlusion and misses: support/
// fake_detector.hpp; NOT the rendered stereo pipeline), its pose is dead reckoning (start pose +
// the World's noisy odometry), its ranges are the World's sonar and laser. Each trial is judged
// on the World's ground truth:
//   joined    the World counts the robot in line (or at the head of an empty line)
//   no cut-in nobody who stands ahead of the robot queued behind it in the World's order (the
//             World itself takes the robot in only behind its last member)
//   spacing   its distance to the one ahead lies in their closest..farthest band
//   no bump   no bump panel was ever pressed
// and succeeds when all four hold. Prints the success per scenario and overall for the behaviour
// as built and in paper mode, side by side, and the real-time factor.
//
//   lineup_bench_line [--seeds N] [--scenario NAME ...] [--quick]
#include <CLI/CLI.hpp>

#include <lineup/line_model/line_model.hpp>
#include <lineup/stand_in_line/behavior.hpp>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <map>
#include <set>
#include <string>
#include <vector>

#include "lineup/sim/geometry.hpp"
#include "lineup/sim/scenario.hpp"
#include "lineup/sim/world.hpp"
#include "support/fake_detector.hpp"

namespace ln = lineup::line;
namespace sim = lineup::sim;

namespace {

ln::Pose2 to_line(const sim::Pose2& p) { return {p.x_m, p.y_m, p.theta_rad}; }

struct Outcome {
  bool joined = false, no_cut_in = false, spacing = false, no_bump = true;
  bool ok() const { return joined && no_cut_in && spacing && no_bump; }
  std::string why;
  double sim_s = 0.0;
};

Outcome trial(sim::Scenario s, std::uint64_t seed, bool paper_mode) {
  s.seed = seed;
  s.time_limit_s = std::min(s.time_limit_s, 400.0);
  sim::World w(s);
  ln::BehaviorConfig cfg;
  cfg.paper_mode = paper_mode;
  ln::Behavior b(cfg);
  ln::testing::FakeDetector det({}, seed * 7919 + 1);
  const sim::Pose2 start = s.robot.start;
  const sim::Pose2 pos = s.places.pose("point_of_service");
  const ln::Pose2 task{pos.x_m, pos.y_m, sim::wrap_angle(pos.theta_rad + ln::kPi)};
  b.start(task, 0.0);
  const auto sonar_geo = sim::sonar_geometry(w.sonar_params());
  const auto& laser = w.laser_params();
  double pan = 0.0, pan_cmd = 0.0;
  std::set<std::uint32_t> ahead_at_join;
  bool reported = false;
  double still_since = -1.0;
  ln::State last_state = ln::State::kIdle;
  std::string last_detail;
  Outcome out;
  for (long k = 0; !w.time_up(); ++k) {
    w.step();
    const double t = w.time_s();
    if (w.bump_bits() != 0) out.no_bump = false;
    pan += std::clamp(pan_cmd - pan, -1.5 * s.step_s, 1.5 * s.step_s);
    if (k % 10 != 0) continue;  // 10 Hz control and ranges
    const ln::Pose2 X = ln::compose(to_line(start), to_line(w.odometry().pose));
    ln::RangePoints r;
    r.sonar_valid = r.laser_valid = true;
    const auto sonar = w.sense_sonar();
    for (std::size_t i = 0; i < sonar.ranges_m.size() && i < sonar_geo.size(); ++i) {
      if (!std::isfinite(sonar.ranges_m[i])) continue;
      const auto& g = sonar_geo[i];
      r.sonar_R.push_back({g.x_m + sonar.ranges_m[i] * std::cos(g.theta_rad),
                           g.y_m + sonar.ranges_m[i] * std::sin(g.theta_rad)});
    }
    const auto scan = w.sense_laser();
    for (int i = 0; i < static_cast<int>(scan.ranges_m.size()); ++i) {
      if (!std::isfinite(scan.ranges_m[static_cast<std::size_t>(i)])) continue;
      const double a = sim::laser_ray_bearing_rad(laser, i), d = scan.ranges_m[static_cast<std::size_t>(i)];
      r.laser_R.push_back({laser.mount_R.x_m + d * std::cos(a), laser.mount_R.y_m + d * std::sin(a)});
    }
    b.on_ranges(r);
    if (k % 20 == 0) {  // 5 Hz camera
      std::vector<ln::testing::TruePerson> people;
      for (const auto& p : w.people()) people.push_back({to_line(p.pose), p.id});
      const auto seen = det.detect(people, to_line(w.robot_state().pose), pan);
      b.on_people(t, X, pan, seen);
    }
    const ln::Command c = b.step(t, X, pan, std::abs(pan - pan_cmd) > 1e-3);
    w.command_velocity(c.drive ? c.v_mps : 0.0, c.drive ? c.omega_radps : 0.0);
    if (c.head_pan_rad) pan_cmd = std::clamp(*c.head_pan_rad, -2.7, 2.7);
    if (c.say) w.hear(*c.say);
    const ln::State st = b.state();
    if (std::getenv("LINE_BENCH_DEBUG") && (st != last_state || b.detail() != last_detail)) {
      const auto rp = w.robot_state().pose;
      std::printf("    %7.1f %-10s robot (%.2f, %.2f) %s\n", t, ln::to_string(st), rp.x_m, rp.y_m, b.detail().c_str());
      last_state = st;
      last_detail = b.detail();
    }
    if ((st == ln::State::kInLine || st == ln::State::kAtHead) && !reported) {
      reported = true;
      for (const auto& m : w.line()) {
        if (!m.is_robot) ahead_at_join.insert(m.id);
      }
    }
    if (st == ln::State::kFailed) {
      out.why = "failed: " + b.detail();
      break;
    }
    const bool still = std::abs(w.robot_state().v_mps) < 0.01 && std::abs(w.robot_state().omega_rad_s) < 0.01;
    if (reported && still && (st == ln::State::kInLine || st == ln::State::kAtHead)) {
      if (still_since < 0.0) still_since = t;
      if (t - still_since > 5.0) break;
    } else {
      still_since = -1.0;
    }
  }
  out.sim_s = w.time_s();
  const int ri = w.robot_line_index();
  out.joined = reported && ri >= 0;
  if (!reported && out.why.empty()) out.why = "never in line: " + std::string(ln::to_string(b.state())) + ": " + b.detail();
  if (reported && ri < 0) out.why = "the World does not count it in line";
  if (out.joined) {
    out.no_cut_in = true;
    const auto& line = w.line();
    for (std::size_t k = static_cast<std::size_t>(ri) + 1; k < line.size(); ++k) {
      if (ahead_at_join.count(line[k].id) && w.person(line[k].id)->line_index >= 0 &&
          w.line_path().project(sim::position(w.person(line[k].id)->pose)) <
              w.line_path().project(sim::position(w.robot_state().pose))) {
        out.no_cut_in = false;
        out.why = "stands ahead of the robot but queued behind it: person " + std::to_string(line[k].id);
      }
    }
    if (ri == 0) {
      out.spacing = true;  // the head: nobody to space from
    } else {
      const sim::Spacing band = w.spacing_bounds(static_cast<std::size_t>(ri));
      const sim::Pose2 a = w.person(line[static_cast<std::size_t>(ri) - 1].id)->pose;
      const double gap = sim::norm(sim::position(a) - sim::position(w.robot_state().pose));
      out.spacing = gap >= band.closest_m && gap <= band.farthest_m;
      if (!out.spacing) {
        char buf[128];
        std::snprintf(buf, sizeof buf, "spacing %.2f m outside %.2f..%.2f", gap, band.closest_m, band.farthest_m);
        out.why = buf;
      }
    }
  }
  if (!out.no_bump) out.why += out.why.empty() ? "bumped" : ", bumped";
  if (std::getenv("LINE_BENCH_DEBUG") && !out.ok()) {
    const auto rp = w.robot_state().pose;
    std::printf("    t %.1f robot (%.2f, %.2f) state %s: %s\n", w.time_s(), rp.x_m, rp.y_m, ln::to_string(b.state()),
                b.detail().c_str());
    for (const auto& m : w.line()) {
      const sim::Pose2 p = m.is_robot ? rp : w.person(m.id)->pose;
      std::printf("    line: %s %u at (%.2f, %.2f)\n", m.is_robot ? "robot" : "person", m.id, p.x_m, p.y_m);
    }
    for (const auto& e : w.events()) std::printf("    %8.1f %s\n", e.time_ns * 1e-9, e.text.c_str());
  }
  return out;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"stand_in_line trials in the simulator's world (closed loop, no DDS, fake detector)"};
  int seeds = 10;
  bool quick = false, verbose = false;
  std::vector<std::string> names{"empty_counter", "line_of_3",   "line_of_6",          "curved_line",
                                 "late_joiner",   "bystander_near_end", "mixed_orientations", "varied_bodies"};
  app.add_option("--seeds", seeds, "seeds per scenario and mode")->check(CLI::Range(1, 1000));
  app.add_option("--scenario", names, "scenario names under config/scenarios");
  app.add_flag("--quick", quick, "smoke run: 1 seed of 3 scenarios");
  app.add_flag("-v,--verbose", verbose, "print every failed trial");
  CLI11_PARSE(app, argc, argv);
  if (quick) {
    seeds = 1;
    names = {"empty_counter", "line_of_3", "late_joiner"};
  }
  std::printf("%-20s %10s %10s   (success out of %d seeds each)\n", "scenario", "improved", "paper", seeds);
  int total[2] = {0, 0}, n = 0;
  double sim_s = 0.0;
  const auto t0 = std::chrono::steady_clock::now();
  for (const auto& name : names) {
    const sim::Scenario s = sim::load_scenario(std::string(LINEUP_SOURCE_CONFIG_DIR) + "/scenarios/" + name + ".yaml");
    int ok[2] = {0, 0};
    for (int seed = 1; seed <= seeds; ++seed) {
      for (int mode = 0; mode < 2; ++mode) {
        const Outcome o = trial(s, static_cast<std::uint64_t>(seed), mode == 1);
        sim_s += o.sim_s;
        if (o.ok()) {
          ++ok[mode];
        } else if (verbose) {
          std::printf("  %s seed %d %s: %s\n", name.c_str(), seed, mode ? "paper" : "improved", o.why.c_str());
        }
      }
      ++n;
    }
    total[0] += ok[0];
    total[1] += ok[1];
    std::printf("%-20s %9.0f%% %9.0f%%\n", name.c_str(), 100.0 * ok[0] / seeds, 100.0 * ok[1] / seeds);
  }
  const double wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  std::printf("%-20s %9.1f%% %9.1f%%   (%d trials per mode)\n", "overall", 100.0 * total[0] / n, 100.0 * total[1] / n, n);
  std::printf("simulated %.0f s in %.1f s wall: real-time factor %.0f\n", sim_s, wall_s, sim_s / wall_s);
  return quick && (total[0] == 0) ? 1 : 0;
}
