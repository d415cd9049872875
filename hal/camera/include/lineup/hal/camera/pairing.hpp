#pragma once
// Stereo pairing by time stamp, for two free-running cameras (no hardware sync). A plain
// function over the capture stamps of the frames waiting on each side, and a small assembler
// that keeps those queues; no threads, no OpenCV.

#include <cstddef>
#include <deque>
#include <mutex>
#include <optional>
#include <utility>
#include <vector>

#include "lineup/core/clock.hpp"
#include "lineup/hal/camera.hpp"

namespace lineup::hal::camera {

struct PairMatch {
  std::vector<std::pair<std::size_t, std::size_t>> pairs;  // (left index, right index), in order
  std::size_t consumed_left = 0;   // leading entries decided (paired or dropped); the rest wait
  std::size_t consumed_right = 0;
};

// `left` and `right`: capture stamps, each ascending. A left and a right frame pair when their
// stamps differ by at most `max_skew` and neither side's next waiting frame is closer to the
// other; a frame older than every frame waiting on the other side by more than `max_skew` can
// never pair (later frames are later still) and is dropped. Frames at the end that may still
// pair with frames not yet captured are left waiting.
PairMatch match_pairs(const std::vector<Nanos>& left, const std::vector<Nanos>& right, Nanos max_skew);

struct StereoFrames {
  MonoFrame left;
  MonoFrame right;
  Nanos skew{0};  // right stamp - left stamp
};

// Keeps the frames waiting for a partner (at most `max_waiting` a side: a stalled camera makes
// the other side's oldest frames drop) and pairs them with match_pairs. Thread-safe: each
// camera's capture thread pushes its own side.
class StereoAssembler {
 public:
  StereoAssembler(Nanos max_skew, std::size_t max_waiting = 8);
  // Adds a frame of one side; returns the pairs it completed (oldest first).
  std::vector<StereoFrames> push(bool left_side, MonoFrame frame);
  struct Stats {
    std::uint64_t pairs = 0, dropped_left = 0, dropped_right = 0;
  };
  Stats stats() const;

 private:
  Nanos max_skew_;
  std::size_t max_waiting_;
  mutable std::mutex mutex_;
  std::deque<MonoFrame> left_, right_;
  Stats stats_;
};

}  // namespace lineup::hal::camera
