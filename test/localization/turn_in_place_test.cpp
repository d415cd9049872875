// The localized flag while turning on the spot: MCL (lineup::localization) on the simulator's
// world stepped in process (lineup::sim, no DDS), typical odometry noise, people in line at the
// counter. The filter is told the robot's true start pose with the component's default spread
// (0.6 m, 25 degrees); after 1 s standing the robot turns twice on the spot, as the navigator
// turns before and after its legs. The filter may need the first updates of the turn to be
// localized; from then on the flag must stay true and the pose close to the truth at every
// 10 Hz sample.
#include <catch2/catch.hpp>

#include <cmath>
#include <numbers>
#include <sstream>
#include <string>

#include "lineup/geom/geometry.hpp"
#include "lineup/localizer/mcl.hpp"
#include "lineup/sim/scenario.hpp"
#include "lineup/sim/world.hpp"
#include "sim_scans.hpp"

namespace geom = lineup::geom;
namespace loc = lineup::localizer;
namespace sim = lineup::sim;

namespace {

constexpr double kDeg = std::numbers::pi / 180.0;

struct TurnResult {
  int samples = 0, not_localized = 0, updates = 0;
  double localized_turned_rad = -1.0;  // how far it had turned when first localized
  double max_pos_m = 0.0, max_head_rad = 0.0, max_std_m = 0.0, max_std_rad = 0.0;
  double max_pos_second_turn_m = 0.0;  // during the second full turn and after
  std::string first_reason;
};

// Turns on the spot at `omega` for `turn_rad` (then stops), sampling the published pose (last
// correction composed with the newest odometry) at 10 Hz once the filter first says localized.
TurnResult turn(const std::string& place, std::uint64_t seed, double omega, double turn_rad) {
  sim::Scenario sc = sim::load_scenario(LINEUP_TEST_SCENARIO_DIR "/lab_start.yaml");
  sc.seed = seed;
  sc.robot.start = sc.places.pose(place);
  sim::World world(sc);
  loc::Mcl mcl(world.map(), loc::MclParams{}, seed);
  mcl.initialize(world.robot_state().pose, 0.6, 25.0 * kDeg, world.odometry().pose);  // the known start

  TurnResult r;
  const int steps_per_scan = static_cast<int>(std::lround(0.1 / sc.step_s));
  const double t_turn = std::abs(turn_rad / omega);
  double turned = 0.0;
  for (int step = 1; world.time_s() < t_turn + 4.0; ++step) {
    const double t = world.time_s();
    world.command_velocity(0.0, t > 1.0 && turned < turn_rad ? omega : 0.0);
    const double before = world.robot_state().pose.theta_rad;
    world.step();
    turned += std::abs(geom::wrap_angle(world.robot_state().pose.theta_rad - before));
    if (step % steps_per_scan != 0) continue;
    const geom::Pose2 odom = world.odometry().pose;
    if (mcl.update_due(odom)) {
      const auto sonar = lineup::test::sonar_scan(world.sonar_params(), world.sense_sonar());
      const auto laser = lineup::test::laser_scan(world.laser_params(), world.sense_laser());
      mcl.update(odom, &sonar, &laser);
      ++r.updates;
    }
    const auto& e = mcl.estimate();
    if (r.localized_turned_rad < 0.0 && e.localized) r.localized_turned_rad = turned;
    if (r.localized_turned_rad < 0.0) continue;  // from the first localized estimate on
    const geom::Pose2 est = geom::compose(mcl.X_MO(), odom);
    const geom::Pose2 truth = world.robot_state().pose;
    ++r.samples;
    if (!e.localized) {
      ++r.not_localized;
      if (r.first_reason.empty()) r.first_reason = e.reason;
    }
    const double err_m = std::hypot(est.x_m - truth.x_m, est.y_m - truth.y_m);
    r.max_pos_m = std::max(r.max_pos_m, err_m);
    if (turned > 2.0 * std::numbers::pi) r.max_pos_second_turn_m = std::max(r.max_pos_second_turn_m, err_m);
    r.max_head_rad = std::max(r.max_head_rad, std::abs(geom::wrap_angle(est.theta_rad - truth.theta_rad)));
    r.max_std_m = std::max(r.max_std_m, std::sqrt(std::max(e.covariance[0], e.covariance[4])));
    r.max_std_rad = std::max(r.max_std_rad, std::sqrt(e.covariance[8]));
  }
  return r;
}

}  // namespace

TEST_CASE("turning on the spot keeps the filter localized and the pose close, in the lab, corridor and foyer") {
  struct Case {
    const char* place;
    double omega;
  };
  for (const Case c : {Case{"lab_home", 0.8}, Case{"lab_door", -0.8}, Case{"foyer_entrance", 0.8},
                       Case{"line_approach", -0.5}}) {
    for (std::uint64_t seed : {1, 2, 3}) {
      const TurnResult r = turn(c.place, seed, c.omega, 4.0 * std::numbers::pi);  // two full turns
      std::ostringstream d;
      d << c.place << " seed " << seed << ": " << r.updates << " updates, not localized in " << r.not_localized << "/"
        << r.samples << " samples (first: '" << r.first_reason << "'), max error " << r.max_pos_m << " m ("
        << r.max_pos_second_turn_m << " m in the second turn) / " << r.max_head_rad / kDeg << " deg, max spread "
        << r.max_std_m << " m / " << r.max_std_rad / kDeg << " deg; localized after turning "
        << r.localized_turned_rad / kDeg << " deg";
      INFO(d.str());
      WARN(d.str());
      CHECK(r.updates >= 45);
      CHECK(r.localized_turned_rad >= 0.0);
      CHECK(r.localized_turned_rad < 0.5 * std::numbers::pi);  // localized within the first quarter turn
      CHECK(r.samples > 150);  // 720 degrees in steps of at least 10 (14 at 0.8 rad/s and 10 Hz scans)
      CHECK(r.not_localized == 0);
      // Right after localizing the cloud may still be narrowing from the 0.6 m start spread (along
      // the corridor at the lab's door); turning adds no translation to refine it further, so a
      // residual of up to ~0.1 m can stay for the second turn.
      CHECK(r.max_pos_m < 0.30);
      CHECK(r.max_pos_second_turn_m < 0.15);
      CHECK(r.max_head_rad < 3.0 * kDeg);
    }
  }
}
