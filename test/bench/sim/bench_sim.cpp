// Simulator benchmark on the standard scenario (config/scenarios/line_of_3.yaml by default):
//  (a) wall time to render one stereo pair (default 640x480) of the scenario's world as the
//      robot sees it at its start pose: median, min and max of N renders;
//  (b) the real-time factor (simulated s per wall s) of stepping the World as fast as possible:
//      world only; with sonar and laser at 10 Hz; and with sonar, laser and the stereo pair at
//      5 Hz rendered inline on this thread (the simulator component renders on its own thread,
//      overlapping the steps, so its factor with cameras is at best min(sensors-only factor,
//      camera period / render time)).
//
//   lineup_bench_sim [--scenario FILE] [--renders N] [--sim-s S] [--camera-hz HZ] [--threads T]
//   [--quick]
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <string>
#include <vector>

#include "lineup/sim/render/stereo_renderer.hpp"
#include "lineup/sim/render/world_scene.hpp"
#include "lineup/sim/scenario.hpp"
#include "lineup/sim/world.hpp"

namespace lr = lineup::sim::render;

namespace {

struct Args {
  std::string scenario = "scenarios/line_of_3.yaml";
  int renders = 20;
  double sim_s = 60.0;
  double camera_hz = 5.0;
  int threads = 1;
  bool quick = false;
};

void usage() {
  std::printf(
      "lineup_bench_sim: stereo render time and real-time factor of the standard scenario\n"
      "  --scenario FILE  scenario (default scenarios/line_of_3.yaml; relative: against config/)\n"
      "  --renders N      renders for the render time (default 20)\n"
      "  --sim-s S        simulated seconds per real-time-factor run (default 60)\n"
      "  --camera-hz HZ   camera rate of the third run (default 5)\n"
      "  --threads T      render threads (default 1)\n"
      "  --quick          2 renders, 2 simulated seconds: a smoke test (no timing claims)\n");
}

bool parse(int argc, char** argv, Args& a) {
  for (int i = 1; i < argc; ++i) {
    const std::string s = argv[i];
    auto value = [&](const char* name) -> const char* {
      if (i + 1 >= argc) {
        std::fprintf(stderr, "%s needs a value\n", name);
        std::exit(2);
      }
      return argv[++i];
    };
    if (s == "--scenario") {
      a.scenario = value("--scenario");
    } else if (s == "--renders") {
      a.renders = std::atoi(value("--renders"));
    } else if (s == "--sim-s") {
      a.sim_s = std::atof(value("--sim-s"));
    } else if (s == "--camera-hz") {
      a.camera_hz = std::atof(value("--camera-hz"));
    } else if (s == "--threads") {
      a.threads = std::atoi(value("--threads"));
    } else if (s == "--quick") {
      a.quick = true;
    } else if (s == "--help" || s == "-h") {
      usage();
      std::exit(0);
    } else {
      std::fprintf(stderr, "unknown option '%s'\n", s.c_str());
      usage();
      return false;
    }
  }
  if (a.quick) {
    a.renders = 2;
    a.sim_s = 2.0;
  }
  if (a.renders < 1 || a.sim_s <= 0.0 || a.camera_hz <= 0.0 || a.threads < 1) {
    std::fprintf(stderr, "--renders, --sim-s, --camera-hz and --threads must be positive\n");
    return false;
  }
  return true;
}

using Clock = std::chrono::steady_clock;
double ms_since(Clock::time_point t0) {
  return std::chrono::duration<double, std::milli>(Clock::now() - t0).count();
}

// The scene the simulator component renders (the same function it calls).
using lr::scene_of;

struct RtfResult {
  double sim_s = 0.0;
  double wall_s = 0.0;
  int renders = 0;
  double rtf() const { return wall_s > 0.0 ? sim_s / wall_s : 0.0; }
};

RtfResult run(const lineup::sim::Scenario& scenario, double sim_s, bool sensors, double camera_hz,
              int threads) {
  lineup::sim::World world(scenario);
  const auto scene = scene_of(world);
  lr::StereoCameraConfig cfg;
  cfg.threads = threads;
  lr::StereoRenderer renderer(cfg);
  lr::StereoFrame frame;
  const auto every = [&](double hz) {
    return std::max<std::int64_t>(1, std::llround(1e9 / hz / static_cast<double>(world.step_ns())));
  };
  const std::int64_t sensor_every = every(10.0);
  const std::int64_t camera_every = camera_hz > 0.0 ? every(camera_hz) : 0;
  const auto steps =
      static_cast<std::int64_t>(std::llround(sim_s * 1e9 / static_cast<double>(world.step_ns())));
  RtfResult r;
  volatile double sink = 0.0;
  const auto t0 = Clock::now();
  for (std::int64_t k = 1; k <= steps && !world.time_up(); ++k) {
    world.step();
    if (sensors && k % sensor_every == 0) {
      sink = sink + world.sense_sonar().ranges_m.size() + world.sense_laser().ranges_m.size();
    }
    if (camera_every > 0 && k % camera_every == 0) {
      renderer.render(scene, world.people(), world.robot_state().pose, {},
                      static_cast<std::uint64_t>(k), frame);
      ++r.renders;
    }
  }
  r.wall_s = ms_since(t0) * 1e-3;
  r.sim_s = world.time_s();
  return r;
}

}  // namespace

int main(int argc, char** argv) {
  Args args;
  if (!parse(argc, argv, args)) return 2;
  std::filesystem::path path(args.scenario);
  if (path.is_relative()) path = std::filesystem::path(LINEUP_SOURCE_CONFIG_DIR) / path;
  try {
    const auto scenario = lineup::sim::load_scenario(path);
    std::printf("scenario %s (%zu people at start, step %.0f ms)\n", path.string().c_str(),
                lineup::sim::World(scenario).people().size(), scenario.step_s * 1e3);

    // (a) render time
    {
      lineup::sim::World world(scenario);
      const auto scene = scene_of(world);
      lr::StereoCameraConfig cfg;
      cfg.threads = args.threads;
      lr::StereoRenderer renderer(cfg);
      lr::StereoFrame frame;
      std::vector<double> ms;
      for (int i = 0; i < args.renders; ++i) {
        const auto t0 = Clock::now();
        renderer.render(scene, world.people(), world.robot_state().pose, {},
                        static_cast<std::uint64_t>(i), frame);
        ms.push_back(ms_since(t0));
      }
      std::sort(ms.begin(), ms.end());
      std::printf(
          "(a) stereo pair %dx%d, %d thread(s), %d renders: median %.1f ms, min %.1f ms, max %.1f "
          "ms\n",
          cfg.width_px, cfg.height_px, cfg.threads, args.renders, ms[ms.size() / 2], ms.front(),
          ms.back());
    }

    // (b) real-time factor, as fast as possible
    std::printf("(b) real-time factor over %.0f simulated s, stepped as fast as possible:\n",
                args.sim_s);
    const auto world_only = run(scenario, args.sim_s, false, 0.0, args.threads);
    std::printf("    world only                       %9.1f x  (%.2f s wall)\n", world_only.rtf(),
                world_only.wall_s);
    const auto sensors = run(scenario, args.sim_s, true, 0.0, args.threads);
    std::printf("    + sonar, laser at 10 Hz          %9.1f x  (%.2f s wall)\n", sensors.rtf(),
                sensors.wall_s);
    const auto cameras = run(scenario, args.sim_s, true, args.camera_hz, args.threads);
    std::printf("    + stereo pair at %4.1f Hz, inline %9.1f x  (%.2f s wall, %d pairs)\n",
                args.camera_hz, cameras.rtf(), cameras.wall_s, cameras.renders);
    if (args.quick) std::printf("(--quick: a smoke test; the numbers mean nothing)\n");
  } catch (const std::exception& e) {
    std::fprintf(stderr, "lineup_bench_sim: %s\n", e.what());
    return 1;
  }
  return 0;
}
