#pragma once
// One-way latency bookkeeping for the transport benchmark. Stamps are CLOCK_MONOTONIC in
// nanoseconds, written into header.stamp_ns right before the publish call; every process of
// the machine reads the same clock, so the receiver computes now - stamp.
#include <time.h>

#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <mutex>
#include <utility>
#include <vector>

namespace lineup::bench {

inline std::int64_t monotonic_ns() {
  timespec ts{};
  ::clock_gettime(CLOCK_MONOTONIC, &ts);
  return static_cast<std::int64_t>(ts.tv_sec) * 1'000'000'000 + ts.tv_nsec;
}

template <class T>
void stamp_sample(T& sample, std::uint64_t seq) {
  sample.header().seq(seq);
  sample.header().stamp_ns(static_cast<std::uint64_t>(monotonic_ns()));  // last: right before publish
}

// Latency of each sequence number of one stream (-1: not received). Filled by the one thread
// that receives the stream, read once that thread is gone.
class Recorder {
 public:
  explicit Recorder(std::size_t total) : latency_ns_(total, -1) {}

  // The receive path of every implementation calls this first thing with the sample.
  template <class T>
  void on_sample(const T& sample) {
    const std::int64_t now = monotonic_ns();
    record(sample.header().seq(), now - static_cast<std::int64_t>(sample.header().stamp_ns()));
  }
  void record(std::uint64_t seq, std::int64_t latency_ns) {
    std::lock_guard<std::mutex> lock(mutex_);
    if (seq >= latency_ns_.size()) {
      ++foreign_;
    } else if (latency_ns_[seq] >= 0) {
      ++duplicates_;
    } else {
      latency_ns_[seq] = std::max<std::int64_t>(latency_ns, 0);
      ++received_;
    }
  }
  // A taken sample that the writer had already reused (is_sample_valid() said no).
  void count_invalid() {
    std::lock_guard<std::mutex> lock(mutex_);
    ++invalid_;
  }

  std::size_t total() const { return latency_ns_.size(); }
  std::size_t received() const {
    std::lock_guard<std::mutex> lock(mutex_);
    return received_;
  }
  std::uint64_t invalid() const {
    std::lock_guard<std::mutex> lock(mutex_);
    return invalid_;
  }
  std::uint64_t duplicates() const {
    std::lock_guard<std::mutex> lock(mutex_);
    return duplicates_ + foreign_;
  }
  std::vector<std::int64_t> snapshot() const {
    std::lock_guard<std::mutex> lock(mutex_);
    return latency_ns_;
  }
  // For the child process: replaces the contents with what it reported.
  void restore(std::vector<std::int64_t> latency_ns, std::uint64_t invalid, std::uint64_t duplicates) {
    std::lock_guard<std::mutex> lock(mutex_);
    latency_ns_ = std::move(latency_ns);
    received_ = static_cast<std::size_t>(
        std::count_if(latency_ns_.begin(), latency_ns_.end(), [](std::int64_t v) { return v >= 0; }));
    invalid_ = invalid;
    duplicates_ = duplicates;
    foreign_ = 0;
  }

 private:
  mutable std::mutex mutex_;
  std::vector<std::int64_t> latency_ns_;
  std::size_t received_ = 0;
  std::uint64_t invalid_ = 0, duplicates_ = 0, foreign_ = 0;
};

struct LatencyStats {
  std::size_t count = 0;
  double p50_us = 0, p99_us = 0;
};

// The latencies of the received samples with seq >= warmup.
inline std::vector<std::int64_t> measured(const std::vector<std::int64_t>& latency_ns, std::size_t warmup) {
  std::vector<std::int64_t> v;
  for (std::size_t i = warmup; i < latency_ns.size(); ++i) {
    if (latency_ns[i] >= 0) v.push_back(latency_ns[i]);
  }
  return v;
}

// Nearest-rank percentiles.
inline LatencyStats stats_of(std::vector<std::int64_t> v) {
  LatencyStats s;
  s.count = v.size();
  if (v.empty()) return s;
  std::sort(v.begin(), v.end());
  auto rank = [&](double q) {
    const auto k = static_cast<std::size_t>(q * static_cast<double>(v.size()) + 0.999999);
    return static_cast<double>(v[std::clamp<std::size_t>(k, 1, v.size()) - 1]) / 1000.0;
  };
  s.p50_us = rank(0.50);
  s.p99_us = rank(0.99);
  return s;
}

}  // namespace lineup::bench
