#include "mip_texture.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <map>
#include <mutex>
#include <utility>

#include "texture.hpp"

namespace lineup::sim::render::detail {

namespace {

// Tileable fractal value noise on a w x h texel grid, around 0.5: octaves with a lattice every
// `spacing` texels (a power of two dividing w and h), halving, each `gain` times the amplitude of
// the previous; smooth interpolation between wrapped lattice values.
std::vector<float> periodic_fbm(int w, int h, int spacing, int octaves, float gain,
                                std::uint32_t seed) {
  std::vector<float> field(static_cast<std::size_t>(w) * h, 0.0f);
  std::vector<float> lattice;
  std::vector<float> weight_x(static_cast<std::size_t>(w));
  std::vector<int> cell_x(static_cast<std::size_t>(w));
  float norm = 0.0f, amp = 1.0f;
  for (int o = 0; o < octaves && spacing >= 1; ++o, spacing /= 2, amp *= gain) {
    const int px = std::max(1, w / spacing);
    const int py = std::max(1, h / spacing);
    lattice.resize(static_cast<std::size_t>(px) * py);
    for (int j = 0; j < py; ++j) {
      for (int i = 0; i < px; ++i) {
        lattice[static_cast<std::size_t>(j) * px + i] =
            unit_float(hash2i(i, j, seed + 977u * o)) - 0.5f;
      }
    }
    for (int x = 0; x < w; ++x) {
      const float gx = (x + 0.5f) / spacing - 0.5f;  // lattice points at texel centres
      const int ix = static_cast<int>(std::floor(gx));
      weight_x[static_cast<std::size_t>(x)] = fade(gx - ix);
      cell_x[static_cast<std::size_t>(x)] = ((ix % px) + px) % px;
    }
    for (int y = 0; y < h; ++y) {
      const float gy = (y + 0.5f) / spacing - 0.5f;
      const int iy = static_cast<int>(std::floor(gy));
      const float ty = fade(gy - iy);
      const float* r0 = &lattice[static_cast<std::size_t>(((iy % py) + py) % py) * px];
      const float* r1 = &lattice[static_cast<std::size_t>(((iy + 1) % py + py) % py) * px];
      float* out = &field[static_cast<std::size_t>(y) * w];
      for (int x = 0; x < w; ++x) {
        const int c0 = cell_x[static_cast<std::size_t>(x)];
        const int c1 = c0 + 1 == px ? 0 : c0 + 1;
        const float tx = weight_x[static_cast<std::size_t>(x)];
        const float a = r0[c0] + tx * (r0[c1] - r0[c0]);
        const float b = r1[c0] + tx * (r1[c1] - r1[c0]);
        out[x] += amp * (a + ty * (b - a));
      }
    }
    norm += amp;
  }
  for (float& v : field) v = 0.5f + v / norm;
  return field;
}

std::shared_ptr<const SceneTextures> bake(const SceneStyle& st) {
  auto t = std::make_shared<SceneTextures>();
  const std::uint32_t seed = st.texture_seed;

  // Floor: 4 x 4 tiles of floor_tile_m in a 512 x 512 texture, 1 cm grout, per-tile shade, noise
  // from 1/8 tile down to two texels.
  {
    const int n = 512;
    const double texel = 4.0 * st.floor_tile_m / n;
    const int per_tile = n / 4;
    const double grout_texels = 0.005 / texel;  // half width
    const std::vector<float> noise = periodic_fbm(n, n, 32, 5, 0.85f, seed ^ 0x0f100f10u);
    t->floor.build(n, n, texel, [&](int ix, int iy) {
      const int tx = ix / per_tile, ty = iy / per_tile;
      const float shade = 0.40f + 0.26f * unit_float(hash2i(tx, ty, seed ^ 0x1f1f1f1fu));
      const double ex = std::min(ix % per_tile + 0.5, per_tile - (ix % per_tile + 0.5));
      const double ey = std::min(iy % per_tile + 0.5, per_tile - (iy % per_tile + 0.5));
      float a = shade + 0.75f * (noise[static_cast<std::size_t>(iy) * n + ix] - 0.5f);
      if (std::min(ex, ey) < grout_texels) a = 0.2f;
      return clamp01(a);
    });
  }
  // Walls: 5.12 m x 2.56 m at 5 mm, noise from 32 cm down to 1 cm, two posters per period.
  {
    const int w = 1024, h = 512;
    const double texel = 0.005;
    const std::vector<float> noise = periodic_fbm(w, h, 64, 6, 0.85f, seed ^ 0x3a3a3a3au);
    const std::vector<float> poster = periodic_fbm(w, h, 16, 4, 0.9f, seed ^ 0x9000u);
    t->wall.build(w, h, texel, [&](int ix, int iy) {
      const std::size_t i = static_cast<std::size_t>(iy) * w + ix;
      const double u = (ix + 0.5) * texel;
      const double z = (iy + 0.5) * texel;
      float a = 0.55f + 0.9f * (noise[i] - 0.5f);
      for (int k = 0; k < 2; ++k) {
        const double x0 = 0.4 + 2.5 * k;
        if (u > x0 && u < x0 + 1.1 && z > 1.0 && z < 1.9) {
          const float base = 0.25f + 0.5f * unit_float(hash2i(k, 7, seed));
          a = base + 1.1f * (poster[i] - 0.5f);
          const double edge = std::min(std::min(u - x0, x0 + 1.1 - u), std::min(z - 1.0, 1.9 - z));
          if (edge < 0.02) a = 0.9f;
        }
      }
      return clamp01(a);
    });
  }
  // Ceiling: 4 x 4 panels of 0.6 m with 1.5 cm frames.
  {
    const int n = 512;
    const double texel = 2.4 / n;
    const int per_panel = n / 4;
    const double frame_texels = 0.0075 / texel;
    const std::vector<float> noise = periodic_fbm(n, n, 16, 4, 0.85f, seed ^ 0xce111e00u);
    t->ceiling.build(n, n, texel, [&](int ix, int iy) {
      float a = 0.70f + 0.6f * (noise[static_cast<std::size_t>(iy) * n + ix] - 0.5f);
      const double ex = std::min(ix % per_panel + 0.5, per_panel - (ix % per_panel + 0.5));
      const double ey = std::min(iy % per_panel + 0.5, per_panel - (iy % per_panel + 0.5));
      if (std::min(ex, ey) < frame_texels) a = 0.45f;
      return clamp01(a);
    });
  }
  return t;
}

}  // namespace

void MipTexture::build(int width, int height, double texel_m,
                       const std::function<float(int, int)>& albedo) {
  width_ = width;
  height_ = height;
  texel_m_ = texel_m;
  inv_texel_ = 1.0 / texel_m;
  period_x_ = width * texel_m;
  period_y_ = height * texel_m;
  inv_period_x_ = 1.0 / period_x_;
  inv_period_y_ = 1.0 / period_y_;
  levels_.clear();
  Level l0;
  l0.resize(width, height);
  l0.scale = 1.0f;
  for (int y = 0; y < height; ++y) {
    for (int x = 0; x < width; ++x) {
      l0.texels[static_cast<std::size_t>(y) * l0.stride + x] =
          static_cast<std::uint8_t>(clamp01(albedo(x, y)) * 255.0f + 0.5f);
    }
  }
  l0.wrap_edges();
  levels_.push_back(std::move(l0));
  while (levels_.back().w > 1 && levels_.back().h > 1) {
    const Level& p = levels_.back();
    Level l;
    l.resize(p.w / 2, p.h / 2);
    l.scale = p.scale * 0.5f;
    for (int y = 0; y < l.h; ++y) {
      for (int x = 0; x < l.w; ++x) {
        const int s = p.at(2 * x, 2 * y) + p.at(2 * x + 1, 2 * y) + p.at(2 * x, 2 * y + 1) +
                      p.at(2 * x + 1, 2 * y + 1);
        l.texels[static_cast<std::size_t>(y) * l.stride + x] = static_cast<std::uint8_t>((s + 2) / 4);
      }
    }
    l.wrap_edges();
    levels_.push_back(std::move(l));
  }
  n_levels_ = levels_.size();
}

void MipTexture::Level::resize(int width, int height) {
  w = width;
  h = height;
  mask_x = width - 1;
  mask_y = height - 1;
  stride = static_cast<std::size_t>(width) + 1;
  texels.assign(stride * (static_cast<std::size_t>(height) + 1), 0);
}

void MipTexture::Level::wrap_edges() {
  for (int y = 0; y < h; ++y) texels[static_cast<std::size_t>(y) * stride + w] = at(0, y);
  for (int x = 0; x <= w; ++x) texels[static_cast<std::size_t>(h) * stride + x] = at(x, 0);
}

std::shared_ptr<const SceneTextures> scene_textures(const SceneStyle& style) {
  static std::mutex mutex;
  static std::map<std::pair<std::uint32_t, double>, std::weak_ptr<const SceneTextures>> cache;
  const auto key = std::make_pair(style.texture_seed, style.floor_tile_m);
  std::lock_guard<std::mutex> lock(mutex);
  if (auto hit = cache[key].lock()) return hit;
  auto t = bake(style);
  cache[key] = t;
  return t;
}

}  // namespace lineup::sim::render::detail
