#include "lineup/people_detection/tracker.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace lineup::people_detection {

void TrackerConfig::validate() const {
  if (!std::isfinite(gate_m) || !(gate_m > 0.0) || gate_m > 10.0) {
    throw std::invalid_argument("TrackerConfig.gate_m: expected 0..10 m (got " +
                                std::to_string(gate_m) + ")");
  }
  if (max_missed < 0 || max_missed > 1000) {
    throw std::invalid_argument("TrackerConfig.max_missed: expected 0..1000 (got " +
                                std::to_string(max_missed) + ")");
  }
}

Tracker::Tracker(TrackerConfig config) : config_(config) { config_.validate(); }

void Tracker::reset() { tracks_.clear(); }

void Tracker::robot_moved(double x_m, double y_m, double theta_rad) {
  if (!std::isfinite(x_m) || !std::isfinite(y_m) || !std::isfinite(theta_rad)) return;
  // p_new = R(-theta) (p_old - t)
  const double c = std::cos(theta_rad), s = std::sin(theta_rad);
  for (auto& t : tracks_) {
    const double dx = t.at.x_m - x_m, dy = t.at.y_m - y_m;
    t.at = {c * dx + s * dy, -s * dx + c * dy};
  }
}

std::vector<std::uint32_t> Tracker::update(std::span<const FloorPoint> positions) {
  std::vector<std::uint32_t> ids(positions.size(), 0);
  struct Pair {
    double d;
    std::size_t det, track;
  };
  std::vector<Pair> pairs;
  for (std::size_t i = 0; i < positions.size(); ++i) {
    const auto& p = positions[i];
    if (!std::isfinite(p.x_m) || !std::isfinite(p.y_m)) continue;
    for (std::size_t k = 0; k < tracks_.size(); ++k) {
      const double d = std::hypot(p.x_m - tracks_[k].at.x_m, p.y_m - tracks_[k].at.y_m);
      if (d <= config_.gate_m) pairs.push_back({d, i, k});
    }
  }
  std::sort(pairs.begin(), pairs.end(), [](const Pair& a, const Pair& b) {
    return a.d != b.d ? a.d < b.d : (a.det != b.det ? a.det < b.det : a.track < b.track);
  });
  std::vector<bool> det_done(positions.size(), false), track_done(tracks_.size(), false);
  for (const auto& pr : pairs) {
    if (det_done[pr.det] || track_done[pr.track]) continue;
    det_done[pr.det] = track_done[pr.track] = true;
    Track& t = tracks_[pr.track];
    t.at = positions[pr.det];
    t.missed = 0;
    ids[pr.det] = t.id;
  }
  // Unmatched tracks age; old ones go.
  std::vector<Track> kept;
  kept.reserve(tracks_.size() + positions.size());
  for (std::size_t k = 0; k < tracks_.size(); ++k) {
    Track t = tracks_[k];
    if (!track_done[k]) ++t.missed;
    if (t.missed <= config_.max_missed) kept.push_back(t);
  }
  // Unmatched detections start tracks.
  for (std::size_t i = 0; i < positions.size(); ++i) {
    const auto& p = positions[i];
    if (det_done[i] || !std::isfinite(p.x_m) || !std::isfinite(p.y_m)) continue;
    if (next_id_ == 0) next_id_ = 1;
    Track t{next_id_++, p, 0};
    ids[i] = t.id;
    kept.push_back(t);
  }
  tracks_ = std::move(kept);
  return ids;
}

}  // namespace lineup::people_detection
