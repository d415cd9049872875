#include "fake_detector.hpp"

#include <algorithm>
#include <cmath>

namespace lineup::line::testing {

std::vector<SeenPerson> FakeDetector::detect(const std::vector<TruePerson>& people, const Pose2& X_WR,
                                             double pan_rad) {
  struct Cand {
    double range_m, bearing_rad;
    const TruePerson* p;
  };
  std::vector<Cand> in_view;
  for (const TruePerson& p : people) {
    const Vec2 d = position(p.pose) - position(X_WR);
    const double range = norm(d);
    const double bearing = wrap_angle(std::atan2(d.y_m, d.x_m) - X_WR.theta_rad - pan_rad);
    if (range > cfg_.max_range_m || std::abs(bearing) > 0.5 * cfg_.fov_rad) continue;
    in_view.push_back({range, bearing, &p});  // nearer than min_range_m: in the image, not reported
  }
  std::sort(in_view.begin(), in_view.end(), [](const Cand& a, const Cand& b) { return a.range_m < b.range_m; });
  std::normal_distribution<double> n01(0.0, 1.0);
  std::uniform_real_distribution<double> u01(0.0, 1.0);
  std::vector<SeenPerson> out;
  for (std::size_t i = 0; i < in_view.size(); ++i) {
    const Cand& c = in_view[i];
    bool hidden = false;
    for (std::size_t j = 0; j < i; ++j) {
      // A body (0.2 m to each side of its centre) hides what is right behind it, wider the nearer.
      const double half_rad = std::max(cfg_.occlusion_rad, std::atan2(0.2, in_view[j].range_m));
      hidden = hidden || std::abs(wrap_angle(in_view[j].bearing_rad - c.bearing_rad)) < half_rad;
    }
    if (c.range_m < cfg_.min_range_m || hidden || u01(rng_) < cfg_.miss_probability) continue;
    const double sigma = cfg_.position_sigma_m + cfg_.position_sigma_per_m * c.range_m;
    const Vec2 p_R = to_body(X_WR, position(c.p->pose));
    // Seen from behind (the person faces away from the camera): the orientation is worst.
    const double view = std::abs(wrap_angle(c.p->pose.theta_rad - heading(position(X_WR), position(c.p->pose))));
    const double back = 1.0 - view / kPi;  // 1: seen straight from behind
    const double o_sigma = cfg_.orientation_sigma_side_rad +
                           back * (cfg_.orientation_sigma_back_rad - cfg_.orientation_sigma_side_rad);
    SeenPerson s;
    s.p_R = {p_R.x_m + sigma * n01(rng_), p_R.y_m + sigma * n01(rng_)};
    s.theta_R_rad = wrap_angle(c.p->pose.theta_rad - X_WR.theta_rad + o_sigma * n01(rng_));
    s.orientation_confidence = std::clamp(1.0 - o_sigma, 0.0, 1.0);
    out.push_back(s);
  }
  return out;
}

}  // namespace lineup::line::testing
