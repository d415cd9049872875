#pragma once
// Internal: baked, tileable, mip-mapped textures for the large static surfaces (floor, walls,
// ceiling). Baking once per scene and filtering by mip level (box-filtered pyramid, trilinear
// lookup chosen by the pixel footprint) is both faster than evaluating fractal noise per pixel and
// properly band-limited, so the two cameras see the same texture.

#include <cmath>
#include <cstdint>
#include <cstring>
#include <functional>
#include <memory>
#include <vector>

#include "lineup/sim/render/scene.hpp"

namespace lineup::sim::render::detail {

class MipTexture {
 public:
  // width and height must be powers of two; texel_m is the texel edge of level 0. `albedo(ix, iy)`
  // gives level 0 in [0, 1] (it must tile: column width-1 meets column 0).
  void build(int width, int height, double texel_m,
             const std::function<float(int ix, int iy)>& albedo);

  // A level of w x h texels, stored with its first column repeated after the last and its first
  // row after the last (stride w + 1): the texel right of any texel, wrapping, is the next byte,
  // and the one below it, wrapping, is one stride further.
  struct Level {
    int w = 0;
    int h = 0;
    int mask_x = 0;  // w - 1 (w and h are powers of two)
    int mask_y = 0;
    std::size_t stride = 0;
    float scale = 1.0f;  // level texels per level-0 texel
    std::vector<std::uint8_t> texels;
    std::uint8_t at(int x, int y) const { return texels[static_cast<std::size_t>(y) * stride + x]; }
    void resize(int width, int height);
    void wrap_edges();  // copies the first column and row into the padding
  };

  // A sample in two steps: where() picks the levels and the texel coordinates in them, fetch()
  // filters. A loop over many pixels can do all the first steps, then all the second ones: two
  // short chains of dependent operations per pixel, which the processor overlaps across pixels
  // better than one long one.
  struct Lookup {
    const Level* a = nullptr;
    const Level* b = nullptr;  // null: level a alone
    float ax = 0.0f, ay = 0.0f;
    float bx = 0.0f, by = 0.0f;
    float f = 0.0f;  // weight of level b
  };

  // Where the albedo at (x_m, y_m) (wrapped), averaged over about footprint_m, is read.
  Lookup where(double x_m, double y_m, float footprint_m) const {
    // Wrap once into the period, then work in float texel units.
    const double wx = x_m - floor_d(x_m * inv_period_x_) * period_x_;
    const double wy = y_m - floor_d(y_m * inv_period_y_) * period_y_;
    const auto fx = static_cast<float>(wx * inv_texel_);
    const auto fy = static_cast<float>(wy * inv_texel_);
    const float ratio = footprint_m * static_cast<float>(inv_texel_);
    const Level* levels = levels_.data();
    Lookup q;
    if (ratio <= 1.0f) {
      q.a = &levels[0];
      q.ax = fx;
      q.ay = fy;
      return q;
    }
    const float lod = fast_log2(ratio);
    const auto l0 = static_cast<std::size_t>(lod);
    if (l0 + 1 >= n_levels_) {
      const Level& last = levels_.back();
      q.a = &last;
      q.ax = fx * last.scale;
      q.ay = fy * last.scale;
      return q;
    }
    q.f = lod - static_cast<float>(l0);
    q.a = &levels[l0];
    q.b = &levels[l0 + 1];
    q.ax = fx * q.a->scale;
    q.ay = fy * q.a->scale;
    q.bx = fx * q.b->scale;
    q.by = fy * q.b->scale;
    return q;
  }

  // The albedo a lookup reads: trilinear between two levels, or bilinear in one.
  static float fetch(const Lookup& q) {
    if (!q.b) return bilinear(*q.a, q.ax, q.ay);
    const float a = bilinear(*q.a, q.ax, q.ay);
    const float b = bilinear(*q.b, q.bx, q.by);
    return a + q.f * (b - a);
  }

  float sample(double x_m, double y_m, float footprint_m) const {
    return fetch(where(x_m, y_m, footprint_m));
  }

  double period_x_m() const { return width_ * texel_m_; }
  double period_y_m() const { return height_ * texel_m_; }

 private:
  // floor without a libm call (baseline x86-64 has no rounding instruction); |v| < 2^62.
  static double floor_d(double v) {
    const auto i = static_cast<double>(static_cast<std::int64_t>(v));
    return v < i ? i - 1.0 : i;
  }

  // log2 of a positive float, to about 0.09 (enough to pick a mip level).
  static float fast_log2(float x) {
    std::uint32_t bits = 0;
    std::memcpy(&bits, &x, sizeof bits);
    const auto e = static_cast<float>(static_cast<int>((bits >> 23) & 0xffu) - 127);
    bits = (bits & 0x007fffffu) | 0x3f800000u;  // mantissa in [1, 2)
    float m = 0.0f;
    std::memcpy(&m, &bits, sizeof m);
    return e + (m - 1.0f);
  }

  // (x, y) in texels of this level, within [0, w) x [0, h) up to rounding.
  static float bilinear(const Level& l, float x, float y) {
    const float tx = x - 0.5f;
    const float ty = y - 0.5f;
    const auto ix0 = static_cast<int>(tx + 1.0f) - 1;  // floor for tx >= -1
    const auto iy0 = static_cast<int>(ty + 1.0f) - 1;
    const float fx = tx - static_cast<float>(ix0);
    const float fy = ty - static_cast<float>(iy0);
    const std::uint8_t* r0 = l.texels.data() + static_cast<std::size_t>(iy0 & l.mask_y) * l.stride +
                             static_cast<std::size_t>(ix0 & l.mask_x);
    const std::uint8_t* r1 = r0 + l.stride;
    const float a00 = r0[0], a10 = r0[1], a01 = r1[0], a11 = r1[1];
    const float a = a00 + fx * (a10 - a00);
    const float b = a01 + fx * (a11 - a01);
    return (a + fy * (b - a)) * (1.0f / 255.0f);
  }

  int width_ = 0;
  int height_ = 0;
  double texel_m_ = 0.0;
  double inv_texel_ = 0.0;
  double period_x_ = 0.0, period_y_ = 0.0;
  double inv_period_x_ = 0.0, inv_period_y_ = 0.0;
  std::vector<Level> levels_;
  std::size_t n_levels_ = 0;
};

struct SceneTextures {
  MipTexture floor;
  MipTexture wall;
  MipTexture ceiling;
};

// Baked for a style (floor tiles, texture seed); shared by the scenes that use the same style.
std::shared_ptr<const SceneTextures> scene_textures(const SceneStyle& style);

}  // namespace lineup::sim::render::detail
