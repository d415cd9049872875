// The cup-holder camera: the image changes when a cup is put in, and only by noise otherwise.
#include <catch2/catch.hpp>

#include <cmath>
#include <cstdlib>
#include <algorithm>

#include "lineup/sim/render/cup_holder.hpp"

namespace lr = lineup::sim::render;

namespace {

double mean_abs_diff(const lr::Image8& a, const lr::Image8& b) {
  double s = 0.0;
  for (std::size_t i = 0; i < a.data.size(); ++i) s += std::abs(a.data[i] - b.data[i]);
  return s / static_cast<double>(a.data.size());
}

double centre_mean(const lr::Image8& a, int half) {
  double s = 0.0;
  int n = 0;
  for (int v = a.height / 2 - half; v < a.height / 2 + half; ++v) {
    for (int u = a.width / 2 - half; u < a.width / 2 + half; ++u) {
      s += a.at(u, v);
      ++n;
    }
  }
  return s / n;
}

}  // namespace

TEST_CASE("a cup in the holder changes the image; noise alone does not", "[cup]") {
  const lr::Image8 empty1 = lr::render_cup_holder(false, 1);
  const lr::Image8 empty2 = lr::render_cup_holder(false, 2);
  const lr::Image8 cup1 = lr::render_cup_holder(true, 3);
  const lr::Image8 cup2 = lr::render_cup_holder(true, 4);
  REQUIRE(empty1.width == 160);
  REQUIRE(empty1.height == 120);
  CHECK(mean_abs_diff(empty1, empty2) < 3.0);  // sigma 2: E|N(0, 2 sqrt 2)| = 2.26
  CHECK(mean_abs_diff(cup1, cup2) < 3.0);
  CHECK(mean_abs_diff(empty1, cup1) > 15.0);
  // Looking into the empty hole is dark; the cup's lid is light.
  CHECK(centre_mean(empty1, 10) < 60.0);
  CHECK(centre_mean(cup1, 10) > 150.0);
  // Same seed, same image.
  CHECK(lr::render_cup_holder(true, 3).data == cup1.data);
}

TEST_CASE("cup holder config validation names the field", "[cup]") {
  lr::CupHolderCameraConfig c;
  c.cup_radius_m = 0.06;  // wider than the hole
  CHECK_THROWS_WITH(lr::render_cup_holder(true, 1, c), Catch::Contains("cup_radius_m"));
  c = {};
  c.width_px = 2;
  CHECK_THROWS_WITH(lr::render_cup_holder(true, 1, c), Catch::Contains("width_px"));
}

TEST_CASE("cup holder lighting drifts and flickers, deterministically and within its amplitudes", "[cup]") {
  lr::CupLighting l;
  double g_min = 10, g_max = 0, o_max = 0;
  for (std::uint64_t f = 0; f < 500; ++f) {
    double g = 0, o = 0;
    lr::cup_lighting(l, 0.2 * static_cast<double>(f), f, 9, g, o);
    double g2 = 0, o2 = 0;
    lr::cup_lighting(l, 0.2 * static_cast<double>(f), f, 9, g2, o2);
    CHECK(g == g2);
    CHECK(o == o2);
    g_min = std::min(g_min, g);
    g_max = std::max(g_max, g);
    o_max = std::max(o_max, std::abs(o));
  }
  CHECK(g_min >= 1.0 - l.drift_amplitude - l.flicker_amplitude);
  CHECK(g_max <= 1.0 + l.drift_amplitude + l.flicker_amplitude);
  CHECK(g_max - g_min > l.drift_amplitude);  // 100 s covers two drift periods
  CHECK(o_max <= l.offset_amplitude_grey);
  // Frame to frame the gain changes (flicker), even at the same time.
  double a = 0, b = 0, o = 0;
  lr::cup_lighting(l, 3.0, 1, 9, a, o);
  lr::cup_lighting(l, 3.0, 2, 9, b, o);
  CHECK(a != b);
  l.flicker_amplitude = 0.7;
  CHECK_THROWS_WITH(lr::cup_lighting(l, 0, 0, 0, a, o), Catch::Contains("flicker_amplitude"));
}

TEST_CASE("a brighter frame of the same holder is brighter by the gain", "[cup]") {
  lr::CupHolderCameraConfig c;
  c.noise_sigma = 0.0;
  const lr::Image8 base = lr::render_cup_holder(false, 1, c);
  c.gain = 1.2;
  c.offset_grey = 3.0;
  const lr::Image8 bright = lr::render_cup_holder(false, 1, c);
  double sb = 0, sl = 0;
  for (std::size_t i = 0; i < base.data.size(); ++i) {
    sb += base.data[i];
    sl += bright.data[i];
  }
  const double n = static_cast<double>(base.data.size());
  CHECK(sl / n == Approx(1.2 * sb / n + 3.0).margin(1.0));
}

TEST_CASE("the cup-holder renderer's kept shading gives the same images, bit for bit", "[cup]") {
  // Frame after frame, as the simulator renders them: lighting and noise change every frame, the
  // cup comes and goes, and the geometry changes once (a cup standing elsewhere in the hole).
  lr::CupHolderRenderer renderer;
  lr::CupHolderCameraConfig c;
  int frames = 0;
  for (int k = 0; k < 12; ++k) {
    const bool cup = (k / 3) % 2 == 1;
    c.gain = 0.8 + 0.05 * k;
    c.offset_grey = -4.0 + k;
    c.noise_sigma = k == 5 ? 0.0 : 2.0;
    if (k == 8) c.cup_offset_x_m = 0.004;
    const auto seed = static_cast<std::uint64_t>(1000 + k);
    const lr::Image8 kept = renderer.render(cup, seed, c);
    const lr::Image8 fresh = lr::render_cup_holder(cup, seed, c);
    INFO("frame " << k << ", cup " << cup);
    REQUIRE(kept.width == fresh.width);
    CHECK(kept.data == fresh.data);
    ++frames;
  }
  CHECK(frames == 12);
  c.cup_radius_m = 1.0;  // bad config: refused as by the free function
  CHECK_THROWS_WITH(renderer.render(true, 1, c), Catch::Contains("cup_radius_m"));
}
