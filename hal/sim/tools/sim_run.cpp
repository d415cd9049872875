// lineup_sim_run <scenario.yaml> [--out DIR] [--no-driver] [--record-every-s S] [--quiet]
// Runs a scenario headless, as fast as the machine allows, with the ground-truth demo driver
// (or with the robot standing still), and writes DIR/<name>.csv and DIR/<name>.png.
#include <chrono>
#include <cstdio>
#include <cstring>
#include <exception>
#include <string>

#include "lineup/sim/demo_driver.hpp"
#include "lineup/sim/trace.hpp"
#include "lineup/sim/world.hpp"

int main(int argc, char** argv) {
  using namespace lineup::sim;
  std::string scenario_file;
  std::string out_dir = ".";
  bool drive = true;
  bool quiet = false;
  double record_every_s = 0.5;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--out" && i + 1 < argc) {
      out_dir = argv[++i];
    } else if (a == "--no-driver") {
      drive = false;
    } else if (a == "--quiet") {
      quiet = true;
    } else if (a == "--record-every-s" && i + 1 < argc) {
      record_every_s = std::stod(argv[++i]);
    } else if (!a.empty() && a[0] != '-' && scenario_file.empty()) {
      scenario_file = a;
    } else {
      std::fprintf(stderr, "usage: %s <scenario.yaml> [--out DIR] [--no-driver] [--record-every-s S] [--quiet]\n", argv[0]);
      return 2;
    }
  }
  if (scenario_file.empty()) {
    std::fprintf(stderr, "usage: %s <scenario.yaml> [--out DIR] [--no-driver] [--record-every-s S] [--quiet]\n", argv[0]);
    return 2;
  }
  try {
    const Scenario scenario = load_scenario(scenario_file);
    World world(scenario);
    DemoDriver driver(world);
    Trace trace;
    trace.record(world);
    const auto wall0 = std::chrono::steady_clock::now();
    const std::int64_t control_ns = 100'000'000;  // 10 Hz control, sonar and laser
    const auto record_ns = static_cast<std::int64_t>(record_every_s * 1e9);
    std::int64_t next_control = 0;
    std::int64_t next_record = record_ns;
    while (!world.time_up()) {
      if (world.time_ns() >= next_control) {
        (void)world.sense_sonar();
        (void)world.sense_laser();
        if (drive) driver.tick(world);
        next_control += control_ns;
        if (drive && driver.phase() == DemoDriver::Phase::kDone) break;
      }
      world.step();
      if (world.time_ns() >= next_record) {
        trace.record(world);
        next_record += record_ns;
      }
    }
    trace.record(world);
    const double wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count();
    const std::string base = out_dir + "/" + scenario.name;
    write_trace_csv(trace, base + ".csv");
    const auto [w, h] = write_trace_png(trace, world.map(), world.places(), base + ".png");
    if (!quiet) {
      for (const WorldEvent& e : world.events()) std::printf("%8.2f s  %s\n", static_cast<double>(e.time_ns) * 1e-9, e.text.c_str());
    }
    std::printf("%s: %.1f s simulated in %.3f s (real-time factor %.0f), driver %s, cup %s; wrote %s.csv, %s.png (%dx%d)\n",
                scenario.name.c_str(), world.time_s(), wall_s, wall_s > 0 ? world.time_s() / wall_s : 0.0,
                drive ? DemoDriver::name(driver.phase()) : "off", world.robot_served() ? "received" : "not received",
                base.c_str(), base.c_str(), w, h);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "lineup_sim_run: %s\n", e.what());
    return 1;
  }
  return 0;
}
