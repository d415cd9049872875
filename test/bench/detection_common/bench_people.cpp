#include "bench_people.hpp"

#include <cstdio>
#include <exception>

#include <lineup/people_detection/detector_params.hpp>

namespace lineup::bench::detection {

bool load_params(const std::string& path, pd::DetectorConfig& out) {
  try {
    out = pd::detector_config_from_file(path);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "--params: %s\n", e.what());
    return false;
  }
  return true;
}

bool apply_matcher_name(const std::string& name, pd::DisparityConfig& d) {
  std::string base = name;
  auto strip = [&base](const std::string& suffix) {
    if (base.size() > suffix.size() && base.compare(base.size() - suffix.size(), suffix.size(),
                                                    suffix) == 0) {
      base.resize(base.size() - suffix.size());
      return true;
    }
    return false;
  };
  const bool cut = strip("_cut");
  const bool b3 = strip("_b3");
  const bool rows2 = strip("_rows2");
  const bool half = strip("_half");
  d = pd::DisparityConfig{};
  if (base == "default") return !(cut || b3 || rows2 || half);  // the detector's defaults, alone
  // The named matchers match every row with 7 px blocks unless told otherwise (the defaults
  // before 2026-12-24), so that their names keep their meaning in the docs.
  d.row_step = 1;
  d.block_size_px = 7;
  if (base == "sgbm") {
    d.sgbm_mode = pd::SgbmMode::kSgbm;
  } else if (base == "sgbm_3way") {
    d.sgbm_mode = pd::SgbmMode::kSgbm3Way;
  } else if (base == "sgbm_hh4") {
    d.sgbm_mode = pd::SgbmMode::kHh4;
  } else if (base == "bm") {
    d.matcher = pd::MatcherKind::kBm;
    d.block_size_px = 9;
  } else {
    return false;
  }
  if (half) {
    d.downscale = 2;
    d.num_disparities = 32;  // half-size px: down to 0.94 m at f b = 60 full-size px m
    if (d.matcher == pd::MatcherKind::kBm) d.block_size_px = 7;
    else d.block_size_px = 5;
  }
  if (rows2) d.row_step = 2;
  if (b3) d.block_size_px = 3;
  if (cut) {
    // The range the detector uses (<= 4.6 m) and no nearer than 1.0 m: at the bench camera's
    // f b = 60 px m, disparities 13..60 full size (48 of them), 6..37 half size (32).
    d.min_disparity_px = half ? 6 : 13;
    d.num_disparities = half ? 32 : 48;
  }
  return true;
}

}  // namespace lineup::bench::detection
