#pragma once
// Replay of recorded image sequences with their time stamps. The index is a CSV file (a
// directory means its index.csv); `#` starts a comment, an optional first line names the
// columns, and each line is one frame:
//
//   stamp_ns,image            mono (the cup-holder camera)
//   stamp_ns,left,right       stereo (raw pairs; the backend rectifies them)
//
// Stamps are integers in ns and must increase; image paths are relative to the index's
// directory (PNG or anything cv::imread reads; colour is turned to mono8).

#include <atomic>
#include <condition_variable>
#include <mutex>
#include <cstdint>
#include <functional>
#include <string>
#include <thread>
#include <vector>

#include "lineup/core/clock.hpp"
#include "lineup/hal/camera.hpp"

namespace lineup::hal::camera {

struct ReplayEntry {
  Nanos stamp{0};
  std::vector<std::string> files;  // 1 (mono) or 2 (left, right), absolute
};

// Throws std::runtime_error "<index>:<line>: <problem>" for a bad line, a stamp that does not
// increase, a missing image file or the wrong number of columns; "<index>: no frames" when empty.
std::vector<ReplayEntry> load_replay_index(const std::string& path, std::size_t images_per_frame);

// Reads one image as mono8; throws std::runtime_error naming the file when it cannot.
MonoFrame read_mono(const std::string& file);

// Plays the entries on the wall clock on its own thread: entry i goes to `sink` at
// start + (stamp_i - stamp_0) / speed, stamped start_stamp + (stamp_i - stamp_0) / speed, with
// its images read. With `loop` it starts again after the last entry (one mean period later).
// An image that cannot be read is reported to `warn` and skipped.
class ReplayPlayer {
 public:
  using Sink = std::function<void(Nanos stamp, std::uint64_t seq, std::vector<MonoFrame>&& images)>;
  ReplayPlayer(std::vector<ReplayEntry> entries, Nanos start_stamp, double speed, bool loop, Sink sink,
               std::function<void(const std::string&)> warn);
  ~ReplayPlayer();
  ReplayPlayer(const ReplayPlayer&) = delete;
  ReplayPlayer& operator=(const ReplayPlayer&) = delete;
  bool finished() const { return finished_; }

 private:
  void run();
  std::vector<ReplayEntry> entries_;
  Nanos start_stamp_;
  double speed_;
  bool loop_;
  Sink sink_;
  std::function<void(const std::string&)> warn_;
  std::mutex mutex_;
  std::condition_variable wake_;
  bool stop_ = false;  // under mutex_
  std::atomic<bool> finished_{false};
  std::thread thread_;
};

}  // namespace lineup::hal::camera
