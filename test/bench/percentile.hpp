#pragma once
// Nearest-rank percentile of a sample (q in [0, 1]; 0 for an empty one), for the benchmarks.
#include <algorithm>
#include <cmath>
#include <cstddef>
#include <vector>

namespace lineup::bench {

inline double percentile(std::vector<double> v, double q) {
  if (v.empty()) return 0.0;
  std::sort(v.begin(), v.end());
  return v[static_cast<std::size_t>(std::min<double>(static_cast<double>(v.size() - 1),
                                                     std::floor(q * static_cast<double>(v.size() - 1) + 0.5)))];
}

}  // namespace lineup::bench
