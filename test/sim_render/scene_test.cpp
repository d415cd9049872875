// The wall grid of the static scene: 2-D ray casting against occupied cells.
#include <catch2/catch.hpp>

#include <cmath>
#include <random>
#include <stdexcept>

#include "lineup/sim/render/scene.hpp"
#include "scenes.hpp"

namespace lr = lineup::sim::render;
using lineup::sim::OccupancyMap;

namespace {

// Reference: march in tiny steps.
double brute_force(const OccupancyMap& m, double x, double y, double dx, double dy, double max_s) {
  const double step = 1e-4;
  for (double s = 0.0; s <= max_s; s += step) {
    const double px = x + s * dx;
    const double py = y + s * dy;
    const int c = static_cast<int>(std::floor((px - m.origin.x_m) / m.resolution_m));
    const int r = static_cast<int>(std::floor((py - m.origin.y_m) / m.resolution_m));
    if (m.inside(c, r) && m.at(c, r) >= 50) return s;
  }
  return -1.0;
}

}  // namespace

TEST_CASE("walls of a room are met at their faces", "[scene]") {
  const OccupancyMap map =
      lr::test::room_map(10.0, 8.0);  // inner faces at x = 0.1, 9.9; y = 0.1, 7.9
  const lr::StaticScene scene(map);
  REQUIRE(scene.has_map());
  lr::WallHit h = scene.cast_walls(2.0, 4.0, 1.0, 0.0, 100.0);
  REQUIRE(h.hit);
  CHECK(h.distance_m == Approx(7.9).margin(1e-9));
  CHECK(h.x_face);
  h = scene.cast_walls(2.0, 4.0, 0.0, -2.0, 100.0);  // direction not unit: s in its units
  REQUIRE(h.hit);
  CHECK(h.distance_m == Approx(3.9 / 2.0).margin(1e-9));
  CHECK_FALSE(h.x_face);
  // Out of reach.
  CHECK_FALSE(scene.cast_walls(2.0, 4.0, 1.0, 0.0, 5.0).hit);
  CHECK(scene.is_wall(0.05, 4.0));
  CHECK_FALSE(scene.is_wall(5.0, 4.0));
}

TEST_CASE("empty-space skipping agrees with a fine march", "[scene]") {
  OccupancyMap map = lr::test::room_map(12.0, 9.0, -1.0, -2.0);
  lr::test::fill(map, 3.0, 1.0, 3.4, 4.0);
  lr::test::fill(map, 6.0, -1.0, 6.1, 0.5);
  lr::test::fill(map, 1.0, 3.0, 2.0, 3.05);
  const lr::StaticScene scene(map);
  std::mt19937 rng(42);
  std::uniform_real_distribution<double> ux(0.0, 10.0), uy(-1.5, 6.5), ua(-M_PI, M_PI);
  int checked = 0;
  for (int i = 0; i < 300; ++i) {
    const double x = ux(rng), y = uy(rng), a = ua(rng);
    if (scene.is_wall(x, y)) continue;
    const double dx = std::cos(a), dy = std::sin(a);
    const double ref = brute_force(map, x, y, dx, dy, 20.0);
    const lr::WallHit h = scene.cast_walls(x, y, dx, dy, 20.0);
    REQUIRE(h.hit == (ref >= 0.0));
    if (h.hit) CHECK(h.distance_m == Approx(ref).margin(2e-4));
    ++checked;
  }
  CHECK(checked > 200);
}

TEST_CASE("outside the grid is solid by default; cells under a box are not walls", "[scene]") {
  OccupancyMap map = lr::test::room_map(4.0, 4.0);
  lr::test::fill(map, 2.0, 1.0, 3.0, 1.5);  // the counter drawn into the map
  lr::Box counter;
  counter.pose = {2.5, 1.25, 0.0};
  counter.length_m = 1.0;
  counter.depth_m = 0.5;
  lr::SceneStyle open;
  open.outside_is_wall = false;
  const lr::StaticScene scene(map, {counter}, open);
  CHECK_FALSE(scene.is_wall(2.5, 1.25));
  CHECK_FALSE(scene.is_wall(-1.0, 2.0));
  // With an open outside, a ray from outside enters the grid and meets the border wall.
  lr::WallHit h = scene.cast_walls(-3.0, 2.0, 1.0, 0.0, 100.0);
  REQUIRE(h.hit);
  CHECK(h.distance_m == Approx(3.0).margin(1e-9));

  // A map without border walls: by default the ray stops where it leaves the grid.
  const OccupancyMap bare = lr::test::room_map(4.0, 3.0, 0.0, 0.0, 0);
  const lr::StaticScene solid(bare);
  CHECK(solid.is_wall(-1.0, 2.0));
  h = solid.cast_walls(1.0, 1.0, 1.0, 0.0, 100.0);
  REQUIRE(h.hit);
  CHECK(h.distance_m == Approx(3.0).margin(1e-9));
  CHECK(h.x_face);
  h = solid.cast_walls(1.0, 1.0, 0.0, 0.5, 100.0);
  REQUIRE(h.hit);
  CHECK(h.distance_m == Approx(4.0).margin(1e-9));
  CHECK_FALSE(h.x_face);
  CHECK_FALSE(solid.cast_walls(1.0, 1.0, 1.0, 0.0, 2.0).hit);   // out of reach
  CHECK_FALSE(solid.cast_walls(-1.0, 1.0, 1.0, 0.0, 9.0).hit);  // from inside the solid
  const lr::StaticScene hollow(bare, {}, open);
  CHECK_FALSE(hollow.cast_walls(1.0, 1.0, 1.0, 0.0, 100.0).hit);
}

TEST_CASE("bad maps and styles are refused with the reason", "[scene]") {
  OccupancyMap map = lr::test::room_map(2.0, 2.0);
  map.occupancy.pop_back();
  CHECK_THROWS_WITH(lr::StaticScene(map), Catch::Contains("test_room") && Catch::Contains("cells"));
  map = lr::test::room_map(2.0, 2.0);
  map.resolution_m = 0.0;
  CHECK_THROWS_WITH(lr::StaticScene(map), Catch::Contains("resolution_m"));
  lr::SceneStyle style;
  style.wall_height_m = -1.0;
  CHECK_THROWS_WITH(lr::StaticScene({}, style), Catch::Contains("wall_height_m"));
}
