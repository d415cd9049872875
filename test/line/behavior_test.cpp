// The stand_in_line state machine (components/stand_in_line/lib) on synthetic inputs: the robot's
// pose integrated from its own commands, people placed by hand and seen through the test-only
// fake detector, range points given directly. No DDS, no simulator.
#include <catch2/catch.hpp>

#include <lineup/stand_in_line/behavior.hpp>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <functional>
#include <optional>
#include <random>
#include <string>
#include <vector>

#include "support/fake_detector.hpp"

using namespace lineup::line;
using lineup::line::testing::FakeDetector;
using lineup::line::testing::FakeDetectorConfig;
using lineup::line::testing::TruePerson;

namespace {

// Robot centre to a person's centre where the simulator's robot (radius 0.31 m) touches the
// widest body (shoulders and arms, 0.33 m from the centre): nearer is a bump in the trials.
constexpr double kContactM = 0.64;

// Counter to the east of the origin; the line forms toward -x.
const Pose2 kPos{0.0, 0.0, kPi};

FakeDetectorConfig exact_detector() {
  FakeDetectorConfig c;
  c.miss_probability = 0.0;
  c.position_sigma_m = 0.0;
  c.position_sigma_per_m = 0.0;
  c.orientation_sigma_side_rad = 0.0;
  c.orientation_sigma_back_rad = 0.0;
  return c;
}

// Integrates the robot's commands, moves the head, feeds the camera at 5 Hz.
struct Rig {
  Behavior b;
  Pose2 robot;
  double pan = 0.0, pan_cmd = 0.0;
  double t = 0.0;
  std::vector<TruePerson> people;
  FakeDetector detector;
  std::vector<std::string> said;
  int frames = 0;
  std::function<RangePoints(const Rig&)> ranges;  // optional
  std::function<std::vector<SeenPerson>(const Rig&)> phantoms;  // optional: false detections added
  // Optional localisation error: the pose the behaviour is given is off the true one by a random
  // offset (sigma per axis, m; a tenth of it in rad), drawn anew at each laser update (10 Hz).
  double pose_sigma_m = 0.0;
  Pose2 pose_error{0.0, 0.0, 0.0};
  std::mt19937_64 pose_rng{11};

  Rig(BehaviorConfig cfg, Pose2 start, FakeDetectorConfig det = exact_detector())
      : b(cfg), robot(start), detector(det, 7) {}

  // Where the behaviour believes the robot is.
  Pose2 believed() const {
    return {robot.x_m + pose_error.x_m, robot.y_m + pose_error.y_m, wrap_angle(robot.theta_rad + pose_error.theta_rad)};
  }

  void tick(double dt = 0.05) {
    const bool moving = std::abs(pan - pan_cmd) > 1e-3;
    if (pose_sigma_m > 0.0 && frames % 2 == 0) {
      std::normal_distribution<double> n(0.0, pose_sigma_m);
      pose_error = {n(pose_rng), n(pose_rng), 0.1 * n(pose_rng)};
    }
    if (ranges) b.on_ranges(ranges(*this));
    const Command c = b.step(t, believed(), pan, moving);
    if (c.head_pan_rad) pan_cmd = *c.head_pan_rad;
    if (c.say) said.push_back(*c.say);
    const double v = c.drive ? c.v_mps : 0.0, w = c.drive ? c.omega_radps : 0.0;
    REQUIRE(std::abs(v) <= b.config().max_speed_mps + 1e-9);
    robot.x_m += v * dt * std::cos(robot.theta_rad + 0.5 * w * dt);
    robot.y_m += v * dt * std::sin(robot.theta_rad + 0.5 * w * dt);
    robot.theta_rad = wrap_angle(robot.theta_rad + w * dt);
    const double step = 1.5 * dt;
    pan += std::clamp(pan_cmd - pan, -step, step);
    t += dt;
    if (std::getenv("LINE_DEBUG") && frames % 20 == 0) {
      std::printf("t %6.2f %-11s (%.2f, %.2f, %.2f) pan %.2f v %.2f w %.2f: %s\n", t, to_string(b.state()), robot.x_m,
                  robot.y_m, robot.theta_rad, pan, v, w, b.detail().c_str());
      if (std::getenv("LINE_PLAN")) std::printf("   plan %s\n", b.plan_summary().c_str());
    }
    if (++frames % 4 == 0) {
      auto seen = detector.detect(people, robot, pan);
      if (phantoms) {
        const auto more = phantoms(*this);
        seen.insert(seen.end(), more.begin(), more.end());
      }
      b.on_people(t, believed(), pan, seen);
    }
  }
  bool run_until(const std::function<bool()>& pred, double max_s) {
    const double end = t + max_s;
    while (t < end) {
      if (pred()) return true;
      tick();
    }
    return pred();
  }
  bool run_until_state(State s, double max_s) {
    return run_until([&] { return b.state() == s; }, max_s);
  }
};

std::vector<TruePerson> straight_line(int n, double gap, double x0 = 0.0) {
  std::vector<TruePerson> v;
  for (int i = 0; i < n; ++i) v.push_back({{x0 - gap * i, 0.0, 0.0}, static_cast<std::uint32_t>(i + 1)});
  return v;
}

BehaviorConfig mode(bool paper) {
  BehaviorConfig c;
  c.paper_mode = paper;
  return c;
}

// At the observation point (1.5 m south of the point of service, facing the line), beside n
// people standing 0.8 m apart, task started.
Rig beside_line(BehaviorConfig cfg, int n) {
  Rig rig(cfg, {0.0, -1.5, kPi / 2});
  rig.people = straight_line(n, 0.8);
  rig.b.start(kPos, 0.0);
  return rig;
}

// The distance along the ray from `from` in direction `a` to the nearest leg (two circles of
// 0.07 m, 0.2 m apart, each person), or `max_m`.
double leg_range_m(const Vec2& from, double a, const std::vector<TruePerson>& people, double max_m) {
  double best = max_m;
  for (const auto& p : people) {
    for (double side : {-0.1, 0.1}) {
      const Vec2 c = position(p.pose) + side * unit(p.pose.theta_rad + 0.5 * kPi);
      const Vec2 oc = from - c;
      const double bq = dot(oc, unit(a)), cq = dot(oc, oc) - 0.07 * 0.07, disc = bq * bq - cq;
      if (disc >= 0.0 && -bq - std::sqrt(disc) > 0.0) best = std::min(best, -bq - std::sqrt(disc));
    }
  }
  return best;
}

// Range points of people's legs for the laser stripe (64 rays over 30 degrees), by ray casting.
RangePoints legs_in_front(const Pose2& robot, const std::vector<TruePerson>& people) {
  RangePoints r;
  r.laser_valid = r.sonar_valid = true;
  const Vec2 mount = to_world(robot, {0.28, 0.0});
  for (int i = 0; i < 64; ++i) {
    const double a = robot.theta_rad - 0.2618 + 0.5236 * i / 63.0;
    const double range = leg_range_m(mount, a, people, 4.0);
    if (range < 4.0) r.laser_R.push_back(to_body(robot, mount + range * unit(a)));
  }
  return r;
}

// The laser's legs plus a ring of 24 sonars (25-degree beams from a 0.31 m ring, 7 rays each,
// the nearest leg surface in the beam reported on its axis, as the simulator's).
RangePoints legs_all_round(const Pose2& robot, const std::vector<TruePerson>& people) {
  RangePoints r = legs_in_front(robot, people);
  for (int k = 0; k < 24; ++k) {
    const double axis = 2.0 * kPi * k / 24.0;
    const Vec2 from = to_world(robot, 0.31 * unit(axis));
    double best = 6.5;
    for (int j = 0; j < 7; ++j) {
      const double a = robot.theta_rad + axis + (j - 3) * (25.0 * kPi / 180.0) / 6.0;
      best = std::min(best, leg_range_m(from, a, people, 6.5));
    }
    if (best < 6.5) r.sonar_R.push_back((0.31 + best) * unit(axis));
  }
  return r;
}

// The laser stripe on a flat counter face at x = face_x_m (the point of service is 0.5 m from
// it), seen only from within `reach_m` of the robot's centre.
RangePoints counter_face(const Pose2& robot, double reach_m = 4.0, double face_x_m = 0.5) {
  RangePoints p;
  p.laser_valid = p.sonar_valid = true;
  if (face_x_m - robot.x_m > reach_m) return p;
  const Vec2 mount = to_world(robot, {0.28, 0.0});
  for (int i = 0; i < 64; ++i) {
    const double a = robot.theta_rad - 0.2618 + 0.5236 * i / 63.0;
    const double t = (face_x_m - mount.x_m) / std::cos(a);
    if (t > 0 && t < 4.0) p.laser_R.push_back(to_body(robot, mount + t * unit(a)));
  }
  return p;
}

// Runs the rig until the robot is IN_LINE (REQUIREd within max_s): how near it came to `who`
// (centre to centre) and whether it backed off from something unseen on the way.
struct WayIn {
  double nearest_m = 10.0;
  bool backed_off = false;
};
WayIn run_into_line(Rig& rig, const Pose2& who, double max_s = 300.0) {
  WayIn w;
  REQUIRE(rig.run_until(
      [&] {
        w.nearest_m = std::min(w.nearest_m, norm(position(rig.robot) - position(who)));
        w.backed_off = w.backed_off || rig.b.detail().find("backing off") != std::string::npos;
        return rig.b.state() == State::kInLine;
      },
      max_s));
  return w;
}

}  // namespace

TEST_CASE("behaviour: approaches the observation point 1.5 m beside the point of service, on its side",
          "[behavior]") {
  Rig rig(mode(false), {-4.0, -3.0, 0.0});
  rig.b.start(kPos, 0.0);
  CHECK(rig.b.state() == State::kApproaching);
  REQUIRE(rig.run_until([&] { return rig.b.state() != State::kApproaching; }, 120.0));
  // Arrived on the robot's side (south of the line's axis), facing across the line.
  CHECK(rig.robot.x_m == Approx(0.0).margin(0.08));
  CHECK(rig.robot.y_m == Approx(-1.5).margin(0.08));
  CHECK(wrap_angle(rig.robot.theta_rad - kPi / 2) == Approx(0.0).margin(0.08));
  // The same from the other side: the north.
  Rig north(mode(false), {-4.0, 3.0, 0.0});
  north.b.start(kPos, 0.0);
  REQUIRE(north.run_until([&] { return north.b.state() != State::kApproaching; }, 120.0));
  CHECK(north.robot.y_m == Approx(1.5).margin(0.08));
}

TEST_CASE("behaviour: nobody at the point of service: takes the head of the line", "[behavior]") {
  for (bool paper : {true, false}) {
    INFO("paper_mode " << paper);
    Rig rig(mode(paper), {0.0, -1.5, kPi / 2});
    rig.b.start(kPos, 0.0);
    REQUIRE(rig.run_until_state(State::kJoining, 20.0));
    CHECK(rig.b.line().members.empty());
    // Beyond the paper, from behind along the line's axis, as the next customer steps up, not
    // along the counter's face from the observation point (seed 10059: blocked at the counter's
    // corner, the robot ordered from there and was never served).
    bool from_behind = false;
    REQUIRE(rig.run_until(
        [&] {
          from_behind = from_behind || (rig.robot.x_m < -0.6 && std::abs(rig.robot.y_m) < 0.15);
          return rig.b.state() == State::kAtHead;
        },
        90.0));
    CHECK(from_behind == !paper);
    CHECK(norm(position(rig.robot) - position(kPos)) < 0.08);
    CHECK(std::abs(wrap_angle(rig.robot.theta_rad)) < 0.08);  // facing the counter
    CHECK(rig.b.people_ahead() == 0);
  }
}

// Seed 9111 of the trial suite: the head of the line had just been served and the next one had
// not moved up yet; from beside the point of service the camera saw nobody, and the robot took
// the head of a line of five. Now it looks down the line first.
TEST_CASE("behaviour: nobody at the point of service but a line behind it: joins the line",
          "[behavior]") {
  // Whole people are found only well inside the image: a camera of 0.9 rad (52 deg) here, so
  // that from beside the point of service the first look (0.45 m down the line) misses the
  // first in line at 1.5 m.
  FakeDetectorConfig camera = exact_detector();
  camera.fov_rad = 0.9;
  for (bool paper : {false, true}) {
    INFO("paper_mode " << paper);
    BehaviorConfig cfg = mode(paper);
    cfg.camera_fov_rad = camera.fov_rad;
    Rig rig(cfg, {0.0, -1.5, kPi / 2}, camera);
    rig.people = straight_line(3, 0.9, -1.5);  // x = -1.5, -2.4, -3.3
    rig.b.start(kPos, 0.0);
    REQUIRE(rig.run_until([&] { return rig.b.state() == State::kJoining; }, 60.0));
    if (paper) {
      // The paper's robot looks once, sees nobody at the point of service and takes the head.
      CHECK(rig.b.line().members.empty());
      continue;
    }
    REQUIRE(rig.run_until_state(State::kInLine, 200.0));
    CHECK(rig.b.line().members.size() == 3);
    CHECK(rig.robot.x_m == Approx(-4.15).margin(0.2));
    CHECK(std::abs(rig.robot.y_m) < 0.2);
  }
}

TEST_CASE("behaviour: a short line in view: joins behind the last at the mean spacing", "[behavior]") {
  for (bool paper : {true, false}) {
    INFO("paper_mode " << paper);
    Rig rig(mode(paper), {0.0, -1.5, kPi / 2});
    rig.people = straight_line(2, 0.8);  // at x 0 and -0.8
    rig.b.start(kPos, 0.0);
    REQUIRE(rig.run_until_state(State::kInLine, 120.0));
    REQUIRE(rig.b.line().members.size() == 2);
    // Behind the second person (x = -0.8), at 0.85 m (0.40 back + 0.65 front, mean), facing them.
    CHECK(rig.robot.x_m == Approx(-1.65).margin(0.08));
    CHECK(rig.robot.y_m == Approx(0.0).margin(0.08));
    CHECK(std::abs(wrap_angle(rig.robot.theta_rad)) < 0.1);
    CHECK(rig.b.people_ahead() == 2);
  }
}

TEST_CASE("behaviour: a long line: moves down it, looking, until the gap opens", "[behavior]") {
  for (bool paper : {true, false}) {
    INFO("paper_mode " << paper);
    Rig rig(mode(paper), {0.0, -1.5, kPi / 2}, FakeDetectorConfig{});  // with noise
    rig.people = straight_line(5, 0.9);
    // Someone 2 m behind the last: not in line (the gap exceeds the farthest spacing).
    rig.people.push_back({{-3.6 - 2.0, 0.0, 0.0}, 9});
    rig.b.start(kPos, 0.0);
    bool searched = false;
    REQUIRE(rig.run_until(
        [&] {
          searched = searched || rig.b.state() == State::kSearching;
          return rig.b.state() == State::kInLine;
        },
        300.0));
    CHECK(searched);
    CHECK(rig.b.line().members.size() == 5);
    // Behind the fifth (x = -3.6): 0.85 m further.
    CHECK(rig.robot.x_m == Approx(-4.45).margin(0.15));
    CHECK(rig.robot.y_m == Approx(0.0).margin(0.15));
  }
}

TEST_CASE("behaviour: people hidden behind the one nearer the camera are not forgotten", "[behavior][occlusion]") {
  Behavior b(mode(false));
  b.start(kPos, 0.0);
  const std::vector<TruePerson> people = straight_line(3, 0.8);  // x = 0, -0.8, -1.6
  FakeDetector det(exact_detector(), 3);
  double t = 0.0;
  // From the side: all three seen, tracked.
  const Pose2 side{-0.8, -2.0, kPi / 2};
  for (int i = 0; i < 4; ++i) b.on_people(t += 0.2, side, 0.0, det.detect(people, side, 0.0));
  REQUIRE(b.tracks().size() == 3u);
  // From behind, on the line's axis: only the last is seen; the two ahead are hidden behind them.
  const Pose2 behind{-2.9, 0.0, 0.0};  // 1.3 m behind the last: nearer, the detector misses them
  for (int i = 0; i < 8; ++i) {
    const auto seen = det.detect(people, behind, 0.0);
    REQUIRE(seen.size() == 1u);
    b.on_people(t += 0.2, behind, 0.0, seen);
  }
  CHECK(b.tracks().size() == 3u);
  // Someone in plain view who is no longer there is forgotten.
  const std::vector<TruePerson> two(people.begin(), people.begin() + 2);
  for (int i = 0; i < 4; ++i) b.on_people(t += 0.2, side, 0.0, det.detect(two, side, 0.0));
  CHECK(b.tracks().size() == 2u);
}

TEST_CASE("behaviour: someone too near for the camera hides who stands behind them", "[behavior][occlusion]") {
  // Seed 10032 of the trials: a bystander 0.7 m in front of the robot, nearer than the detector
  // finds people, hid the customer at the point of service. Not seen, the customer was counted
  // as missed and forgotten, and the robot took the head of the line; the bystander's own track
  // was forgotten too, so nothing told the robot what blocked its way.
  Behavior b(mode(false));
  b.start(kPos, 0.0);
  const std::vector<TruePerson> people = {{{0.0, 0.0, 0.0}, 1}, {{-1.6, 0.1, kPi / 2}, 2}};
  FakeDetector det(exact_detector(), 5);
  double t = 0.0;
  const Pose2 side{-0.8, -2.0, kPi / 2};  // both seen from here
  for (int i = 0; i < 4; ++i) b.on_people(t += 0.2, side, 0.0, det.detect(people, side, 0.0));
  REQUIRE(b.tracks().size() == 2u);
  // 0.7 m behind the bystander, facing the point of service: the camera reports nobody.
  const Pose2 near{-2.3, 0.05, 0.0};
  for (int i = 0; i < 8; ++i) {
    const auto seen = det.detect(people, near, 0.0);
    REQUIRE(seen.empty());
    b.on_people(t += 0.2, near, 0.0, seen);
  }
  CHECK(b.tracks().size() == 2u);
}

TEST_CASE("behaviour: a bystander in the way into the line: goes round them (not in paper mode)",
          "[behavior][bystander]") {
  Rig rig = beside_line(mode(false), 2);
  // Off the line, facing away from it, right on the way from where the robot looks down the line
  // (1.5 m beside it) into the spot behind the second person.
  const TruePerson bystander{{-1.6, -0.8, -kPi / 2}, 9};
  rig.people.push_back(bystander);
  rig.ranges = [](const Rig& r) { return legs_in_front(r.robot, r.people); };
  double nearest = 10.0;
  bool detoured = false;
  REQUIRE(rig.run_until(
      [&] {
        nearest = std::min(nearest, norm(position(rig.robot) - position(bystander.pose)));
        detoured = detoured || std::abs(rig.robot.x_m + 1.6) > 0.5;  // stepped round them
        return rig.b.state() == State::kInLine;
      },
      200.0));
  CHECK(rig.b.line().members.size() == 2);
  CHECK(rig.robot.x_m == Approx(-1.65).margin(0.15));
  CHECK(std::abs(rig.robot.y_m) < 0.15);
  CHECK(nearest > kContactM);
  CHECK(detoured);
}

// Seed 9105 of the trial suite: a bystander stood on the robot's way from the observation point,
// where it would go to enter the line from the side, 0.8 m ahead of it: nearer than the camera
// sees whole people, and with the head turned to the spot. The robot was blocked for good.
// Now, blocked, it looks ahead; a bystander on its way is gone round, and one standing on the
// waypoint beside the spot makes it drive on to the spot itself.
TEST_CASE("behaviour: a bystander on the way from the observation point: goes round or past them",
          "[behavior][bystander]") {
  struct Case {
    const char* what;
    int in_line;
    double gap_m;
    Pose2 bystander;
    double x_end_m;
    double camera_min_range_m;
  };
  const Case cases[] = {
      // Two in line, the bystander on the waypoint beside the spot behind the second, facing the
      // line (the trial's layout); another one near the end, off the axis.
      {"on the waypoint beside the spot", 2, 0.8, {-1.78, -1.57, 1.68}, -1.65, 0.6},
      // The same with a camera that sees people from 1 m on (the simulated stereo: nearer, the
      // head leaves the image): blocked 0.8 m from them, the robot backs off to see them.
      {"on the waypoint, seen from 1 m on", 2, 0.8, {-1.78, -1.57, 1.68}, -1.65, 1.0},
      // Five in line: the bystander on the way down the line to the next observation point.
      {"on the way down a long line", 5, 0.9, {-1.3, -1.5, kPi / 2}, -4.45, 0.6},
      // Seeds 9314 and 9323: the bystander right beside the observation point, 0.75 m down the
      // line from it, facing the line, nearer than the camera sees people: the robot backs off
      // to see them, then goes round them (it bumped them four times).
      {"beside the observation point, seen from 1 m on", 5, 0.9, {-0.75, -1.45, kPi / 2}, -4.45, 1.0},
  };
  for (const Case& k : cases) {
    INFO(k.what);
    FakeDetectorConfig camera = exact_detector();
    camera.min_range_m = k.camera_min_range_m;
    BehaviorConfig cfg = mode(false);
    cfg.camera_min_range_m = k.camera_min_range_m;  // what the behaviour expects to see
    Rig rig(cfg, {0.0, -1.5, kPi / 2}, camera);
    rig.people = straight_line(k.in_line, k.gap_m);
    const TruePerson bystander{k.bystander, 9};
    rig.people.push_back(bystander);
    if (k.in_line == 2) rig.people.push_back({{-2.55, 0.45, 0.55}, 8});
    rig.ranges = [](const Rig& r) { return legs_in_front(r.robot, r.people); };
    rig.b.start(kPos, 0.0);
    const WayIn w = run_into_line(rig, bystander.pose);
    const double nearest = w.nearest_m;
    CHECK(w.backed_off == (k.camera_min_range_m > 0.9));
    CHECK(rig.b.line().members.size() == static_cast<std::size_t>(k.in_line));
    CHECK(rig.robot.x_m == Approx(k.x_end_m).margin(0.2));
    CHECK(std::abs(rig.robot.y_m) < 0.2);
    CHECK(nearest > kContactM);
  }
}

// Seeds 11032, 11232: on the way down the line, round a bystander, the first waypoint of the way
// round was blocked by something no track stood for; the robot stood there, blocked, for good.
// Here an unseen pillar (legs for the laser and sonar only) stands on each way round in turn.
TEST_CASE("behaviour: blocked on the way round a bystander by something unseen: gives up that waypoint",
          "[behavior][bystander]") {
  const TruePerson bystander{{-1.3, -1.5, kPi / 2}, 9};
  int given_up_total = 0;
  for (const Vec2 pillar : {Vec2{-0.85, -2.05}, Vec2{-1.3, -2.25}}) {
    INFO("pillar at " << pillar.x_m << ", " << pillar.y_m);
    Rig rig(mode(false), {0.0, -1.5, kPi / 2});
    rig.people = straight_line(5, 0.9);
    rig.people.push_back(bystander);
    const TruePerson unseen{{pillar.x_m, pillar.y_m, 0.0}, 10};
    rig.ranges = [unseen](const Rig& r) {
      std::vector<TruePerson> all = r.people;
      all.push_back(unseen);
      return legs_all_round(r.robot, all);
    };
    rig.b.start(kPos, 0.0);
    const WayIn w = run_into_line(rig, bystander.pose);
    given_up_total += rig.b.waypoints_given_up();
    CHECK(rig.b.line().members.size() == 5);
    CHECK(rig.robot.x_m == Approx(-4.45).margin(0.25));
    CHECK(w.nearest_m > kContactM);
  }
  CHECK(given_up_total >= 1);
}

// Seed 11232: going round a bystander on its way into the line, the robot was blocked by something
// unseen, looked again, and found the line grown beyond its view; it moved down the line with the
// ways round of the plan before still ahead of the new goal, on the far side of the bystander,
// and stood blocked for good. Moving down the line starts from no waypoints.
TEST_CASE("behaviour: moving down the line drops the ways round of the plan before",
          "[behavior][bystander]") {
  Rig rig = beside_line(mode(false), 2);
  const TruePerson bystander{{-1.6, -0.8, -kPi / 2}, 9};
  rig.people.push_back(bystander);
  std::optional<TruePerson> unseen;  // legs for the laser only
  rig.ranges = [&unseen](const Rig& r) {
    std::vector<TruePerson> all = r.people;
    if (unseen) all.push_back(*unseen);
    return legs_in_front(r.robot, all);
  };
  REQUIRE(rig.run_until(
      [&] { return rig.b.detail().find("going round them") != std::string::npos; }, 120.0));
  // On its way to the first waypoint round them, something unseen stands 0.55 m ahead; five more
  // join the line behind the second meanwhile, out to 5.05 m from the point of service.
  const std::string plan = rig.b.plan_summary();
  const std::size_t via = plan.find(" via (");
  REQUIRE(via != std::string::npos);
  Vec2 w{};
  REQUIRE(std::sscanf(plan.c_str() + via, " via (%lf, %lf)", &w.x_m, &w.y_m) == 2);
  const Vec2 here = position(rig.robot);
  const Vec2 block = here + 0.55 * unit(heading(here, w));
  unseen = TruePerson{{block.x_m, block.y_m, 0.0}, 20};
  for (int i = 0; i < 5; ++i)
    rig.people.push_back({{-1.65 - 0.85 * i, 0.0, 0.0}, static_cast<std::uint32_t>(3 + i)});
  bool moved_down = false;
  std::string plan_then;  // the plan as it starts down the line
  REQUIRE(rig.run_until(
      [&] {
        if (!moved_down && rig.b.detail().rfind("moving down the line", 0) == 0) {
          moved_down = true;
          plan_then = rig.b.plan_summary();
          unseen.reset();
        }
        return moved_down;
      },
      120.0));
  INFO("plan when moving down the line: " << plan_then);
  CHECK(plan_then.find(" via ") == std::string::npos);
  double nearest_m = 10.0;
  REQUIRE(rig.run_until(
      [&] {
        nearest_m = std::min(nearest_m, norm(position(rig.robot) - position(bystander.pose)));
        return rig.b.state() == State::kInLine;
      },
      300.0));
  CHECK(rig.b.line().members.size() == 7);
  CHECK(rig.robot.x_m == Approx(-5.9).margin(0.2));
  CHECK(std::abs(rig.robot.y_m) < 0.2);
  CHECK(nearest_m > kContactM);
}

// Seed 9405: someone the camera does not see (too near), a little off the robot's way, where
// the laser's fan (30 degrees) does not reach: only the sonar ring sees their legs. Their
// shoulders and arms reach 0.23 m beyond the legs' centres, so while moving into place the
// sonar's echoes keep the robot off as far as the laser's do.
TEST_CASE("behaviour: a bystander just beyond the spot, on the far side of the line: the robot still enters",
          "[behavior][bystander]") {
  // Seed 9532 of the trials: three in line, a bystander 0.8 m behind the last along the axis and
  // 0.52 m off it on the far side, facing away across it. The spot behind the last lies 0.5 m from
  // them; the robot, entering from its side, stopped 0.17 m short of the spot (their body's disc)
  // and stood there for good, still JOINING.
  Rig rig(mode(false), {0.0, -1.5, kPi / 2});
  rig.people = {{{0.0, 0.0, 0.0}, 1}, {{-0.83, 0.0, 0.0}, 2}, {{-1.48, 0.0, 0.0}, 3}};
  const TruePerson bystander{{-2.28, 0.52, 1.34}, 9};  // facing away from the line, as in the trial
  rig.people.push_back(bystander);
  rig.ranges = [](const Rig& r) { return legs_all_round(r.robot, r.people); };
  rig.b.start(kPos, 0.0);
  const WayIn w = run_into_line(rig, bystander.pose, 200.0);
  CHECK(rig.b.line().members.size() == 3);
  CHECK(rig.robot.x_m == Approx(-2.33).margin(0.2));
  CHECK(w.nearest_m > kContactM);
}

// Seeds 10432 and 10468: the same on the far side, nearer: 0.55 m behind the last and 0.55 m off
// the axis. No spot in the band keeps clear of them; blocked a few centimetres short of it, the
// robot went round them and back to it for good (240 s without moving 0.2 m). Already inside the
// band behind the last, it now stands in line where it is, facing the last (facing the
// bystander, it took them for the one in front and asked them).
TEST_CASE("behaviour: blocked short of the spot, inside the band: in line from there, facing the last",
          "[behavior][bystander]") {
  for (const double facing : {0.9, -2.0}) {
    INFO("bystander facing " << facing);
    Rig rig(mode(false), {0.0, -1.5, kPi / 2});
    rig.people = {{{0.0, 0.0, 0.0}, 1}, {{-0.83, 0.0, 0.0}, 2}, {{-1.48, 0.0, 0.0}, 3}};
    const TruePerson bystander{{-2.03, 0.55, facing}, 9};
    rig.people.push_back(bystander);
    rig.ranges = [](const Rig& r) { return legs_all_round(r.robot, r.people); };
    rig.b.start(kPos, 0.0);
    const WayIn w = run_into_line(rig, bystander.pose, 200.0);
    const Vec2 last = position(rig.people[2].pose);
    CHECK(rig.b.line().members.size() == 3);
    CHECK(w.nearest_m > kContactM);
    // Settled: in line behind the last, inside their band, facing them; nobody asked.
    rig.run_until([] { return false; }, 30.0);
    CHECK(rig.b.state() == State::kInLine);
    const double d = norm(position(rig.robot) - last);
    const Spacing band = chain_spacing(rig.b.personal_space(), rig.people[2].pose, rig.robot);
    CHECK(d >= band.closest_m - 0.05);
    CHECK(d <= band.farthest_m + 0.05);
    CHECK(std::abs(wrap_angle(heading(position(rig.robot), last) - rig.robot.theta_rad)) < 0.3);
    CHECK(rig.said.empty());
  }
}

// Seed 13331 of the trials: blocked short of the spot by someone too near for the camera, the robot
// stood still for 240 s and none of the blocked rules fired. Its pose jittered with the
// localisation, and 0.13 m from the spot a few centimetres turn the bearing to it by a lot: the
// block came and went (turning in place is not being blocked), and each moment unblocked
// restarted the blocked timer. Blocked is now a want of progress: the timer restarts only once
// the robot has moved, or has driven unblocked for a while.
TEST_CASE("behaviour: blocked short of the spot with the pose jittering: the blocked rules still fire",
          "[behavior][bystander]") {
  // The geometry of "blocked short of the spot, inside the band" above; the time it takes with an
  // exact pose is the yardstick.
  double exact_s = 0.0;
  for (const double sigma_m : {0.0, 0.01, 0.02, 0.03}) {
    INFO("pose sigma " << sigma_m << " m");
    Rig rig(mode(false), {0.0, -1.5, kPi / 2});
    rig.pose_sigma_m = sigma_m;
    rig.people = {{{0.0, 0.0, 0.0}, 1}, {{-0.83, 0.0, 0.0}, 2}, {{-1.48, 0.0, 0.0}, 3}};
    // Beside the spot, on the line's far side, facing across it: the spot is on their body.
    const TruePerson bystander{{-2.03, 0.55, -2.0}, 9};
    rig.people.push_back(bystander);
    rig.ranges = [](const Rig& r) { return legs_all_round(r.robot, r.people); };
    rig.b.start(kPos, 0.0);
    const WayIn w = run_into_line(rig, bystander.pose, 200.0);
    INFO(rig.b.detail() << " at " << rig.t << " s");
    CHECK(w.nearest_m > kContactM);
    const Spacing band = chain_spacing(rig.b.personal_space(), rig.people[2].pose, rig.robot);
    const double d = norm(position(rig.robot) - position(rig.people[2].pose));
    CHECK(d >= band.closest_m - 0.05);
    CHECK(d <= band.farthest_m + 0.1);
    // In line as soon as with an exact pose, give or take a few seconds (before the fix: 25 s
    // later with 2 and 3 cm).
    if (sigma_m == 0.0) exact_s = rig.t;
    CHECK(rig.t < exact_s + 5.0);
  }
}

// The other side of that rule: blocked for a moment, then free to drive on, the robot does not act
// on the block (back off, step round, look again) in the second or so before it has moved far
// enough for the timer to restart.
TEST_CASE("behaviour: blocked for a moment, then free: drives on without acting on the block",
          "[behavior]") {
  Rig rig(mode(false), {-4.0, -3.0, 0.0});
  rig.b.start(kPos, 0.0);
  // Something unseen (legs, laser only) stands 0.55 m ahead of the robot from 3 s to 3.8 s.
  std::optional<TruePerson> in_way;
  rig.ranges = [&in_way](const Rig& r) {
    if (r.t >= 3.0 && r.t < 3.8) {
      if (!in_way) in_way = TruePerson{{r.robot.x_m + 0.55 * std::cos(r.robot.theta_rad),
                                        r.robot.y_m + 0.55 * std::sin(r.robot.theta_rad), r.robot.theta_rad + kPi},
                                       99};
      return legs_in_front(r.robot, {*in_way});
    }
    RangePoints none;
    none.laser_valid = none.sonar_valid = true;
    return none;
  };
  bool was_blocked = false, acted = false;
  rig.run_until(
      [&] {
        was_blocked = was_blocked || rig.b.plan_summary().find("blocked") != std::string::npos;
        const std::string& d = rig.b.detail();
        acted = acted || d.find("backing off") != std::string::npos || d.find("blocked") != std::string::npos ||
                d.find("stepping round") != std::string::npos;
        return rig.t > 8.0;
      },
      10.0);
  CHECK(was_blocked);  // the test stopped the robot
  INFO(rig.b.detail());
  CHECK_FALSE(acted);
  CHECK(rig.b.state() == State::kApproaching);
}

// Seed 10405: a bystander 1.6 m beside the line's last person, on the robot's side, right on its
// way from the observation point down the line, too near for the camera (seen once, never twice).
// Blocked, backed off, blocked again: the robot queued behind them, 1.5 m off the line. What blocks
// the way clear of the line is gone round instead.
TEST_CASE("behaviour: blocked twice by someone unseen clear of the line: goes round them, not in line behind them",
          "[behavior][bystander]") {
  Rig rig(mode(false), {0.0, -1.5, kPi / 2});
  rig.people = {{{0.0, 0.0, 0.0}, 1}, {{-0.83, 0.0, 0.0}, 2}, {{-1.48, 0.0, 0.0}, 3}};
  const TruePerson unseen{{-1.3, -1.55, kPi / 2}, 9};
  rig.ranges = [unseen](const Rig& r) {
    std::vector<TruePerson> all = r.people;
    all.push_back(unseen);
    return legs_all_round(r.robot, all);
  };
  rig.b.start(kPos, 0.0);
  const WayIn w = run_into_line(rig, unseen.pose, 300.0);
  CHECK(rig.b.line().members.size() == 3);
  CHECK(rig.robot.x_m == Approx(-2.33).margin(0.25));
  CHECK(std::abs(rig.robot.y_m) < 0.25);
  CHECK(w.nearest_m > kContactM);
}

TEST_CASE("behaviour: someone unseen beside the way: the sonar keeps the robot off their body",
          "[behavior][bystander]") {
  for (const double y : {-1.95, -1.05}) {
    INFO("unseen at y " << y);
    Rig rig(mode(false), {0.0, -1.5, kPi / 2});
    rig.people = straight_line(5, 0.9);
    const TruePerson unseen{{-1.0, y, kPi / 2}, 9};
    rig.ranges = [unseen](const Rig& r) {
      std::vector<TruePerson> all = r.people;
      all.push_back(unseen);
      return legs_all_round(r.robot, all);
    };
    rig.b.start(kPos, 0.0);
    const double nearest = run_into_line(rig, unseen.pose).nearest_m;
    CHECK(rig.b.line().members.size() == 5);
    CHECK(nearest > kContactM);
  }
}

TEST_CASE("behaviour: a curved line: follows the local direction of the last two", "[behavior][curved]") {
  Rig rig(mode(false), {0.0, -1.5, kPi / 2});
  Vec2 p{0, 0};
  double dir = kPi;
  for (int i = 0; i < 4; ++i) {
    rig.people.push_back({{p.x_m, p.y_m, wrap_angle(dir + kPi)}, static_cast<std::uint32_t>(i + 1)});
    dir -= 0.35;  // bends left seen from the counter (toward -y)... away from the robot's side? no: toward it
    p = p + 0.85 * unit(dir);
  }
  rig.b.start(kPos, 0.0);
  REQUIRE(rig.run_until_state(State::kInLine, 300.0));
  REQUIRE(rig.b.line().members.size() == 4);
  const Vec2 last = position(rig.people.back().pose), prev = position(rig.people[2].pose);
  const double local = heading(prev, last);
  const Vec2 expect = last + 0.85 * unit(local);
  CHECK(norm(position(rig.robot) - expect) < 0.2);
}

TEST_CASE("behaviour: a late joiner takes the spot: re-plans behind them (not in paper mode)",
          "[behavior][late_joiner]") {
  Rig rig = beside_line(mode(false), 2);
  REQUIRE(rig.run_until_state(State::kJoining, 60.0));
  // While the robot looks at or enters the spot, someone steps in behind the second person.
  rig.people.push_back({{-1.65, 0.0, 0.0}, 3});
  REQUIRE(rig.run_until_state(State::kInLine, 200.0));
  CHECK(rig.b.line().members.size() == 3);
  CHECK(rig.robot.x_m == Approx(-2.5).margin(0.12));  // behind the joiner, not in their place
  CHECK(rig.b.replans() >= 1);
}

TEST_CASE("behaviour: paper mode does not look again before entering", "[behavior][late_joiner]") {
  Rig rig = beside_line(mode(true), 2);
  REQUIRE(rig.run_until_state(State::kJoining, 60.0));
  rig.people.push_back({{-1.65, 0.0, 0.0}, 3});
  REQUIRE(rig.run_until([&] { return rig.b.state() == State::kInLine; }, 120.0));
  CHECK(rig.b.line().members.size() == 2);  // it never saw the joiner as in line
  CHECK(rig.b.replans() == 0);
}

TEST_CASE("behaviour: paper mode takes someone in the spot for an obstacle: steps round, then stands",
          "[behavior][late_joiner]") {
  Rig rig = beside_line(mode(true), 2);
  rig.ranges = [](const Rig& r) { return legs_in_front(r.robot, r.people); };
  REQUIRE(rig.run_until_state(State::kJoining, 60.0));
  // The spot behind the second person is taken while the robot enters from beside it.
  rig.people.push_back({{-1.65, 0.0, 0.0}, 3});
  double furthest_along_m = 0.0;  // how far along the line the robot strays from the spot
  REQUIRE(rig.run_until(
      [&] {
        if (rig.robot.y_m > -1.0) furthest_along_m = std::max(furthest_along_m, std::abs(rig.robot.x_m + 1.65));
        return rig.b.state() == State::kInLine;
      },
      200.0));
  CHECK(rig.b.detail() == "in line (blocked while entering)");
  CHECK(furthest_along_m > 0.4);  // it stepped round the one in the spot, along the line
  CHECK(rig.b.replans() == 0);
}

TEST_CASE("behaviour: does not queue behind a bystander who turned away off the line", "[behavior][bystander]") {
  Rig rig(mode(false), {0.0, -1.5, kPi / 2});
  rig.people = straight_line(2, 0.8);
  // 0.7 m behind the second and 0.45 m toward the robot's side, facing out (south).
  rig.people.push_back({{-1.5, -0.45, -kPi / 2}, 5});
  rig.b.start(kPos, 0.0);
  REQUIRE(rig.run_until_state(State::kJoining, 80.0));
  CHECK(rig.b.line().members.size() == 2);
}

TEST_CASE("behaviour in line: moves up when the gap opens, backs off when crowded, holds otherwise",
          "[behavior][in_line]") {
  Rig rig = beside_line(mode(false), 1);
  REQUIRE(rig.run_until_state(State::kJoining, 60.0));
  rig.ranges = [](const Rig& r) { return legs_in_front(r.robot, r.people); };
  REQUIRE(rig.run_until_state(State::kInLine, 120.0));
  const double x0 = rig.robot.x_m;
  CHECK(x0 == Approx(-0.85).margin(0.08));
  rig.run_until([] { return false; }, 3.0);
  CHECK(rig.robot.x_m == Approx(x0).margin(0.03));  // holds
  // The person in front steps forward by 0.6 m: the robot moves up to keep the spacing.
  rig.people[0].pose.x_m += 0.6;
  rig.run_until([] { return false; }, 10.0);
  CHECK(rig.robot.x_m == Approx(x0 + 0.6).margin(0.1));
  // ... and backs into the robot's space: it backs off (rear sonar clear).
  rig.ranges = [](const Rig& r) {
    RangePoints p = legs_in_front(r.robot, r.people);
    p.sonar_R.push_back({-3.0, 0.0});
    return p;
  };
  rig.people[0].pose.x_m -= 0.3;
  rig.run_until([] { return false; }, 10.0);
  const double gap = rig.people[0].pose.x_m - rig.robot.x_m;
  CHECK(gap > 0.65);
  CHECK(gap < 1.05);
  CHECK(rig.b.state() == State::kInLine);
}

TEST_CASE("behaviour in line: moving up with nobody ahead, the sonar keeps the robot off someone beside the way",
          "[behavior][bystander]") {
  // Seed 9614 of the trials: in line with nobody in the laser's corridor ahead, the robot moved up
  // toward the point of service and touched someone standing beside its way, too near for the
  // camera and outside the laser's fan: only the sonar saw them, and it counted their echoes as
  // half as wide as a body.
  Rig rig = beside_line(mode(false), 1);
  const TruePerson unseen{{-0.35, 0.55, 0.0}, 9};  // never seen by the camera
  rig.ranges = [unseen](const Rig& r) {
    std::vector<TruePerson> all = r.people;
    all.push_back(unseen);
    return legs_all_round(r.robot, all);
  };
  REQUIRE(rig.run_until_state(State::kInLine, 120.0));
  rig.run_until([] { return false; }, 2.0);
  rig.people.clear();  // the one in front is served and goes
  double nearest = 10.0;
  rig.run_until(
      [&] {
        nearest = std::min(nearest, norm(position(rig.robot) - position(unseen.pose)));
        return false;
      },
      30.0);
  INFO("nearest " << nearest << " m");
  CHECK(nearest > kContactM);
}

TEST_CASE("behaviour in line: the counter's smooth laser profile ends the line (AT_HEAD)", "[behavior][counter]") {
  Rig rig = beside_line(mode(false), 1);
  rig.ranges = [](const Rig& r) {
    return r.people.empty() ? counter_face(r.robot) : legs_in_front(r.robot, r.people);
  };
  REQUIRE(rig.run_until_state(State::kInLine, 120.0));
  CHECK(rig.b.state() == State::kInLine);
  rig.people.clear();  // served, gone
  REQUIRE(rig.run_until_state(State::kAtHead, 60.0));
  CHECK(norm(position(rig.robot) - position(kPos)) < 0.2);
  CHECK(rig.b.people_ahead() == 0);
  // LEAVE: steps out of the line.
  rig.b.leave(rig.t);
  REQUIRE(rig.run_until_state(State::kLeft, 60.0));
  CHECK(norm(position(rig.robot) - position(kPos)) > 1.0);
}

// Seed 9323: after going round a bystander, the robot came up to the head of the line from the
// side and first saw the counter's face 0.9 m ahead, where the laser's 30-degree fan covers only
// 0.33 m of it: it took the face for someone in front and stood there for good.
TEST_CASE("behaviour in line: a counter first seen up close still ends the line", "[behavior][counter]") {
  Rig rig = beside_line(mode(false), 1);
  rig.ranges = [](const Rig& r) {
    if (!r.people.empty()) return legs_in_front(r.robot, r.people);
    return counter_face(r.robot, 0.88);  // the face out of the stripe's reach until 0.88 m
  };
  REQUIRE(rig.run_until_state(State::kInLine, 120.0));
  rig.people.clear();  // served, gone
  CHECK(rig.run_until_state(State::kAtHead, 60.0));
  CHECK(norm(position(rig.robot) - position(kPos)) < 0.2);
}

// Seed 12976 of the trials: taking an empty head, the robot never recognised the counter's face
// (here: out of the stripe's reach until the fan covers too little of it). Taken for legs, the
// face blocked the robot 0.13 m short of the point of service (the face lies 0.5 m beyond it,
// just beyond where the way ahead counts; 3 cm of localisation error, here, bring it in). Blocked
// twice, it stood "in line behind what blocks the way" for good. Nobody fits between the robot
// and the counter there: it is at the head.
TEST_CASE("behaviour: an unrecognised counter face at the point of service is the head, not someone in front",
          "[behavior][counter]") {
  Rig rig(mode(false), {0.0, -1.5, kPi / 2});
  rig.ranges = [](const Rig& r) { return counter_face(r.robot, 0.62, 0.47); };
  rig.b.start(kPos, 0.0);
  const bool at_head = rig.run_until_state(State::kAtHead, 150.0);
  INFO(to_string(rig.b.state()) << ": " << rig.b.detail());
  CHECK(at_head);
  CHECK(norm(position(rig.robot) - position(kPos)) < 0.25);
  CHECK(rig.b.people_ahead() == 0);
}

TEST_CASE("behaviour in line: legs are not the counter", "[behavior][counter]") {
  Rig rig(mode(false), {-0.85, 0.0, 0.0});
  rig.people = straight_line(1, 0.8);
  const RangePoints legs = legs_in_front(rig.robot, rig.people);
  REQUIRE(legs.laser_R.size() > 10);
  rig.b.start(kPos, 0.0);
  rig.ranges = [](const Rig& r) { return legs_in_front(r.robot, r.people); };
  REQUIRE(rig.run_until_state(State::kInLine, 120.0));
  rig.run_until([] { return false; }, 5.0);
  CHECK(rig.b.state() == State::kInLine);
}

// In line behind n people (the laser sees their legs), with quick stall settings.
Rig in_line_behind(int n, bool paper, double max_s = 200.0) {
  BehaviorConfig cfg = mode(paper);
  cfg.stall_s = 5.0;
  cfg.answer_wait_s = 4.0;
  Rig rig = beside_line(cfg, n);
  rig.ranges = [](const Rig& r) { return legs_in_front(r.robot, r.people); };
  REQUIRE(rig.run_until_state(State::kInLine, max_s));
  return rig;
}

TEST_CASE("behaviour in line: asks the one in front who stays still while the line moves on",
          "[behavior][bystander]") {
  for (bool paper : {false, true}) {
    INFO("paper_mode " << paper);
    Rig rig = in_line_behind(3, paper);
    const BehaviorConfig& cfg = rig.b.config();
    const double x0 = rig.robot.x_m;
    CHECK(x0 == Approx(-2.45).margin(0.1));
    // A while later (longer than front_reaction_s: they all stood still meanwhile) the head is
    // served and leaves, the second moves up (0.7 m aside, so the camera sees them past the third,
    // whose body 0.85 m in front hides 0.23 rad to each side); the third stands still: not in line
    // after all.
    rig.run_until([] { return false; }, cfg.front_reaction_s + 1.0);
    REQUIRE(rig.b.state() == State::kInLine);
    rig.people[0].pose = {1.0, 2.0, 0.0};
    rig.people[1].pose = {0.0, 0.7, 0.0};
    rig.run_until([&] { return rig.b.state() != State::kInLine; }, 40.0);
    if (paper) {
      CHECK(rig.said.empty());
      CHECK(rig.b.state() == State::kInLine);
      CHECK(rig.robot.x_m == Approx(x0).margin(0.05));
    } else {
      REQUIRE(rig.said.size() == 1);
      CHECK(rig.said[0] == "Excuse me, are you in line?");
      CHECK(rig.b.state() == State::kJoining);
      CHECK(rig.b.detail() == "the person in front is not in line: joining behind the next");
      // It goes round them and joins behind the one who moved up.
      REQUIRE(rig.run_until_state(State::kInLine, 120.0));
      const Vec2 g = position(rig.people[1].pose), f = position(rig.people[2].pose);
      const Vec2 expect = g + 0.85 * unit(heading(g, f));  // behind them, toward the bystander
      CHECK(norm(position(rig.robot) - expect) < 0.2);
      CHECK(rig.b.replans() == 1);
    }
  }
}

// Seed 10468: asked, the one in front stays; meanwhile the one who had moved up ahead of them is
// no longer seen (the camera on the one in front), so the line ahead no longer seems to move. The
// answer is still awaited: not moving up after the question is the answer.
TEST_CASE("behaviour in line: asked, the answer counts when the line ahead is lost from view",
          "[behavior][bystander]") {
  Rig rig = in_line_behind(3, false);
  rig.run_until([] { return false; }, rig.b.config().front_reaction_s + 1.0);
  rig.people[0].pose = {1.0, 2.0, 0.0};
  rig.people[1].pose = {0.0, 0.7, 0.0};
  REQUIRE(rig.run_until([&] { return !rig.said.empty(); }, 40.0));
  rig.people[1].pose = {6.0, 6.0, 0.0};  // gone out of sight
  rig.people[0].pose = {6.0, 7.0, 0.0};
  REQUIRE(rig.run_until([&] { return rig.b.state() != State::kInLine; }, 30.0));
  CHECK(rig.said.size() == 1);
  CHECK(rig.b.detail() == "the person in front is not in line: joining behind the next");
  // Behind the one who moved up, where they were last seen: not seen lately, they still count
  // (the head of the line instead would cut in before them), and their track from before they
  // moved up (at x = -0.8, hidden behind the one in front since) is not taken for them (joining
  // behind it would be joining behind the bystander: 0.95 m from here).
  REQUIRE(rig.b.line().join_pose);
  const Vec2 g{0.0, 0.7}, f = position(rig.people[2].pose);
  const Vec2 expect = g + 0.85 * unit(heading(g, f));
  CHECK(norm(position(*rig.b.line().join_pose) - expect) < 0.25);
}

// Beyond the paper (721a0d3): whoever stands beyond the point of service (the counter's side,
// more than 0.3 m) is never ahead of anyone in line. The attendant, there and moving as they
// serve, would otherwise look like the line ahead moving on while the one in front (rightly)
// waits still behind the one being served: the robot would ask them, then join behind the
// attendant.
TEST_CASE("behaviour in line: the attendant moving behind the counter is not the line moving on",
          "[behavior][bystander]") {
  // Third in a straight line, nobody in line moves (the head is being served); those ahead of
  // the one in front are hidden behind them. The attendant, 0.5-0.8 m beyond the point of
  // service and 0.9-1.1 m to the side, is in the camera's view past the one in front, nearer the
  // point of service than they are, and steps about every 2.5 s.
  Rig rig = in_line_behind(3, false);
  const double x0 = rig.robot.x_m;
  CHECK(x0 == Approx(-2.45).margin(0.1));
  rig.people.push_back({{0.5, 0.9, kPi}, 9});
  for (int k = 0; k < 8; ++k) {
    rig.people.back().pose = k % 2 == 0 ? Pose2{0.8, 1.1, kPi} : Pose2{0.5, 0.9, kPi};
    rig.run_until([] { return false; }, 2.5);
  }
  CHECK(rig.said.empty());
  CHECK(rig.b.state() == State::kInLine);
  CHECK(rig.robot.x_m == Approx(x0).margin(0.05));
}

TEST_CASE("behaviour in line: the one in front moving up with the line is not asked", "[behavior][bystander]") {
  // As above, but the one in front steps up too, in the same moment as the one ahead of them:
  // a person who moves with the line is in it, even if they leave a gap.
  Rig rig = in_line_behind(3, false);
  rig.run_until([] { return false; }, rig.b.config().front_reaction_s + 1.0);
  rig.people[0].pose = {1.0, 2.0, 0.0};
  rig.people[1].pose = {0.0, 0.7, 0.0};
  rig.people[2].pose.x_m += 0.25;
  rig.run_until([&] { return rig.b.state() != State::kInLine; }, 40.0);
  CHECK(rig.said.empty());
  CHECK(rig.b.state() == State::kInLine);
}

TEST_CASE("behaviour in line: straight behind a line, the hidden ones ahead are not taken for gone",
          "[behavior][occlusion]") {
  // Four people in a straight line, nobody moving: from behind the last, the camera sees only
  // them. Not seen is not gone: the point of service is not "free", nobody is asked.
  Rig rig = in_line_behind(4, false, 300.0);
  REQUIRE(std::abs(rig.robot.y_m) < 0.1);  // on the line's axis
  rig.run_until([] { return false; }, 40.0);
  CHECK(rig.said.empty());
  CHECK(rig.b.state() == State::kInLine);
}

TEST_CASE("behaviour in line: looking past a still one in front, comes back when they move up",
          "[behavior][occlusion]") {
  // Four in a straight line, all still: after peek_stall_s the robot steps aside to look past the
  // one in front (from straight behind them it cannot see the point of service). Meanwhile the
  // head is served and the rest move up one place: the robot breaks off, goes back to its place
  // and follows them, instead of finishing its look out of its place while the gap opens (seed
  // 9411: 20 s, and the spacing out of the band for 9 % of its wait).
  BehaviorConfig cfg = mode(false);
  cfg.stall_s = 5.0;
  cfg.peek_stall_s = 8.0;
  Rig rig = beside_line(cfg, 4);
  rig.ranges = [](const Rig& r) { return legs_all_round(r.robot, r.people); };
  REQUIRE(rig.run_until_state(State::kInLine, 300.0));
  rig.run_until([] { return false; }, 2.0);
  const Pose2 place = rig.robot;
  REQUIRE(rig.run_until([&] { return norm(position(rig.robot) - position(place)) > 0.1; }, 60.0));
  rig.people.erase(rig.people.begin());
  for (auto& p : rig.people) p.pose.x_m += 0.8;
  const double moved_s = rig.t;
  // Back behind the new last (x = -1.6) at the spacing it had (0.85 m), facing them.
  const double want_x = place.x_m + 0.8;
  REQUIRE(rig.run_until(
      [&] {
        return std::abs(rig.robot.x_m - want_x) < 0.1 && std::abs(rig.robot.y_m - place.y_m) < 0.1 &&
               std::abs(wrap_angle(rig.robot.theta_rad - place.theta_rad)) < 0.1;
      },
      60.0));
  const double back_s = rig.t - moved_s;
  INFO("back in line " << back_s << " s after they moved up; " << rig.b.detail());
  CHECK(back_s < 12.0);
  CHECK(rig.b.state() == State::kInLine);
  CHECK(rig.said.empty());
}

TEST_CASE("behaviour in line: behind a still bystander who hides the line, steps aside and looks past them",
          "[behavior][bystander]") {
  // Three in line and, 0.7 m behind the third and 0.45 m off the axis on the far side, a
  // bystander facing along the line: by position and orientation the fourth in line. From behind
  // them the camera sees neither the point of service nor the line (seed 7201). The three ahead
  // are served and go; the bystander stays. Without looking past them the robot waits for good.
  // A second bystander beside the line (seed 9323), still, nearer the point of service than the
  // first and in the camera's view from the robot's place in line: seen when the line was
  // ordered and not in it, they are not taken for the next one ahead (who would keep the robot
  // waiting as long as they stand still).
  // And (seed 10311) with the stereo's phantom of the bystander, too near for it:
  // reported 0.65 m beyond them on the same bearing, still, "ahead" in line (the robot waited
  // behind them for good).
  struct Case {
    bool paper;
    bool side_bystander;
    bool phantom = false;
    bool aside_later = false;
  };
  // And (seed 10805) with someone first seen once the line has gone, still, 2 m to the side of the
  // way from the bystander to the point of service and a little nearer it: not the one ahead.
  for (const Case k : {Case{false, false}, Case{true, false}, Case{false, true}, Case{false, false, true},
                       Case{false, false, false, true}}) {
    const bool paper = k.paper;
    INFO("paper_mode " << paper << ", side bystander " << k.side_bystander << ", phantom " << k.phantom
                       << ", aside later " << k.aside_later);
    BehaviorConfig cfg = mode(paper);
    cfg.stall_s = 5.0;
    cfg.peek_stall_s = 5.0;
    cfg.answer_wait_s = 4.0;
    Rig rig(cfg, {0.0, -1.5, kPi / 2});
    rig.people = straight_line(3, 0.8);
    const TruePerson bystander{{-2.35, 0.45, 0.0}, 9};
    rig.people.push_back(bystander);
    if (k.side_bystander) rig.people.push_back({{-0.8, -0.6, kPi / 2}, 10});
    // The laser and the sonar ring. Once the line is served and gone, the side bystander stands
    // nearest the point of service (1 m): left out of the line whenever it was ordered, and still
    // since, they are not made its head (before, the robot went round the first bystander and
    // queued behind this one).
    rig.ranges = [](const Rig& r) { return legs_all_round(r.robot, r.people); };
    rig.b.start(kPos, 0.0);
    REQUIRE(rig.run_until_state(State::kInLine, 200.0));
    REQUIRE(rig.b.line().members.size() == 4);  // the bystander taken for the fourth
    rig.run_until([] { return false; }, cfg.front_reaction_s + 1.0);
    rig.people.erase(rig.people.begin(), rig.people.begin() + 3);  // served and gone
    if (k.aside_later) {
      rig.phantoms = [](const Rig& r) {
        return std::vector<SeenPerson>{{to_body(r.robot, {-1.0, -1.75}), wrap_angle(kPi / 2 - r.robot.theta_rad), 0.9}};
      };
    }
    if (k.phantom) {
      rig.phantoms = [bystander](const Rig& r) {
        const Vec2 cam = position(r.robot), b = position(bystander.pose);
        if (norm(b - cam) > 1.0) return std::vector<SeenPerson>{};
        const Vec2 p = b + 0.65 * unit(heading(cam, b));
        return std::vector<SeenPerson>{{to_body(r.robot, p), wrap_angle(0.0 - r.robot.theta_rad), 0.9}};
      };
    }
    bool stepped_aside = false;
    const Pose2 place = rig.robot;
    rig.run_until(
        [&] {
          stepped_aside = stepped_aside || norm(position(rig.robot) - position(place)) > 0.3;
          return !rig.said.empty();
        },
        60.0);
    if (paper) {
      CHECK(rig.said.empty());
      CHECK_FALSE(stepped_aside);
    } else {
      CHECK(stepped_aside);
      REQUIRE(rig.said.size() == 1);
      CHECK(rig.said[0] == "Excuse me, are you in line?");
      // They do not move: it goes round them to the head of the line.
      REQUIRE(rig.run_until([&] { return rig.b.state() == State::kAtHead; }, 120.0));
      CHECK(norm(position(rig.robot)) < 0.3);
    }
  }
}

TEST_CASE("behaviour: cancel stops at once", "[behavior]") {
  Rig rig(mode(false), {-4.0, -3.0, 0.0});
  rig.b.start(kPos, 0.0);
  rig.run_until([] { return false; }, 3.0);
  rig.b.cancel(rig.t);
  const Command c = rig.b.step(rig.t, rig.robot, 0.0, false);
  CHECK(rig.b.state() == State::kCancelled);
  CHECK(c.v_mps == 0.0);
  CHECK(c.omega_radps == 0.0);
}

TEST_CASE("behaviour: bad settings are refused, naming the field", "[behavior][config]") {
  BehaviorConfig c;
  c.max_speed_mps = 0.0;
  CHECK_THROWS_WITH(Behavior(c), "stand_in_line: max_speed_mps: must be in (0, 1]");
  c = {};
  c.join_fraction = 1.5;
  CHECK_THROWS_WITH(Behavior(c), "stand_in_line: join_fraction: must be in [0, 1]");
  c = {};
  c.observe_side = 2;
  CHECK_THROWS_WITH(Behavior(c), "stand_in_line: observe_side: must be -1, 0 or 1");
}

TEST_CASE("pose history: interpolates between samples, nearest at the ends", "[behavior]") {
  PoseHistory h(2.0);
  CHECK_FALSE(h.at(0.0).has_value());
  h.add(1.0, {0.0, 0.0, 3.0});
  h.add(2.0, {1.0, 2.0, -3.0});  // across +-pi
  const Pose2 mid = *h.at(1.5);
  CHECK(mid.x_m == Approx(0.5));
  CHECK(mid.y_m == Approx(1.0));
  CHECK(std::abs(wrap_angle(mid.theta_rad - kPi)) < 1e-9);
  CHECK(h.at(0.0)->x_m == 0.0);
  CHECK(h.at(5.0)->x_m == 1.0);
}
