// lineup_bench_errand_trials: the coffee errand, many times, judged against ground truth (issue 6).
//
// Each trial is one `lineup_host` process running the whole errand deployment (by default
// config/sim_coffee.yaml: simulator, drivers, rendered stereo, people detection, localisation,
// navigation, stand_in_line, cup detection, errand) on a scenario family with its own seed, in a
// DDS domain and shared-memory directory of its own. This program orders the coffee the way
// `lineup order coffee` does, watches errand/status, line/status and the simulator's ground truth
// (allowed here: this is an evaluation tool), stops the host by its PID, and judges:
//   success = the errand reports DONE, and by the world's own rule the robot joined the line
//             (sim/ground_truth robot_line_index >= 0) without ever being given a place ahead of
//             people who were already in line (no cutting in), was served, got the cup, came back
//             to within --return-tolerance-m of where it started, and no bump panel was pressed.
// Prints success per family and overall, side by side for "paper mode" (the improvements beyond
// the paper switched off) and the full behaviour, the simulated/wall time ratio, and the reason
// for every failure; each failed trial keeps its deployment, host log and trace PNG in --out.
//
//   lineup_bench_errand_trials --trials 200 --modes both --out /tmp/trials
#include <fcntl.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>
#include <yaml-cpp/yaml.h>

#include <CLI/CLI.hpp>
#include <algorithm>
#include <array>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <map>
#include <mutex>
#include <optional>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include <lineup/core/header.hpp>
#include <lineup/line_model/line_model.hpp>
#include <lineup/map/occupancy_map.hpp>
#include <lineup/topics.hpp>

#include "support/observer.hpp"

extern char** environ;

namespace {

namespace fs = std::filesystem;
namespace msg = lineup::msg;
namespace topics = lineup::topics;
using namespace std::chrono_literals;
using SteadyClock = std::chrono::steady_clock;

std::atomic<bool> g_interrupted{false};
extern "C" void on_signal(int) { g_interrupted = true; }

// The scenario families of issue 6 and the scenario file each one varies by seed.
const std::vector<std::pair<std::string, std::string>> kFamilies = {
    {"empty", "scenarios/empty_counter.yaml"},     {"short", "scenarios/line_of_3.yaml"},
    {"long", "scenarios/line_of_6.yaml"},          {"curved", "scenarios/curved_line.yaml"},
    {"late_joiner", "scenarios/late_joiner.yaml"}, {"bystander", "scenarios/bystander_near_end.yaml"},
    {"mixed", "scenarios/mixed_orientations.yaml"}, {"varied", "scenarios/varied_bodies.yaml"},
    {"moving", "scenarios/line_moving.yaml"},
};

struct Options {
  fs::path source_dir;
  fs::path host_exe;
  fs::path deployment;
  fs::path out_dir = "errand_trials";
  std::vector<std::string> families;
  std::string modes = "full";  // full | paper | both
  int trials = 18;
  // One more trial than cores: a trial is a chain of executors handing each step on in lockstep,
  // so it keeps about one core busy and leaves it idle at each hand-over. Short seed 9801 here
  // (2 cores): 2 at once 7.35 s of wall per trial, 3 at once 6.93 s, 4 at once 6.90 s.
  int jobs = std::clamp(static_cast<int>(std::thread::hardware_concurrency()) + 1, 1, 8);
  std::uint32_t seed = 1000;
  int first_domain = 220;
  double sim_limit_s = 1200.0;
  double wall_limit_s = 3600.0;  // lockstep: slow machines are slow, not wrong
  // A robot that has not moved 0.2 m in this much simulated time after the order is stuck (e.g.
  // queued behind someone who is not in line): the trial fails then instead of at sim_limit_s.
  double stuck_s = 240.0;
  double return_tolerance_m = 0.6;
  std::string places = "maps/xavier_floor.places.yaml";
  std::string return_place;  // empty: the robot's start pose
  bool keep_all = false;
  bool require_success = false;
  std::string log_level = "info";
  bool lockstep = true;
  double band_tolerance_m = 0.05;   // spacing counts as inside the band within this margin
  double band_min_fraction = 0.95;  // of the waiting time, spacing inside the band (issue 6)
  bool print_spacing = false;       // every judged spacing sample to stderr
  lineup::line::PersonalSpace personal_space;  // the simulator steps only when the host's components are idle  // the hosts' log level (failed trials keep host.log)
};

struct Trial {
  int index = 0;
  std::string family;
  std::string scenario;
  std::uint32_t seed = 0;
  bool paper_mode = false;
};

struct Verdict {
  bool success = false;
  std::string reason;
  double sim_s = 0.0;
  double wall_s = 0.0;
  int people_ahead_at_join = -1;
  double waiting_s = 0.0;      // time in line with someone in front
  double in_band_s = 0.0;      // of that, spacing inside the closest..farthest band
  double band_fraction() const { return waiting_s > 0.0 ? in_band_s / waiting_s : 1.0; }
};

// ---- one trial ------------------------------------------------------------------------------

struct Watch {
  std::mutex m;
  std::optional<msg::ErrandStatus> status;
  bool errand_seen = false;
  bool joined = false;             // robot_line_index >= 0 seen
  int first_index = -1;            // the robot's place when it first joined
  int in_line_before_join = 0;     // people in line (not the robot) when it first joined
  int best_index = 1 << 30;        // smallest place seen (0 = at the point of service)
  bool cut_in = false;
  bool served = false;
  bool cup = false;
  bool bumped = false;
  std::uint32_t bump_bits = 0;
  double sim_s = 0.0;
  bool have_start = false;
  msg::Pose2D start;
  msg::Pose2D last;
  int last_in_line = 0;
  int last_index = -1;
  bool let_in = false;             // someone who came later got ahead of the robot
  double last_truth_s = -1.0;
  msg::Pose2D moved_from;          // where the robot was when it last moved 0.2 m
  double moved_s = 0.0;            // ... and when
  double waiting_s = 0.0;
  double in_band_s = 0.0;
  bool settled = false;            // has stood inside the band once (entered)
  double ahead_moved_s = -1e9;     // when the one in front last moved
  std::map<std::uint32_t, std::pair<double, double>> people_at;  // last positions, by id
};

// The spacing to the one in front by the chain of personal spaces (paper, Section 2), over the
// time since the last ground truth, while the robot waits in line: from the first moment it stands
// inside the band (before that it is still entering: the world counts it in line once it is near
// its place), not while it moves, and not while the one in front moves up or within
// kReactionS after (a person in line lags the one ahead by a reaction time too).
constexpr double kReactionS = 1.5;
constexpr double kMovingMps = 0.05;

void judge_spacing(const Options& opt, const msg::GroundTruth& g, int idx, double dt_s, Watch& w) {
  for (const auto& p : g.people()) {
    auto it = w.people_at.find(p.id());
    if (it != w.people_at.end() && dt_s > 0.0 && static_cast<int>(p.line_index()) == idx - 1 && p.in_line() &&
        std::hypot(p.pose().x_m() - it->second.first, p.pose().y_m() - it->second.second) > kMovingMps * dt_s)
      w.ahead_moved_s = w.sim_s;
    w.people_at[p.id()] = {p.pose().x_m(), p.pose().y_m()};
  }
  if (idx <= 0 || dt_s <= 0.0 || dt_s > 1.0) return;
  if (std::abs(g.robot_twist().vx_mps()) > 0.01 || std::abs(g.robot_twist().omega_radps()) > 0.05) return;
  for (const auto& p : g.people()) {
    if (!p.in_line() || static_cast<int>(p.line_index()) != idx - 1) continue;
    const lineup::line::Pose2 ahead{p.pose().x_m(), p.pose().y_m(), p.pose().theta_rad()};
    const lineup::line::Pose2 robot{g.robot_pose().x_m(), g.robot_pose().y_m(), g.robot_pose().theta_rad()};
    const auto band = lineup::line::chain_spacing(opt.personal_space, ahead, robot);
    const double d = std::hypot(ahead.x_m - robot.x_m, ahead.y_m - robot.y_m);
    const bool inside = d >= band.closest_m - opt.band_tolerance_m && d <= band.farthest_m + opt.band_tolerance_m;
    if (!w.settled && !inside) return;  // still entering
    w.settled = true;
    if (w.sim_s - w.ahead_moved_s < kReactionS) return;
    w.waiting_s += dt_s;
    if (inside) w.in_band_s += dt_s;
    if (opt.print_spacing)
      std::fprintf(stderr, "spacing t %.1f s: %.3f m, band %.3f..%.3f m, %s\n", w.sim_s, d, band.closest_m,
                   band.farthest_m, inside ? "in" : "OUT");
    return;
  }
}

// The data-sharing directory of a trial's host, shared with the trial's observer.
std::string trial_shm_dir(int domain) {
  return "/dev/shm/lineup_trial_" + std::to_string(getpid()) + "_" + std::to_string(domain);
}

pid_t spawn_host(const Options& opt, const fs::path& config, int domain, const fs::path& log) {
  std::vector<std::string> args = {opt.host_exe.string(), "--config", config.string(), "--domain",
                                    std::to_string(domain), "--log-level", opt.log_level};
  std::vector<char*> argv;
  for (auto& a : args) argv.push_back(a.data());
  argv.push_back(nullptr);

  std::vector<std::string> env;
  for (char** e = environ; *e; ++e) {
    const std::string s(*e);
    if (s.rfind("LINEUP_SHM_DIR=", 0) == 0 || s.rfind("LINEUP_DOMAIN=", 0) == 0) continue;
    env.push_back(s);
  }
  env.push_back("LINEUP_SHM_DIR=" + trial_shm_dir(domain));
  env.push_back("LINEUP_DOMAIN=" + std::to_string(domain));
  if (!std::getenv("LINEUP_DDS_PROFILES"))
    env.push_back("LINEUP_DDS_PROFILES=" + (opt.source_dir / "config/dds/lineup.xml").string());
  std::vector<char*> envp;
  for (auto& e : env) envp.push_back(e.data());
  envp.push_back(nullptr);

  posix_spawn_file_actions_t fa;
  posix_spawn_file_actions_init(&fa);
  posix_spawn_file_actions_addopen(&fa, 1, log.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  posix_spawn_file_actions_adddup2(&fa, 1, 2);
  pid_t pid = -1;
  const int rc = posix_spawn(&pid, opt.host_exe.c_str(), &fa, nullptr, argv.data(), envp.data());
  posix_spawn_file_actions_destroy(&fa);
  if (rc != 0) throw std::runtime_error("cannot start " + opt.host_exe.string() + ": " + std::strerror(rc));
  return pid;
}

// Ends the host we started (by its PID): SIGINT for an orderly shutdown, SIGKILL after 15 s.
void stop_host(pid_t pid) {
  if (pid <= 0) return;
  kill(pid, SIGINT);
  const auto deadline = SteadyClock::now() + 15s;
  int status = 0;
  while (SteadyClock::now() < deadline) {
    if (waitpid(pid, &status, WNOHANG) == pid) return;
    std::this_thread::sleep_for(50ms);
  }
  kill(pid, SIGKILL);
  waitpid(pid, &status, 0);
}

bool host_exited(pid_t pid, int* status) { return waitpid(pid, status, WNOHANG) == pid; }

fs::path write_deployment(const Options& opt, const Trial& t, const fs::path& dir) {
  YAML::Node root = YAML::LoadFile(opt.deployment.string());
  for (auto c : root["components"]) {
    const std::string lib = c["library"].as<std::string>("");
    if (lib == "simulator") {
      c["parameters"]["scenario"] = (opt.source_dir / "config" / t.scenario).string();
      c["parameters"]["seed"] = t.seed;
      c["parameters"]["real_time_factor"] = 0.0;
      c["parameters"]["lockstep"] = opt.lockstep;
      c["parameters"]["trace_dir"] = dir.string();
    } else if (lib == "stand_in_line") {
      c["parameters"]["paper_mode"] = t.paper_mode;
    }
  }
  const fs::path path = dir / "deployment.yaml";
  std::ofstream(path) << root << "\n";
  return path;
}

msg::Pose2D place_pose(const lineup::map::Places& places, const std::string& name) {
  const auto& p = places.pose(name);
  msg::Pose2D m;
  m.x_m(p.x_m);
  m.y_m(p.y_m);
  m.theta_rad(p.theta_rad);
  return m;
}

Verdict run_trial(const Options& opt, const Trial& t, int domain, const lineup::map::Places& places) {
  Verdict v;
  const fs::path dir = opt.out_dir / (t.family + (t.paper_mode ? "_paper_" : "_full_") + std::to_string(t.seed));
  fs::create_directories(dir);
  const fs::path config = write_deployment(opt, t, dir);
  const auto wall_start = SteadyClock::now();

  lineup::test::Observer obs(domain, trial_shm_dir(domain));
  Watch w;
  auto status_sub = obs.context.subscribe(topics::kErrandStatus, [&](const msg::ErrandStatus& s) {
    std::lock_guard lock(w.m);
    w.status = s;
    w.errand_seen = true;
  });
  auto truth_sub = obs.context.subscribe(topics::kSimGroundTruth, [&](const msg::GroundTruth& g) {
    std::lock_guard lock(w.m);
    w.sim_s = static_cast<double>(g.header().stamp_ns()) * 1e-9;
    const double dt_s = w.last_truth_s >= 0.0 ? w.sim_s - w.last_truth_s : 0.0;
    w.last_truth_s = w.sim_s;
    if (!w.have_start) {
      w.start = g.robot_pose();
      w.have_start = true;
    }
    w.last = g.robot_pose();
    if (std::hypot(w.last.x_m() - w.moved_from.x_m(), w.last.y_m() - w.moved_from.y_m()) > 0.2) {
      w.moved_from = w.last;
      w.moved_s = w.sim_s;
    }
    int in_line = 0;
    for (const auto& p : g.people()) in_line += p.in_line() ? 1 : 0;
    const int idx = g.robot_line_index();
    if (idx >= 0 && !w.joined) {
      // The robot's first place must be the end: everyone in line at that moment is ahead of it.
      // (Counted in the same sample: someone may reach the line in the same instant.)
      w.joined = true;
      w.first_index = idx;
      w.in_line_before_join = in_line;
    }
    // Cutting in: the robot given a place ahead of someone who was in line before it, i.e. its
    // index falls while the number of people ahead did not.
    if (idx >= 0 && w.last_index >= 0 && idx < w.last_index && in_line >= w.last_in_line) w.cut_in = true;
    // Letting someone in: its index grows while it stands in line (nobody ahead left).
    if (idx >= 0 && w.last_index >= 0 && idx > w.last_index) w.let_in = true;
    judge_spacing(opt, g, idx, dt_s, w);
    if (idx >= 0) w.best_index = std::min(w.best_index, idx);
    w.last_index = idx;
    w.last_in_line = in_line;
    w.served = w.served || g.robot_served() != 0;
    w.cup = w.cup || g.cup_in_holder() != 0;
    if (g.robot_bump_bits() != 0) {
      w.bumped = true;
      w.bump_bits = g.robot_bump_bits();
    }
  });
  auto order_pub = obs.context.publisher(topics::kErrandOrder);

  const pid_t pid = spawn_host(opt, config, domain, dir / "host.log");
  bool ordered = false;
  int exit_status = 0;
  bool exited = false;
  std::string reason;
  // The simulated clock stopping for this long (wall) ends the trial: the world reached its
  // scenario's time_limit_s (or the host stalled). Until then such a trial waited for the wall
  // limit (empty seed 9709: 1418 s of wall for nothing).
  constexpr double kStalledWallS = 30.0;
  double last_sim_s = -1.0;
  auto progress_wall = SteadyClock::now();
  while (!g_interrupted) {
    std::this_thread::sleep_for(50ms);
    if (host_exited(pid, &exit_status)) {
      exited = true;
      reason = "the host exited early (status " + std::to_string(exit_status) + "), see host.log";
      break;
    }
    const double wall_s = std::chrono::duration<double>(SteadyClock::now() - wall_start).count();
    std::lock_guard lock(w.m);
    if (!ordered && w.errand_seen && w.have_start && order_pub.matched() > 0) {
      msg::ErrandOrder o;
      lineup::stamp(o.header(), lineup::Nanos{0}, 0, "map");
      // NaN: the errand's own point of service (its places file), as `lineup order coffee` sends.
      // (An order's point_of_service heading is the direction the line forms, not the places
      // file's heading toward the counter.)
      o.point_of_service().x_m(std::nan(""));
      o.point_of_service().y_m(std::nan(""));
      o.point_of_service().theta_rad(std::nan(""));
      o.return_pose(opt.return_place.empty() ? w.start : place_pose(places, opt.return_place));
      o.order_id(static_cast<std::uint32_t>(t.index + 1));
      o.action(msg::ERRAND_ACTION_START);
      o.item("coffee");
      o.phrase("One coffee, please.");
      ordered = order_pub.publish(o);
    }
    if (w.status && w.status->order_id() == static_cast<std::uint32_t>(t.index + 1)) {
      const auto phase = w.status->phase();
      if (phase == msg::ERRAND_PHASE_DONE) break;
      if (phase == msg::ERRAND_PHASE_FAILED) {
        reason = "errand failed: " + w.status->detail().to_string();
        break;
      }
    }
    if (w.sim_s > opt.sim_limit_s) {
      reason = "simulated time limit reached";
      break;
    }
    if (ordered && opt.stuck_s > 0.0 && w.sim_s - w.moved_s > opt.stuck_s) {
      reason = "stuck: the robot did not move 0.2 m in " + std::to_string(static_cast<int>(opt.stuck_s)) +
               " simulated s (errand: " + (w.status ? w.status->detail().to_string() : std::string("?")) + ")";
      break;
    }
    if (wall_s > opt.wall_limit_s) {
      reason = "wall time limit reached";
      break;
    }
    if (w.sim_s != last_sim_s) {
      last_sim_s = w.sim_s;
      progress_wall = SteadyClock::now();
    } else if (w.sim_s > 0.0 &&
               std::chrono::duration<double>(SteadyClock::now() - progress_wall).count() > kStalledWallS) {
      reason = "the simulated clock stopped at " + std::to_string(w.sim_s) +
               " s (the scenario's time_limit_s, or a stalled host; errand: " +
               (w.status ? w.status->detail().to_string() : std::string("?")) + ")";
      break;
    }
  }
  if (!exited) stop_host(pid);

  std::lock_guard lock(w.m);
  v.sim_s = w.sim_s;
  v.wall_s = std::chrono::duration<double>(SteadyClock::now() - wall_start).count();
  v.people_ahead_at_join = w.joined ? w.first_index : -1;
  v.waiting_s = w.waiting_s;
  v.in_band_s = w.in_band_s;
  const double return_error_m = std::hypot(w.last.x_m() - (opt.return_place.empty() ? w.start.x_m() : place_pose(places, opt.return_place).x_m()),
                                           w.last.y_m() - (opt.return_place.empty() ? w.start.y_m() : place_pose(places, opt.return_place).y_m()));
  if (g_interrupted && reason.empty()) reason = "interrupted";
  if (reason.empty()) {
    if (!w.joined) reason = "DONE reported, but the world never counted the robot in line";
    else if (w.first_index != w.in_line_before_join)
      reason = "joined at place " + std::to_string(w.first_index) + " with " + std::to_string(w.in_line_before_join) + " in line";
    else if (w.cut_in) reason = "cut in";
    else if (w.let_in) reason = "someone who came later got ahead of the robot";
    else if (v.band_fraction() < opt.band_min_fraction)
      reason = "spacing inside the band for only " + std::to_string(100.0 * v.band_fraction()) + " % of " +
               std::to_string(w.waiting_s) + " s in line";
    else if (!w.served) reason = "never served";
    else if (!w.cup) reason = "never got the cup";
    else if (w.bumped) reason = "bumped (panels 0x" + [&] { std::ostringstream s; s << std::hex << w.bump_bits; return s.str(); }() + ")";
    else if (return_error_m > opt.return_tolerance_m)
      reason = "came back to " + std::to_string(return_error_m) + " m from the return pose";
  }
  v.success = reason.empty();
  v.reason = v.success ? "ok" : reason;
  if (v.success && !opt.keep_all) fs::remove_all(dir);
  return v;
}

}  // namespace

int main(int argc, char** argv) {
  Options opt;
  opt.source_dir = LINEUP_SOURCE_DIR;
  opt.host_exe = LINEUP_HOST_EXE;
  opt.deployment = opt.source_dir / "config/sim_coffee.yaml";
  CLI::App app{"The coffee errand over many seeded trials, judged against the simulator's ground truth"};
  app.add_option("--trials", opt.trials, "trials per mode, spread over the families round-robin")->check(CLI::PositiveNumber);
  app.add_option("--families", opt.families, "families to run (default: all)")->delimiter(',');
  app.add_option("--modes", opt.modes, "full, paper or both")->check(CLI::IsMember({"full", "paper", "both"}));
  app.add_option("--jobs", opt.jobs, "trials at once (each is one host process; default: cores + 1)")->check(CLI::Range(1, 8));
  app.add_option("--seed", opt.seed, "seed of the first trial; trial i uses seed + i");
  app.add_option("--first-domain", opt.first_domain, "DDS domain of job 0; job j uses first + j")->check(CLI::Range(0, 232));
  app.add_option("--sim-limit-s", opt.sim_limit_s, "simulated time limit per trial, s");
  app.add_option("--stuck-s", opt.stuck_s, "fail a trial whose robot has not moved 0.2 m in this long (simulated s, 0 = never)");
  app.add_option("--wall-limit-s", opt.wall_limit_s, "wall time limit per trial, s");
  app.add_option("--return-tolerance-m", opt.return_tolerance_m, "how near the return pose counts as back, m");
  app.add_option("--deployment", opt.deployment, "the errand deployment to run")->check(CLI::ExistingFile);
  app.add_option("--host", opt.host_exe, "lineup_host executable")->check(CLI::ExistingFile);
  app.add_option("--out", opt.out_dir, "where failed trials keep their deployment, log and trace");
  app.add_flag("--keep-all", opt.keep_all, "keep the files of successful trials too");
  app.add_option("--log-level", opt.log_level, "log level of the hosts (host.log of each trial)")
      ->check(CLI::IsMember({"trace", "debug", "info", "warn", "error", "off"}));
  app.add_option("--lockstep", opt.lockstep,
                 "lockstep: the world waits for perception and control (results do not depend on the "
                 "machine's load); false: the world runs free");
  app.add_flag("--require-success", opt.require_success, "exit 1 unless every full-mode trial succeeds (the ctest)");
  std::string personal_space_file = (opt.source_dir / "config/personal_space.yaml").string();
  app.add_option("--personal-space", personal_space_file, "personal space table of the spacing judgement")
      ->check(CLI::ExistingFile);
  app.add_option("--band-min-fraction", opt.band_min_fraction,
                 "fraction of the waiting time the spacing must be inside the closest..farthest band")
      ->check(CLI::Range(0.0, 1.0));
  app.add_flag("--print-spacing", opt.print_spacing,
               "print every judged spacing sample (time, distance to the one in front, band) to stderr");
  CLI11_PARSE(app, argc, argv);
  try {
    opt.personal_space = lineup::line::load_personal_space(personal_space_file);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "%s\n", e.what());
    return 2;
  }
  signal(SIGINT, on_signal);
  signal(SIGTERM, on_signal);

  std::vector<std::pair<std::string, std::string>> families;
  for (const auto& f : kFamilies)
    if (opt.families.empty() || std::find(opt.families.begin(), opt.families.end(), f.first) != opt.families.end())
      families.push_back(f);
  for (const auto& name : opt.families)
    if (std::none_of(kFamilies.begin(), kFamilies.end(), [&](const auto& f) { return f.first == name; })) {
      std::fprintf(stderr, "--families: unknown family '%s'\n", name.c_str());
      return 2;
    }
  const auto places = lineup::map::load_places(opt.source_dir / "config" / opt.places);

  std::vector<bool> modes;
  if (opt.modes != "paper") modes.push_back(false);
  if (opt.modes != "full") modes.push_back(true);
  std::vector<Trial> trials;
  for (bool paper : modes)
    for (int i = 0; i < opt.trials; ++i) {
      const auto& f = families[static_cast<std::size_t>(i) % families.size()];
      trials.push_back({static_cast<int>(trials.size()), f.first, f.second, opt.seed + static_cast<std::uint32_t>(i), paper});
    }
  fs::create_directories(opt.out_dir);

  std::vector<Verdict> verdicts(trials.size());
  std::atomic<std::size_t> next{0};
  std::mutex print_mutex;
  const auto wall_start = SteadyClock::now();
  auto since_start_s = [&] { return std::chrono::duration<double>(SteadyClock::now() - wall_start).count(); };
  // When each trial began and ended (wall s from the start): the span of each mode.
  std::vector<double> began_s(trials.size(), 0.0), ended_s(trials.size(), 0.0);
  std::vector<std::thread> workers;
  for (int j = 0; j < opt.jobs; ++j)
    workers.emplace_back([&, j] {
      for (std::size_t i = next++; i < trials.size() && !g_interrupted; i = next++) {
        began_s[i] = since_start_s();
        try {
          verdicts[i] = run_trial(opt, trials[i], opt.first_domain + j, places);
        } catch (const std::exception& e) {
          verdicts[i].reason = e.what();
        }
        ended_s[i] = since_start_s();
        std::lock_guard lock(print_mutex);
        const auto& t = trials[i];
        std::printf("%3zu %-11s %-5s seed %-5u %-4s sim %6.1f s wall %6.1f s  %s\n", i, t.family.c_str(),
                    t.paper_mode ? "paper" : "full", t.seed, verdicts[i].success ? "OK" : "FAIL", verdicts[i].sim_s,
                    verdicts[i].wall_s, verdicts[i].reason.c_str());
        std::fflush(stdout);
      }
    });
  for (auto& w : workers) w.join();
  const double wall_s = std::chrono::duration<double>(SteadyClock::now() - wall_start).count();

  // ---- summary: success per family, full vs paper mode
  // A trial never started, or stopped by us, has no verdict.
  auto judged = [&](std::size_t i) { return !verdicts[i].reason.empty() && verdicts[i].reason != "interrupted"; };
  std::ofstream csv(opt.out_dir / "trials.csv");
  csv << "index,family,mode,seed,success,sim_s,wall_s,waiting_s,in_band_fraction,reason\n";
  double sim_total_s = 0.0;
  std::map<std::string, std::array<int, 4>> table;  // family -> ok_full, n_full, ok_paper, n_paper
  std::size_t not_run = 0;
  for (std::size_t i = 0; i < trials.size(); ++i) {
    const auto& t = trials[i];
    const auto& v = verdicts[i];
    if (!judged(i)) {
      ++not_run;
      continue;
    }
    csv << i << ',' << t.family << ',' << (t.paper_mode ? "paper" : "full") << ',' << t.seed << ',' << v.success << ','
        << v.sim_s << ',' << v.wall_s << ',' << v.waiting_s << ',' << v.band_fraction() << ",\"" << v.reason << "\"\n";
    sim_total_s += v.sim_s;
    auto& row = table[t.family];
    const int k = t.paper_mode ? 2 : 0;
    row[k] += v.success ? 1 : 0;
    row[k + 1] += 1;
  }
  std::printf("\n%-12s %14s %14s\n", "family", "full", "paper mode");
  std::array<int, 4> all{};
  auto cell = [](int ok, int n) {
    char b[32];
    if (n == 0) return std::string("-");
    std::snprintf(b, sizeof b, "%d/%d %5.1f%%", ok, n, 100.0 * ok / n);
    return std::string(b);
  };
  for (const auto& [family, row] : table) {
    std::printf("%-12s %14s %14s\n", family.c_str(), cell(row[0], row[1]).c_str(), cell(row[2], row[3]).c_str());
    for (int k = 0; k < 4; ++k) all[static_cast<std::size_t>(k)] += row[static_cast<std::size_t>(k)];
  }
  std::printf("%-12s %14s %14s\n", "overall", cell(all[0], all[1]).c_str(), cell(all[2], all[3]).c_str());
  std::printf("goal: full >= 99%% (the paper: 70%%)  %s\n",
              all[1] == 0 ? "-" : (all[0] >= 0.99 * all[1] ? "MET" : "NOT MET"));
  if (not_run > 0) std::printf("%zu trial(s) not run or interrupted: left out above\n", not_run);
  std::printf("wall %.0f s for %zu trials with %d job(s); simulated %.0f s; simulated/wall %.2f\n", wall_s,
              trials.size() - not_run, opt.jobs, sim_total_s, wall_s > 0 ? sim_total_s / wall_s : 0.0);
  // Issue 6: the whole suite within 30 minutes. Each mode's span runs from its first trial's start
  // to its last one's end (the two overlap by the trials in flight when the modes change over).
  for (bool paper : modes) {
    double first = -1.0, last = 0.0;
    for (std::size_t i = 0; i < trials.size(); ++i) {
      if (trials[i].paper_mode != paper || !judged(i)) continue;
      first = first < 0.0 ? began_s[i] : std::min(first, began_s[i]);
      last = std::max(last, ended_s[i]);
    }
    if (first >= 0.0) std::printf("%s mode: %.1f min from its first trial's start to its last one's end\n", paper ? "paper" : "full", (last - first) / 60.0);
  }
  std::printf("goal: the suite within 30 min: %.1f min for %s  %s\n", wall_s / 60.0,
              modes.size() == 2 ? "both modes" : (modes.front() ? "paper mode" : "full mode"),
              not_run > 0       ? "- (trials not run)"
              : opt.trials < 200 ? "- (the goal is for at least 200 trials per mode)"
              : wall_s <= 1800.0 ? "MET"
                                 : "NOT MET");
  std::printf("results: %s\n", (opt.out_dir / "trials.csv").c_str());
  if (g_interrupted) return 130;
  return opt.require_success && all[0] < all[1] ? 1 : 0;
}
