#include "lineup/sim/render/body_model.hpp"

#include <algorithm>
#include <cmath>

namespace lineup::sim::render {

BodyLayout body_layout(const BodyShape& b) {
  BodyLayout l;
  const double h = b.height_m;
  l.head_center_x_m = b.head_forward_m;
  l.head_center_z_m = h - b.head_radius_m;
  l.shoulder_z_m = h - 2.0 * b.head_radius_m - b.neck_length_m;
  l.hip_z_m = std::min(0.47 * h, l.shoulder_z_m - 0.2);
  l.waist_z_m = std::clamp(0.58 * h, l.hip_z_m, l.shoulder_z_m);
  l.hand_z_m = std::min(0.42 * h, l.hip_z_m);
  l.wrist_z_m = std::min(0.47 * h, l.shoulder_z_m - 0.1);
  l.arm_y_m = 0.5 * b.shoulder_width_m + 0.6 * b.arm_radius_m;
  l.neck_x_m = 0.0;
  l.neck_bottom_z_m = l.shoulder_z_m - 0.03;
  l.top_z_m = h;
  if (b.hat) {
    l.hat_bottom_z_m = h - 0.3 * b.head_radius_m;
    l.hat_top_z_m = h + std::max(b.hat_height_m, 0.0);
    l.hat_crown_radius_m = 1.02 * b.head_radius_m;
    l.hat_brim_radius_m = b.hat_radius_m > l.hat_crown_radius_m + 0.005 ? b.hat_radius_m : 0.0;
    l.top_z_m = std::max(h, l.hat_top_z_m);
  }
  // Every part within bound_radius_m of the person's z axis.
  double r = l.arm_y_m + b.arm_radius_m;
  r = std::max(r, std::max(0.5 * b.shoulder_width_m, 0.5 * b.chest_depth_m));
  r = std::max(r, 0.5 * b.leg_separation_m + b.leg_radius_m);
  r = std::max(r, std::abs(l.neck_x_m) + b.neck_radius_m);
  const double head_reach = std::abs(l.head_center_x_m) +
                            std::max({b.head_radius_m, l.hat_crown_radius_m, l.hat_brim_radius_m});
  r = std::max(r, head_reach);
  l.bound_radius_m = r + 1e-3;
  return l;
}

}  // namespace lineup::sim::render
