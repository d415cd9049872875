#pragma once
// The simulated world: map, places, people, the robot, random streams and the simulated clock.
// step() advances everything deterministically: the same scenario and seed, with the same calls
// in the same order, give a bit-identical trace.
//
// Who is in line: the people (and the robot) in line(), in order from the point of service.
// Person::line_index >= 0 means in line; a person moving up keeps the index and has role kWalking.
// The robot joins the line when it stands behind the last member within that member's farthest
// personal-space spacing (+ line.join_tolerance_m) and near the line's path, or at the point of
// service when nobody is in line. When it is the head and within service.radius_m of the point of
// service, the attendant takes its order: hear() text containing "coffee" puts a cup in the
// holder after the robot's service time. The served robot leaves the line when it is 1 m away
// from the point of service; any robot leaves it when it strays 2 x lateral_tolerance_m off the
// line's path.

#include <chrono>
#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include "lineup/sim/line_path.hpp"
#include "lineup/sim/robot.hpp"
#include "lineup/sim/scenario.hpp"
#include "lineup/sim/sensors.hpp"

namespace lineup::sim {

inline constexpr std::uint32_t kRobotId = 0;  // people have ids from 1 (the attendant is 1)

struct LineMember {
  bool is_robot = false;
  std::uint32_t id = 0;  // kRobotId for the robot
  friend bool operator==(const LineMember&, const LineMember&) = default;
};

struct RobotState {
  Pose2 pose;  // ground truth, world frame
  double v_mps = 0.0;
  double omega_rad_s = 0.0;
  std::uint32_t bump_bits = 0;  // panels in contact during the last step
  int line_index = -1;
  bool cup_in_holder = false;
};

struct WorldEvent {
  std::int64_t time_ns = 0;
  std::string text;
};

class World {
 public:
  // Builds the people and the robot; throws std::runtime_error naming the scenario file and the
  // entry when someone would stand in a wall, in the counter, or on someone else.
  explicit World(const Scenario& scenario);

  // --- time ---
  std::int64_t time_ns() const { return time_ns_; }
  double time_s() const { return static_cast<double>(time_ns_) * 1e-9; }
  std::int64_t step_ns() const { return step_ns_; }
  bool time_up() const { return time_ns_ >= limit_ns_; }
  // One fixed step (scenario step_s).
  void step();
  // Advances by dt, in equal sub-steps of at most the fixed step.
  void step(std::chrono::nanoseconds dt);

  // --- the robot ---
  void command_velocity(double v_mps, double omega_rad_s);
  const SynchroDrive& robot() const { return robot_; }
  RobotState robot_state() const;
  const Odometry& odometry() const { return robot_.odometry(); }
  std::uint32_t bump_bits() const { return bump_bits_; }
  // Each call draws from its own random stream.
  RangeScan sense_sonar();
  RangeScan sense_laser();
  const SonarParams& sonar_params() const { return scenario_.robot.sonar; }
  const LaserParams& laser_params() const { return scenario_.robot.laser; }

  // --- speech and service ---
  void hear(std::string_view text);
  bool cup_in_holder() const { return cup_in_holder_; }
  void take_cup() { cup_in_holder_ = false; }
  bool robot_served() const { return robot_served_; }
  int robot_line_index() const { return robot_line_index_; }

  // --- ground truth (for evaluation and the renderer; never for behaviour) ---
  const std::vector<Person>& people() const { return people_; }
  const Person* person(std::uint32_t id) const;
  const std::vector<LineMember>& line() const { return line_; }
  const LinePath& line_path() const { return path_; }
  const OccupancyMap& map() const { return scenario_.map; }
  const Places& places() const { return scenario_.places; }
  const Scenario& scenario() const { return scenario_; }
  const std::vector<WorldEvent>& events() const { return events_; }
  // Spacing bounds between line members k-1 and k as they stand now (k >= 1).
  Spacing spacing_bounds(std::size_t k) const;

 private:
  enum class Activity { kStanding, kWaiting, kMovingUp, kArriving, kLeaving, kStatic };
  struct Agent {
    Activity activity = Activity::kStatic;
    double spacing_fraction = 0.5;
    double facing_offset_rad = 0.0;
    double reaction_s = 0.5;
    double service_s = 30.0;
    double speed_mps = 0.0;
    std::int64_t move_at_ns = 0;
    Pose2 target;
    double target_s_m = 0.0;
    std::size_t route_index = 0;
  };
  struct Pending {
    std::int64_t time_ns = 0;
    std::string from_place;
    double robot_within_m = -1.0;  // < 0: no condition on the robot
    double interval_s = 0.0;       // after the one before it of the same group, once triggered
    int group = -1;                // late_joiners[group]
  };

  void build_people();
  std::uint32_t add_person(const Pose2& pose, const BodyShape& body, Role role, const Agent& agent);
  Agent draw_line_agent(int index_in_spec);
  void check_clear(const Person& p, const std::string& entry) const;
  std::size_t index_of(std::uint32_t id) const;
  Pose2 member_pose(const LineMember& m) const;

  void substep(std::int64_t dt_ns);
  void spawn_late_joiners();
  void serve();
  void update_robot_membership();
  void layout_line();
  void move_people(double dt_s);
  void move_robot(double dt_s);
  bool walk_toward(std::size_t i, Vec2 goal, double dt_s, bool face_motion);
  void turn_toward(std::size_t i, double heading_rad, double dt_s);
  Slot end_slot(const Agent& a) const;
  void refresh_line_indices();
  void log(std::string text);

  Scenario scenario_;
  std::int64_t time_ns_ = 0;
  std::int64_t step_ns_ = 10'000'000;
  std::int64_t limit_ns_ = 0;
  Rng people_rng_;
  Rng sonar_rng_;
  Rng laser_rng_;
  LinePath path_;
  SynchroDrive robot_;
  std::uint32_t bump_bits_ = 0;
  std::vector<Person> people_;
  std::vector<Agent> agents_;  // parallel to people_
  std::vector<LineMember> line_;
  std::vector<Pending> pending_;  // late joiners not yet arrived
  std::uint32_t next_id_ = 1;
  int robot_line_index_ = -1;
  // Attendant
  enum class Service { kIdle, kServingPerson, kWaitingForOrder, kPreparingCup, kDone };
  Service service_ = Service::kIdle;
  std::uint32_t serving_id_ = 0;
  std::int64_t service_end_ns_ = 0;
  double robot_service_s_ = 15.0;
  bool cup_in_holder_ = false;
  bool robot_served_ = false;
  std::vector<WorldEvent> events_;
};

}  // namespace lineup::sim
