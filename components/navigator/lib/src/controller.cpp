#include "lineup/nav/controller.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>
#include <string>

namespace lineup::nav {

namespace {

double toward(double from, double to, double max_step) {
  return from + std::clamp(to - from, -max_step, max_step);
}

}  // namespace

void ControllerConfig::validate() const {
  auto need = [](bool ok, const char* field, const char* what) {
    if (!ok) throw std::invalid_argument(std::string("controller: ") + field + " " + what);
  };
  need(max_v_mps > 0.0 && max_v_mps <= 2.0, "max_v_mps", "must be in (0, 2] m/s");
  need(max_omega_radps > 0.0 && max_omega_radps <= 6.0, "max_omega_radps", "must be in (0, 6] rad/s");
  need(accel_mps2 > 0.0, "accel_mps2", "must be > 0 m/s^2");
  need(rot_accel_radps2 > 0.0, "rot_accel_radps2", "must be > 0 rad/s^2");
  need(period_s > 0.0 && period_s <= 1.0, "period_s", "must be in (0, 1] s");
  need(horizon_s >= period_s && horizon_s <= 10.0, "horizon_s", "must be in [period_s, 10] s");
  need(sim_step_s > 0.0 && sim_step_s <= horizon_s, "sim_step_s", "must be in (0, horizon_s] s");
  need(v_samples >= 2 && v_samples <= 50, "v_samples", "must be in [2, 50]");
  need(omega_samples >= 3 && omega_samples <= 100, "omega_samples", "must be in [3, 100]");
  need(lookahead_m > 0.0, "lookahead_m", "must be > 0 m");
  need(safety_margin_m >= 0.0, "safety_margin_m", "must be >= 0 m");
  need(rotate_in_place_rad > 0.0, "rotate_in_place_rad", "must be > 0 rad");
}

LocalController::LocalController(ControllerConfig config) : config_(config) { config_.validate(); }

void LocalController::set_path(std::vector<Vec2> path_W) {
  path_ = std::move(path_W);
  progress_ = 0;
}

double LocalController::remaining_m(Vec2 robot_W) const {
  if (path_.empty()) return 0.0;
  const std::size_t i = std::min(progress_, path_.size() - 1);
  double d = geom::norm(path_[i] - robot_W);
  for (std::size_t k = i + 1; k < path_.size(); ++k) d += geom::norm(path_[k] - path_[k - 1]);
  return d;
}

Vec2 LocalController::carrot(Vec2 robot_W) {
  // Advance progress to the nearest point within a short window ahead (never backwards).
  const std::size_t window_end = std::min(path_.size(), progress_ + 30);
  double best = geom::norm(path_[progress_] - robot_W);
  for (std::size_t k = progress_ + 1; k < window_end; ++k) {
    const double d = geom::norm(path_[k] - robot_W);
    if (d < best) {
      best = d;
      progress_ = k;
    }
  }
  double along = 0.0;
  std::size_t k = progress_;
  while (k + 1 < path_.size() && along < config_.lookahead_m) {
    along += geom::norm(path_[k + 1] - path_[k]);
    ++k;
  }
  return path_[k];
}

ControlOutput LocalController::brake(double v_now, double omega_now) const {
  ControlOutput out;
  out.v_mps = toward(v_now, 0.0, config_.accel_mps2 * config_.period_s);
  out.omega_radps = toward(omega_now, 0.0, config_.rot_accel_radps2 * config_.period_s);
  return out;
}

ControlOutput LocalController::rotate_to(double heading_rad, const Pose2& X_WR, double omega_now,
                                         double max_omega_radps) const {
  const double w_max = max_omega_radps > 0.0 ? std::min(max_omega_radps, config_.max_omega_radps) : config_.max_omega_radps;
  const double err = geom::wrap_angle(heading_rad - X_WR.theta_rad);
  // Proportional, and slow enough to stop at the heading: |w| <= sqrt(2 * alpha * |err|).
  double w = std::clamp(config_.heading_gain * err, -w_max, w_max);
  const double w_stop = std::sqrt(2.0 * config_.rot_accel_radps2 * std::abs(err));
  w = std::clamp(w, -w_stop, w_stop);
  ControlOutput out;
  out.v_mps = 0.0;
  out.omega_radps = toward(omega_now, w, config_.rot_accel_radps2 * config_.period_s);
  out.rotating = true;
  return out;
}

ControlOutput LocalController::compute(const Costmap& cm, const Pose2& X_WR, double v_now, double omega_now,
                                       double max_v_mps, double max_omega_radps) {
  if (path_.empty()) return brake(v_now, omega_now);
  const double v_max = max_v_mps > 0.0 ? std::min(max_v_mps, config_.max_v_mps) : config_.max_v_mps;
  const double w_max =
      max_omega_radps > 0.0 ? std::min(max_omega_radps, config_.max_omega_radps) : config_.max_omega_radps;
  const Vec2 p = geom::position(X_WR);
  const Vec2 target = carrot(p);
  const double radius = cm.config().robot_radius_m;

  // Turn on the spot when the path is well off to the side or behind (and we are slow).
  const double heading_err = geom::wrap_angle(geom::heading_to(p, target) - X_WR.theta_rad);
  if (geom::norm(target - p) > 0.05 && std::abs(heading_err) > config_.rotate_in_place_rad) {
    if (std::abs(v_now) > 1e-3) {
      ControlOutput out = brake(v_now, omega_now);
      out.rotating = true;
      return out;
    }
    return rotate_to(geom::heading_to(p, target), X_WR, omega_now, w_max);
  }

  // Slow down to stop at the end of the path.
  const double to_end = remaining_m(p);
  const double v_cap = std::min(v_max, std::sqrt(2.0 * 0.8 * config_.accel_mps2 * std::max(0.0, to_end)) + 0.02);

  const double dv = config_.accel_mps2 * config_.period_s;
  const double dw = config_.rot_accel_radps2 * config_.period_s;
  const double v_lo = std::max(0.0, v_now - dv);
  const double v_hi = std::max(v_lo, std::min(v_cap, v_now + dv));  // braking never beyond the limit
  const double w_lo = std::max(-w_max, omega_now - dw), w_hi = std::min(w_max, omega_now + dw);

  ControlOutput best;
  double best_score = -1e18;
  bool found_moving = false;
  const int steps = static_cast<int>(std::ceil(config_.horizon_s / config_.sim_step_s));
  for (int i = 0; i < config_.v_samples; ++i) {
    const double v = v_lo + (v_hi - v_lo) * i / (config_.v_samples - 1);
    for (int j = 0; j < config_.omega_samples; ++j) {
      const double w = w_lo + (w_hi - w_lo) * j / (config_.omega_samples - 1);
      // Roll out a constant arc; the worst clearance along it decides admissibility.
      Pose2 x = X_WR;
      double min_clear = cm.clearance_m(p) - radius;
      bool ok = true;
      for (int s = 0; s < steps && v > 1e-4; ++s) {
        const double mid = x.theta_rad + 0.5 * w * config_.sim_step_s;
        x.x_m += v * config_.sim_step_s * std::cos(mid);
        x.y_m += v * config_.sim_step_s * std::sin(mid);
        x.theta_rad += w * config_.sim_step_s;
        const double c = cm.clearance_m(geom::position(x)) - radius;
        min_clear = std::min(min_clear, c);
        if (c < config_.safety_margin_m) {
          ok = false;
          break;
        }
      }
      if (!ok) continue;
      if (v > 0.01) found_moving = true;
      const Vec2 end = geom::position(x);
      const double err = std::abs(geom::wrap_angle(geom::heading_to(end, target) - x.theta_rad));
      const double d_end = geom::norm(target - end);
      const double score = config_.w_heading * (1.0 - err / std::numbers::pi) +
                           config_.w_distance * (1.0 - std::min(1.0, d_end / (config_.lookahead_m + 0.5))) +
                           config_.w_clearance * std::min(1.0, min_clear / 0.5) +
                           config_.w_speed * v / config_.max_v_mps -
                           config_.w_cost * std::min<double>(cm.cost_at(end), kInscribedCost) / kInscribedCost;
      if (score > best_score) {
        best_score = score;
        best.v_mps = v;
        best.omega_radps = w;
        best.clearance_m = min_clear;
      }
    }
  }
  if (!found_moving && to_end > 0.05) {
    ControlOutput out = brake(v_now, omega_now);
    out.blocked = true;
    return out;
  }
  return best;
}

}  // namespace lineup::nav
