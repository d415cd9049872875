#include "lineup/nav/attention.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

namespace lineup::nav {

void AttentionConfig::validate() const {
  auto need = [](bool ok, const char* field, const char* what) {
    if (!ok) throw std::invalid_argument(std::string("attention: ") + field + " " + what);
  };
  need(std::isfinite(range_m) && range_m > 0.0 && range_m <= 20.0, "range_m",
       "must be in (0, 20] m");
  need(std::isfinite(unexplained_m) && unexplained_m >= 0.0 && unexplained_m <= 5.0,
       "unexplained_m", "must be in [0, 5] m");
  need(std::isfinite(hold_s) && hold_s >= 0.0 && hold_s <= 600.0, "hold_s",
       "must be in [0, 600] s");
  need(std::isfinite(start_s) && start_s >= 0.0 && start_s <= 600.0, "start_s",
       "must be in [0, 600] s");
  need(std::isfinite(lateral_m) && lateral_m >= 0.0 && lateral_m <= 2.0, "lateral_m",
       "must be in [0, 2] m");
  need(cone_rays >= 1 && cone_rays <= 33 && cone_rays % 2 == 1, "cone_rays", "must be odd, 1..33");
}

PeopleAttention::PeopleAttention(AttentionConfig config) : config_(config) { config_.validate(); }

bool PeopleAttention::on_return(const map::OccupancyMap& map, geom::Vec2 origin_W,
                                double bearing_rad, double width_rad, double range_m, double t_s) {
  if (!std::isfinite(range_m) || range_m <= 0.0 || range_m > config_.range_m ||
      !std::isfinite(bearing_rad) || !std::isfinite(origin_W.x_m) || !std::isfinite(origin_W.y_m)) {
    return false;
  }
  // The map's range: the least over rays across the beam, widened by lateral_m either side (the
  // pose is not exact: a thin ray that grazes a corner hits it or not by a centimetre); nothing
  // within the return plus the tolerance (cast no farther) leaves it unexplained.
  const double cast_m = range_m + config_.unexplained_m;
  const double beam_rad =
      std::isfinite(width_rad) ? std::clamp(width_rad, 0.0, 3.14) : 0.0;  // a bad width: a ray
  const double half_rad = 0.5 * beam_rad + std::atan2(config_.lateral_m, range_m);
  const int n = half_rad > 0.0 ? config_.cone_rays : 1;
  double expected_m = std::numeric_limits<double>::infinity();
  for (int i = 0; i < n; ++i) {
    const double a = n == 1
                         ? bearing_rad
                         : bearing_rad + half_rad * (2.0 * static_cast<double>(i) / (n - 1) - 1.0);
    if (const auto hit = map::cast_ray(map, origin_W, a, cast_m))
      expected_m = std::min(expected_m, hit->range_m);
  }
  if (range_m >= expected_m - config_.unexplained_m) return false;
  ++unexplained_;
  cause(t_s);
  return true;
}

bool PeopleAttention::wanted(double t_s) const {
  if (goal_s_ && t_s - *goal_s_ <= config_.start_s) return true;
  return last_cause_s_ && t_s - *last_cause_s_ <= config_.hold_s;
}

}  // namespace lineup::nav
