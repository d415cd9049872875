// PeopleAttention: when the navigator asks for stereo pairs while it drives.
#include <catch2/catch.hpp>
#include <cmath>
#include <limits>
#include <numbers>
#include <stdexcept>

#include <lineup/nav/attention.hpp>

#include "test_maps.hpp"

using lineup::geom::Vec2;
using lineup::nav::AttentionConfig;
using lineup::nav::PeopleAttention;
using lineup::nav::test::empty_room;

namespace {
constexpr double kPi = std::numbers::pi;
}

TEST_CASE("attention: a return at the map's range is explained, one well short of it is not") {
  const auto m = empty_room(8.0, 4.0);  // walls at x = 0..0.05 and 7.95..8
  PeopleAttention a({});
  const Vec2 o{4.0, 2.0};
  // Facing +x: the wall's face is 3.95 m away.
  CHECK_FALSE(a.on_return(m, o, 0.0, 0.0, 3.93, 10.0));
  CHECK_FALSE(a.on_return(m, o, 0.0, 0.0, 3.75, 10.0));  // within unexplained_m (0.3) of it
  CHECK_FALSE(a.wanted(10.0));
  CHECK(a.on_return(m, o, 0.0, 0.0, 2.0, 10.0));  // something 2 m short of the wall
  CHECK(a.unexplained() == 1);
  CHECK(a.wanted(10.0));
  CHECK(a.wanted(13.9));  // hold_s 4
  CHECK_FALSE(a.wanted(14.1));
}

TEST_CASE("attention: a wide beam is explained by the nearest wall inside its cone") {
  const auto m = empty_room(8.0, 4.0);  // the wall along y = 4 has its face at y = 3.95
  // 2.45 m below that wall, a sonar beam 60 deg wide with its axis at 60 deg: the cone spans
  // 30..90 deg, and its nearest echo comes from straight up, 2.45 m away. Along the axis alone
  // the wall is 2.45 / sin(60 deg) = 2.83 m away.
  const Vec2 o{4.0, 1.5};
  const double axis = 60.0 * kPi / 180.0, width = 60.0 * kPi / 180.0;
  AttentionConfig exact;  // the pose taken as exact: the beam's own width alone
  exact.lateral_m = 0.0;
  PeopleAttention a(exact);
  CHECK_FALSE(a.on_return(m, o, axis, width, 2.45, 1.0));
  CHECK_FALSE(a.wanted(1.0));
  // The same echo taken as a thin ray along the axis: the map does not explain it.
  CHECK(a.on_return(m, o, axis, 0.0, 2.45, 1.0));
  CHECK(a.wanted(1.0));
}

TEST_CASE("attention: a thin ray that grazes a corner is explained within the pose's error") {
  // A block at x 2..3, y 2..4 in an 8 x 6 room: from (0.5, 1.95) a ray along +x passes 5 cm below
  // its corner (2, 2); the sensor, from a pose a few centimetres off, hit its face 1.5 m away.
  auto m = empty_room(8.0, 6.0);
  lineup::nav::test::fill(m, 2.0, 2.0, 3.0, 4.0);
  const Vec2 o{0.5, 1.95};
  AttentionConfig exact;
  exact.lateral_m = 0.0;
  PeopleAttention thin(exact);
  CHECK(thin.on_return(m, o, 0.0, 0.0, 1.5, 1.0));  // along the ray itself the wall is 7.45 m away
  PeopleAttention a({});                            // lateral_m 0.15: the corner counts
  CHECK_FALSE(a.on_return(m, o, 0.0, 0.0, 1.5, 1.0));
  CHECK(a.on_return(m, o, 0.0, 0.0, 1.0, 1.0));  // half a metre short of the corner still counts
}

TEST_CASE(
    "attention: a goal's first seconds and people seen ask for pairs; far and bad returns do not") {
  const auto m = empty_room(12.0, 4.0);
  AttentionConfig c;
  c.start_s = 2.0;
  c.hold_s = 3.0;
  PeopleAttention a(c);
  CHECK_FALSE(a.wanted(0.0));
  a.on_goal(5.0);
  CHECK(a.wanted(6.9));
  CHECK_FALSE(a.wanted(7.1));
  a.on_people_seen(20.0);
  CHECK(a.wanted(22.9));
  CHECK_FALSE(a.wanted(23.1));
  const Vec2 o{6.0, 2.0};
  // Beyond range_m (4): nothing counts, even well short of the wall 5.95 m away.
  CHECK_FALSE(a.on_return(m, o, 0.0, 0.0, 4.5, 30.0));
  CHECK_FALSE(a.on_return(m, o, 0.0, 0.0, std::numeric_limits<double>::quiet_NaN(), 30.0));
  CHECK_FALSE(a.on_return(m, o, 0.0, 0.0, -1.0, 30.0));
  CHECK_FALSE(a.on_return(m, {std::numeric_limits<double>::infinity(), 2.0}, 0.0, 0.0, 1.0, 30.0));
  CHECK_FALSE(a.wanted(30.0));
  CHECK(a.on_return(m, o, 0.0, 0.0, 3.0, 30.0));
  CHECK(a.wanted(30.0));
  // A beam of no finite width is taken as a ray (a malformed sonar sample): 3.45 m from the wall.
  const Vec2 near_wall{8.5, 2.0};
  CHECK_FALSE(a.on_return(m, near_wall, 0.0, std::numeric_limits<double>::quiet_NaN(), 3.44, 40.0));
  CHECK(a.on_return(m, near_wall, 0.0, std::numeric_limits<double>::quiet_NaN(), 2.0, 40.0));
}

TEST_CASE("attention: bad configuration is refused naming the field") {
  AttentionConfig c;
  c.range_m = 0.0;
  CHECK_THROWS_WITH(PeopleAttention(c), Catch::Contains("range_m"));
  c = {};
  c.cone_rays = 4;
  CHECK_THROWS_WITH(PeopleAttention(c), Catch::Contains("cone_rays"));
  c = {};
  c.hold_s = -1.0;
  CHECK_THROWS_AS(PeopleAttention(c), std::invalid_argument);
}
