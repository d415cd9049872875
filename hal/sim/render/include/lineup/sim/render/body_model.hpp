#pragma once
// How a BodyShape becomes solids, in the person frame: origin at the centre of the chest
// ellipse on the floor, x the direction the chest faces, y to the person's left, z up.
//
//   legs   two vertical cylinders (leg_radius_m) at y = +-leg_separation_m / 2, floor to hip_z_m
//   torso  vertical elliptic cylinder, semi-axes chest_depth_m / 2 (x) and shoulder_width_m / 2
//          (y), from hip_z_m to shoulder_z_m; trousers below waist_z_m, shirt above
//   arms   vertical cylinders (arm_radius_m) beside the torso, at y = +-(shoulder_width_m / 2 +
//          0.6 arm_radius_m), from hand_z_m to 2 cm below the shoulders; skin below wrist_z_m
//   neck   vertical cylinder (neck_radius_m) on the body axis, from inside the torso to the head
//          centre; neck_length_m of it is visible between shoulders and head
//   head   sphere (head_radius_m) centred at (head_forward_m, 0, height_m - head_radius_m): the
//          head juts forward, the cue that tells front from back (paper, Section 3.1)
//   hat    (when hat) crown cylinder of radius 1.02 head_radius_m on the head's axis, from
//          0.3 head radii below the top of the head to hat_height_m above it, and a 1 cm brim of
//          radius hat_radius_m at the crown's bottom when that is wider than the crown by > 5 mm
// The same cuts as the range sensors' footprints in lineup/sim/body.hpp: legs up to 0.47 height,
// the chest ellipse up to the shoulders, arms from 0.42 height.
// Waist (0.58 height) and wrists (0.47 height) only change the texture (trousers, skin).

#include "lineup/sim/types.hpp"

namespace lineup::sim::render {

struct BodyLayout {
  double hip_z_m = 0.0;       // top of the legs, bottom of the torso
  double waist_z_m = 0.0;     // trousers below, shirt above
  double shoulder_z_m = 0.0;  // top of the torso
  double hand_z_m = 0.0;      // bottom of the arms
  double wrist_z_m = 0.0;
  double arm_y_m = 0.0;   // arm axis, |y|
  double neck_x_m = 0.0;  // neck axis, x
  double neck_bottom_z_m = 0.0;
  double head_center_x_m = 0.0;
  double head_center_z_m = 0.0;
  double hat_bottom_z_m = 0.0;  // when the body has a hat
  double hat_top_z_m = 0.0;
  double hat_crown_radius_m = 0.0;
  double hat_brim_radius_m = 0.0;  // 0: no brim
  double top_z_m = 0.0;            // highest point (hat included)
  double bound_radius_m = 0.0;     // every part lies within this distance of the z axis
};

BodyLayout body_layout(const BodyShape& body);

}  // namespace lineup::sim::render
