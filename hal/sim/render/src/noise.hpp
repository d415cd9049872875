#pragma once
// Internal: Gaussian image noise drawn per pixel from a hash, through a fixed table of standard
// normal samples (Box-Muller on a fixed splitmix64 stream, so identical on every platform).

#include <cstdint>

#include "texture.hpp"

namespace lineup::sim::render::detail {

inline constexpr std::uint32_t kGaussianTableBits = 16;

// 2^kGaussianTableBits standard normal samples.
const float* gaussian_table();

// A standard normal sample for one pixel of one camera of one frame.
inline float pixel_gaussian(const float* table, std::uint64_t stream, std::uint32_t pixel) {
  const std::uint64_t h = mix64(stream + 0x9e3779b97f4a7c15ull * (pixel + 1ull));
  // Two independent table entries, averaged and rescaled: a finer-grained distribution.
  const float a = table[h & ((1u << kGaussianTableBits) - 1u)];
  const float b = table[(h >> 32) & ((1u << kGaussianTableBits) - 1u)];
  return (a + b) * 0.70710678f;
}

inline std::uint8_t to_grey(float v) {
  if (!(v > 0.0f)) return 0;  // also NaN
  if (v >= 255.0f) return 255;
  return static_cast<std::uint8_t>(v + 0.5f);
}

}  // namespace lineup::sim::render::detail
