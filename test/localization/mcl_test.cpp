// The MCL library (lineup::localization) on synthetic cases: the likelihood field, the weighted
// mean and covariance, low-variance resampling, convergence in a corridor from a start that is
// 0.5 m and 20 degrees off, and a kidnapping detected as "not localized".
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <map>
#include <numbers>
#include <random>

#include "lineup/geom/geometry.hpp"
#include "lineup/localizer/likelihood_field.hpp"
#include "lineup/localizer/mcl.hpp"
#include "synthetic.hpp"

namespace loc = lineup::localizer;
using lineup::geom::Pose2;
using lineup::geom::Vec2;

namespace {

constexpr double kDeg = std::numbers::pi / 180.0;

double position_error(const Pose2& a, const Pose2& b) { return std::hypot(a.x_m - b.x_m, a.y_m - b.y_m); }
double heading_error(const Pose2& a, const Pose2& b) {
  return std::abs(lineup::geom::wrap_angle(a.theta_rad - b.theta_rad));
}

// The robot's truth, its drifting odometry and the filter, stepped together.
struct Drive {
  lineup::map::OccupancyMap map = lineup::test::corridor_map();
  lineup::test::SyntheticSensors sensors{map};
  loc::Mcl mcl;
  Pose2 truth;
  Pose2 odom;  // X_OB
  std::mt19937_64 rng{11};

  Drive(const Pose2& start, const loc::MclParams& p = {}, std::uint64_t seed = 5) : mcl(map, p, seed), truth(start) {}

  // Moves the truth by (distance, rotation) and the odometry by a noisy copy of it; updates the
  // filter when due. Returns true when an update ran.
  // The pose now: the last update's correction composed with the newest odometry.
  Pose2 pose() const { return lineup::geom::compose(mcl.X_MO(), odom); }

  bool step(double distance_m, double rotation_rad) {
    std::normal_distribution<double> n(0.0, 1.0);
    truth = lineup::geom::compose(truth, {distance_m, 0.0, rotation_rad});
    const double d = distance_m * (1.0 + 0.01 * n(rng));
    const double a = rotation_rad * (1.0 + 0.01 * n(rng)) + 0.005 * std::sqrt(std::abs(distance_m)) * n(rng);
    odom = lineup::geom::compose(odom, {d, 0.0, a});
    if (!mcl.update_due(odom)) return false;
    const auto sonar = sensors.sonar(truth);
    const auto laser = sensors.laser(truth);
    mcl.update(odom, &sonar, &laser);
    return true;
  }
};

}  // namespace

TEST_CASE("the likelihood field holds the distance to the nearest wall face") {
  const auto map = lineup::test::corridor_map();
  const loc::LikelihoodField field(map, 2.0);
  // Corridor y 0.5..2.5: the centre line is 1 m from both walls (to a cell's resolution).
  CHECK(field.distance_m({2.0, 1.5}) == Approx(1.0).margin(0.05));
  CHECK(field.distance_m({2.0, 0.6}) == Approx(0.1).margin(0.05));
  CHECK(field.distance_m({2.0, 0.4}) == Approx(0.1).margin(0.05));  // 0.1 m inside the wall
  CHECK(field.signed_distance_m({2.0, 0.4}) < 0.0);
  CHECK(field.signed_distance_m({2.0, 0.6}) > 0.0);
  CHECK(field.signed_distance_m({-1.0, 1.0}) < 0.0);  // off the grid
  CHECK(field.distance_m({11.0, 3.0}) == Approx(2.0).margin(0.03));  // room centre: capped at 2 m
  // Sphere tracing agrees with the exact cell traversal of the map.
  for (double a : {0.0, 0.3, 1.2, 2.0, 3.0, -1.0}) {
    const auto hit = lineup::map::cast_ray(map, {3.0, 1.5}, a, 12.0);
    const double t = field.trace_m({3.0, 1.5}, a, 12.0);
    REQUIRE(hit);
    CHECK(t == Approx(hit->range_m).margin(0.08));
  }
  CHECK(field.trace_m({10.0, 3.0}, 0.0, 2.0) < 0.0);  // 3 m to the east wall: nothing within 2 m
}

TEST_CASE("the estimate is the weighted mean with a circular mean heading, and its covariance") {
  std::vector<loc::Particle> ps = {{{1.0, 2.0, std::numbers::pi - 0.1}, 0.25},
                                   {{3.0, 2.0, -std::numbers::pi + 0.1}, 0.25},
                                   {{2.0, 4.0, std::numbers::pi - 0.1}, 0.25},
                                   {{2.0, 0.0, -std::numbers::pi + 0.1}, 0.25}};
  const auto e = loc::mean_and_covariance(ps);
  CHECK(e.X_MB.x_m == Approx(2.0));
  CHECK(e.X_MB.y_m == Approx(2.0));
  CHECK(std::abs(e.X_MB.theta_rad) == Approx(std::numbers::pi));  // across the +-pi cut, not 0
  CHECK(e.covariance[0] == Approx(0.5));                         // var x: (1 + 1 + 0 + 0) / 4
  CHECK(e.covariance[4] == Approx(2.0));                         // var y: (0 + 0 + 4 + 4) / 4
  CHECK(e.covariance[8] == Approx(0.01).epsilon(1e-6));          // heading 0.1 rad either side
  CHECK(e.covariance[1] == Approx(0.0).margin(1e-12));
  CHECK(e.covariance[1] == e.covariance[3]);
  // Weights matter: a heavy particle pulls the mean.
  ps[0].weight = 0.7;
  ps[1].weight = ps[2].weight = ps[3].weight = 0.1;
  const auto w = loc::mean_and_covariance(ps);
  CHECK(w.X_MB.x_m == Approx(0.7 * 1.0 + 0.1 * 3.0 + 0.2 * 2.0));
  CHECK(w.X_MB.y_m == Approx(0.7 * 2.0 + 0.1 * 2.0 + 0.1 * 4.0 + 0.1 * 0.0));
  // x and y covary when the particles lie on a diagonal.
  const std::vector<loc::Particle> diag = {{{0.0, 0.0, 0.0}, 0.5}, {{1.0, 1.0, 0.0}, 0.5}};
  CHECK(loc::mean_and_covariance(diag).covariance[1] == Approx(0.25));
}

TEST_CASE("low-variance resampling keeps the best particles in proportion to their weights") {
  std::vector<loc::Particle> ps;
  const std::vector<double> w = {0.4, 0.0, 0.3, 0.0, 0.2, 0.0, 0.1, 0.0, 0.0, 0.0};
  for (std::size_t i = 0; i < w.size(); ++i) ps.push_back({{static_cast<double>(i), 0.0, 0.0}, w[i]});
  CHECK(loc::effective_sample_size(ps) == Approx(1.0 / (0.16 + 0.09 + 0.04 + 0.01)));
  const auto out = loc::low_variance_resample(ps, 10, 0.05);
  REQUIRE(out.size() == 10);
  std::map<int, int> count;
  for (const auto& p : out) {
    ++count[static_cast<int>(p.X_MB.x_m)];
    CHECK(p.weight == Approx(0.1));
  }
  CHECK(count[0] == 4);
  CHECK(count[2] == 3);
  CHECK(count[4] == 2);
  CHECK(count[6] == 1);
  CHECK(count.size() == 4);  // weightless particles are gone
  CHECK(loc::effective_sample_size(out) == Approx(10.0));

  // Random weights: whatever the offset, every particle heavier than 1/N survives.
  std::mt19937_64 rng(2);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  std::vector<loc::Particle> many;
  double total = 0.0;
  for (int i = 0; i < 200; ++i) {
    const double wi = std::pow(u(rng), 8.0);
    many.push_back({{static_cast<double>(i), 0.0, 0.0}, wi});
    total += wi;
  }
  for (auto& p : many) p.weight /= total;
  for (double u0 : {0.0, 0.001, 0.00499}) {
    const auto r = loc::low_variance_resample(many, 200, u0);
    std::map<int, int> c;
    for (const auto& p : r) ++c[static_cast<int>(p.X_MB.x_m)];
    for (int i = 0; i < 200; ++i) {
      if (many[static_cast<std::size_t>(i)].weight > 1.0 / 200) CHECK(c[i] >= 1);
    }
  }
}

TEST_CASE("the sensor model prefers the true pose") {
  const auto map = lineup::test::corridor_map();
  lineup::test::SyntheticSensors sensors(map);
  const loc::Mcl mcl(map, {});
  // Facing the corridor's north wall at an angle, so that the laser stripe sees it.
  const Pose2 truth{3.0, 1.4, 1.1};
  const auto sonar = sensors.sonar(truth);
  const auto laser = sensors.laser(truth);
  const auto& p = mcl.params();
  for (const Pose2& off : {Pose2{3.3, 1.4, 1.1}, Pose2{3.0, 1.7, 1.1}, Pose2{3.0, 1.4, 1.4}, Pose2{3.3, 1.8, 1.45}}) {
    CAPTURE(off.x_m, off.y_m, off.theta_rad);
    CHECK(mcl.log_likelihood(truth, sonar, p.sonar) > mcl.log_likelihood(off, sonar, p.sonar));
    CHECK(mcl.log_likelihood(truth, laser, p.laser) > mcl.log_likelihood(off, laser, p.laser));
  }
  // A no-echo reading where the map puts a wall 1 m ahead along the beam is unlikely.
  loc::RangeScan none;
  none.range_max_m = 6.5;
  none.beams.push_back({{0.0, 0.0}, std::numbers::pi / 2, std::numeric_limits<double>::infinity()});
  int n = 0;
  CHECK(mcl.log_likelihood({3.0, 1.5, 0.0}, none, p.sonar, &n) == Approx(std::log(p.sonar.no_echo_blocked)));
  CHECK(n == 1);
  none.beams[0].bearing_rad = 0.0;  // along the corridor: 6 m to the room's east wall... within 6.5
  CHECK(mcl.log_likelihood({10.5, 1.5, 0.0}, none, p.sonar) == Approx(std::log(p.sonar.no_echo_blocked)));
  CHECK(mcl.log_likelihood({3.0, 1.5, 0.0}, none, p.sonar) ==
        Approx(std::log(p.sonar.z_hit + p.sonar.z_rand)));  // 10 m of corridor and room ahead: open
}

TEST_CASE("it converges in a corridor from a start 0.5 m and 20 degrees off") {
  for (std::uint64_t seed : {1, 2, 3}) {
    CAPTURE(seed);
    const Pose2 start{2.0, 1.5, 0.0};
    Drive drive(start, {}, seed);
    // Told 0.3 m along, 0.4 m across and 20 degrees off; the particles cover 0.6 m and 25 degrees.
    drive.mcl.initialize({2.3, 1.9, 20.0 * kDeg}, 0.6, 25.0 * kDeg, drive.odom);
    CHECK_FALSE(drive.mcl.estimate().localized);
    int updates = 0;
    for (int i = 0; i < 400 && drive.truth.x_m < 6.0; ++i) updates += drive.step(0.02, 0.0) ? 1 : 0;
    const auto& e = drive.mcl.estimate();
    CHECK(updates >= 15);
    CHECK(position_error(drive.pose(), drive.truth) < 0.08);
    CHECK(heading_error(drive.pose(), drive.truth) < 3.0 * kDeg);
    CHECK(e.localized);
    CHECK(e.reason.empty());
    CHECK(e.confidence > 0.5);
    CHECK(std::sqrt(e.covariance[0]) < 0.15);
    CHECK(std::sqrt(e.covariance[8]) < 5.0 * kDeg);
    // Turning around in the room keeps it.
    for (int i = 0; i < 200 && drive.truth.x_m < 10.5; ++i) drive.step(0.02, 0.0);
    for (int i = 0; i < 90; ++i) drive.step(0.0, 2.0 * kDeg);
    CHECK(position_error(drive.pose(), drive.truth) < 0.10);
    CHECK(heading_error(drive.pose(), drive.truth) < 3.0 * kDeg);
    CHECK(drive.mcl.estimate().localized);
    // The map -> odom correction turns the odometry into the map pose.
    const Pose2 composed = lineup::geom::compose(drive.mcl.X_MO(), drive.odom);
    CHECK(position_error(composed, drive.mcl.estimate().X_MB) < 1e-9);
  }
}

TEST_CASE("a standing robot is not updated again; a moving one is, past the thresholds") {
  Drive drive({2.0, 1.5, 0.0});
  drive.mcl.initialize({2.0, 1.5, 0.0}, 0.1, 0.05, drive.odom);
  CHECK(drive.mcl.update_due(drive.odom));  // the first scans always count
  CHECK(drive.step(0.0, 0.0));
  CHECK_FALSE(drive.step(0.0, 0.0));
  CHECK_FALSE(drive.step(0.05, 0.0));
  CHECK(drive.step(0.06, 0.0));  // 0.11 m > 0.10 m
  CHECK_FALSE(drive.step(0.0, 5.0 * kDeg));
  CHECK(drive.step(0.0, 6.0 * kDeg));  // 11 degrees > 10
  CHECK(drive.mcl.updates() == 3);
}

TEST_CASE("a kidnapping is detected: the estimate is no longer localized, with a reason") {
  Drive drive({2.0, 1.5, 0.0}, {}, 7);
  drive.mcl.initialize({2.0, 1.5, 0.0}, 0.2, 5.0 * kDeg, drive.odom);
  for (int i = 0; i < 150; ++i) drive.step(0.02, 0.0);
  REQUIRE(drive.mcl.estimate().localized);
  const double fit_before = drive.mcl.estimate().fit;
  // Carried into the room and turned, with no odometry of it.
  drive.truth = {11.5, 4.2, -2.0};
  bool lost = false;
  std::string reason;
  for (int i = 0; i < 60 && !lost; ++i) {
    drive.step(0.0, 3.0 * kDeg);
    drive.step(0.0, 3.0 * kDeg);
    drive.step(0.0, 3.0 * kDeg);
    drive.step(0.0, 3.0 * kDeg);
    lost = !drive.mcl.estimate().localized;
    reason = drive.mcl.estimate().reason;
  }
  CHECK(lost);
  CHECK_FALSE(reason.empty());
  CHECK(drive.mcl.estimate().fit < fit_before);
  INFO("reason: " << reason << ", fit " << drive.mcl.estimate().fit << " before " << fit_before);
  CHECK(drive.mcl.estimate().confidence < 0.5);
}

// While not localized, the correction to publish is the last localized one: the pose follows the
// odometry from the last good fix, not the mean of a cloud that has lost the robot.
TEST_CASE("lost: the held correction is the last localized one, the pose follows the odometry") {
  Drive drive({2.0, 1.5, 0.0}, {}, 7);
  drive.mcl.initialize({2.0, 1.5, 0.0}, 0.2, 5.0 * kDeg, drive.odom);
  CHECK(position_error(lineup::geom::compose(drive.mcl.X_MO_held(), drive.odom), drive.pose()) < 1e-9);
  for (int i = 0; i < 150; ++i) drive.step(0.02, 0.0);
  REQUIRE(drive.mcl.estimate().localized);
  Pose2 held = drive.mcl.X_MO();
  CHECK(position_error(drive.mcl.X_MO_held(), held) < 1e-12);
  // Carried elsewhere with no odometry of it, then turned in place: lost (a few updates later).
  drive.truth = {11.5, 4.2, -2.0};
  bool lost = false;
  for (int i = 0; i < 240 && !lost; ++i) {
    drive.step(0.0, 3.0 * kDeg);
    lost = !drive.mcl.estimate().localized;
    if (!lost) held = drive.mcl.X_MO();
  }
  REQUIRE(lost);
  // Held: exactly the last localized correction, however the cloud's mean moves meanwhile.
  for (int i = 0; i < 20 && !drive.mcl.estimate().localized; ++i) {
    drive.step(0.0, 3.0 * kDeg);
    if (drive.mcl.estimate().localized) break;
    CHECK(position_error(drive.mcl.X_MO_held(), held) < 1e-12);
    CHECK(heading_error(drive.mcl.X_MO_held(), held) < 1e-12);
  }
  // A new start forgets it.
  drive.mcl.initialize({11.5, 4.2, -2.0}, 0.2, 5.0 * kDeg, drive.odom);
  CHECK(position_error(drive.mcl.X_MO_held(), drive.mcl.X_MO()) < 1e-12);
}

TEST_CASE("bad parameters are refused naming the field") {
  const auto map = lineup::test::corridor_map();
  loc::MclParams p;
  p.particles = 3;
  CHECK_THROWS_WITH(loc::Mcl(map, p), Catch::Contains("particles"));
  p = {};
  p.sonar.sigma_m = 0.0;
  CHECK_THROWS_WITH(loc::Mcl(map, p), Catch::Contains("sonar.sigma_m"));
  p = {};
  p.alpha_fast = p.alpha_slow / 2;
  CHECK_THROWS_WITH(loc::Mcl(map, p), Catch::Contains("alpha_slow"));
}
