#pragma once
// Shared by the detection benchmarks: the five body shapes, rendered people with their truth in
// the detector's level frame, error measures and small statistics. No PCL, no OpenCV here.

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <ctime>
#include <limits>
#include <string>
#include <vector>

#include "lineup/people_detection/detector.hpp"
#include "lineup/sim/render/stereo_renderer.hpp"
#include "lineup/sim/types.hpp"

namespace lineup::bench::detection {

namespace pd = lineup::people_detection;
namespace lr = lineup::sim::render;

constexpr double kPi = 3.14159265358979323846;

// Five body shapes: a default adult, a tall broad one, a short slim one, a deep-chested one and a
// slim one with a hat (the paper's trouble cases: size spread and hats).
struct ShapeSpec {
  const char* name;
  double height_m, shoulder_width_m, chest_depth_m, head_radius_m;
  bool hat;
};
inline constexpr std::array<ShapeSpec, 5> kShapes{{
    {"average", 1.70, 0.44, 0.24, 0.095, false},
    {"tall", 1.88, 0.50, 0.27, 0.100, false},
    {"short", 1.55, 0.39, 0.21, 0.088, false},
    {"stout", 1.75, 0.50, 0.32, 0.098, false},
    {"slim_hat", 1.66, 0.38, 0.20, 0.090, true},
}};

inline sim::BodyShape body_of(int shape, std::uint32_t texture_seed) {
  const ShapeSpec& s = kShapes[static_cast<std::size_t>(shape) % kShapes.size()];
  sim::BodyShape b;
  b.height_m = s.height_m;
  b.shoulder_width_m = s.shoulder_width_m;
  b.chest_depth_m = s.chest_depth_m;
  b.head_radius_m = s.head_radius_m;
  b.hat = s.hat;
  if (s.hat) {
    b.hat_height_m = 0.10;
    b.hat_radius_m = 0.15;
  }
  b.texture_seed = texture_seed;
  return b;
}

// A tiny deterministic generator (splitmix64) for jitter and layouts.
struct Rng {
  std::uint64_t s;
  explicit Rng(std::uint64_t seed) : s(seed) {}
  std::uint64_t next() {
    std::uint64_t z = (s += 0x9e3779b97f4a7c15ull);
    z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ull;
    z = (z ^ (z >> 27)) * 0x94d049bb133111ebull;
    return z ^ (z >> 31);
  }
  double uniform(double lo, double hi) {
    return lo + (hi - lo) * static_cast<double>(next() >> 11) * (1.0 / 9007199254740992.0);
  }
};

// Where a person is relative to the camera, in the detector's level frame L (x right, z forward,
// see detector.hpp), at chest height.
struct Truth {
  double x_m = 0.0;
  double z_m = 0.0;
  double orientation_rad = 0.0;  // atan2(facing_x, facing_z)
  double view_cos = 0.0;  // cos of the angle between the facing and the line to the camera
  bool front = false;     // view_cos > 0: the camera sees the front
};

inline lr::Vec3 level_of(const lr::Vec3& v_C, double tilt_rad) {
  const double c = std::cos(tilt_rad), s = std::sin(tilt_rad);
  return {v_C.x, v_C.y * c + v_C.z * s, -v_C.y * s + v_C.z * c};
}

inline Truth truth_of(const sim::Person& p, const lr::StereoFrame& frame, double tilt_rad) {
  const lr::Transform3 X_CW = frame.X_WCL.inverse();
  const lr::Vec3 p_C = level_of(X_CW.apply({p.pose.x_m, p.pose.y_m, 1.2}), tilt_rad);
  const lr::Vec3 f_C = level_of(
      X_CW.rotate({std::cos(p.pose.theta_rad), std::sin(p.pose.theta_rad), 0.0}), tilt_rad);
  Truth t;
  t.x_m = p_C.x;
  t.z_m = p_C.z;
  t.orientation_rad = std::atan2(f_C.x, f_C.z);
  const double r = std::hypot(p_C.x, p_C.z);
  t.view_cos = (f_C.x * -p_C.x + f_C.z * -p_C.z) / (r * std::hypot(f_C.x, f_C.z));
  t.front = t.view_cos > 0.0;
  return t;
}

inline double angle_error(double a, double b) {
  return std::abs(std::remainder(a - b, 2.0 * kPi));
}

// Index of the detection nearest the truth in x-z within max_m, or -1.
template <typename Xz>
int nearest(const std::vector<Xz>& dets, const Truth& t, double max_m) {
  int best = -1;
  double best_d = max_m;
  for (std::size_t i = 0; i < dets.size(); ++i) {
    const double e = std::hypot(dets[i].x_m - t.x_m, dets[i].z_m - t.z_m);
    if (e < best_d) {
      best_d = e;
      best = static_cast<int>(i);
    }
  }
  return best;
}

inline double quantile(std::vector<double> v, double q) {
  if (v.empty()) return std::numeric_limits<double>::quiet_NaN();
  std::sort(v.begin(), v.end());
  const auto i = static_cast<std::size_t>(std::clamp(q, 0.0, 1.0) * static_cast<double>(v.size() - 1) + 0.5);
  return v[std::min(i, v.size() - 1)];
}
inline double median(std::vector<double> v) { return quantile(std::move(v), 0.5); }
inline double mean(const std::vector<double>& v) {
  if (v.empty()) return std::numeric_limits<double>::quiet_NaN();
  double s = 0.0;
  for (double x : v) s += x;
  return s / static_cast<double>(v.size());
}
inline double stddev(const std::vector<double>& v) {
  if (v.size() < 2) return 0.0;
  const double m = mean(v);
  double s = 0.0;
  for (double x : v) s += (x - m) * (x - m);
  return std::sqrt(s / static_cast<double>(v.size() - 1));
}

// CPU time of the calling thread, ms: what one core spends, less disturbed than wall time by
// other processes on a shared machine.
inline double thread_cpu_ms() {
  timespec ts{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) * 1e3 + static_cast<double>(ts.tv_nsec) * 1e-6;
}

inline double ms(std::chrono::nanoseconds ns) { return static_cast<double>(ns.count()) / 1e6; }

// The detector's view of a rendered frame.
struct FrameInput {
  pd::MonoImageView left, right;
  pd::StereoGeometry geometry;
  pd::CameraLevel level;
};
inline FrameInput input_of(const lr::StereoFrame& f, double tilt_rad) {
  FrameInput in;
  in.left = {f.left.width, f.left.height, f.left.data};
  in.right = {f.right.width, f.right.height, f.right.data};
  in.geometry = {f.intrinsics.fx_px, f.intrinsics.cx_px, f.intrinsics.cy_px, f.baseline_m};
  in.level = {f.X_WCL.translation_m.z, tilt_rad};
  return in;
}

// "default" (the detector's own disparity settings: row pairs, 3 px blocks), or "sgbm",
// "sgbm_3way", "sgbm_hh4", "bm" (every row, 7 px blocks; bm 9), each optionally suffixed "_half"
// (matched on a pair downscaled by 2), "_rows2" (row pairs averaged, full width), "_b3" (block
// 3 px; "sgbm_rows2_b3": half the matcher's time, see docs/detection_benchmarks.md) and "_cut"
// (disparity range cut to min_depth_m..max_range_m), in that order: the disparity configuration
// named on the benchmarks' command lines. Returns false for an unknown name.
bool apply_matcher_name(const std::string& name, pd::DisparityConfig& d);

// The detector parameters of a --params FILE (the people_detector component's keys; an empty
// path gives the defaults). On a bad file: prints "--params: <why>" to stderr, returns false.
bool load_params(const std::string& path, pd::DetectorConfig& out);

}  // namespace lineup::bench::detection
