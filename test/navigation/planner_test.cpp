// Costmap and global planner on test maps and the floor plan: reachable, unreachable, narrow
// doors, goals in a wall, in the inflated zone and outside the map.
#include <catch2/catch.hpp>
#include <lineup/nav/planner.hpp>

#include <cmath>

#include "test_maps.hpp"

using namespace lineup::nav;
using lineup::nav::test::two_rooms;

namespace {

// Every path point keeps the robot's radius from every blocked cell.
void require_clear(const Costmap& cm, const std::vector<Vec2>& path) {
  for (const auto& p : path) {
    INFO("path point (" << p.x_m << ", " << p.y_m << ")");
    REQUIRE(cm.static_clearance_m(p) > cm.config().robot_radius_m - 1e-9);
  }
}

double max_gap(const std::vector<Vec2>& path) {
  double g = 0.0;
  for (std::size_t i = 1; i < path.size(); ++i) g = std::max(g, lineup::geom::norm(path[i] - path[i - 1]));
  return g;
}

}  // namespace

TEST_CASE("distance transform is exact Euclidean") {
  std::vector<bool> seed(10 * 8, false);
  seed[3 * 10 + 2] = true;  // (col 2, row 3)
  const auto d = distance_transform(seed, 10, 8);
  for (int r = 0; r < 8; ++r) {
    for (int c = 0; c < 10; ++c) CHECK(d[r * 10 + c] == Approx(std::hypot(c - 2, r - 3)).margin(1e-5));
  }
}

TEST_CASE("costmap: lethal within the robot's radius, a falling gradient beyond, free far away") {
  auto m = lineup::nav::test::empty_room(4.0, 4.0);
  Costmap cm(m, {});
  CHECK(cm.cost_at({0.2, 2.0}) == kLethal);           // 0.15 m from the wall's edge
  const auto near = cm.cost_at({0.40, 2.0});          // ~0.35 m: just beyond the radius
  const auto mid = cm.cost_at({0.60, 2.0});
  CHECK(near > mid);
  CHECK(mid > 0);
  CHECK(cm.cost_at({2.0, 2.0}) == 0);
  CHECK(cm.cost_at({-1.0, 2.0}) == kLethal);  // outside the map
  // A sensed point makes its surroundings lethal; pruning by age forgets it.
  cm.add_points({{2.0, 2.0}}, 10.0);
  cm.update();
  CHECK(cm.cost_at({2.2, 2.0}) == kLethal);
  CHECK(cm.clearance_m({2.5, 2.0}) == Approx(0.5).margin(1e-9));
  cm.prune({2.0, 2.0}, 10.0 + cm.config().obstacle_persist_s + 0.1);
  cm.update();
  CHECK(cm.point_count() == 0);
  CHECK(cm.cost_at({2.2, 2.0}) == 0);
}

TEST_CASE("costmap: personal space costs are soft and larger in front of a person") {
  auto m = lineup::nav::test::empty_room(6.0, 6.0);
  Costmap cm(m, {});
  cm.set_people({PersonObs{{3.0, 3.0, 0.0}}});  // facing +x
  cm.update();
  CHECK(cm.cost_at({3.6, 3.0}) == cm.config().personal_space_cost);  // 0.6 m in front: inside (0.65)
  CHECK(cm.cost_at({2.4, 3.0}) == 0);                                // 0.6 m behind: outside (0.40)
  CHECK(cm.cost_at({3.0, 3.5}) == 0);                                // 0.5 m to the side: outside (0.45)
  CHECK(cm.cost_at({3.0, 3.4}) == cm.config().personal_space_cost);
  PersonalSpaceModel ps;
  CHECK(ps.radius_m(0.0) == Approx(0.65));
  CHECK(ps.radius_m(M_PI / 2) == Approx(0.45));
  CHECK(ps.radius_m(-M_PI / 2) == Approx(0.45));
  CHECK(ps.radius_m(M_PI) == Approx(0.40));
  CHECK(ps.radius_m(M_PI / 8) < 0.65);
  CHECK(ps.radius_m(M_PI / 8) > 0.55);
}

TEST_CASE("planner: through a door wide enough for the robot") {
  const auto m = two_rooms(1.0);
  Costmap cm(m, {});
  const auto r = plan_path(cm, {1.0, 1.0}, {7.0, 3.0});
  REQUIRE(r.plan);
  CHECK(r.error == PlanError::kNone);
  require_clear(cm, r.plan->path_W);
  CHECK(max_gap(r.plan->path_W) <= 0.10 + 1e-9);
  CHECK(r.plan->path_W.front().x_m == Approx(1.0));
  CHECK(r.plan->path_W.back().x_m == Approx(7.0));
  CHECK(r.plan->path_W.back().y_m == Approx(3.0));
  // Through the door: some point lies in the wall's x span near y = 2.
  bool through_door = false;
  for (const auto& p : r.plan->path_W) through_door |= p.x_m > 4.0 && p.x_m < 4.2 && std::abs(p.y_m - 2.0) < 0.3;
  CHECK(through_door);
  // Smoothing: the path is not much longer than the straight-line distance via the door.
  const double via_door = std::hypot(3.0, 1.0) + std::hypot(3.0, 1.0);
  CHECK(r.plan->length_m < via_door * 1.15);
}

TEST_CASE("planner: a narrow door (0.7 m for a 0.62 m robot) is still passable, 0.55 m is not") {
  {
    const auto m = two_rooms(0.7);
    Costmap cm(m, {});
    const auto r = plan_path(cm, {1.0, 2.0}, {7.0, 2.0});
    REQUIRE(r.plan);
    require_clear(cm, r.plan->path_W);
  }
  {
    const auto m = two_rooms(0.55);
    Costmap cm(m, {});
    const auto r = plan_path(cm, {1.0, 2.0}, {7.0, 2.0});
    CHECK_FALSE(r.plan);
    CHECK(r.error == PlanError::kUnreachable);
    CHECK_THAT(r.reason, Catch::Contains("unreachable"));
  }
}

TEST_CASE("planner: bad goals are refused with a reason") {
  const auto m = two_rooms(1.0);
  Costmap cm(m, {});
  auto r = plan_path(cm, {1.0, 1.0}, {20.0, 1.0});
  CHECK(r.error == PlanError::kOutsideMap);
  CHECK_THAT(r.reason, Catch::Contains("outside the map") && Catch::Contains("(20.00, 1.00)"));
  r = plan_path(cm, {1.0, 1.0}, {4.1, 0.5});
  CHECK(r.error == PlanError::kInWall);
  CHECK_THAT(r.reason, Catch::Contains("wall"));
  r = plan_path(cm, {1.0, 1.0}, {3.85, 0.5});  // 0.15 m from the wall
  CHECK(r.error == PlanError::kInInflatedZone);
  CHECK_THAT(r.reason, Catch::Contains("inflated"));
  // Unknown space counts as a wall.
  auto u = two_rooms(1.0);
  lineup::nav::test::fill(u, 6.0, 1.0, 7.0, 2.0, lineup::map::kUnknown);
  Costmap cu(u, {});
  CHECK(plan_path(cu, {1.0, 1.0}, {6.5, 1.5}).error == PlanError::kInWall);
  // An enclosed pocket: free, but no way in.
  auto e = lineup::nav::test::empty_room(6.0, 6.0);
  lineup::nav::test::fill(e, 3.0, 3.0, 5.5, 3.1);
  lineup::nav::test::fill(e, 3.0, 5.0, 5.5, 5.1);
  lineup::nav::test::fill(e, 3.0, 3.0, 3.1, 5.1);
  lineup::nav::test::fill(e, 5.4, 3.0, 5.5, 5.1);
  Costmap ce(e, {});
  r = plan_path(ce, {1.0, 1.0}, {4.25, 4.05});
  CHECK(r.error == PlanError::kUnreachable);
}

TEST_CASE("planner: a robot starting inside the inflated zone can still leave it") {
  const auto m = lineup::nav::test::empty_room(4.0, 4.0);
  Costmap cm(m, {});
  REQUIRE(cm.cost_at({0.25, 2.0}) == kLethal);
  const auto r = plan_path(cm, {0.25, 2.0}, {3.0, 2.0});
  REQUIRE(r.plan);
}

TEST_CASE("planner: sensed obstacles are planned around") {
  const auto m = lineup::nav::test::empty_room(6.0, 4.0);
  Costmap cm(m, {});
  std::vector<Vec2> wall;  // a sensed barrier across the middle, gap at the top
  for (double y = 0.0; y < 2.6; y += 0.05) wall.push_back({3.0, y});
  cm.add_points(wall, 0.0);
  cm.update();
  const auto r = plan_path(cm, {1.0, 1.0}, {5.0, 1.0});
  REQUIRE(r.plan);
  for (const auto& p : r.plan->path_W) CHECK(cm.clearance_m(p) > cm.config().robot_radius_m);
  double top = 0.0;
  for (const auto& p : r.plan->path_W) top = std::max(top, p.y_m);
  CHECK(top > 2.6 + 0.31);
}

TEST_CASE("planner: on the floor plan, lab to foyer to the line") {
  const auto m = lineup::map::load_map(LINEUP_TEST_MAP_DIR "/xavier_floor.yaml");
  const auto places = lineup::map::load_places(LINEUP_TEST_MAP_DIR "/xavier_floor.places.yaml");
  Costmap cm(m, {});
  for (const char* to : {"lab_door", "foyer_entrance", "line_approach", "point_of_service"}) {
    const auto a = places.pose("lab_home");
    const auto b = places.pose(to);
    const auto r = plan_path(cm, {a.x_m, a.y_m}, {b.x_m, b.y_m});
    INFO("lab_home -> " << to << ": " << r.reason);
    REQUIRE(r.plan);
    require_clear(cm, r.plan->path_W);
    CHECK(r.plan->length_m >= std::hypot(b.x_m - a.x_m, b.y_m - a.y_m) - 1e-9);
    CHECK(r.plan->length_m <= std::hypot(b.x_m - a.x_m, b.y_m - a.y_m) * 1.25 + 0.5);
  }
}
