// The cup-holder camera: the image changes when a cup is put in, and only by noise otherwise.
#include <catch2/catch.hpp>

#include <cmath>
#include <cstdlib>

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
