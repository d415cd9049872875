#pragma once
// When the navigator wants stereo pairs while it drives (for people's personal-space costs).
// A pair is the costliest input the robot has (render or capture, then disparity); on an empty way
// it shows nothing the floor plan does not. The range sensors are cheap and always on: a return
// nearer than the map explains along its beam means something stands there that the plan does not
// know, most likely a person, and turns the camera on for hold_s; so do people seen, and the
// first start_s of a goal (a first look). A plain library: no DDS.
//
// The map's range along a beam is the least of `cone_rays` rays cast across its width (a sonar's
// cone; a laser's ray has none) widened by lateral_m to either side at the return's range (the
// pose is not exact): a return shorter than that by more than unexplained_m counts.
#include <cstddef>
#include <optional>

#include "lineup/map/occupancy_map.hpp"

namespace lineup::nav {

struct AttentionConfig {
  double range_m = 4.0;        // returns beyond this do not count (about the detector's range)
  double unexplained_m = 0.3;  // a return this much nearer than the map's range counts
  double hold_s = 4.0;         // pairs for this long after the last cause
  double start_s = 2.0;        // pairs for this long after a goal starts
  double lateral_m = 0.15;     // the map counts this far either side of a ray (the pose's error)
  int cone_rays = 9;           // rays across a beam (odd: the axis is one)
  void validate() const;       // throws std::invalid_argument naming the field
};

class PeopleAttention {
 public:
  explicit PeopleAttention(AttentionConfig config);
  const AttentionConfig& config() const { return config_; }

  // One range return, measured from `origin_W` along `bearing_rad` (map frame), of a beam
  // `width_rad` wide (0: a thin ray). Returns true when the map does not explain it.
  bool on_return(const map::OccupancyMap& map, geom::Vec2 origin_W, double bearing_rad,
                 double width_rad, double range_m, double t_s);
  void on_people_seen(double t_s) { cause(t_s); }
  void on_goal(double t_s) { goal_s_ = t_s; }
  // Are pairs wanted at t_s (the caller asks only while a goal runs)?
  bool wanted(double t_s) const;
  // How many returns the map did not explain (for the log and tests).
  std::size_t unexplained() const { return unexplained_; }

 private:
  void cause(double t_s) {
    if (!last_cause_s_ || t_s > *last_cause_s_) last_cause_s_ = t_s;
  }
  AttentionConfig config_;
  std::optional<double> last_cause_s_;
  std::optional<double> goal_s_;
  std::size_t unexplained_ = 0;
};

}  // namespace lineup::nav
