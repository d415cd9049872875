#pragma once
// Track ids for detections: nearest-neighbour association with a gate. Plain C++, no
// middleware. A detection takes the id of the nearest track within gate_m (pairs taken in
// order of increasing distance, each track and detection at most once); others start new
// tracks. A track that finds no detection for more than max_missed updates in a row is
// dropped. Ids count up from 1 (0 is "untracked" in msg::PersonDetection) and are never reused
// while the tracker lives (they wrap after 2^32 - 1). When the robot moves between two updates,
// robot_moved() carries the tracks into the new robot frame first (people assumed to stand).

#include <cstdint>
#include <span>
#include <vector>

#include "lineup/people_detection/head_mount.hpp"

namespace lineup::people_detection {

struct TrackerConfig {
  double gate_m = 0.5;  // farthest a person may move between two updates and keep the id
  int max_missed = 2;   // updates without a detection before a track is dropped

  // Throws std::invalid_argument naming the field.
  void validate() const;
};

class Tracker {
 public:
  explicit Tracker(TrackerConfig config = {});
  // One id per position, in the same order. Non-finite positions get id 0 and no track.
  std::vector<std::uint32_t> update(std::span<const FloorPoint> positions);
  // The robot's new pose in its previous frame (x_m, y_m forward/left, theta_rad
  // counter-clockwise), e.g. from odometry between two frames. Non-finite motion is ignored.
  void robot_moved(double x_m, double y_m, double theta_rad);
  void reset();
  std::size_t tracks() const { return tracks_.size(); }

 private:
  struct Track {
    std::uint32_t id = 0;
    FloorPoint at;
    int missed = 0;
  };
  TrackerConfig config_;
  std::vector<Track> tracks_;
  std::uint32_t next_id_ = 1;
};

}  // namespace lineup::people_detection
