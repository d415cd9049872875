#include "lineup/hal/camera/pairing.hpp"

#include <cstdlib>

namespace lineup::hal::camera {

namespace {
Nanos gap(Nanos a, Nanos b) { return a > b ? a - b : b - a; }
}  // namespace

PairMatch match_pairs(const std::vector<Nanos>& left, const std::vector<Nanos>& right, Nanos max_skew) {
  PairMatch m;
  std::size_t i = 0, j = 0;
  while (i < left.size() && j < right.size()) {
    const Nanos d = gap(left[i], right[j]);
    if (d <= max_skew) {
      if (j + 1 < right.size() && gap(left[i], right[j + 1]) < d) {
        ++j;  // the next right frame is closer to this left one
      } else if (i + 1 < left.size() && gap(left[i + 1], right[j]) < d) {
        ++i;
      } else {
        m.pairs.emplace_back(i++, j++);
      }
    } else if (left[i] < right[j]) {
      ++i;  // older than every waiting right frame by more than the skew: never pairs
    } else {
      ++j;
    }
  }
  m.consumed_left = i;
  m.consumed_right = j;
  return m;
}

StereoAssembler::StereoAssembler(Nanos max_skew, std::size_t max_waiting)
    : max_skew_(max_skew), max_waiting_(max_waiting < 1 ? 1 : max_waiting) {}

std::vector<StereoFrames> StereoAssembler::push(bool left_side, MonoFrame frame) {
  std::lock_guard<std::mutex> lock(mutex_);
  auto& queue = left_side ? left_ : right_;
  queue.push_back(std::move(frame));
  if (queue.size() > max_waiting_) {
    queue.pop_front();
    ++(left_side ? stats_.dropped_left : stats_.dropped_right);
  }
  std::vector<Nanos> l, r;
  for (const auto& f : left_) l.push_back(f.capture_stamp);
  for (const auto& f : right_) r.push_back(f.capture_stamp);
  const auto m = match_pairs(l, r, max_skew_);
  std::vector<StereoFrames> out;
  for (const auto& [a, b] : m.pairs) {
    StereoFrames p;
    p.skew = right_[b].capture_stamp - left_[a].capture_stamp;
    p.left = std::move(left_[a]);
    p.right = std::move(right_[b]);
    out.push_back(std::move(p));
  }
  stats_.pairs += m.pairs.size();
  stats_.dropped_left += m.consumed_left - m.pairs.size();
  stats_.dropped_right += m.consumed_right - m.pairs.size();
  left_.erase(left_.begin(), left_.begin() + static_cast<std::ptrdiff_t>(m.consumed_left));
  right_.erase(right_.begin(), right_.begin() + static_cast<std::ptrdiff_t>(m.consumed_right));
  return out;
}

StereoAssembler::Stats StereoAssembler::stats() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return stats_;
}

}  // namespace lineup::hal::camera
