// Lines of people: personal space, spacing, curves, orientations, bodies, service and move-up,
// late joiners, bystanders, and the robot's turn at the counter.
#include <catch2/catch.hpp>

#include <cmath>
#include <numbers>

#include "lineup/sim/body.hpp"
#include "lineup/sim/demo_driver.hpp"
#include "lineup/sim/personal_space.hpp"
#include "sim_test_support.hpp"

using namespace lineup::sim;
using lineup::sim::test::run_for;
using lineup::sim::test::scenario_path;

namespace {

constexpr double kPi = std::numbers::pi;
constexpr double kDeg = kPi / 180.0;

const char* const kScenarios[] = {"empty_counter", "line_of_3",          "line_of_6",          "curved_line",
                                  "late_joiner",   "bystander_near_end", "mixed_orientations", "varied_bodies"};

const Person& by_id(const World& w, std::uint32_t id) {
  const Person* p = w.person(id);
  REQUIRE(p != nullptr);
  return *p;
}

// Every adjacent pair in line is spaced within [closest, farthest] for how they stand.
// Where the next person would stand behind the last in line of scenario s (the middle of the band).
Pose2 next_place(const Scenario& s) {
  const World probe(s);
  const Person& last = by_id(probe, probe.line().back().id);
  const double sl = probe.line_path().project(position(last.pose));
  return place_behind(probe.line_path(), s.personal_space, last.pose, sl, 0.5, 0.0).pose;
}

void check_spacing(const World& w) {
  for (std::size_t k = 1; k < w.line().size(); ++k) {
    const Spacing b = w.spacing_bounds(k);
    const auto pose = [&](const LineMember& m) { return m.is_robot ? w.robot().pose() : by_id(w, m.id).pose; };
    const double d = norm(position(pose(w.line()[k])) - position(pose(w.line()[k - 1])));
    INFO("members " << k - 1 << " and " << k << ": " << d << " m, bounds [" << b.closest_m << ", " << b.farthest_m << "]");
    CHECK(d >= b.closest_m - 1e-9);
    CHECK(d <= b.farthest_m + 1e-9);
  }
}

}  // namespace

TEST_CASE("personal space: the radius table, smoothly interpolated and symmetric", "[line][personal_space]") {
  const PersonalSpace ps;
  CHECK(ps.radius_m(0.0) == Approx(0.65));
  CHECK(ps.radius_m(45 * kDeg) == Approx(0.55));
  CHECK(ps.radius_m(90 * kDeg) == Approx(0.45));
  CHECK(ps.radius_m(135 * kDeg) == Approx(0.40));
  CHECK(ps.radius_m(kPi) == Approx(0.40));
  double prev = ps.radius_m(0.0);
  for (int d = 1; d <= 180; ++d) {
    const double r = ps.radius_m(d * kDeg);
    CHECK(r <= prev + 1e-12);  // never grows toward the back
    CHECK(std::abs(r - prev) < 0.01);
    CHECK(ps.radius_m(-d * kDeg) == Approx(r));
    prev = r;
  }
}

TEST_CASE("personal space: closest and farthest spacing for a pair", "[line][personal_space]") {
  const PersonalSpace ps;
  // A ahead facing the counter (+x); B behind facing A: A's back 0.40, B's front 0.65.
  const Spacing s = line_spacing(ps, {0.0, 0.0, 0.0}, {-1.0, 0.0, 0.0});
  CHECK(s.closest_m == Approx(0.65));
  CHECK(s.farthest_m == Approx(1.05));
  // B standing backwards: both show their backs.
  const Spacing back = line_spacing(ps, {0.0, 0.0, 0.0}, {-1.0, 0.0, kPi});
  CHECK(back.closest_m == Approx(0.40));
  CHECK(back.farthest_m == Approx(0.80));
  // B sideways: its side 0.45.
  const Spacing side = line_spacing(ps, {0.0, 0.0, 0.0}, {-1.0, 0.0, 0.5 * kPi});
  CHECK(side.closest_m == Approx(0.45));
  CHECK(side.farthest_m == Approx(0.85));
}

TEST_CASE("every scenario loads; its lines are spaced between closest and farthest", "[line][scenarios]") {
  for (const char* name : kScenarios) {
    INFO(name);
    const Scenario s = load_scenario(scenario_path(name));
    World w(s);
    CHECK(static_cast<int>(w.line().size()) == s.line.count);
    check_spacing(w);
  }
}

TEST_CASE("spacing policies: closest and farthest", "[line]") {
  Scenario s = load_scenario(scenario_path("line_of_6"));
  for (auto policy : {SpacingPolicy::kClosest, SpacingPolicy::kFarthest}) {
    s.line.spacing = policy;
    World w(s);
    for (std::size_t k = 1; k < w.line().size(); ++k) {
      const Spacing b = w.spacing_bounds(k);
      const double d = norm(position(by_id(w, w.line()[k].id).pose) - position(by_id(w, w.line()[k - 1].id).pose));
      CHECK(d == Approx(policy == SpacingPolicy::kClosest ? b.closest_m : b.farthest_m).margin(1e-9));
    }
  }
}

TEST_CASE("people never stand or walk inside walls", "[line][scenarios]") {
  for (const char* name : kScenarios) {
    INFO(name);
    Scenario s = load_scenario(scenario_path(name));
    s.service.time_s = {4.0, 8.0};
    for (auto& l : s.late_joiners) {
      l.time_s = std::min(l.time_s, 5.0);
      l.robot_within_m = -1.0;  // every one walks in, wherever the robot is
    }
    World w(s);
    for (int i = 0; i < 6000; ++i) {  // 60 s: people are served, leave, move up and join
      w.step();
      if (i % 10 != 0) continue;
      for (const Person& p : w.people()) {
        INFO("person " << p.id << " at (" << p.pose.x_m << ", " << p.pose.y_m << ") at t = " << w.time_s());
        REQUIRE_FALSE(ellipse_hits_map(w.map(), body_footprint(p)));
      }
    }
  }
}

TEST_CASE("the attendant serves the head; the served person leaves; the others move up", "[line][service]") {
  Scenario s = load_scenario(scenario_path("line_of_3"));
  s.service.time_s = {5.0, 5.0};
  World w(s);
  const Pose2 pos = w.places().pose("point_of_service");
  REQUIRE(w.line().size() == 3u);
  const std::uint32_t a = w.line()[0].id, b = w.line()[1].id, c = w.line()[2].id;
  const double b_gap = norm(position(by_id(w, b).pose) - position(pos));
  run_for(w, 5.05);
  CHECK(by_id(w, a).line_index == -1);
  CHECK(by_id(w, a).role == Role::kWalking);
  CHECK(by_id(w, b).line_index == 0);
  CHECK(by_id(w, c).line_index == 1);
  // B waits a reaction time, then walks ~1 m up; C follows after its own reaction.
  run_for(w, 0.2);
  CHECK(norm(position(by_id(w, b).pose) - position(pos)) == Approx(b_gap));
  run_for(w, 4.5);
  CHECK(norm(position(by_id(w, b).pose) - position(pos)) < 1e-6);
  CHECK(by_id(w, b).role == Role::kInLine);
  CHECK(by_id(w, c).role == Role::kInLine);
  check_spacing(w);
  // A walks out through the exit and is gone; B is being served.
  run_for(w, 8.0);
  CHECK(w.person(a) == nullptr);
  CHECK(w.line().size() == 1u);  // B served at ~8.7 s and gone by now; C is the head
  CHECK(w.line()[0].id == c);
}

TEST_CASE("service.first_time_s: the one at the counter takes longer, the others as usual", "[line][service]") {
  Scenario s = load_scenario(scenario_path("line_of_3"));
  s.service.time_s = {5.0, 5.0};
  s.service.first_time_s = std::pair{12.0, 12.0};
  World w(s);
  REQUIRE(w.line().size() == 3u);
  const std::uint32_t a = w.line()[0].id, b = w.line()[1].id;
  run_for(w, 11.9);
  CHECK(by_id(w, a).line_index == 0);  // still being served (5 s without first_time_s)
  run_for(w, 0.2);
  CHECK(by_id(w, a).line_index == -1);
  CHECK(by_id(w, b).line_index == 0);
  // The bystander scenario reads it from its file.
  const Scenario by = load_scenario(scenario_path("bystander_near_end"));
  REQUIRE(by.service.first_time_s.has_value());
  CHECK(by.service.first_time_s->first == Approx(80.0));
}

TEST_CASE("a late joiner walks in and joins the end of the line", "[line][late]") {
  Scenario s = load_scenario(scenario_path("late_joiner"));
  s.line.count = 2;
  s.late_joiners = {{1.0, 1, "arrival", 2.0}};
  s.service.time_s = {100.0, 100.0};
  World w(s);
  REQUIRE(w.line().size() == 2u);
  run_for(w, 3.0);
  const Person& joiner = w.people().back();
  const std::uint32_t id = joiner.id;
  CHECK(joiner.role == Role::kWalking);
  CHECK(joiner.line_index == -1);
  CHECK(w.line().size() == 2u);
  // Within walking.join_radius_m of the place behind the last, the end is theirs: in line
  // (index 2) while still walking the last steps.
  bool claimed_while_walking = false;
  for (int k = 0; k < 250 && by_id(w, id).role != Role::kInLine; ++k) {
    run_for(w, 0.1);
    const Person& p = by_id(w, id);
    if (p.line_index == 2 && p.role == Role::kWalking) claimed_while_walking = true;
  }
  CHECK(claimed_while_walking);
  CHECK(by_id(w, id).line_index == 2);
  CHECK(by_id(w, id).role == Role::kInLine);
  check_spacing(w);
}

TEST_CASE("a late joiner gets in line behind the robot when the robot is at the end", "[line][late]") {
  Scenario s = load_scenario(scenario_path("late_joiner"));
  s.line.count = 2;
  s.late_joiners = {{2.0, 1, "arrival", 2.0}};
  s.service.time_s = {100.0, 100.0};
  // Put the robot where the third person would stand.
  s.robot.start = next_place(s);
  World w(s);
  w.step();
  CHECK(w.robot_line_index() == 2);
  run_for(w, 30.0);
  const Person& joiner = w.people().back();
  CHECK(joiner.line_index == 3);
  check_spacing(w);
}

TEST_CASE("a late joiner steps round the robot standing in its way", "[line][late]") {
  Scenario s = load_scenario(scenario_path("late_joiner"));
  s.line.count = 2;
  s.late_joiners = {{1.0, 1, "line_side", 2.0}};
  s.service.time_s = {100.0, 100.0};
  // The robot halfway on the straight way from line_side to where the third would stand.
  const Vec2 slot = position(next_place(s));
  const Vec2 from = position(s.places.pose("line_side"));
  s.robot.start = {0.5 * (slot.x_m + from.x_m), 0.5 * (slot.y_m + from.y_m), 0.0};
  World w(s);
  run_for(w, 25.0);
  const Person& joiner = w.people().back();
  CHECK(joiner.line_index == 2);
  CHECK(joiner.role == Role::kInLine);
  CHECK(w.robot_line_index() == -1);
  CHECK(w.bump_bits() == 0u);
}

TEST_CASE("a robot-triggered late joiner arrives only when the robot nears the end of the line", "[line][late]") {
  Scenario s = load_scenario(scenario_path("late_joiner"));
  LateJoinerSpec l;
  l.time_s = 1.0;
  l.count = 2;
  l.from_place = "arrival";
  l.interval_s = 3.0;
  l.robot_within_m = 2.5;
  s.late_joiners = {l};
  s.service.time_s = {100.0, 100.0};
  World far(s);
  const std::size_t people = far.people().size();
  run_for(far, 20.0);  // the robot stands at the foyer entrance, far from the line
  CHECK(far.people().size() == people);

  // The robot placed behind the last person: the first arrives at once, the second 3 s later.
  s.robot.start = next_place(s);
  s.robot.start.x_m -= 0.8;  // a little further back along the (straight, eastward) line
  World near(s);
  run_for(near, 1.5);
  CHECK(near.people().size() == people + 1);
  run_for(near, 1.0);
  CHECK(near.people().size() == people + 1);
  run_for(near, 2.5);
  CHECK(near.people().size() == people + 2);
}

TEST_CASE("bystanders stand near the line without being in it", "[line][bystanders]") {
  const Scenario s = load_scenario(scenario_path("bystander_near_end"));
  const World w(s);
  int bystanders = 0;
  const Person& last = by_id(w, w.line().back().id);
  for (const Person& p : w.people()) {
    if (p.role != Role::kBystander) continue;
    ++bystanders;
    CHECK(p.line_index == -1);
    for (const LineMember& m : w.line()) CHECK(m.id != p.id);
    CHECK(norm(position(p.pose) - position(last.pose)) < 2.7);
  }
  CHECK(bystanders == 2);
  // The first stands 1.5-2.5 m off the line's axis.
  double lateral = 0.0;
  const Person& first = w.people()[w.people().size() - 2];
  (void)w.line_path().project(position(first.pose), &lateral);
  CHECK(lateral >= 1.5 - 1e-9);
  CHECK(lateral <= 2.5 + 1e-9);
}

TEST_CASE("mixed orientations: sideways and backwards people in line", "[line][orientation]") {
  const Scenario s = load_scenario(scenario_path("mixed_orientations"));
  const World w(s);
  REQUIRE(w.line().size() == 5u);
  const double tolerance = 4.0 * s.line.orientation_sigma_rad;
  const double expected[] = {0.0, 0.5 * kPi, 0.0, kPi, -0.5 * kPi};  // relative to facing the one ahead
  for (std::size_t k = 1; k < 5; ++k) {
    const Person& p = by_id(w, w.line()[k].id);
    const Person& ahead = by_id(w, w.line()[k - 1].id);
    const double toward_ahead = heading_to(position(p.pose), position(ahead.pose));
    INFO("member " << k);
    CHECK(std::abs(wrap_angle(p.pose.theta_rad - toward_ahead - expected[k])) < tolerance);
  }
  const Pose2 pos = w.places().pose("point_of_service");
  CHECK(std::abs(wrap_angle(by_id(w, w.line()[0].id).pose.theta_rad - pos.theta_rad)) < tolerance);
}

TEST_CASE("a curved line bends by about the configured angle per person", "[line][curve]") {
  const Scenario s = load_scenario(scenario_path("curved_line"));
  const World w(s);
  REQUIRE(w.line().size() == 5u);
  std::vector<Vec2> p;
  for (const LineMember& m : w.line()) p.push_back(position(by_id(w, m.id).pose));
  for (std::size_t k = 2; k < p.size(); ++k) {
    const double turn = wrap_angle(heading_to(p[k - 1], p[k]) - heading_to(p[k - 2], p[k - 1]));
    INFO("turn at member " << k - 1 << ": " << turn / kDeg << " degrees");
    CHECK(turn / kDeg == Approx(-15.0).margin(5.0));
  }
}

TEST_CASE("varied bodies: heights, girths and hats as configured and drawn", "[line][bodies]") {
  const Scenario s = load_scenario(scenario_path("varied_bodies"));
  const World w(s);
  const Person& tall = by_id(w, w.line()[0].id);
  const Person& small = by_id(w, w.line()[1].id);
  CHECK(tall.body.height_m == 1.95);
  CHECK(tall.body.hat);
  CHECK(tall.body.hat_height_m > 0.0);
  CHECK(small.body.height_m == 1.50);
  CHECK_FALSE(small.body.hat);
  CHECK(by_id(w, w.line()[2].id).body.shoulder_width_m == Approx(0.52));
  Rng rng(8);
  BodyDistribution dist;
  dist.hat_probability = 0.25;
  int hats = 0;
  for (int i = 0; i < 2000; ++i) {
    const BodyShape b = draw_body(dist, {}, rng);
    CHECK(b.height_m >= 1.50);
    CHECK(b.height_m <= 1.95);
    CHECK(b.head_radius_m >= 0.085);
    CHECK(b.head_radius_m <= 0.105);
    hats += b.hat ? 1 : 0;
  }
  CHECK(hats / 2000.0 == Approx(0.25).margin(0.03));
}

TEST_CASE("at the head of the line, asking for coffee gets a cup after the service time", "[line][coffee]") {
  Scenario s = load_scenario(scenario_path("empty_counter"));
  s.service.robot_time_s = {3.0, 3.0};
  const Pose2 pos = s.places.pose("point_of_service");
  s.robot.start = compose(pos, {-0.2, 0.0, 0.0});
  World w(s);
  w.hear("Hello");  // not yet in line: ignored
  w.step();
  CHECK(w.robot_line_index() == 0);
  w.hear("Good morning.");
  run_for(w, 5.0);
  CHECK_FALSE(w.cup_in_holder());
  w.hear("One coffee, please.");
  run_for(w, 2.9);
  CHECK_FALSE(w.cup_in_holder());
  run_for(w, 0.2);
  CHECK(w.cup_in_holder());
  CHECK(w.robot_served());
  // Driving away leaves the line; the cup stays until taken.
  w.command_velocity(-0.2, 0.0);
  run_for(w, 8.0);
  CHECK(w.robot_line_index() == -1);
  CHECK(w.cup_in_holder());
  w.take_cup();
  CHECK_FALSE(w.cup_in_holder());
}

TEST_CASE("the attendant does not serve the robot while others are ahead of it", "[line][coffee]") {
  Scenario s = load_scenario(scenario_path("line_of_3"));
  s.service.time_s = {100.0, 100.0};
  World w(s);
  w.hear("One coffee, please.");
  run_for(w, 30.0);
  CHECK_FALSE(w.cup_in_holder());
}

TEST_CASE("the demo driver queues behind three people and comes back with coffee", "[line][coffee][driver]") {
  Scenario s = load_scenario(scenario_path("line_of_3"));
  s.service.time_s = {20.0, 25.0};  // the robot (0.2 m/s) needs ~50 s to reach the line
  World w(s);
  DemoDriver driver(w);
  bool was_in_line_behind_people = false;
  while (!w.time_up() && driver.phase() != DemoDriver::Phase::kDone) {
    if (w.time_ns() % 100'000'000 == 0) driver.tick(w);
    w.step();
    if (w.robot_line_index() > 0) was_in_line_behind_people = true;
  }
  CHECK(was_in_line_behind_people);
  CHECK(w.robot_served());
  CHECK(w.cup_in_holder());
  CHECK(driver.phase() == DemoDriver::Phase::kDone);
}
