#include "noise.hpp"

#include <cmath>
#include <vector>

namespace lineup::sim::render::detail {

namespace {

std::vector<float> make_table() {
  const std::size_t n = std::size_t{1} << kGaussianTableBits;
  std::vector<float> table(n);
  std::uint64_t state = 0x5eed5eed12345678ull;
  auto next_unit = [&state]() {
    state += 0x9e3779b97f4a7c15ull;
    // (0, 1]: never 0, for the logarithm.
    return (static_cast<double>(mix64(state) >> 11) + 1.0) * (1.0 / 9007199254740992.0);
  };
  for (std::size_t i = 0; i < n; i += 2) {
    const double r = std::sqrt(-2.0 * std::log(next_unit()));
    const double phi = 6.283185307179586 * next_unit();
    table[i] = static_cast<float>(r * std::cos(phi));
    table[i + 1] = static_cast<float>(r * std::sin(phi));
  }
  // Exactly zero mean and unit variance over the table.
  double mean = 0.0;
  for (float v : table) mean += v;
  mean /= static_cast<double>(n);
  double var = 0.0;
  for (float v : table) var += (v - mean) * (v - mean);
  const double inv_sd = 1.0 / std::sqrt(var / static_cast<double>(n));
  for (float& v : table) v = static_cast<float>((v - mean) * inv_sd);
  return table;
}

}  // namespace

const float* gaussian_table() {
  static const std::vector<float> table = make_table();
  return table.data();
}

}  // namespace lineup::sim::render::detail
