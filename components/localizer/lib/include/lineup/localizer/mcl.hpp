#pragma once
// Monte Carlo localisation on an occupancy map (Thrun, Burgard & Fox, Probabilistic Robotics,
// ch. 5-8), for a synchro-drive base with a sonar ring and a laser stripe. A plain library: no DDS.
//
// Frames: M the map, O the odometry frame (where wheel odometry integrates), B the base (x
// forward, y left). The filter holds particles X_MB; it moves them by the odometry delta between
// updates (X_OB at the last update -> X_OB now) and weighs them with the range readings.
//
//  * Motion model (synchro-drive, odometry form, ch. 5.4): the delta is split into a rotation,
//    a translation and a second rotation; each is perturbed by zero-mean Gaussian noise with
//      sigma_rot   = rot_per_rad * |rot| + rot_per_m * |trans|
//      sigma_trans = trans_per_m * |trans| + trans_per_rad * (|rot1| + |rot2|)
//    (a backward drive is a negative translation).
//  * Sensor model: the likelihood field (ch. 6.4) of the map, from LikelihoodField. A finite
//    reading within the cap range puts an endpoint at that range along the beam; its likelihood is
//    z_hit * exp(-d^2 / 2 sigma^2) + z_rand with d the endpoint's distance to the nearest wall.
//    Wide beams (sonar) report their nearest echo anywhere in the cone: d is the smallest over
//    `arc_samples` endpoints spread over the beam width. A reading with no echo (+inf, or beyond
//    the cap) is scored by tracing the beam axis on the distance field: a wall within the cap
//    along the axis makes it `no_echo_blocked` likely (misses and specular walls happen), an
//    open axis makes it certain (1). Per particle the sensor's log-likelihood is the sum over
//    its beams times `weight` (< 1 tempers beams that are not independent).
//  * Particles whose centre is nearer than `clearance_m` to a wall are impossible (weight * 1e-6).
//  * Resampling: low-variance (systematic) resampling when the effective sample size drops
//    below resample_ess_fraction * N.
//  * Augmented MCL (ch. 8.3.5): short- and long-term averages of the per-beam fit (geometric
//    mean beam likelihood); when the short-term one falls below the long-term one, a fraction
//    1 - w_fast / w_slow (at most max_injection_fraction) of the resampled particles is drawn
//    uniformly over the free map, so the filter can recover from a kidnapping.
//  * Estimate: weighted mean (circular mean of the heading) and its 3x3 covariance over
//    (x_m, y_m, theta_rad) of the posterior, taken before injection (injected particles are
//    guesses for the next update to weigh; counted at 1/N each they would spread the estimate
//    over the map whenever a view that fits worse, such as people in line, triggers injection).
//    Localized when the spread and the fit are within bounds, else a reason. The fit for that is
//    the posterior-weighted beam likelihood (how well the readings fit where the filter believes
//    the robot is), averaged at alpha_fast; the prior-weighted one (how well they fit the cloud
//    before weighting, low right after initialisation with a wide spread) drives injection only.

#include <array>
#include <cstdint>
#include <optional>
#include <random>
#include <string>
#include <vector>

#include "lineup/geom/types.hpp"
#include "lineup/localizer/likelihood_field.hpp"
#include "lineup/map/occupancy_map.hpp"

namespace lineup::localizer {

using geom::Pose2;
using geom::Vec2;

struct Particle {
  Pose2 X_MB;
  double weight = 0.0;  // normalised: the weights sum to 1
};

// One sweep of a range sensor in the base frame.
struct RangeScan {
  struct Beam {
    Vec2 origin_B;           // where the beam starts, in the base frame
    double bearing_rad = 0;  // beam axis, from the base's x axis, counter-clockwise
    double range_m = 0;      // +inf: no echo; NaN: not measured (ignored)
  };
  std::vector<Beam> beams;
  double beam_width_rad = 0.0;  // full opening angle (0: a thin ray)
  double range_min_m = 0.0;
  double range_max_m = 0.0;
};

struct BeamModel {
  double sigma_m = 0.1;          // likelihood-field width
  double z_hit = 0.8;
  double z_rand = 0.2;           // unexplained readings (people, clutter)
  double cap_range_m = 5.0;      // readings beyond this count as "no echo"
  double no_echo_blocked = 0.3;  // likelihood of no echo when the map has a wall within the cap
  int arc_samples = 1;           // endpoints (or rays) across the beam width (1: the axis only)
  int stride = 1;                // use every stride-th beam
  double weight = 1.0;           // exponent on the sensor's likelihood
  // false: likelihood field at the endpoints. true: the cone's expected nearest echo, traced on
  // the distance field along `arc_samples` rays, against the measured range (a beam model).
  bool cone_raycast = false;
};

struct MclParams {
  int particles = 600;            // while not localized (and at initialisation)
  int particles_localized = 200;  // resampled to this many while localized
  // Motion noise (see above): rad/rad, rad/m, m/m, m/rad.
  double rot_per_rad = 0.10;
  double rot_per_m = 0.05;
  double trans_per_m = 0.10;
  double trans_per_rad = 0.02;
  // Filter updates once the odometry moved this far since the last one.
  double update_min_distance_m = 0.10;
  double update_min_angle_rad = 0.1745;  // 10 degrees
  double clearance_m = 0.20;             // particles nearer a wall are impossible
  double resample_ess_fraction = 0.5;
  double alpha_slow = 0.02;
  double alpha_fast = 0.3;
  double max_injection_fraction = 0.1;
  // Localized when sigma_xy <= localized_max_std_m, sigma_theta <= localized_max_std_rad and the
  // short-term fit >= localized_min_fit.
  double localized_max_std_m = 0.25;
  double localized_max_std_rad = 0.1745;  // 10 degrees
  double localized_min_fit = 0.55;
  BeamModel sonar{0.15, 0.8, 0.2, 5.0, 0.3, 5, 1, 0.5, true};
  BeamModel laser{0.08, 0.7, 0.3, 4.0, 0.1, 1, 4, 0.5};
};

// Throws std::invalid_argument naming the field when a parameter is out of range.
void validate(const MclParams& p);

struct Estimate {
  Pose2 X_MB;
  std::array<double, 9> covariance{};  // row-major over (x_m, y_m, theta_rad)
  double fit = 0.0;                    // short-term posterior-weighted geometric-mean beam likelihood, 0..1
  double confidence = 0.0;             // 0..1
  bool localized = false;
  std::string reason;                  // why not localized (empty when localized)
};

// Weighted mean (circular for the heading) and covariance of a particle set.
Estimate mean_and_covariance(const std::vector<Particle>& particles);

// Low-variance resampling to `count` particles with equal weights; `u0` in [0, 1/count).
std::vector<Particle> low_variance_resample(const std::vector<Particle>& particles, int count, double u0);
double effective_sample_size(const std::vector<Particle>& particles);

struct UpdateStats {
  bool resampled = false;
  int injected = 0;
  double fit = 0.0;            // this update's mean beam likelihood over the particles (prior weights)
  double posterior_fit = 0.0;  // ... weighted by the posterior
};

class Mcl {
 public:
  Mcl(const map::OccupancyMap& map, const MclParams& params, std::uint64_t seed = 1);

  // Spreads the particles uniformly over a disc of radius spread_m around X_MB and over
  // +-spread_rad of its heading (cells inside walls are skipped). X_OB: odometry at that moment.
  void initialize(const Pose2& X_MB, double spread_m, double spread_rad, const Pose2& X_OB);
  // Particles uniformly over the whole free map (global localisation).
  void initialize_global(const Pose2& X_OB);
  bool initialized() const { return initialized_; }

  // True when the odometry moved enough since the last update for a new one.
  bool update_due(const Pose2& X_OB) const;
  // Motion from the odometry of the last update to X_OB, then weighting by the scans (either
  // may be null), resampling and injection; the estimate is refreshed.
  UpdateStats update(const Pose2& X_OB, const RangeScan* sonar, const RangeScan* laser);

  const Estimate& estimate() const { return estimate_; }
  // The map -> odometry correction of the last update: X_MO = X_MB * X_OB^-1, so that
  // X_MB(now) = X_MO * X_OB(now) between updates.
  Pose2 X_MO() const;
  // The correction to publish: X_MO() while localized; while not, the one of the last localized
  // update (the pose then follows the odometry from the last good fix instead of the mean of a
  // spread or wrong particle cloud: people round the robot hide the walls, the fit drops, and
  // injected particles pulled the mean 2.4 m along the line in seed 10305 of the trials). Before
  // the first localized update: X_MO().
  Pose2 X_MO_held() const;
  const std::vector<Particle>& particles() const { return particles_; }
  std::vector<Particle>& mutable_particles() { return particles_; }
  const MclParams& params() const { return params_; }
  const LikelihoodField& field() const { return field_; }
  std::uint64_t updates() const { return updates_; }

  // Log-likelihood of one scan seen from pose X_MB, and its beam count (for tests and tuning).
  double log_likelihood(const Pose2& X_MB, const RangeScan& scan, const BeamModel& model, int* beams = nullptr) const;

 private:
  void motion(const Pose2& from_OB, const Pose2& to_OB);
  void refresh_estimate();
  Pose2 random_free_pose();

  MclParams params_;
  LikelihoodField field_;
  std::vector<Vec2> free_;
  std::mt19937_64 rng_;
  std::vector<Particle> particles_;
  Pose2 odom_at_update_;
  bool initialized_ = false;
  bool updated_ = false;  // since the last initialisation
  double w_slow_ = 0.0;
  double w_fast_ = 0.0;
  double fit_ = 0.0;  // short-term average of the posterior fit (the estimate's)
  Estimate estimate_;
  std::optional<Pose2> localized_X_MO_;  // X_MO of the last localized update (X_MO_held)
  std::uint64_t updates_ = 0;
};

}  // namespace lineup::localizer
