#pragma once
// Stage 1: disparity from a rectified pair with OpenCV (the only file that includes OpenCV).

#include <memory>
#include <string>

#include "lineup/people_detection/detector.hpp"

namespace lineup::people_detection::detail {

class DisparityMatcher {
 public:
  explicit DisparityMatcher(const DisparityConfig& config);
  ~DisparityMatcher();
  DisparityMatcher(const DisparityMatcher&) = delete;
  DisparityMatcher& operator=(const DisparityMatcher&) = delete;

  // Fills `out` (float px, 0 = invalid). Returns false with `reason` when OpenCV refuses.
  bool compute(const MonoImageView& left, const MonoImageView& right, DisparityImage& out,
               std::string& reason);

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace lineup::people_detection::detail
