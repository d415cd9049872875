#include "lineup/sim/body.hpp"

#include <algorithm>

namespace lineup::sim {

BodyShape draw_body(const BodyDistribution& dist, const BodyOverride& o, Rng& rng) {
  // Every draw happens whether or not it is overridden, so that overriding one person's height
  // does not change the bodies of the others.
  const double height = rng.uniform(dist.height_m.first, dist.height_m.second);
  const double girth = rng.uniform(dist.girth.first, dist.girth.second);
  const double head = rng.uniform(dist.head_radius_m.first, dist.head_radius_m.second);
  const bool hat = rng.bernoulli(dist.hat_probability);
  const double hat_height = rng.uniform(0.06, 0.16);
  const double hat_brim = rng.uniform(0.01, 0.06);
  const double leg = rng.uniform(0.06, 0.08);
  const auto texture = static_cast<std::uint32_t>(rng.next() >> 32);

  BodyShape b;
  b.height_m = o.height_m.value_or(height);
  const double g = std::clamp(o.girth.value_or(girth), 0.0, 1.0);
  b.shoulder_width_m = 0.38 + 0.14 * g;
  b.chest_depth_m = 0.20 + 0.14 * g;
  b.head_radius_m = o.head_radius_m.value_or(head);
  b.head_forward_m = 0.25 * b.head_radius_m + 0.01;
  b.neck_radius_m = 0.55 * b.head_radius_m;
  b.neck_length_m = 0.06 * b.height_m;
  b.leg_radius_m = leg + 0.01 * g;
  b.leg_separation_m = 0.45 * b.shoulder_width_m;
  b.arm_radius_m = 0.04 + 0.01 * g;
  b.hat = o.hat.value_or(hat);
  b.hat_height_m = b.hat ? hat_height : 0.0;
  b.hat_radius_m = b.hat ? b.head_radius_m + hat_brim : 0.0;
  b.texture_seed = texture;
  return b;
}

double crotch_height_m(const BodyShape& b) { return 0.47 * b.height_m; }

double shoulder_height_m(const BodyShape& b) {
  return b.height_m - 2.0 * b.head_radius_m - b.neck_length_m;
}

Footprint footprint_at_height(const Person& p, double z_m) {
  Footprint f;
  const BodyShape& b = p.body;
  if (z_m < 0.0) return f;
  const Pose2& X = p.pose;
  if (z_m <= crotch_height_m(b)) {
    for (double side : {-1.0, 1.0}) {
      f.circles.push_back({to_world(X, {0.0, side * 0.5 * b.leg_separation_m}), b.leg_radius_m});
    }
  } else if (z_m <= shoulder_height_m(b)) {
    f.ellipse = Ellipse{position(X), X.theta_rad, 0.5 * b.chest_depth_m, 0.5 * b.shoulder_width_m};
  } else if (z_m <= shoulder_height_m(b) + b.neck_length_m) {
    f.circles.push_back({position(X), b.neck_radius_m});
  } else if (z_m <= b.height_m + b.hat_height_m) {
    const bool brim = b.hat && z_m >= b.height_m - 0.3 * b.head_radius_m && z_m <= b.height_m;
    f.circles.push_back({to_world(X, {b.head_forward_m, 0.0}), brim ? b.hat_radius_m : b.head_radius_m});
  }
  if (z_m >= 0.42 * b.height_m && z_m <= shoulder_height_m(b)) {
    for (double side : {-1.0, 1.0}) {
      f.circles.push_back({to_world(X, {0.0, side * (0.5 * b.shoulder_width_m + 0.6 * b.arm_radius_m)}), b.arm_radius_m});
    }
  }
  return f;
}

Ellipse body_footprint(const Person& p) {
  return Ellipse{position(p.pose), p.pose.theta_rad, 0.5 * p.body.chest_depth_m,
                 0.5 * p.body.shoulder_width_m + 1.6 * p.body.arm_radius_m};
}

}  // namespace lineup::sim
