#include "lineup/hal/camera/replay.hpp"

#include "mono_mat.hpp"

#include <opencv2/imgcodecs.hpp>

#include <charconv>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>

namespace lineup::hal::camera {

namespace fs = std::filesystem;

namespace {

std::string trim(const std::string& s) {
  const auto a = s.find_first_not_of(" \t\r");
  if (a == std::string::npos) return {};
  return s.substr(a, s.find_last_not_of(" \t\r") - a + 1);
}

}  // namespace

std::vector<ReplayEntry> load_replay_index(const std::string& path, std::size_t images_per_frame) {
  const fs::path index = fs::is_directory(path) ? fs::path(path) / "index.csv" : fs::path(path);
  std::ifstream in(index);
  if (!in) throw std::runtime_error(index.string() + ": cannot be opened");
  const fs::path dir = index.parent_path();
  std::vector<ReplayEntry> out;
  std::string line;
  int n = 0;
  bool first = true;
  while (std::getline(in, line)) {
    ++n;
    auto fail = [&](const std::string& why) {
      throw std::runtime_error(index.string() + ":" + std::to_string(n) + ": " + why);
    };
    if (const auto hash = line.find('#'); hash != std::string::npos) line.erase(hash);
    line = trim(line);
    if (line.empty()) continue;
    std::vector<std::string> cols;
    std::stringstream ss(line);
    for (std::string c; std::getline(ss, c, ',');) cols.push_back(trim(c));
    std::int64_t stamp = 0;
    const auto& s = cols[0];
    const auto [end, ec] = std::from_chars(s.data(), s.data() + s.size(), stamp);
    const bool numeric = ec == std::errc() && end == s.data() + s.size();
    if (!numeric && first && out.empty()) {  // the column names
      first = false;
      continue;
    }
    first = false;
    if (!numeric) fail("stamp_ns '" + s + "' is not an integer");
    if (cols.size() != 1 + images_per_frame)
      fail("expected " + std::to_string(1 + images_per_frame) + " columns (stamp_ns" +
           (images_per_frame == 1 ? ",image" : ",left,right") + "), found " + std::to_string(cols.size()));
    if (!out.empty() && Nanos(stamp) <= out.back().stamp) fail("stamp_ns does not increase");
    ReplayEntry e;
    e.stamp = Nanos(stamp);
    for (std::size_t i = 1; i < cols.size(); ++i) {
      const fs::path f = fs::path(cols[i]).is_absolute() ? fs::path(cols[i]) : dir / cols[i];
      if (!fs::is_regular_file(f)) fail("image '" + f.string() + "' does not exist");
      e.files.push_back(f.string());
    }
    out.push_back(std::move(e));
  }
  if (out.empty()) throw std::runtime_error(index.string() + ": no frames");
  return out;
}

MonoFrame read_mono(const std::string& file) {
  const cv::Mat m = cv::imread(file, cv::IMREAD_GRAYSCALE);
  if (m.empty()) throw std::runtime_error(file + ": not an image cv::imread can read as mono8");
  return to_mono(m);
}

ReplayPlayer::ReplayPlayer(std::vector<ReplayEntry> entries, Nanos start_stamp, double speed, bool loop, Sink sink,
                           std::function<void(const std::string&)> warn)
    : entries_(std::move(entries)),
      start_stamp_(start_stamp),
      speed_(speed > 0 ? speed : 1.0),
      loop_(loop),
      sink_(std::move(sink)),
      warn_(std::move(warn)) {
  thread_ = std::thread([this] { run(); });
}

ReplayPlayer::~ReplayPlayer() {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    stop_ = true;
  }
  wake_.notify_all();
  thread_.join();
}

void ReplayPlayer::run() {
  using Clock = std::chrono::steady_clock;
  const auto t0 = Clock::now();
  const Nanos first = entries_.front().stamp;
  const Nanos span = entries_.back().stamp - first;
  const Nanos period = entries_.size() > 1 ? span / static_cast<std::int64_t>(entries_.size() - 1) : Nanos(100000000);
  Nanos offset{0};  // recorded time of this pass's first entry, from the first pass's
  std::uint64_t seq = 0;
  for (;;) {
    for (const auto& e : entries_) {
      const auto at = std::chrono::duration_cast<Nanos>((offset + e.stamp - first) / speed_);
      {
        std::unique_lock<std::mutex> lock(mutex_);
        if (wake_.wait_until(lock, t0 + at, [this] { return stop_; })) return;
      }
      std::vector<MonoFrame> images;
      try {
        for (const auto& f : e.files) images.push_back(read_mono(f));
      } catch (const std::exception& ex) {
        if (warn_) warn_(ex.what());
        ++seq;
        continue;
      }
      const Nanos stamp = start_stamp_ + at;
      for (auto& im : images) {
        im.capture_stamp = stamp;
        im.seq = seq;
      }
      if (sink_) sink_(stamp, seq++, std::move(images));
    }
    if (!loop_) break;
    offset += span + period;
  }
  finished_ = true;
}

}  // namespace lineup::hal::camera
