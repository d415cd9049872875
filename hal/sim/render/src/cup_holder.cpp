#include "lineup/sim/render/cup_holder.hpp"

#include <cmath>
#include <numbers>
#include <stdexcept>
#include <string>
#include <vector>

#include "geometry.hpp"
#include "noise.hpp"
#include "texture.hpp"

namespace lineup::sim::render {

void CupHolderCameraConfig::validate() const {
  auto bad = [](const std::string& field, const std::string& expected, double v) {
    throw std::invalid_argument("cup holder camera config: " + field + " must be " + expected +
                                " (got " + std::to_string(v) + ")");
  };
  if (width_px < 8 || width_px > 4096) bad("width_px", "in [8, 4096]", width_px);
  if (height_px < 8 || height_px > 4096) bad("height_px", "in [8, 4096]", height_px);
  if (!(focal_px > 0.0)) bad("focal_px", "> 0", focal_px);
  if (!(camera_height_m > cup_top_m)) bad("camera_height_m", "above cup_top_m", camera_height_m);
  if (!(hole_radius_m > 0.0)) bad("hole_radius_m", "> 0", hole_radius_m);
  if (!(hole_depth_m > 0.0)) bad("hole_depth_m", "> 0", hole_depth_m);
  if (!(rim_width_m >= 0.0)) bad("rim_width_m", ">= 0", rim_width_m);
  if (!(cup_radius_m > 0.0 && cup_radius_m <= hole_radius_m)) {
    bad("cup_radius_m", "in (0, hole_radius_m]", cup_radius_m);
  }
  if (std::hypot(cup_offset_x_m, cup_offset_y_m) + cup_radius_m > hole_radius_m + 1e-9) {
    bad("cup_offset_x_m/cup_offset_y_m", "small enough for the cup to fit in the hole",
        std::hypot(cup_offset_x_m, cup_offset_y_m));
  }
  if (!(noise_sigma >= 0.0 && noise_sigma <= 100.0)) bad("noise_sigma", "in [0, 100]", noise_sigma);
  if (!(gain > 0.0 && gain <= 4.0)) bad("gain", "in (0, 4]", gain);
  if (!(std::abs(offset_grey) <= 255.0)) bad("offset_grey", "in [-255, 255]", offset_grey);
}

void CupLighting::validate() const {
  auto bad = [](const std::string& field, const std::string& expected, double v) {
    throw std::invalid_argument("cup holder lighting: " + field + " must be " + expected + " (got " +
                                std::to_string(v) + ")");
  };
  if (!(drift_amplitude >= 0.0 && drift_amplitude < 0.5)) bad("drift_amplitude", "in [0, 0.5)", drift_amplitude);
  if (!(drift_period_s > 0.0)) bad("drift_period_s", "> 0", drift_period_s);
  if (!(flicker_amplitude >= 0.0 && flicker_amplitude < 0.5)) {
    bad("flicker_amplitude", "in [0, 0.5)", flicker_amplitude);
  }
  if (!(offset_amplitude_grey >= 0.0 && offset_amplitude_grey <= 50.0)) {
    bad("offset_amplitude_grey", "in [0, 50]", offset_amplitude_grey);
  }
}

void cup_lighting(const CupLighting& l, double time_s, std::uint64_t frame, std::uint64_t seed, double& gain,
                  double& offset_grey) {
  using namespace detail;
  l.validate();
  const std::uint64_t h = mix64(mix64(seed ^ 0x11947e5ull) ^ frame);
  const double u1 = static_cast<double>(h >> 11) * 0x1.0p-53;                   // [0, 1)
  const double u2 = static_cast<double>(mix64(h) >> 11) * 0x1.0p-53;            // [0, 1)
  const double phase = static_cast<double>(mix64(seed) >> 11) * 0x1.0p-53 * 2.0 * std::numbers::pi;
  gain = 1.0 + l.drift_amplitude * std::sin(2.0 * std::numbers::pi * time_s / l.drift_period_s + phase) +
         l.flicker_amplitude * (2.0 * u1 - 1.0);
  offset_grey = l.offset_amplitude_grey * (2.0 * u2 - 1.0);
}

namespace {

// The shaded grey of every pixel before the frame's lighting and noise: 235 x albedo x shade.
std::vector<float> shade_cup_holder(bool cup_present, const CupHolderCameraConfig& cfg) {
  using namespace detail;
  std::vector<float> out(static_cast<std::size_t>(cfg.width_px) * static_cast<std::size_t>(cfg.height_px));
  const double cx = 0.5 * (cfg.width_px - 1);
  const double cy = 0.5 * (cfg.height_px - 1);
  const double inv_f = 1.0 / cfg.focal_px;
  const Vec3 o{0.0, 0.0, cfg.camera_height_m};
  const double r_hole = cfg.hole_radius_m;
  const double depth = cfg.hole_depth_m;
  const VCylinder cup = VCylinder::circle(cfg.cup_offset_x_m, cfg.cup_offset_y_m, cfg.cup_radius_m,
                                          -depth, cfg.cup_top_m, BodyPart::kNone);
  const Vec3 light = normalized({0.3, 0.2, 1.0});
  const std::uint32_t tex = cfg.texture_seed;

  for (int v = 0; v < cfg.height_px; ++v) {
    for (int u = 0; u < cfg.width_px; ++u) {
      // Optical z is world -z, optical x world +x, so optical y is world -y.
      const Vec3 d{(u - cx) * inv_f, -(v - cy) * inv_f, -1.0};
      const double fp_scale = std::sqrt(dot(d, d)) * inv_f;
      double t_best = kInf;
      float albedo = 0.0f;
      float light_scale = 1.0f;
      Vec3 n{0.0, 0.0, 1.0};
      // The deck, or the hole in it.
      const double t_deck = -o.z / d.z;
      const Vec3 p_deck = o + t_deck * d;
      const double r_deck = std::hypot(p_deck.x, p_deck.y);
      const float fp = static_cast<float>(t_deck * fp_scale);
      if (r_deck > r_hole) {
        t_best = t_deck;
        if (r_deck < r_hole + cfg.rim_width_m) {
          albedo = 0.78f + 0.2f * (fbm2(static_cast<float>(p_deck.x), static_cast<float>(p_deck.y),
                                        0.01f, 2, 0.7f, fp, tex ^ 0x1u) -
                                   0.5f);
        } else {
          albedo = 0.38f + 0.45f * (fbm2(static_cast<float>(p_deck.x), static_cast<float>(p_deck.y),
                                         0.02f, 4, 0.7f, fp, tex) -
                                    0.5f);
        }
      } else {
        // Inside the hole: the far side of its wall, or its bottom.
        double ta = 0.0, tb = 0.0;
        vertical_circle_span(0.0, 0.0, r_hole, o, d, ta, tb);
        const double t_bottom = (-depth - o.z) / d.z;
        if (tb < t_bottom) {
          t_best = tb;
          const Vec3 p = o + tb * d;
          n = normalized({-p.x, -p.y, 0.0});
          albedo = 0.35f + 0.3f * (fbm2(static_cast<float>(std::atan2(p.y, p.x) * r_hole),
                                        static_cast<float>(p.z), 0.01f, 2, 0.7f,
                                        static_cast<float>(tb * fp_scale), tex ^ 0x2u) -
                                   0.5f);
          light_scale = static_cast<float>(0.85 + 0.6 * p.z / depth);
        } else {
          t_best = t_bottom;
          const Vec3 p = o + t_bottom * d;
          albedo = 0.25f + 0.2f * (fbm2(static_cast<float>(p.x), static_cast<float>(p.y), 0.01f, 2,
                                        0.7f, static_cast<float>(t_bottom * fp_scale), tex ^ 0x3u) -
                                   0.5f);
          light_scale = 0.3f;
        }
      }
      if (cup_present) {
        double t = 0.0;
        Vec3 nc;
        if (intersect(cup, o, d, t_best, t, nc)) {
          t_best = t;
          n = nc;
          const Vec3 p = o + t * d;
          const float fpc = static_cast<float>(t * fp_scale);
          if (nc.z > 0.5) {
            // The lid: white plastic, a groove near its edge and a sip hole.
            const double lx = p.x - cup.cx;
            const double ly = p.y - cup.cy;
            const double rr = std::hypot(lx, ly) / cfg.cup_radius_m;
            light_scale = 1.0f;
            albedo = 0.9f + 0.08f * (fbm2(static_cast<float>(p.x), static_cast<float>(p.y), 0.01f,
                                          2, 0.7f, fpc, tex ^ 0x4u) -
                                     0.5f);
            if (rr > 0.82 && rr < 0.9) albedo = 0.7f;
            if (std::hypot(lx - 0.55 * cfg.cup_radius_m, ly) < 0.15 * cfg.cup_radius_m)
              albedo = 0.1f;
          } else {
            albedo = 0.86f;
            light_scale = p.z < 0.0 ? static_cast<float>(0.85 + 0.6 * p.z / depth) : 1.0f;
          }
        }
      }
      const double k = dot(n, light);
      const float shade = static_cast<float>(0.45 + 0.55 * (k > 0.0 ? k : 0.0)) * light_scale;
      out[static_cast<std::size_t>(v) * static_cast<std::size_t>(cfg.width_px) + static_cast<std::size_t>(u)] =
          235.0f * clamp01(albedo) * shade;
    }
  }
  return out;
}

// The frame: the shaded grey under this frame's gain and offset, plus the noise.
Image8 expose(const std::vector<float>& shaded, std::uint64_t seed, const CupHolderCameraConfig& cfg) {
  using namespace detail;
  Image8 img;
  img.resize(cfg.width_px, cfg.height_px);
  const float* gauss = gaussian_table();
  const std::uint64_t stream = mix64(seed ^ 0xc0ffee00c0ffee00ull);
  const auto gain = static_cast<float>(cfg.gain);
  const auto offset = static_cast<float>(cfg.offset_grey);
  for (int v = 0; v < cfg.height_px; ++v) {
    for (int u = 0; u < cfg.width_px; ++u) {
      const auto i = static_cast<std::uint32_t>(v * cfg.width_px + u);
      float grey = shaded[i] * gain + offset;
      if (cfg.noise_sigma > 0.0) grey += static_cast<float>(cfg.noise_sigma) * pixel_gaussian(gauss, stream, i);
      img.at(u, v) = to_grey(grey);
    }
  }
  return img;
}

// Everything but the frame's lighting and noise.
CupHolderCameraConfig scene_of(CupHolderCameraConfig c) {
  c.gain = 1.0;
  c.offset_grey = 0.0;
  c.noise_sigma = 0.0;
  return c;
}

}  // namespace

Image8 render_cup_holder(bool cup_present, std::uint64_t seed, const CupHolderCameraConfig& cfg) {
  cfg.validate();
  return expose(shade_cup_holder(cup_present, cfg), seed, cfg);
}

Image8 CupHolderRenderer::render(bool cup_present, std::uint64_t seed, const CupHolderCameraConfig& cfg) {
  cfg.validate();
  Cached& c = cached_[cup_present ? 1 : 0];
  if (c.shaded.empty() || c.scene != scene_of(cfg)) {
    c.shaded = shade_cup_holder(cup_present, cfg);
    c.scene = scene_of(cfg);
  }
  return expose(c.shaded, seed, cfg);
}

}  // namespace lineup::sim::render
