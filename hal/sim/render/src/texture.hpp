#pragma once
// Internal: deterministic procedural textures. Value noise on an integer lattice hashed with the
// seed (no tables, so any seed is free), summed in octaves; octaves finer than twice the pixel
// footprint fade out, so textures never alias into patterns that differ between the two cameras.

#include <cmath>
#include <cstdint>

namespace lineup::sim::render::detail {

inline std::uint32_t mix32(std::uint32_t h) {
  h ^= h >> 16;
  h *= 0x7feb352du;
  h ^= h >> 15;
  h *= 0x846ca68bu;
  h ^= h >> 16;
  return h;
}

inline std::uint64_t mix64(std::uint64_t z) {
  z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ull;
  z = (z ^ (z >> 27)) * 0x94d049bb133111ebull;
  return z ^ (z >> 31);
}

inline std::uint32_t hash2i(std::int32_t x, std::int32_t y, std::uint32_t seed) {
  return mix32(static_cast<std::uint32_t>(x) * 0x8da6b343u +
               static_cast<std::uint32_t>(y) * 0xd8163841u + seed * 0x9e3779b9u);
}

inline std::uint32_t hash3i(std::int32_t x, std::int32_t y, std::int32_t z, std::uint32_t seed) {
  return mix32(static_cast<std::uint32_t>(x) * 0x8da6b343u +
               static_cast<std::uint32_t>(y) * 0xd8163841u +
               static_cast<std::uint32_t>(z) * 0xcb1ab31fu + seed * 0x9e3779b9u);
}

inline float floor_fast(float v) {
  const auto i = static_cast<float>(static_cast<std::int32_t>(v));
  return v < i ? i - 1.0f : i;
}

// Uniform in [0, 1).
inline float unit_float(std::uint32_t h) {
  return static_cast<float>(h >> 8) * (1.0f / 16777216.0f);
}

inline float fade(float t) { return t * t * (3.0f - 2.0f * t); }

// Value noise in [0, 1], lattice spacing 1.
inline float value_noise2(float x, float y, std::uint32_t seed) {
  const float fx = floor_fast(x);
  const float fy = floor_fast(y);
  const auto ix = static_cast<std::int32_t>(fx);
  const auto iy = static_cast<std::int32_t>(fy);
  const float tx = fade(x - fx);
  const float ty = fade(y - fy);
  const float v00 = unit_float(hash2i(ix, iy, seed));
  const float v10 = unit_float(hash2i(ix + 1, iy, seed));
  const float v01 = unit_float(hash2i(ix, iy + 1, seed));
  const float v11 = unit_float(hash2i(ix + 1, iy + 1, seed));
  const float a = v00 + tx * (v10 - v00);
  const float b = v01 + tx * (v11 - v01);
  return a + ty * (b - a);
}

inline float value_noise3(float x, float y, float z, std::uint32_t seed) {
  const float fx = floor_fast(x);
  const float fy = floor_fast(y);
  const float fz = floor_fast(z);
  const auto ix = static_cast<std::int32_t>(fx);
  const auto iy = static_cast<std::int32_t>(fy);
  const auto iz = static_cast<std::int32_t>(fz);
  const float tx = fade(x - fx);
  const float ty = fade(y - fy);
  const float tz = fade(z - fz);
  float c[2];
  for (int k = 0; k < 2; ++k) {
    const float v00 = unit_float(hash3i(ix, iy, iz + k, seed));
    const float v10 = unit_float(hash3i(ix + 1, iy, iz + k, seed));
    const float v01 = unit_float(hash3i(ix, iy + 1, iz + k, seed));
    const float v11 = unit_float(hash3i(ix + 1, iy + 1, iz + k, seed));
    const float a = v00 + tx * (v10 - v00);
    const float b = v01 + tx * (v11 - v01);
    c[k] = a + ty * (b - a);
  }
  return c[0] + tz * (c[1] - c[0]);
}

// Weight of a pattern of the given wavelength seen at the given footprint (both metres): 1 when
// the wavelength spans four or more footprints, 0 at two or fewer.
inline float band_weight(float wavelength_m, float footprint_m) {
  const float w = wavelength_m / (2.0f * footprint_m) - 1.0f;
  return w <= 0.0f ? 0.0f : (w >= 1.0f ? 1.0f : w);
}

// Fractal noise around 0.5, roughly in [0, 1]: `octaves` octaves from `wavelength_m` down, each
// half the wavelength and `gain` times the amplitude of the previous one. Faded octaves
// contribute their mean, so the mean grey does not change with distance.
inline float fbm2(float x, float y, float wavelength_m, int octaves, float gain, float footprint_m,
                  std::uint32_t seed) {
  float sum = 0.0f;
  float norm = 0.0f;
  float amp = 1.0f;
  float inv_wl = 1.0f / wavelength_m;
  float wl = wavelength_m;
  for (int i = 0; i < octaves; ++i) {
    const float w = band_weight(wl, footprint_m);
    if (w > 0.0f) sum += amp * w * (value_noise2(x * inv_wl, y * inv_wl, seed + 101u * i) - 0.5f);
    norm += amp;
    amp *= gain;
    inv_wl *= 2.0f;
    wl *= 0.5f;
  }
  return 0.5f + sum / norm;
}

inline float fbm3(float x, float y, float z, float wavelength_m, int octaves, float gain,
                  float footprint_m, std::uint32_t seed) {
  float sum = 0.0f;
  float norm = 0.0f;
  float amp = 1.0f;
  float inv_wl = 1.0f / wavelength_m;
  float wl = wavelength_m;
  for (int i = 0; i < octaves; ++i) {
    const float w = band_weight(wl, footprint_m);
    if (w > 0.0f) {
      sum += amp * w * (value_noise3(x * inv_wl, y * inv_wl, z * inv_wl, seed + 101u * i) - 0.5f);
    }
    norm += amp;
    amp *= gain;
    inv_wl *= 2.0f;
    wl *= 0.5f;
  }
  return 0.5f + sum / norm;
}

// A smooth periodic stripe profile in [-1, 1] (a sine), faded to 0 where it would alias.
inline float stripes(float s, float period_m, float footprint_m) {
  const float w = band_weight(period_m, footprint_m);
  if (w <= 0.0f) return 0.0f;
  return w * std::sin(s * (6.2831853f / period_m));
}

inline float clamp01(float v) { return v < 0.0f ? 0.0f : (v > 1.0f ? 1.0f : v); }

}  // namespace lineup::sim::render::detail
