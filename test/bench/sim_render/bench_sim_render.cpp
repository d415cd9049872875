// Benchmark: time to render one stereo pair (default 640x480) of the simulated foyer with 0, 3 and
// 6 people in line at the counter, on one thread unless --threads says otherwise. Prints wall time
// (mean, median, min) and the median CPU time of the process per pair, and the share of pixels
// ray-cast, in three cases: the camera moving (nothing cached), the camera standing still while
// the people walk (1 cm per pair: the static scene cached, people traced again), and camera and
// people standing still (waiting in line: only the image noise is new). Prints the CPU ratio of
// moving to each of the other two.
//
//   lineup_bench_sim_render [--renders N] [--threads T] [--scale S] [--supersample K] [--quick]
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <ctime>
#include <numeric>
#include <string>
#include <vector>

#include "lineup/sim/render/stereo_renderer.hpp"

namespace lr = lineup::sim::render;
using lineup::sim::OccupancyMap;
using lineup::sim::Person;
using lineup::sim::Pose2;

namespace {

constexpr double kPi = 3.14159265358979323846;

// A 10 m x 8 m foyer (origin at its lower-left corner), a pillar, and a corridor opening.
OccupancyMap foyer() {
  OccupancyMap m;
  m.name = "bench_foyer";
  m.resolution_m = 0.05;
  m.width = 200;
  m.height = 160;
  m.occupancy.assign(static_cast<std::size_t>(m.width) * m.height, 0);
  auto set = [&m](int c, int r) { m.occupancy[static_cast<std::size_t>(r) * m.width + c] = 100; };
  for (int r = 0; r < m.height; ++r) {
    for (int c = 0; c < m.width; ++c) {
      const bool border = c < 3 || r < 3 || c >= m.width - 3 || r >= m.height - 3;
      const bool door = c < 3 && r > 60 && r < 90;
      const bool pillar = c >= 120 && c < 128 && r >= 30 && r < 38;
      if ((border && !door) || pillar) set(c, r);
    }
  }
  return m;
}

std::vector<Person> line_of(int n) {
  std::vector<Person> people;
  // The line forms along -x from the counter at x = 8.2 m, slightly curved.
  for (int i = 0; i < n; ++i) {
    Person p;
    p.id = static_cast<std::uint32_t>(i + 1);
    p.pose = {7.4 - 0.9 * i, 4.0 + 0.05 * i * i, 0.1 * ((i % 3) - 1)};
    p.body.texture_seed = static_cast<std::uint32_t>(100 + i);
    p.body.height_m = 1.6 + 0.05 * (i % 4);
    p.body.hat = i % 3 == 2;
    p.body.hat_height_m = 0.08;
    p.body.hat_radius_m = 0.15;
    p.line_index = i;
    people.push_back(p);
  }
  return people;
}

// CPU time of the whole process (all render threads), ms: less disturbed than wall time by other
// processes sharing the machine.
double process_cpu_ms() {
  timespec ts{};
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &ts);
  return ts.tv_sec * 1e3 + ts.tv_nsec * 1e-6;
}

struct Args {
  int renders = 20;
  int threads = 1;
  double scale = 1.0;
  int supersample = 1;
  bool quick = false;
};

void usage() {
  std::printf(
      "lineup_bench_sim_render: time to ray-cast one stereo pair of the simulated foyer\n"
      "  --renders N      renders per scene (default 20)\n"
      "  --threads T      render threads (default 1)\n"
      "  --scale S        image scale (1 = 640x480, 0.5 = 320x240)\n"
      "  --supersample K  K x K rays per pixel (default 1)\n"
      "  --quick          one render per scene, a smoke test (no timing claims)\n");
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
    if (s == "--renders")
      a.renders = std::atoi(value("--renders"));
    else if (s == "--threads")
      a.threads = std::atoi(value("--threads"));
    else if (s == "--scale")
      a.scale = std::atof(value("--scale"));
    else if (s == "--supersample")
      a.supersample = std::atoi(value("--supersample"));
    else if (s == "--quick")
      a.quick = true;
    else if (s == "--help" || s == "-h") {
      usage();
      std::exit(0);
    } else {
      std::fprintf(stderr, "unknown option '%s'\n", s.c_str());
      usage();
      return false;
    }
  }
  if (a.quick) a.renders = 1;
  if (a.renders < 1) {
    std::fprintf(stderr, "--renders must be >= 1\n");
    return false;
  }
  return true;
}

}  // namespace

int main(int argc, char** argv) {
  Args args;
  if (!parse(argc, argv, args)) return 2;
  lr::StereoCameraConfig cfg;
  cfg.threads = args.threads;
  cfg.supersample = args.supersample;
  cfg = cfg.scaled(args.scale);
  lr::Box counter;
  counter.pose = {8.6, 4.0, kPi / 2.0};
  counter.length_m = 2.0;
  counter.depth_m = 0.7;
  counter.height_m = 1.0;
  try {
    lr::StereoCameraConfig uncached_cfg = cfg;
    uncached_cfg.background_cache = false;
    lr::StereoRenderer uncached(uncached_cfg);
    lr::StereoRenderer cached(cfg);
    const lr::StaticScene scene(foyer(), {counter});
    std::printf(
        "stereo pair %dx%d, f = %.0f px, B = %.2f m, supersample %d, %d thread(s), %d renders\n",
        cfg.width_px, cfg.height_px, cfg.focal_px, cfg.baseline_m, cfg.supersample, cfg.threads,
        args.renders);
    std::printf("%-8s %-8s %10s %10s %10s %10s %10s\n", "people", "camera", "mean_ms", "median_ms",
                "min_ms", "cpu_med_ms", "pairs/s");
    lr::StereoFrame frame;
    // The robot stands behind the line, looking at the counter.
    const Pose2 robot{1.2, 3.7, 0.05};
    const lr::HeadState head{0.0, 0.08};
    enum class Case { kMoving, kWalking, kStill };
    for (int n : {0, 3, 6}) {
      double cpu_moving_ms = 0.0;
      for (Case c : {Case::kMoving, Case::kWalking, Case::kStill}) {
        lr::StereoRenderer& renderer = c == Case::kMoving ? uncached : cached;
        const bool still = c != Case::kMoving;
        std::vector<Person> people = line_of(n);
        renderer.render(scene, people, robot, head, 0, frame);  // warm-up (fills the cache)
        std::vector<double> ms;
        std::vector<double> cpu_ms;
        double traced = 0.0;
        for (int i = 0; i < args.renders; ++i) {
          if (c == Case::kWalking) {
            for (Person& p : people) p.pose.x_m += 0.01;
          }
          const double c0 = process_cpu_ms();
          const auto t0 = std::chrono::steady_clock::now();
          renderer.render(scene, people, robot, head, static_cast<std::uint64_t>(i + 1), frame);
          const auto t1 = std::chrono::steady_clock::now();
          cpu_ms.push_back(process_cpu_ms() - c0);
          ms.push_back(std::chrono::duration<double, std::milli>(t1 - t0).count());
          traced += static_cast<double>(frame.traced_px);
        }
        traced /= args.renders * 2.0 * cfg.width_px * cfg.height_px;
        int person_px = 0;
        for (lr::Label l : frame.labels.data)
          person_px += lr::label_kind(l) == lr::SurfaceKind::kPerson;
        const double mean = std::accumulate(ms.begin(), ms.end(), 0.0) / ms.size();
        std::vector<double> sorted = ms;
        std::sort(sorted.begin(), sorted.end());
        const double median = sorted[sorted.size() / 2];
        std::sort(cpu_ms.begin(), cpu_ms.end());
        const double cpu_med = cpu_ms[cpu_ms.size() / 2];
        const char* name = c == Case::kMoving ? "moving" : c == Case::kWalking ? "walking" : "still";
        std::printf(
            "%-8d %-8s %10.2f %10.2f %10.2f %10.2f %10.1f   (%.1f%% of the left image on people, "
            "%.1f%% of pixels traced)",
            n, name, mean, median, sorted.front(), cpu_med, 1000.0 / mean,
            100.0 * person_px / static_cast<double>(frame.labels.data.size()), 100.0 * traced);
        if (still && cpu_med > 0.0) std::printf("  moving/%s %.1fx", name, cpu_moving_ms / cpu_med);
        std::printf("\n");
        if (!still) cpu_moving_ms = cpu_med;
        if (person_px == 0 && n > 0) {
          std::fprintf(stderr, "error: no person visible in the %d-person scene\n", n);
          return 1;
        }
      }
    }
  } catch (const std::exception& e) {
    std::fprintf(stderr, "error: %s\n", e.what());
    return 1;
  }
  return 0;
}
