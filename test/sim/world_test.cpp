// The world as a whole: determinism, scenario errors, traces.
#include <catch2/catch.hpp>

#include <fstream>

#include "lineup/sim/demo_driver.hpp"
#include "lineup/sim/trace.hpp"
#include "sim_test_support.hpp"

using namespace lineup::sim;
using lineup::sim::test::scenario_path;
using lineup::sim::test::TempDir;
using lineup::sim::test::write_file;

namespace {

// Runs a scenario with the demo driver and both range sensors; the trace and the sensor readings.
std::pair<std::string, std::vector<double>> run(const Scenario& s, double seconds) {
  World w(s);
  DemoDriver driver(w);
  Trace trace;
  std::vector<double> readings;
  const auto steps = static_cast<long>(seconds / 0.01);
  for (long i = 0; i < steps; ++i) {
    if (i % 10 == 0) {
      const RangeScan sonar = w.sense_sonar();
      const RangeScan laser = w.sense_laser();
      readings.insert(readings.end(), sonar.ranges_m.begin(), sonar.ranges_m.end());
      readings.insert(readings.end(), laser.ranges_m.begin(), laser.ranges_m.end());
      driver.tick(w);
      trace.record(w);
    }
    w.step();
  }
  return {trace_csv(trace), readings};
}

bool same_bits(const std::vector<double>& a, const std::vector<double>& b) {
  if (a.size() != b.size()) return false;
  for (std::size_t i = 0; i < a.size(); ++i) {
    if (std::isnan(a[i]) != std::isnan(b[i])) return false;
    if (!std::isnan(a[i]) && a[i] != b[i]) return false;
  }
  return true;
}

std::string scenario_error(const std::filesystem::path& p) {
  try {
    (void)load_scenario(p);
  } catch (const std::runtime_error& e) {
    return e.what();
  }
  return "(no error)";
}

}  // namespace

TEST_CASE("the same scenario and seed give a bit-identical trace; another seed does not", "[world][determinism]") {
  Scenario s = load_scenario(scenario_path("late_joiner"));
  s.late_joiners[0].time_s = 3.0;
  s.late_joiners[0].robot_within_m = -1.0;  // at a time, not when the robot comes near
  const auto a = run(s, 40.0);
  const auto b = run(s, 40.0);
  CHECK(a.first == b.first);
  CHECK(same_bits(a.second, b.second));
  CHECK(a.first.size() > 10000u);
  s.seed += 1;
  const auto c = run(s, 40.0);
  CHECK(a.first != c.first);
  CHECK_FALSE(same_bits(a.second, c.second));
}

TEST_CASE("step(dt) splits into fixed sub-steps deterministically", "[world]") {
  const Scenario s = load_scenario(scenario_path("line_of_3"));
  World a(s), b(s);
  a.command_velocity(0.2, 0.1);
  b.command_velocity(0.2, 0.1);
  for (int i = 0; i < 100; ++i) a.step();
  b.step(std::chrono::seconds(1));
  CHECK(a.time_ns() == b.time_ns());
  CHECK(a.robot().pose().x_m == b.robot().pose().x_m);
  CHECK(a.robot().pose().theta_rad == b.robot().pose().theta_rad);
}

TEST_CASE("bad scenarios are refused naming the file and the entry", "[world][errors]") {
  TempDir dir;
  const std::string map = (lineup::sim::test::config_dir() / "maps" / "xavier_floor.yaml").string();
  const std::string good = "map: " + map +
                           "\nseed: 4\ntime_limit_s: 100\nrobot:\n  start: {place: foyer_entrance}\n"
                           "line:\n  count: 3\n  spacing: uniform\n";
  write_file(dir / "good.yaml", good);
  CHECK(scenario_error(dir / "good.yaml") == "(no error)");
  struct Case {
    const char* name;
    std::string text;
    std::string expect;
  };
  const std::vector<Case> cases = {
      {"unknown_key", good + "speed: 3\n", "speed: unknown key"},
      {"unknown_nested", good + "  cont: 3\n", "line.cont: unknown key"},
      {"missing_map", "map: nowhere/none.yaml\n" + good.substr(good.find("seed")), "nowhere/none.yaml' not found"},
      {"bad_seed", good + "step_s: fast\n", "step_s: must be a number (got 'fast')"},
      {"negative_count", good.substr(0, good.find("  count")) + "  count: -2\n", "line.count: must be in [0, 40] (got -2)"},
      {"bad_enum", good + "  facings: [forward, upside_down]\n", "line.facings[1]: must be one of"},
      {"bad_policy", good.substr(0, good.find("  spacing")) + "  spacing: tight\n", "line.spacing: unknown value 'tight'"},
      {"person_in_wall",
       good + "people:\n  - {x_m: 20, y_m: 5}\n  - {x_m: 21, y_m: 6}\n  - {x_m: 22, y_m: 5}\n  - {x_m: 2.1, y_m: 4.0}\n",
       "people[3]: inside a wall at (2.10, 4.00)"},
      {"person_on_person", good + "people:\n  - {place: point_of_service}\n", "people[0]: at (25.60, 14.00) overlaps person"},
      {"robot_in_wall", good.substr(0, good.find("robot:")) + "robot:\n  start: {x_m: 16.0, y_m: 12.0}\n" +
                            good.substr(good.find("line:")),
       "robot.start: inside a wall at (16.00, 12.00)"},
      {"unknown_place", good.substr(0, good.find("robot:")) + "robot:\n  start: {place: kitchen}\n" +
                            good.substr(good.find("line:")),
       "robot.start.place: no place named 'kitchen'"},
      {"line_into_counter", good + "  direction_deg: 0\n", "line[1]: inside a wall at"},
      {"late_joiner_place", good + "late_joiners:\n  - {time_s: 3, from: roof}\n", "late_joiners[0].from: no place named 'roof'"},
      {"probabilities", good + "  sideways_probability: 0.7\n  backwards_probability: 0.6\n",
       "line.backwards_probability: sideways_probability + backwards_probability must not exceed 1"},
      {"range", good + "service:\n  time_s: [40, 20]\n", "service.time_s: low (40) is above high (20)"},
      {"no_time_limit", "map: " + map + "\nrobot:\n  start: {place: foyer_entrance}\n", "time_limit_s: missing"},
  };
  for (const Case& c : cases) {
    const auto file = dir / (std::string(c.name) + ".yaml");
    write_file(file, c.text);
    const std::string msg = scenario_error(file);
    INFO(c.name << ": " << msg);
    CHECK(msg.rfind(file.string() + ": ", 0) == 0);
    CHECK(msg.find(c.expect) != std::string::npos);
  }
}

TEST_CASE("a trace is written as CSV and as a top-down PNG", "[world][trace]") {
  TempDir dir;
  Scenario s = load_scenario(scenario_path("bystander_near_end"));
  World w(s);
  DemoDriver driver(w);
  Trace trace;
  for (int i = 0; i < 3000; ++i) {
    if (i % 10 == 0) driver.tick(w);
    if (i % 50 == 0) trace.record(w);
    w.step();
  }
  trace.record(w);
  write_trace_csv(trace, dir / "t.csv");
  const auto [width, height] = write_trace_png(trace, w.map(), w.places(), dir / "t.png");
  REQUIRE(std::filesystem::exists(dir / "t.png"));
  CHECK(std::filesystem::file_size(dir / "t.png") > 1000u);
  // The PNG header says what the writer said.
  std::ifstream png(dir / "t.png", std::ios::binary);
  unsigned char h[24] = {};
  png.read(reinterpret_cast<char*>(h), sizeof h);
  CHECK(h[1] == 'P');
  CHECK(h[2] == 'N');
  CHECK(h[3] == 'G');
  const int png_w = (h[16] << 24) | (h[17] << 16) | (h[18] << 8) | h[19];
  const int png_h = (h[20] << 24) | (h[21] << 16) | (h[22] << 8) | h[23];
  CHECK(png_w == width);
  CHECK(png_h == height);
  CHECK(width >= 200);
  CHECK(width <= 1800);  // at most the 30 m map at 60 px/m
  CHECK(height >= 200);
  CHECK(height <= 1300);
  std::ifstream csv(dir / "t.csv");
  std::string header;
  std::getline(csv, header);
  CHECK(header.rfind("t_s,entity,id,x_m,y_m,theta_rad,role,line_index", 0) == 0);
  CHECK(std::filesystem::file_size(dir / "t.csv") > 5000u);
  CHECK_THROWS_AS(write_trace_png(trace, w.map(), w.places(), dir / "t.csv" / "t.png"),
                  std::runtime_error);
}
