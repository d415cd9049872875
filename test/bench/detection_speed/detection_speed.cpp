// Benchmark: time per 640x480 stereo frame with 3 people, split by stage (paper Table 1), on one
// thread (OpenCV's own threads off), for several disparity configurations, beside PCL's people
// module on the same disparity and the paper's 800 ms a frame.
//
//   lineup_bench_detection_speed [--frames N] [--matchers default,sgbm,bm_half,...] [--no-pcl] [--quick]
//
// Per stage: median and p90 of the wall time over N frames (the library's StageTimings), and
// the median thread CPU time of the disparity and of stages 2-7, which other processes on a
// shared machine disturb less. The goals (stages 2-7 <= 3 ms, the whole frame <= 30 ms, one
// core) are judged on the thread CPU time, and the wall verdict is printed beside it.
// Exit code 1 when the benchmark itself breaks (no person found, a NaN), never for timing.
#include <CLI/CLI.hpp>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <sstream>
#include <string>
#include <vector>

#include <opencv2/core/utility.hpp>

#include "bench_people.hpp"
#include "lineup/sim/render/stereo_renderer.hpp"
#include "pcl_people.hpp"
#include "scenes.hpp"

namespace det = lineup::bench::detection;
namespace pd = lineup::people_detection;
namespace lr = lineup::sim::render;
using lineup::sim::Person;
using lineup::sim::Pose2;

namespace {

constexpr double kPaperMs = 800.0;

struct Sample {
  pd::StageTimings wall;
  double cpu_disparity_ms = 0.0;
  double cpu_rest_ms = 0.0;
  int found = 0;  // of the 3 people, within 0.3 m
};

std::vector<std::string> split(const std::string& s) {
  std::vector<std::string> out;
  std::stringstream ss(s);
  std::string item;
  while (std::getline(ss, item, ',')) {
    if (!item.empty()) out.push_back(item);
  }
  return out;
}

const char* verdict(bool met) { return met ? "MET" : "NOT MET"; }

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"Time per frame of the stereo people detector, by stage, on one thread"};
  int frames = 30;
  std::string matchers =
      "default,sgbm,sgbm_cut,sgbm_3way,sgbm_hh4,bm,sgbm_half,sgbm_3way_half,bm_half";
  bool no_pcl = false;
  bool quick = false;
  app.add_option("--frames", frames, "frames timed per configuration")->check(CLI::Range(1, 10000));
  app.add_option("--matchers", matchers,
                 "comma-separated disparity configurations: default (the detector's: row pairs, 3 px "
                 "blocks), or sgbm, sgbm_3way, sgbm_hh4, bm (every row, 7 px blocks), each "
                 "optionally with _half (pair downscaled by 2), _rows2 (row pairs), _b3 (block 3) "
                 "and/or _cut (1.0-4.6 m); params: the disparity settings of --params as they are");
  app.add_flag("--no-pcl", no_pcl, "skip PCL's people module");
  app.add_flag("--quick", quick, "smoke run: 2 frames, default and bm_half");
  std::string params_file;
  app.add_option("--params", params_file,
                 "detector parameters, a YAML map with the people_detector component's keys (each "
                 "configuration of --matchers but params replaces its disparity settings)")
      ->check(CLI::ExistingFile);
  CLI11_PARSE(app, argc, argv);
  pd::DetectorConfig base_config;
  if (!det::load_params(params_file, base_config)) return 2;
  if (quick) {
    frames = 2;
    matchers = "default,bm_half";
  }
  cv::setNumThreads(1);  // one core: no OpenCV worker threads in the matcher

  // The frames: a room 10 m x 8 m, three people at 2.0, 2.6 and 3.3 m (as in the detector's
  // tests), each frame with its own textures, noise and a little pose jitter.
  lr::StereoRenderer renderer{lr::StereoCameraConfig{}};
  const lr::StaticScene scene{lr::test::room_map(10.0, 8.0, -2.0, -4.0)};
  std::vector<lr::StereoFrame> rendered(static_cast<std::size_t>(frames));
  std::vector<std::vector<det::Truth>> truths(static_cast<std::size_t>(frames));
  for (int i = 0; i < frames; ++i) {
    det::Rng rng(1000 + static_cast<std::uint64_t>(i));
    std::vector<Person> people = {
        lr::test::person(1, 2.0, 0.5, det::kPi, 21), lr::test::person(2, 2.6, -0.1, -det::kPi / 2, 22),
        lr::test::person(3, 3.3, -0.9, 0.0, 23)};
    for (std::size_t k = 0; k < people.size(); ++k) {
      people[k].body = det::body_of(static_cast<int>(k + static_cast<std::size_t>(i)) % 5,
                                    static_cast<std::uint32_t>(100 * i + static_cast<int>(k)));
      people[k].pose.x_m += rng.uniform(-0.05, 0.05);
      people[k].pose.y_m += rng.uniform(-0.05, 0.05);
      people[k].pose.theta_rad += rng.uniform(-0.1, 0.1);
    }
    renderer.render(scene, people, Pose2{0.0, 0.0, 0.0}, lr::HeadState{0.0, 0.0},
                    static_cast<std::uint64_t>(i + 1), rendered[static_cast<std::size_t>(i)]);
    for (const auto& p : people) {
      truths[static_cast<std::size_t>(i)].push_back(
          det::truth_of(p, rendered[static_cast<std::size_t>(i)], 0.0));
    }
  }
  std::printf("detection speed: %d frames of %dx%d, 3 people each, one thread\n", frames,
              rendered[0].left.width, rendered[0].left.height);

  bool broken = false;
  double default_rest_cpu = 0.0, default_whole_cpu = 0.0;
  std::vector<pd::DisparityImage> default_disparity;
  const std::vector<std::string> names = split(matchers);
  if (names.empty()) {
    std::fprintf(stderr, "--matchers: no configuration given\n");
    return 2;
  }
  for (const std::string& name : names) {
    const bool first = name == names.front();
    pd::DetectorConfig config = base_config;
    if (name != "params" && !det::apply_matcher_name(name, config.disparity)) {
      std::fprintf(stderr, "--matchers: unknown configuration '%s'\n", name.c_str());
      return 2;
    }
    pd::PeopleDetector detector(config);
    std::vector<Sample> samples;
    for (int i = -1; i < frames; ++i) {  // frame -1: warm-up, not counted
      const auto& fr = rendered[static_cast<std::size_t>(std::max(i, 0))];
      const det::FrameInput in = det::input_of(fr, 0.0);
      Sample s;
      const pd::DetectionResult res = detector.detect(in.left, in.right, in.geometry, in.level);
      s.wall = res.timings;
      double t0 = det::thread_cpu_ms();
      pd::DisparityImage disparity = detector.compute_disparity(in.left, in.right);
      s.cpu_disparity_ms = det::thread_cpu_ms() - t0;
      t0 = det::thread_cpu_ms();
      const pd::DetectionResult rest = detector.detect(disparity, in.geometry, in.level);
      s.cpu_rest_ms = det::thread_cpu_ms() - t0;
      if (i < 0) continue;
      for (const auto& t : truths[static_cast<std::size_t>(i)]) {
        if (det::nearest(res.people, t, 0.3) >= 0) ++s.found;
      }
      for (const auto& d : res.people) {
        if (!std::isfinite(d.x_m) || !std::isfinite(d.z_m) || !std::isfinite(d.orientation_rad)) {
          broken = true;
        }
      }
      if (res.status != pd::Status::kOk || rest.people.size() != res.people.size()) broken = true;
      if (first) default_disparity.push_back(std::move(disparity));
      samples.push_back(s);
    }
    auto stat = [&](auto get) {
      std::vector<double> v;
      for (const auto& s : samples) v.push_back(get(s));
      return std::pair{det::median(v), det::quantile(v, 0.9)};
    };
    int found = 0;
    for (const auto& s : samples) found += s.found;
    const double rate = static_cast<double>(found) / (3.0 * static_cast<double>(samples.size()));
    if (found == 0) broken = true;
    std::printf("\n[%s] people found %d/%zu (%.1f %%)\n", name.c_str(), found, 3 * samples.size(),
                100.0 * rate);
    std::printf("  %-14s %9s %9s   (wall ms)\n", "stage", "median", "p90");
    const std::pair<const char*, std::chrono::nanoseconds pd::StageTimings::*> stages[] = {
        {"disparity", &pd::StageTimings::disparity},     {"distance_map", &pd::StageTimings::distance_map},
        {"smoothing", &pd::StageTimings::smoothing},     {"clustering", &pd::StageTimings::clustering},
        {"body_levels", &pd::StageTimings::body_levels}, {"hough", &pd::StageTimings::hough},
        {"total", &pd::StageTimings::total}};
    for (const auto& [label, member] : stages) {
      const auto [med, p90] = stat([&](const Sample& s) { return det::ms(s.wall.*member); });
      std::printf("  %-14s %9.3f %9.3f\n", label, med, p90);
    }
    const auto [rest_med, rest_p90] =
        stat([](const Sample& s) { return det::ms(s.wall.total - s.wall.disparity); });
    std::printf("  %-14s %9.3f %9.3f\n", "after_disparity", rest_med, rest_p90);
    const auto [cd_med, cd_p90] = stat([](const Sample& s) { return s.cpu_disparity_ms; });
    const auto [cr_med, cr_p90] = stat([](const Sample& s) { return s.cpu_rest_ms; });
    std::printf("  thread CPU ms: disparity median %.3f p90 %.3f, stages 2-7 median %.3f p90 %.3f, "
                "whole %.3f\n",
                cd_med, cd_p90, cr_med, cr_p90, cd_med + cr_med);
    const double total_med = stat([](const Sample& s) { return det::ms(s.wall.total); }).first;
    std::printf("  goal stages 2-7 <= 3 ms: CPU %.2f ms %s (wall %.2f ms %s)\n", cr_med,
                verdict(cr_med <= 3.0), rest_med, verdict(rest_med <= 3.0));
    std::printf("  goal whole frame <= 30 ms: CPU %.2f ms %s (wall %.2f ms %s)\n", cd_med + cr_med,
                verdict(cd_med + cr_med <= 30.0), total_med, verdict(total_med <= 30.0));
    std::printf("  paper 800 ms / ours: %.1f x (CPU), %.1f x (wall)\n",
                kPaperMs / (cd_med + cr_med), kPaperMs / total_med);
    if (first) {
      default_rest_cpu = cr_med;
      default_whole_cpu = cd_med + cr_med;
    }
  }

  if (!no_pcl && !default_disparity.empty()) {
    pd::DetectorConfig config;
    det::PclPeopleDetector pcl(config);
    std::vector<double> cpu, wall;
    int found = 0;
    for (std::size_t i = 0; i < default_disparity.size(); ++i) {
      const det::FrameInput in = det::input_of(rendered[i], 0.0);
      const det::PclResult r = pcl.detect(default_disparity[i], in.geometry, in.level);
      cpu.push_back(r.cpu_ms);
      wall.push_back(r.wall_ms);
      for (const auto& t : truths[i]) {
        if (det::nearest(r.people, t, 0.3) >= 0) ++found;
      }
    }
    const double pcl_cpu = det::median(cpu);
    std::printf("\n[pcl people, on the disparity of '%s'] people found %d/%zu; after disparity: "
                "median CPU %.2f ms (p90 %.2f), wall %.2f ms\n",
                names.front().c_str(), found, 3 * default_disparity.size(), pcl_cpu,
                det::quantile(cpu, 0.9), det::median(wall));
    std::printf("  ratio PCL / ours after disparity: %.1f x; whole frame (same disparity): "
                "%.2f x\n",
                pcl_cpu / default_rest_cpu,
                (default_whole_cpu - default_rest_cpu + pcl_cpu) / default_whole_cpu);
    if (!std::isfinite(pcl_cpu)) broken = true;
  }
  if (broken) {
    std::printf("\nBENCHMARK BROKEN: a configuration found nobody, a NaN, or a bad status\n");
    return 1;
  }
  return 0;
}
