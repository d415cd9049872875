#pragma once
// Helpers for the simulator tests: temporary directories, small maps, standard scenarios.

#include <unistd.h>

#include <atomic>
#include <filesystem>
#include <fstream>
#include <string>

#include "lineup/sim/map.hpp"
#include "lineup/sim/scenario.hpp"
#include "lineup/sim/world.hpp"

#include "support/temp_dir.hpp"

namespace lineup::sim::test {

inline std::filesystem::path config_dir() { return LINEUP_SIM_CONFIG_DIR; }
inline std::filesystem::path scenario_path(const std::string& name) {
  return config_dir() / "scenarios" / (name + ".yaml");
}

class TempDir : public lineup::test::TempDir {
 public:
  TempDir() : lineup::test::TempDir("sim_test") {}
};

inline void write_file(const std::filesystem::path& p, const std::string& text) {
  std::ofstream out(p, std::ios::binary);
  out << text;
}

// A closed room [0, w] x [0, h] (inside), walls one cell thick outside it, origin at (-res, -res).
inline OccupancyMap box_map(double w_m, double h_m, double res_m = 0.05) {
  OccupancyMap m;
  m.name = "box";
  m.resolution_m = res_m;
  m.origin = {-res_m, -res_m, 0.0};
  m.width = static_cast<int>(std::lround(w_m / res_m)) + 2;
  m.height = static_cast<int>(std::lround(h_m / res_m)) + 2;
  m.occupancy.assign(static_cast<std::size_t>(m.width) * m.height, kFree);
  for (int r = 0; r < m.height; ++r) {
    for (int c = 0; c < m.width; ++c) {
      if (r == 0 || c == 0 || r == m.height - 1 || c == m.width - 1) {
        m.occupancy[static_cast<std::size_t>(r) * m.width + c] = kOccupied;
      }
    }
  }
  return m;
}

// A scenario in a w x h box with the point of service near the east wall: nobody in line, exact
// odometry, noiseless sensors; the robot at `start`.
inline Scenario box_scenario(double w_m, double h_m, Pose2 start) {
  Places places;
  places.map_file = "box.yaml";
  places.counter = Box2{{w_m - 0.3, 0.5 * h_m, 0.0}, 0.4, 1.0};
  places.poses["point_of_service"] = {w_m - 1.0, 0.5 * h_m, 0.0};
  places.poses["attendant"] = {w_m - 0.3, 0.5 * h_m + 1.2, 3.14159};
  places.poses["exit_waypoint"] = {1.0, 1.0, 0.0};
  places.poses["exit"] = {0.6, 0.6, 0.0};
  Scenario s = make_scenario(box_map(w_m, h_m), places, "box_scenario");
  s.robot.start = start;
  s.robot.params.odometry = OdometryNoise{};
  s.robot.sonar.miss_probability = 0.0;
  s.robot.sonar.noise_sigma_m = 0.0;
  s.robot.sonar.noise_fraction = 0.0;
  s.robot.laser.noise_sigma_m = 0.0;
  return s;
}

inline void run_for(World& w, double seconds) {
  const auto n = static_cast<long>(std::lround(seconds / (static_cast<double>(w.step_ns()) * 1e-9)));
  for (long i = 0; i < n; ++i) w.step();
}

}  // namespace lineup::sim::test
