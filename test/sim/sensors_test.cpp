// Sonar ring and laser stripe against analytic geometry.
#include <catch2/catch.hpp>

#include <cmath>
#include <numbers>

#include "lineup/sim/body.hpp"
#include "lineup/sim/sensors.hpp"
#include "sim_test_support.hpp"

using namespace lineup::sim;
using lineup::sim::test::box_map;

namespace {

constexpr double kDeg = std::numbers::pi / 180.0;

SonarParams quiet_sonar() {
  SonarParams p;
  p.miss_probability = 0.0;
  p.noise_sigma_m = 0.0;
  p.noise_fraction = 0.0;
  return p;
}

LaserParams quiet_laser() {
  LaserParams p;
  p.noise_sigma_m = 0.0;
  return p;
}

}  // namespace

TEST_CASE("sonar: walls at known distances", "[sensors][sonar]") {
  const OccupancyMap map = box_map(6.0, 4.0);
  const SonarParams p = quiet_sonar();
  Rng rng(1);
  const Pose2 robot{2.0, 1.5, 0.0};
  const RangeScan scan = sense_sonar(p, robot, map, {}, rng);
  REQUIRE(scan.ranges_m.size() == 24u);
  CHECK(scan.ranges_m[0] == Approx(6.0 - 2.0 - 0.31).margin(1e-9));   // east wall, straight ahead
  CHECK(scan.ranges_m[6] == Approx(4.0 - 1.5 - 0.31).margin(1e-9));   // north wall, 90 degrees left
  CHECK(scan.ranges_m[12] == Approx(2.0 - 0.31).margin(1e-9));        // west wall, behind
  CHECK(scan.ranges_m[18] == Approx(1.5 - 0.31).margin(1e-9));        // south wall, right
  // Transducer geometry: every 15 degrees on the rim.
  const auto g = sonar_geometry(p);
  CHECK(g[1].theta_rad == Approx(15.0 * kDeg));
  CHECK(norm(position(g[5])) == Approx(0.31));
}

TEST_CASE("sonar: a beam 25 degrees wide sees a pole off its axis, up to half the width", "[sensors][sonar]") {
  const OccupancyMap map = box_map(20.0, 20.0);
  const SonarParams p = quiet_sonar();
  Rng rng(1);
  const Pose2 robot{10.0, 10.0, 0.0};
  const Vec2 sonar0{10.31, 10.0};
  for (double off_deg : {0.0, 8.0, 12.0}) {
    Obstacles o;
    o.circles.push_back({sonar0 + 2.0 * unit(off_deg * kDeg), 0.05});
    const double r = sense_sonar(p, robot, map, o, rng).ranges_m[0];
    INFO("pole at " << off_deg << " degrees");
    CHECK(r < 2.0);
    CHECK(r > 1.9);
  }
  Obstacles far_off;
  far_off.circles.push_back({sonar0 + 2.0 * unit(20.0 * kDeg), 0.05});
  // Outside the beam: nothing within range (the walls are 9.7 m away).
  CHECK(std::isnan(sense_sonar(p, robot, map, far_off, rng).ranges_m[0]));
}

TEST_CASE("sonar: grazing incidence gives no echo", "[sensors][sonar]") {
  // A long corridor: the robot 0.5 m + rim from the north wall, sonar 0 looking along it.
  const OccupancyMap map = box_map(30.0, 3.0);
  SonarParams p = quiet_sonar();
  Rng rng(1);
  const Pose2 robot{1.0, 3.0 - 0.5, 0.0};
  // The beam's outer ray (12.5 degrees) meets the wall 0.5 / sin(12.5) from the transducer at an
  // incidence of 77.5 degrees: lost at the default 70 degree limit, the far wall is out of range.
  CHECK(std::isnan(sense_sonar(p, robot, map, {}, rng).ranges_m[0]));
  p.grazing_angle_rad = 89.0 * kDeg;
  CHECK(sense_sonar(p, robot, map, {}, rng).ranges_m[0] == Approx(0.5 / std::sin(12.5 * kDeg)).margin(0.01));
}

TEST_CASE("sonar: missed echoes at the configured rate; range noise as configured", "[sensors][sonar]") {
  const OccupancyMap map = box_map(4.0, 4.0);
  SonarParams p = quiet_sonar();
  p.miss_probability = 0.3;
  p.noise_sigma_m = 0.02;
  Rng rng(5);
  const Pose2 robot{2.0, 2.0, 0.0};
  int missed = 0;
  int total = 0;
  double sum = 0.0, sum2 = 0.0;
  int n_front = 0;
  for (int i = 0; i < 2000; ++i) {
    const RangeScan s = sense_sonar(p, robot, map, {}, rng);
    for (double r : s.ranges_m) {
      ++total;
      if (std::isnan(r)) ++missed;
    }
    if (!std::isnan(s.ranges_m[0])) {
      const double e = s.ranges_m[0] - (2.0 - 0.31);
      sum += e;
      sum2 += e * e;
      ++n_front;
    }
  }
  CHECK(static_cast<double>(missed) / total == Approx(0.3).margin(0.01));
  const double mean = sum / n_front;
  CHECK(std::abs(mean) < 0.002);
  CHECK(std::sqrt(sum2 / n_front - mean * mean) == Approx(0.02).epsilon(0.1));
}

TEST_CASE("sonar: readings closer than the minimum range are lost", "[sensors][sonar]") {
  const OccupancyMap map = box_map(4.0, 4.0);
  Rng rng(1);
  const Pose2 robot{4.0 - 0.31 - 0.1, 2.0, 0.0};  // transducer 0.1 m from the east wall
  CHECK(std::isnan(sense_sonar(quiet_sonar(), robot, map, {}, rng).ranges_m[0]));
}

TEST_CASE("laser stripe: a wall ahead and a leg at a known range and bearing", "[sensors][laser]") {
  const OccupancyMap map = box_map(6.0, 6.0);
  const LaserParams p = quiet_laser();
  Rng rng(1);
  const Pose2 robot{2.0, 3.0, 0.0};
  const Vec2 mount = to_world(robot, p.mount_R);
  RangeScan s = sense_laser(p, robot, map, {}, rng);
  REQUIRE(s.ranges_m.size() == 64u);
  CHECK(laser_ray_bearing_rad(p, 0) == Approx(-15.0 * kDeg));
  CHECK(laser_ray_bearing_rad(p, 63) == Approx(15.0 * kDeg));
  // The east wall at x = 6: ray i at bearing b hits at (6 - mount_x) / cos(b).
  for (int i : {0, 20, 31, 63}) {
    CHECK(s.ranges_m[static_cast<std::size_t>(i)] ==
          Approx((6.0 - mount.x_m) / std::cos(laser_ray_bearing_rad(p, i))).margin(1e-9));
  }
  // A leg (circle r = 0.07) centred 1.5 m away along ray 40.
  const double b = laser_ray_bearing_rad(p, 40);
  Obstacles o;
  o.circles.push_back({mount + 1.5 * unit(b), 0.07});
  s = sense_laser(p, robot, map, o, rng);
  CHECK(s.ranges_m[40] == Approx(1.5 - 0.07).margin(1e-9));
  CHECK(s.ranges_m[20] == Approx((6.0 - mount.x_m) / std::cos(laser_ray_bearing_rad(p, 20))).margin(1e-9));
}

TEST_CASE("laser stripe: out of range is NaN; noise is small and seeded", "[sensors][laser]") {
  const OccupancyMap map = box_map(10.0, 4.0);
  LaserParams p;
  Rng a(3), b(3);
  const Pose2 robot{1.0, 2.0, 0.0};
  const RangeScan s1 = sense_laser(p, robot, map, {}, a);
  const RangeScan s2 = sense_laser(p, robot, map, {}, b);
  for (std::size_t i = 0; i < s1.ranges_m.size(); ++i) {
    CHECK(std::isnan(s1.ranges_m[i]));  // the east wall is 8.7 m away, beyond 4 m
  }
  const Pose2 near{6.0, 2.0, 0.0};
  const RangeScan n1 = sense_laser(p, near, map, {}, a);
  const RangeScan n2 = sense_laser(p, near, map, {}, b);
  for (std::size_t i = 0; i < n1.ranges_m.size(); ++i) {
    CHECK(n1.ranges_m[i] == n2.ranges_m[i]);  // same seed, same draws
    const double truth = (10.0 - 6.28) / std::cos(laser_ray_bearing_rad(p, static_cast<int>(i)));
    CHECK(std::abs(n1.ranges_m[i] - truth) < 0.03);  // 6 sigma
  }
  (void)s2;
}

TEST_CASE("people are seen as legs at laser height and as legs or torso at sonar height", "[sensors]") {
  Person person;
  person.pose = {3.0, 0.0, std::numbers::pi};  // facing the sensor at the origin
  person.body.height_m = 1.75;
  const Footprint legs = footprint_at_height(person, 0.3);
  CHECK(legs.circles.size() == 2u);
  CHECK_FALSE(legs.ellipse.has_value());
  const Footprint torso = footprint_at_height(person, 1.2);
  REQUIRE(torso.ellipse.has_value());
  CHECK(torso.ellipse->a_m == Approx(0.5 * person.body.chest_depth_m));
  CHECK(footprint_at_height(person, 2.5).circles.empty());
  // The world's laser sees the person's legs at the right range and bearing.
  Scenario s = lineup::sim::test::box_scenario(8.0, 6.0, {1.0, 2.0, 0.0});
  s.people.push_back({{3.28, 2.0, std::numbers::pi}, {1.75, 0.5, 0.095, false}});
  World w(s);
  const RangeScan scan = w.sense_laser();
  const Person& p = w.people().back();
  const double leg_y = 0.5 * p.body.leg_separation_m;
  const double expected = std::hypot(2.0, leg_y) - p.body.leg_radius_m;  // from the mount at x = 1.28
  double best = 1e9;
  int best_i = -1;
  for (std::size_t i = 0; i < scan.ranges_m.size(); ++i) {
    if (!std::isnan(scan.ranges_m[i]) && scan.ranges_m[i] < best) {
      best = scan.ranges_m[i];
      best_i = static_cast<int>(i);
    }
  }
  CHECK(best == Approx(expected).margin(0.01));
  // ... at the bearing of one of the legs (+-2.6 degrees), to within a ray spacing.
  const double leg_bearing = std::atan2(leg_y, 2.0);
  CHECK(std::abs(std::abs(laser_ray_bearing_rad(w.laser_params(), best_i)) - leg_bearing) < 0.6 * kDeg);
  // The sonar ring sees the legs (at 0.6 m) in its front transducer, between the near side of a
  // leg and its centre, and the side walls in the others.
  const RangeScan sonar = w.sense_sonar();
  const double to_leg = std::hypot(3.28 - 1.31, leg_y);
  CHECK(sonar.ranges_m[0] >= to_leg - p.body.leg_radius_m - 1e-9);
  CHECK(sonar.ranges_m[0] <= to_leg);
  CHECK(sonar.ranges_m[6] == Approx(6.0 - 2.0 - 0.31).margin(1e-9));
  CHECK(sonar.ranges_m[18] == Approx(2.0 - 0.31).margin(1e-9));
}
