#include "lineup/localizer/mcl.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <sstream>
#include <stdexcept>
#include <utility>

#include "lineup/geom/geometry.hpp"

namespace lineup::localizer {

namespace {

constexpr double kPi = std::numbers::pi;
constexpr double kImpossibleLog = -13.8;  // log(1e-6): a particle inside a wall

void require(bool ok, const std::string& field, const std::string& expected) {
  if (!ok) throw std::invalid_argument("localizer parameter " + field + ": must be " + expected);
}

void validate_beam(const BeamModel& b, const std::string& name) {
  require(b.sigma_m > 0.0 && b.sigma_m < 5.0, name + ".sigma_m", "in (0, 5) m");
  require(b.z_hit >= 0.0 && b.z_rand > 0.0 && b.z_hit + b.z_rand <= 1.0 + 1e-9, name + ".z_hit/z_rand",
          "z_hit >= 0, z_rand > 0, z_hit + z_rand <= 1");
  require(b.cap_range_m > 0.0, name + ".cap_range_m", "> 0 m");
  require(b.no_echo_blocked > 0.0 && b.no_echo_blocked <= 1.0, name + ".no_echo_blocked", "in (0, 1]");
  require(b.arc_samples >= 1 && b.arc_samples <= 15, name + ".arc_samples", "in [1, 15]");
  require(b.stride >= 1 && b.stride <= 64, name + ".stride", "in [1, 64]");
  require(b.weight >= 0.0 && b.weight <= 10.0, name + ".weight", "in [0, 10]");
}

std::string fmt(double v, int precision = 2) {
  std::ostringstream s;
  s.setf(std::ios::fixed);
  s.precision(precision);
  s << v;
  return s.str();
}

}  // namespace

void validate(const MclParams& p) {
  require(p.particles >= 10 && p.particles <= 100000, "particles", "in [10, 100000]");
  require(p.particles_localized >= 10 && p.particles_localized <= p.particles, "particles_localized",
          "in [10, particles]");
  require(p.rot_per_rad >= 0.0 && p.rot_per_m >= 0.0 && p.trans_per_m >= 0.0 && p.trans_per_rad >= 0.0,
          "motion noise", ">= 0");
  require(p.update_min_distance_m >= 0.0 && p.update_min_angle_rad >= 0.0, "update thresholds", ">= 0");
  require(p.clearance_m >= 0.0 && p.clearance_m < 2.0, "clearance_m", "in [0, 2) m");
  require(p.resample_ess_fraction > 0.0 && p.resample_ess_fraction <= 1.0, "resample_ess_fraction", "in (0, 1]");
  require(p.alpha_slow > 0.0 && p.alpha_slow < p.alpha_fast && p.alpha_fast <= 1.0, "alpha_slow/alpha_fast",
          "0 < alpha_slow < alpha_fast <= 1");
  require(p.max_injection_fraction >= 0.0 && p.max_injection_fraction <= 1.0, "max_injection_fraction", "in [0, 1]");
  require(p.localized_max_std_m > 0.0 && p.localized_max_std_rad > 0.0, "localized thresholds", "> 0");
  require(p.localized_min_fit >= 0.0 && p.localized_min_fit <= 1.0, "localized_min_fit", "in [0, 1]");
  validate_beam(p.sonar, "sonar");
  validate_beam(p.laser, "laser");
}

Estimate mean_and_covariance(const std::vector<Particle>& particles) {
  Estimate e;
  double sw = 0.0, sx = 0.0, sy = 0.0, sc = 0.0, ss = 0.0;
  for (const auto& p : particles) {
    sw += p.weight;
    sx += p.weight * p.X_MB.x_m;
    sy += p.weight * p.X_MB.y_m;
    sc += p.weight * std::cos(p.X_MB.theta_rad);
    ss += p.weight * std::sin(p.X_MB.theta_rad);
  }
  if (!(sw > 0.0)) return e;
  e.X_MB = {sx / sw, sy / sw, std::atan2(ss, sc)};
  double c[3][3] = {};
  for (const auto& p : particles) {
    const double d[3] = {p.X_MB.x_m - e.X_MB.x_m, p.X_MB.y_m - e.X_MB.y_m,
                         geom::wrap_angle(p.X_MB.theta_rad - e.X_MB.theta_rad)};
    for (int i = 0; i < 3; ++i) {
      for (int j = 0; j < 3; ++j) c[i][j] += p.weight * d[i] * d[j];
    }
  }
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 3; ++j) e.covariance[static_cast<std::size_t>(3 * i + j)] = c[i][j] / sw;
  }
  return e;
}

double effective_sample_size(const std::vector<Particle>& particles) {
  double s2 = 0.0, s = 0.0;
  for (const auto& p : particles) {
    s += p.weight;
    s2 += p.weight * p.weight;
  }
  return s2 > 0.0 ? s * s / s2 : 0.0;
}

std::vector<Particle> low_variance_resample(const std::vector<Particle>& particles, int count, double u0) {
  std::vector<Particle> out;
  if (particles.empty() || count <= 0) return out;
  double total = 0.0;
  for (const auto& p : particles) total += p.weight;
  out.reserve(static_cast<std::size_t>(count));
  const double step = total / count;
  double c = particles[0].weight;
  std::size_t i = 0;
  for (int m = 0; m < count; ++m) {
    const double u = (u0 * count) * step + m * step;  // u0 in [0, 1/count) scaled to the total
    while (u > c && i + 1 < particles.size()) c += particles[++i].weight;
    out.push_back({particles[i].X_MB, 1.0 / count});
  }
  return out;
}

Mcl::Mcl(const map::OccupancyMap& map, const MclParams& params, std::uint64_t seed)
    : params_(params), field_(map, 2.0), rng_(seed) {
  validate(params_);
  free_ = field_.free_positions(params_.clearance_m);
  if (free_.empty()) throw std::invalid_argument("localizer: map '" + map.name + "' has no free space for the robot");
}

Pose2 Mcl::random_free_pose() {
  std::uniform_int_distribution<std::size_t> pick(0, free_.size() - 1);
  std::uniform_real_distribution<double> jitter(-0.5 * field_.resolution_m(), 0.5 * field_.resolution_m());
  std::uniform_real_distribution<double> heading(-kPi, kPi);
  const Vec2 c = free_[pick(rng_)];
  return {c.x_m + jitter(rng_), c.y_m + jitter(rng_), heading(rng_)};
}

void Mcl::initialize(const Pose2& X_MB, double spread_m, double spread_rad, const Pose2& X_OB) {
  particles_.clear();
  particles_.reserve(static_cast<std::size_t>(params_.particles));
  std::uniform_real_distribution<double> u01(0.0, 1.0);
  const double w = 1.0 / params_.particles;
  for (int k = 0; k < params_.particles; ++k) {
    Pose2 p = X_MB;
    for (int attempt = 0; attempt < 20; ++attempt) {
      const double r = spread_m * std::sqrt(u01(rng_));
      const double a = 2.0 * kPi * u01(rng_);
      p = {X_MB.x_m + r * std::cos(a), X_MB.y_m + r * std::sin(a),
           geom::wrap_angle(X_MB.theta_rad + spread_rad * (2.0 * u01(rng_) - 1.0))};
      if (field_.signed_distance_m({p.x_m, p.y_m}) >= params_.clearance_m) break;
    }
    particles_.push_back({p, w});
  }
  odom_at_update_ = X_OB;
  initialized_ = true;
  updated_ = false;
  w_slow_ = w_fast_ = fit_ = 0.0;
  localized_X_MO_.reset();  // a new prior: nothing to hold
  refresh_estimate();
}

void Mcl::initialize_global(const Pose2& X_OB) {
  particles_.clear();
  const double w = 1.0 / params_.particles;
  for (int k = 0; k < params_.particles; ++k) particles_.push_back({random_free_pose(), w});
  odom_at_update_ = X_OB;
  initialized_ = true;
  updated_ = false;
  w_slow_ = w_fast_ = fit_ = 0.0;
  localized_X_MO_.reset();  // a new prior: nothing to hold
  refresh_estimate();
}

bool Mcl::update_due(const Pose2& X_OB) const {
  if (!initialized_) return false;
  if (!updated_) return true;  // the first scans after (re)initialisation always count
  const double d = std::hypot(X_OB.x_m - odom_at_update_.x_m, X_OB.y_m - odom_at_update_.y_m);
  const double a = std::abs(geom::wrap_angle(X_OB.theta_rad - odom_at_update_.theta_rad));
  return d >= params_.update_min_distance_m || a >= params_.update_min_angle_rad;
}

Pose2 Mcl::X_MO() const { return geom::compose(estimate_.X_MB, geom::inverse(odom_at_update_)); }

Pose2 Mcl::X_MO_held() const {
  return !estimate_.localized && localized_X_MO_ ? *localized_X_MO_ : X_MO();
}

void Mcl::motion(const Pose2& from, const Pose2& to) {
  const double dx = to.x_m - from.x_m;
  const double dy = to.y_m - from.y_m;
  double trans = std::hypot(dx, dy);
  double rot1 = trans < 1e-4 ? 0.0 : geom::wrap_angle(std::atan2(dy, dx) - from.theta_rad);
  if (std::abs(rot1) > 0.5 * kPi) {  // driving backwards
    rot1 = geom::wrap_angle(rot1 + kPi);
    trans = -trans;
  }
  const double rot2 = geom::wrap_angle(to.theta_rad - from.theta_rad - rot1);
  const double at = std::abs(trans);
  const double s_rot1 = params_.rot_per_rad * std::abs(rot1) + params_.rot_per_m * at;
  const double s_rot2 = params_.rot_per_rad * std::abs(rot2) + params_.rot_per_m * at;
  const double s_trans = params_.trans_per_m * at + params_.trans_per_rad * (std::abs(rot1) + std::abs(rot2));
  std::normal_distribution<double> n01(0.0, 1.0);
  for (auto& p : particles_) {
    const double r1 = rot1 + s_rot1 * n01(rng_);
    const double t = trans + s_trans * n01(rng_);
    const double r2 = rot2 + s_rot2 * n01(rng_);
    const double heading = p.X_MB.theta_rad + r1;
    p.X_MB.x_m += t * std::cos(heading);
    p.X_MB.y_m += t * std::sin(heading);
    p.X_MB.theta_rad = geom::wrap_angle(heading + r2);
  }
}

double Mcl::log_likelihood(const Pose2& X_MB, const RangeScan& scan, const BeamModel& m, int* beams) const {
  double ll = 0.0;
  int n = 0;
  const double inv_2s2 = 1.0 / (2.0 * m.sigma_m * m.sigma_m);
  const double cap = scan.range_max_m > 0.0 ? std::min(m.cap_range_m, scan.range_max_m) : m.cap_range_m;
  const double p_clear = m.z_hit + m.z_rand;
  const int arcs = scan.beam_width_rad > 0.0 ? m.arc_samples : 1;
  const double c = std::cos(X_MB.theta_rad), s = std::sin(X_MB.theta_rad);
  for (std::size_t i = 0; i < scan.beams.size(); i += static_cast<std::size_t>(m.stride)) {
    const auto& b = scan.beams[i];
    if (std::isnan(b.range_m)) continue;
    const Vec2 o{X_MB.x_m + c * b.origin_B.x_m - s * b.origin_B.y_m, X_MB.y_m + s * b.origin_B.x_m + c * b.origin_B.y_m};
    const double axis = X_MB.theta_rad + b.bearing_rad;
    double p = p_clear;
    const bool echo = std::isfinite(b.range_m) && b.range_m <= cap;
    if (m.cone_raycast) {
      double expected = std::numeric_limits<double>::infinity();
      for (int k = 0; k < arcs; ++k) {
        const double a = arcs == 1 ? axis : axis - 0.5 * scan.beam_width_rad + k * scan.beam_width_rad / (arcs - 1);
        const double t = field_.trace_m(o, a, cap);
        if (t >= 0.0) expected = std::min(expected, t);
      }
      if (echo) {
        const double e = std::isfinite(expected) ? b.range_m - expected : std::numeric_limits<double>::infinity();
        p = m.z_hit * std::exp(-e * e * inv_2s2) + m.z_rand;
      } else if (expected < 0.9 * cap) {
        p = m.no_echo_blocked;
      }
    } else if (echo) {
      // The nearest wall to the arc at the measured range (0 where the arc crosses a wall).
      double d = std::numeric_limits<double>::infinity();
      bool inside = false, outside = false;
      for (int k = 0; k < arcs; ++k) {
        const double a = arcs == 1 ? axis : axis - 0.5 * scan.beam_width_rad + k * scan.beam_width_rad / (arcs - 1);
        const double sd = field_.signed_distance_m({o.x_m + b.range_m * std::cos(a), o.y_m + b.range_m * std::sin(a)});
        d = std::min(d, std::abs(sd));
        (sd < 0.0 ? inside : outside) = true;
      }
      if (inside && outside) d = 0.0;
      p = m.z_hit * std::exp(-d * d * inv_2s2) + m.z_rand;
    } else {
      // No echo within the cap: unlikely if the map has a wall in front of the beam well within it.
      const double t = field_.trace_m(o, axis, cap);
      if (t >= 0.0 && t < 0.9 * cap) p = m.no_echo_blocked;
    }
    ll += std::log(p);
    ++n;
  }
  if (beams) *beams = n;
  return ll;
}

UpdateStats Mcl::update(const Pose2& X_OB, const RangeScan* sonar, const RangeScan* laser) {
  UpdateStats stats;
  if (!initialized_) return stats;
  motion(odom_at_update_, X_OB);
  odom_at_update_ = X_OB;

  const std::size_t n = particles_.size();
  std::vector<double> logw(n), fits(n);
  double fit_sum = 0.0, prior_sum = 0.0;
  bool any_beams = false;
  for (std::size_t i = 0; i < n; ++i) {
    auto& p = particles_[i];
    double raw = 0.0, tempered = 0.0;
    int beams = 0;
    for (const auto& [scan, model] : {std::pair{sonar, &params_.sonar}, std::pair{laser, &params_.laser}}) {
      if (!scan) continue;
      int b = 0;
      const double ll = log_likelihood(p.X_MB, *scan, *model, &b);
      raw += ll;
      tempered += model->weight * ll;
      beams += b;
    }
    if (field_.signed_distance_m({p.X_MB.x_m, p.X_MB.y_m}) < params_.clearance_m) tempered += kImpossibleLog;
    const double fit = beams > 0 ? std::exp(raw / beams) : 0.0;
    fits[i] = fit;
    any_beams = any_beams || beams > 0;
    fit_sum += p.weight * fit;
    prior_sum += p.weight;
    logw[i] = std::log(std::max(p.weight, 1e-300)) + tempered;
  }
  const double max_log = *std::max_element(logw.begin(), logw.end());
  double total = 0.0;
  for (std::size_t i = 0; i < n; ++i) {
    particles_[i].weight = std::exp(logw[i] - max_log);
    total += particles_[i].weight;
  }
  double posterior_fit = 0.0;
  for (std::size_t i = 0; i < n; ++i) {
    particles_[i].weight /= total;
    posterior_fit += particles_[i].weight * fits[i];
  }

  if (any_beams) {
    stats.fit = prior_sum > 0.0 ? fit_sum / prior_sum : 0.0;
    stats.posterior_fit = posterior_fit;
    if (w_slow_ <= 0.0) {
      w_slow_ = w_fast_ = stats.fit;
      fit_ = posterior_fit;
    } else {
      w_slow_ += params_.alpha_slow * (stats.fit - w_slow_);
      w_fast_ += params_.alpha_fast * (stats.fit - w_fast_);
      fit_ += params_.alpha_fast * (posterior_fit - fit_);
    }
  }

  if (effective_sample_size(particles_) < params_.resample_ess_fraction * static_cast<double>(n)) {
    const int count = estimate_.localized ? params_.particles_localized : params_.particles;
    std::uniform_real_distribution<double> u(0.0, 1.0 / count);
    particles_ = low_variance_resample(particles_, count, u(rng_));
    stats.resampled = true;
    // The estimate is the posterior's: particles injected now are guesses for the next update
    // to weigh, not part of the belief (counted at 1/N they would spread it over the map).
    ++updates_;
    updated_ = true;
    refresh_estimate();
    const double frac =
        w_slow_ > 0.0 ? std::clamp(1.0 - w_fast_ / w_slow_, 0.0, params_.max_injection_fraction) : 0.0;
    const int inject = static_cast<int>(std::floor(frac * count));
    if (inject > 0) {
      std::uniform_int_distribution<std::size_t> pick(0, particles_.size() - 1);
      for (int k = 0; k < inject; ++k) particles_[pick(rng_)].X_MB = random_free_pose();
    }
    stats.injected = inject;
    return stats;
  }
  ++updates_;
  updated_ = true;
  refresh_estimate();
  return stats;
}

void Mcl::refresh_estimate() {
  Estimate e = mean_and_covariance(particles_);
  e.fit = fit_;
  const double sxy = std::sqrt(std::max(0.0, 0.5 * (e.covariance[0] + e.covariance[4])));
  const double sth = std::sqrt(std::max(0.0, e.covariance[8]));
  // 0 at the localized threshold of the fit, 1 for a perfect fit.
  const double fit_term =
      std::clamp((e.fit - params_.localized_min_fit) / std::max(1e-6, 1.0 - params_.localized_min_fit), 0.0, 1.0);
  const double rx = sxy / params_.localized_max_std_m;
  const double rt = sth / params_.localized_max_std_rad;
  e.confidence = fit_term / (1.0 + rx * rx + rt * rt);
  const double sxy_max = std::sqrt(std::max(e.covariance[0], e.covariance[4]));
  if (!initialized_) {
    e.reason = "no initial pose";
  } else if (!updated_) {
    e.reason = "no range readings yet";
  } else if (e.fit < params_.localized_min_fit) {
    e.reason = "range readings do not fit the map (fit " + fmt(e.fit) + " < " + fmt(params_.localized_min_fit) +
               "): lost or kidnapped";
  } else if (sxy_max > params_.localized_max_std_m) {
    e.reason = "position spread " + fmt(sxy_max) + " m > " + fmt(params_.localized_max_std_m) + " m";
  } else if (sth > params_.localized_max_std_rad) {
    e.reason = "heading spread " + fmt(sth * 180.0 / kPi, 1) + " deg > " +
               fmt(params_.localized_max_std_rad * 180.0 / kPi, 1) + " deg";
  }
  e.localized = e.reason.empty();
  estimate_ = e;
  if (e.localized) localized_X_MO_ = X_MO();
}

}  // namespace lineup::localizer
