#pragma once
// A scenario: the map, the robot, the line at the counter, late joiners, bystanders, service
// times, seed and time limit. Loaded from strict YAML (config/scenarios/*.yaml; format in
// docs/simulator.md). Every error names the file and the entry, e.g.
//   config/scenarios/x.yaml: people[3]: inside a wall at (2.10, 4.00)

#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "lineup/sim/body.hpp"
#include "lineup/sim/map.hpp"
#include "lineup/sim/personal_space.hpp"
#include "lineup/sim/robot.hpp"
#include "lineup/sim/sensors.hpp"

namespace lineup::sim {

enum class SpacingPolicy { kClosest, kMiddle, kFarthest, kUniform };

// Which way a person in line faces, before the Gaussian variance: toward the one ahead (the
// counter, for the head of the line), turned 90 degrees left or right, or backwards.
enum class Facing { kForward, kLeft, kRight, kSideways /* left or right at random */, kBackwards };

struct LineSpec {
  int count = 0;
  SpacingPolicy spacing = SpacingPolicy::kUniform;
  double orientation_sigma_rad = 0.14;       // ~8 degrees
  double sideways_probability = 0.0;
  double backwards_probability = 0.0;
  std::vector<Facing> facings;               // per person from the head; overrides the probabilities
  double bend_rad_per_person = 0.0;          // curved line: the line turns by this per person
  std::vector<Vec2> polyline;                // or: the line follows these points after the head
  std::optional<double> direction_rad;       // default: straight away from the counter
  std::vector<BodyOverride> bodies;          // per person from the head
  double join_tolerance_m = 0.3;             // the robot is in line within farthest + this ...
  double lateral_tolerance_m = 0.6;          // ... and this far from the line's path
};

struct LateJoinerSpec {
  double time_s = 0.0;               // not before this time
  int count = 1;
  std::string from_place = "arrival";
  double interval_s = 2.0;
  // >= 0: not before the robot comes this close to the end of the line: the place where the next
  // person would stand (behind the last in it, or the point of service when nobody is). A race for
  // the last place, as in the paper's failures.
  double robot_within_m = -1.0;
};

enum class BystanderNear { kLast, kHead };
enum class BystanderSide { kLeft, kRight, kRandom };
enum class BystanderFacing { kLine, kAway, kAlong, kRandom };

struct BystanderSpec {
  BystanderNear near = BystanderNear::kLast;
  BystanderSide side = BystanderSide::kRandom;
  std::pair<double, double> offset_m{1.5, 2.5};  // off the line's axis
  std::pair<double, double> along_m{-0.5, 0.5};  // along it (positive: away from the counter)
  BystanderFacing facing = BystanderFacing::kRandom;
  BodyOverride body;
};

// A person placed by hand (a bystander, not in line).
struct PersonSpec {
  Pose2 pose;
  BodyOverride body;
};

struct ServiceSpec {
  std::pair<double, double> time_s{20.0, 40.0};        // per person in line, uniform
  // The one at the point of service when the run starts, when set (a long order: the line stands
  // still until the robot has had a look at it).
  std::optional<std::pair<double, double>> first_time_s;
  std::pair<double, double> robot_time_s{10.0, 20.0};  // order heard -> cup in the holder
  double radius_m = 0.6;  // the robot is served within this of the point of service
  std::vector<std::string> leave_route{"exit_waypoint", "exit"};
};

struct WalkSpec {
  double speed_mps = 1.0;
  double acceleration_mps2 = 1.0;
  double turn_rate_rad_s = 3.0;
  std::pair<double, double> reaction_s{0.3, 1.0};  // delay before moving up
  double move_threshold_m = 0.15;                   // a gap this big makes someone move up
  // People walking keep this much room between their body and the robot's rim: they stop or
  // step round it rather than brush past (a robot entering the line is given way to).
  double robot_clearance_m = 0.25;
  // A late joiner takes the end of the line once this near the place behind the last (they walk
  // the last steps in line, as someone moving up): the robot, too, counts as joined when near its
  // place, and whoever gets there first is ahead.
  double join_radius_m = 0.35;
};

struct RobotSpec {
  Pose2 start;
  RobotParams params;
  SonarParams sonar;
  LaserParams laser;
};

struct Scenario {
  std::string file;  // as given to load_scenario (used in error messages)
  std::string name;
  std::filesystem::path map_path;
  std::filesystem::path places_path;
  OccupancyMap map;
  Places places;
  std::uint64_t seed = 1;
  double time_limit_s = 600.0;
  double step_s = 0.01;
  RobotSpec robot;
  LineSpec line;
  std::vector<LateJoinerSpec> late_joiners;
  std::vector<BystanderSpec> bystanders;
  std::vector<PersonSpec> people;
  ServiceSpec service;
  WalkSpec walking;
  BodyDistribution bodies;
  PersonalSpace personal_space;
};

// Parses the file, loads its map and places, and builds the world once to check that everyone
// stands clear of walls, the counter and each other. Throws std::runtime_error.
Scenario load_scenario(const std::filesystem::path& path);

// A scenario in code, on a given map and places (for tests and tools); `file` names it in errors.
Scenario make_scenario(OccupancyMap map, Places places, std::string file = "(in code)");

}  // namespace lineup::sim
