#pragma once
// A line of people as a chain of personal spaces (paper, Section 2, Figures 1 and 10).
//
// For A ahead of B (A nearer the point of service), with r_A = A's radius toward B and r_B = B's
// radius toward A:
//   closest spacing  = max(r_A, r_B)  the spaces overlap, but neither stands in the other's space
//   farthest spacing = r_A + r_B      the spaces just touch: nobody could cut in
// B is the next person in line after A when their centre distance lies in that band (with a
// tolerance for detection noise), B stands roughly along the line's local direction beyond A,
// and (unless the rules ignore orientation, as the paper does) B does not turn away from the line
// while standing off its axis. An ordered line starts at the point of service and chains people
// one by one; its end and local direction come from its last two members; the robot joins at the
// mean of the closest and farthest spacing behind the last one (the paper's choice).
//
// A plain library: no middleware. Poses in one frame (the map).
#include <cstdint>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "lineup/line_model/geometry.hpp"
#include "lineup/line_model/personal_space.hpp"

namespace lineup::line {

struct Spacing {
  double closest_m = 0.0;
  double farthest_m = 0.0;
  double mean_m() const { return 0.5 * (closest_m + farthest_m); }
  double at(double fraction) const { return closest_m + fraction * (farthest_m - closest_m); }
};

// The band for A ahead of B, as they stand.
Spacing chain_spacing(const PersonalSpace& ps, const Pose2& ahead, const Pose2& behind);
// The band for someone who would stand behind `ahead` in direction direction_rad (from ahead),
// facing `ahead` turned by facing_offset_rad (0: facing it, as the robot does).
Spacing spacing_behind(const PersonalSpace& ps, const Pose2& ahead, double direction_rad,
                       double facing_offset_rad = 0.0);

// A person as the line model sees them (from detections, in the map frame).
struct Person {
  Pose2 pose;                          // centre on the floor and body orientation
  double orientation_confidence = 1.0; // 0..1; below rules.min_orientation_confidence the
                                       // orientation is not used (the person is taken to face
                                       // the one ahead)
  std::uint32_t id = 0;                // caller's id (detection track or list index)
};

struct ChainRules {
  double spacing_tolerance_m = 0.25;   // slack on both ends of the closest..farthest band (noise)
  double max_bend_rad = 0.87;          // 50 deg: A->B may turn this far from the local direction
  double head_radius_m = 0.8;          // someone this close to the point of service is its head
  double head_search_m = 1.6;          // ... or the nearest within this, along the line's direction
  double min_orientation_confidence = 0.3;
  // Beyond the paper: orientation also counts against a link. A person who turns away from the
  // line (facing more than max_facing_off_axis_rad from the line's local direction, e.g. facing out
  // sideways) and stands off the axis by more than max_offset_turned_m is not taken as in line.
  bool use_orientation = true;
  double max_facing_off_axis_rad = 1.22;  // 70 deg
  double max_offset_turned_m = 0.25;
};

// The rules of the paper (spacing only; orientation enters through the personal-space radii).
ChainRules paper_rules();

struct LinkCheck {
  bool in_line = false;
  Spacing spacing;          // for the two as they stand
  double gap_m = 0.0;       // centre distance
  double bend_rad = 0.0;    // of A->B against the local direction
  double score = 0.0;       // higher is better (for choosing among candidates)
  std::string why;          // when not in line
};

// Is B the next person in line after A? direction_rad: the line's local direction at A (away
// from the point of service).
LinkCheck next_in_line(const PersonalSpace& ps, const ChainRules& rules, const Person& a,
                       const Person& b, double direction_rad);

struct OrderedLine {
  std::vector<std::size_t> members;  // indices into the input, from the point of service
  std::vector<double> gaps_m;        // to the member ahead (0 for the head)
  std::vector<std::size_t> others;   // everyone not in line (bystanders, passers-by)
  bool empty() const { return members.empty(); }
};

// Orders people into a line starting at the point of service. point_of_service.theta_rad is the
// direction in which the line forms (away from the counter). Greedy: the head is the person at
// (or nearest to, within head_search_m along the line) the point of service; then, again and
// again, the best-scoring next person in line after the last member.
OrderedLine order_line(const PersonalSpace& ps, const ChainRules& rules,
                       std::span<const Person> people, const Pose2& point_of_service);

// The line's local direction at its end, away from the point of service: from the second-last
// to the last member (paper, Figure 10), from the point of service to a lone head when that is
// far enough, else the given line direction.
double end_direction(std::span<const Person> people, const OrderedLine& line,
                     const Pose2& point_of_service);

// Where the next person would stand behind `last`: the mean spacing (facing `last`) along
// direction_rad from it.
Vec2 expected_next(const PersonalSpace& ps, const Person& last, double direction_rad);

struct JoinPlan {
  Pose2 pose;        // where the robot stands, facing `last`
  Spacing spacing;   // the band for that pose
  double direction_rad = 0.0;
};
// Where to stand to join behind `last`: at closest + fraction * (farthest - closest) (0.5: the
// paper's mean) along direction_rad from it, facing it.
JoinPlan join_behind(const PersonalSpace& ps, const Person& last, double direction_rad,
                     double fraction = 0.5);

}  // namespace lineup::line
