// The stereo renderer against analytic geometry, determinism and the image noise model.
#include <catch2/catch.hpp>

#include <cmath>
#include <limits>
#include <vector>

#include "lineup/sim/render/body_model.hpp"
#include "lineup/sim/render/stereo_renderer.hpp"
#include "scenes.hpp"

namespace lr = lineup::sim::render;
using lineup::sim::OccupancyMap;
using lineup::sim::Person;
using lineup::sim::Pose2;

namespace {

constexpr double kPi = 3.14159265358979323846;

// Open floor with one wall whose face is the plane x = 4 m (cells from x = 4 to 4.5).
struct WallScene {
  OccupancyMap map = [] {
    OccupancyMap m = lr::test::room_map(20.0, 20.0, -5.0, -10.0, 0);
    lr::test::fill(m, 4.0, -10.0, 4.5, 10.0);
    return m;
  }();
  lr::StaticScene scene{map};
};

lr::StereoCameraConfig no_noise() {
  lr::StereoCameraConfig c;
  c.noise_sigma = 0.0;
  return c;
}

struct Extent {
  int count = 0;
  int u_min = std::numeric_limits<int>::max();
  int u_max = -1;
  int v_min = std::numeric_limits<int>::max();
  double u_sum = 0.0;
  double u_mid() const { return 0.5 * (u_min + u_max); }
  double u_mean() const { return u_sum / count; }
};

// Pixels of person `id` (optionally one body part, optionally one row).
Extent person_extent(const lr::LabelImage& labels, std::uint32_t id, lr::BodyPart part,
                     int row = -1) {
  Extent e;
  for (int v = 0; v < labels.height; ++v) {
    if (row >= 0 && v != row) continue;
    for (int u = 0; u < labels.width; ++u) {
      const lr::Label l = labels.at(u, v);
      if (lr::label_kind(l) != lr::SurfaceKind::kPerson || lr::label_index(l) != id) continue;
      if (part != lr::BodyPart::kNone && lr::label_part(l) != part) continue;
      ++e.count;
      e.u_min = std::min(e.u_min, u);
      e.u_max = std::max(e.u_max, u);
      e.v_min = std::min(e.v_min, v);
      e.u_sum += u;
    }
  }
  return e;
}

}  // namespace

TEST_CASE("a wall at a known distance has that depth", "[renderer]") {
  WallScene w;
  lr::StereoRenderer renderer(no_noise());
  const lr::StereoFrame f = renderer.render(w.scene, {}, Pose2{}, {}, 1);
  REQUIRE(f.depth.width == 640);
  REQUIRE(f.depth.height == 480);
  // The wall is perpendicular to the optical axis: depth 4 m wherever it is seen.
  CHECK(f.depth.at(320, 240) == Approx(4.0).margin(1e-4));
  CHECK(f.depth.at(319, 239) == Approx(4.0).margin(1e-4));
  CHECK(f.depth.at(10, 100) == Approx(4.0).margin(1e-4));
  CHECK(lr::label_kind(f.labels.at(320, 240)) == lr::SurfaceKind::kWall);
  // The bottom row sees the floor: depth = camera height * f / (v - cy).
  CHECK(lr::label_kind(f.labels.at(320, 479)) == lr::SurfaceKind::kFloor);
  CHECK(f.depth.at(320, 479) == Approx(1.2 * 500.0 / 239.5).epsilon(1e-6));
  // Panned by 30 degrees, the left camera (6 cm left of the pan axis) moves back by
  // 0.06 sin(30 deg) and its optical axis meets the wall at (4 + that) / cos(30 deg). Between the
  // four central pixels the depth is that of the axis.
  const lr::StereoFrame g = renderer.render(w.scene, {}, Pose2{}, {kPi / 6.0, 0.0}, 1);
  const double centre = 0.25 * (g.depth.at(319, 239) + g.depth.at(320, 239) + g.depth.at(319, 240) +
                                g.depth.at(320, 240));
  CHECK(centre == Approx((4.0 + 0.06 * std::sin(kPi / 6.0)) / std::cos(kPi / 6.0)).epsilon(1e-4));
}

TEST_CASE("the ceiling closes the room; without it the far field is background", "[renderer]") {
  WallScene w;
  lr::SceneStyle style;
  style.ceiling = false;
  style.wall_height_m = 1.5;
  const lr::StaticScene open(w.map, {}, style);
  lr::StereoRenderer renderer(no_noise());
  // Row 0 looks up by atan(239.5 / 500): at the 4 m wall that is 1.2 + 1.92 m, above the wall.
  const lr::StereoFrame f = renderer.render(open, {}, Pose2{}, {}, 1);
  CHECK(lr::label_kind(f.labels.at(320, 0)) == lr::SurfaceKind::kNone);
  CHECK(std::isinf(f.depth.at(320, 0)));
  CHECK(lr::label_kind(f.labels.at(320, 220)) == lr::SurfaceKind::kWall);
  const lr::StereoFrame g = renderer.render(w.scene, {}, Pose2{}, {}, 1);
  CHECK(lr::label_kind(g.labels.at(320, 0)) == lr::SurfaceKind::kCeiling);
  // The ceiling at 2.5 m: depth = 1.3 m * f / (cy - v).
  CHECK(g.depth.at(320, 0) == Approx(1.3 * 500.0 / 239.5).epsilon(1e-6));
  CHECK(lr::label_kind(g.labels.at(320, 200)) == lr::SurfaceKind::kWall);
}

TEST_CASE("a person appears at the expected column, the head at the expected row", "[renderer]") {
  const lr::StaticScene scene;  // floor and ceiling only
  lr::StereoRenderer renderer(no_noise());
  const double f_px = 500.0;
  const double cx = 319.5, cy = 239.5;
  // Facing the robot, 3 m ahead and 0.5 m to its left.
  const std::vector<Person> people{lr::test::person(7, 3.0, 0.5, kPi)};
  const lr::StereoFrame f = renderer.render(scene, people, Pose2{}, {}, 1);
  // Left camera at y = +0.06: the person's axis is 0.44 m left of it. At a row through the torso,
  // the silhouette is symmetric about the axis.
  const int row = 260;
  const Extent torso = person_extent(f.labels, 7, lr::BodyPart::kNone, row);
  REQUIRE(torso.count > 20);
  CHECK(torso.u_mid() == Approx(cx - f_px * 0.44 / 3.0).margin(1.5));

  // Head: the highest head pixel row is where the upper tangent plane through the camera's x axis
  // touches the sphere.
  const lr::BodyLayout l = lr::body_layout(people[0].body);
  const double r = people[0].body.head_radius_m;
  const double c_y = -(l.head_center_z_m - 1.2);  // optical y is down
  const double c_z = 3.0 - l.head_center_x_m;     // the head is ahead of the chest, towards us
  // (c_y - s c_z)^2 = r^2 (1 + s^2)
  const double qa = c_z * c_z - r * r, qb = -2.0 * c_y * c_z, qc = c_y * c_y - r * r;
  const double s_top = (-qb - std::sqrt(qb * qb - 4.0 * qa * qc)) / (2.0 * qa);
  const double v_top = cy + f_px * s_top;
  const Extent head = person_extent(f.labels, 7, lr::BodyPart::kHead);
  REQUIRE(head.count > 50);
  CHECK(head.v_min == static_cast<int>(std::ceil(v_top)));
  // The depth on the chest centre is the distance of the chest front: 3 m - half the chest depth.
  const int u_axis = static_cast<int>(std::lround(cx - f_px * 0.44 / 3.0));
  const double v_chest = cy - f_px * ((l.shoulder_z_m - 0.2) - 1.2) / (3.0 - 0.12);
  const float z = f.depth.at(u_axis, static_cast<int>(std::lround(v_chest)));
  CHECK(z == Approx(3.0 - 0.5 * people[0].body.chest_depth_m).margin(0.01));
}

TEST_CASE("the head sits ahead of the chest: facing left or right shows it", "[renderer]") {
  const lr::StaticScene scene;
  lr::StereoRenderer renderer(no_noise());
  for (double facing : {kPi / 2.0, -kPi / 2.0}) {
    CAPTURE(facing);
    // 3 m ahead on the left camera's axis, seen from the side.
    const std::vector<Person> people{lr::test::person(3, 3.0, 0.06, facing)};
    const lr::StereoFrame f = renderer.render(scene, people, Pose2{}, {}, 1);
    const Extent head = person_extent(f.labels, 3, lr::BodyPart::kHead);
    const Extent torso = person_extent(f.labels, 3, lr::BodyPart::kTorso, 250);
    REQUIRE(head.count > 50);
    REQUIRE(torso.count > 20);
    // Facing +y (the robot's left) puts the head 3 cm to the left: 5 px at 3 m.
    const double expected = -std::copysign(500.0 * 0.03 / 3.0, facing);
    CHECK(head.u_mean() - torso.u_mid() == Approx(expected).margin(1.0));
  }
}

TEST_CASE("hats, people behind the robot and occlusion", "[renderer]") {
  const lr::StaticScene scene;
  lr::StereoRenderer renderer(no_noise());
  std::vector<Person> people{lr::test::person(1, 2.0, 0.0, kPi), lr::test::person(2, 4.0, 0.0, kPi),
                             lr::test::person(3, -2.0, 0.0, 0.0)};
  people[0].body.hat = true;
  people[0].body.hat_height_m = 0.08;
  people[0].body.hat_radius_m = 0.16;
  const lr::StereoFrame f = renderer.render(scene, people, Pose2{}, {}, 1);
  CHECK(person_extent(f.labels, 1, lr::BodyPart::kHat).count > 100);
  // Person 2 stands right behind person 1, which is nearer and as big, so it hides almost all of
  // person 2 (a little may show between person 1's legs).
  const std::vector<Person> alone{people[1]};
  const int seen_alone =
      person_extent(renderer.render(scene, alone, Pose2{}, {}, 1).labels, 2, lr::BodyPart::kNone)
          .count;
  CHECK(person_extent(f.labels, 2, lr::BodyPart::kNone).count < seen_alone / 10);
  CHECK(person_extent(f.labels, 3, lr::BodyPart::kNone).count == 0);  // behind the camera
  // A person with an impossible body is refused with its id.
  people[2].body.head_radius_m = -1.0;
  CHECK_THROWS_WITH(renderer.render(scene, people, Pose2{}, {}, 1),
                    Catch::Contains("person 3") && Catch::Contains("head_radius_m"));
}

TEST_CASE("same inputs give identical images; threads do not change them", "[renderer]") {
  OccupancyMap map = lr::test::room_map(8.0, 8.0, -2.0, -4.0);
  const lr::StaticScene scene(map);
  const std::vector<Person> people{lr::test::person(1, 2.0, 0.3, 3.0, 11),
                                   lr::test::person(2, 3.0, -0.6, 1.0, 12)};
  lr::StereoRenderer a{lr::StereoCameraConfig{}};
  lr::StereoCameraConfig two;
  two.threads = 2;
  lr::StereoRenderer b{two};
  const lr::StereoFrame f1 = a.render(scene, people, Pose2{0.1, 0.0, 0.05}, {0.1, 0.05}, 99);
  const lr::StereoFrame f2 = a.render(scene, people, Pose2{0.1, 0.0, 0.05}, {0.1, 0.05}, 99);
  const lr::StereoFrame f3 = b.render(scene, people, Pose2{0.1, 0.0, 0.05}, {0.1, 0.05}, 99);
  CHECK(f1.left.data == f2.left.data);
  CHECK(f1.right.data == f2.right.data);
  CHECK(f1.left.data == f3.left.data);
  CHECK(f1.right.data == f3.right.data);
  CHECK(f1.labels.data == f3.labels.data);
  // Another frame seed: other noise, same geometry.
  const lr::StereoFrame f4 = a.render(scene, people, Pose2{0.1, 0.0, 0.05}, {0.1, 0.05}, 100);
  CHECK(f1.left.data != f4.left.data);
  CHECK(f1.depth.data == f4.depth.data);
  // Rendering into an existing frame reuses it and gives the same result.
  lr::StereoFrame reuse = f4;
  a.render(scene, people, Pose2{0.1, 0.0, 0.05}, {0.1, 0.05}, 99, reuse);
  CHECK(reuse.left.data == f1.left.data);
}

// A caching renderer beside fresh ones: render() checks that every frame of the first equals a
// fresh render bit for bit, and returns how many pixels the caching one traced.
struct CacheCheck {
  const lr::StaticScene& scene;
  lr::StereoCameraConfig cfg = lr::StereoCameraConfig{}.scaled(0.5);
  lr::StereoRenderer cached{cfg};
  Pose2 robot{0.1, 0.0, 0.05};
  int frame = 0;
  std::size_t all_px() const { return 2 * static_cast<std::size_t>(cfg.width_px) * cfg.height_px; }
  std::size_t render(const std::vector<Person>& people, const lineup::sim::render::HeadState& head) {
    INFO("frame " << frame);
    lr::StereoCameraConfig uncached = cfg;
    uncached.background_cache = false;
    const lr::StereoFrame a = cached.render(scene, people, robot, head, 50 + frame);
    const lr::StereoFrame b = lr::StereoRenderer(uncached).render(scene, people, robot, head, 50 + frame);
    CHECK(a.left.data == b.left.data);
    CHECK(a.right.data == b.right.data);
    CHECK(a.depth.data == b.depth.data);
    CHECK(a.labels.data == b.labels.data);
    CHECK(b.traced_px == all_px());
    ++frame;
    return a.traced_px;
  }
};

TEST_CASE("the background cache gives the same images as rendering from scratch", "[renderer][cache]") {
  // The cameras stand still while people walk, leave the view and come back; then the head
  // pans. Every frame of the caching renderer must equal a fresh renderer's, bit for bit.
  OccupancyMap map = lr::test::room_map(8.0, 8.0, -2.0, -4.0);
  lr::test::fill(map, 5.0, -1.0, 5.3, 1.0);
  const lr::StaticScene scene(map, {lr::Box{{3.5, -1.2, 0.3}, 1.0, 0.5, 1.0, 7}});
  CacheCheck cc{scene};
  lineup::sim::render::HeadState head{0.1, 0.05};
  auto check = [&](const std::vector<Person>& people) { cc.render(people, head); };
  for (double x = 1.5; x <= 4.0; x += 0.5) check({lr::test::person(1, x, 0.4 - 0.2 * x, 1.0 + x, 11)});
  check({});  // everyone gone: what people covered must come back as background
  check({lr::test::person(2, 2.5, -0.3, 0.0, 12), lr::test::person(3, 3.2, 0.6, 2.0, 13)});
  head.pan_rad = 0.3;  // the cameras move: the cache starts over
  check({lr::test::person(2, 2.5, -0.3, 0.0, 12)});
  check({lr::test::person(2, 2.6, -0.2, 0.0, 12)});
}

TEST_CASE("people who stand still are not traced again, and the images stay exact", "[renderer][cache]") {
  // A line of people standing still in front of cameras that stand still: after the first frame
  // only the pixels of someone who moves (or of what they uncover) are traced. Each frame is
  // compared with a fresh renderer's, bit for bit.
  OccupancyMap map = lr::test::room_map(8.0, 8.0, -2.0, -4.0);
  const lr::StaticScene scene(map, {lr::Box{{3.5, -1.2, 0.3}, 1.0, 0.5, 1.0, 7}});
  CacheCheck cc{scene};
  const lineup::sim::render::HeadState head{0.0, 0.05};
  const std::size_t all_px = cc.all_px();
  auto render = [&](const std::vector<Person>& people) { return cc.render(people, head); };
  // Two people, the second partly behind the first.
  std::vector<Person> line{lr::test::person(1, 2.0, 0.1, 0.0, 11), lr::test::person(2, 2.8, 0.25, 0.0, 12)};
  CHECK(render(line) == all_px);
  CHECK(render(line) == 0);  // nobody moved: nothing traced, yet new noise
  CHECK(render(line) == 0);
  line[1].pose.x_m -= 0.2;  // the one behind moves up: only around them
  const std::size_t moved = render(line);
  CHECK(moved > 0);
  CHECK(moved < all_px / 4);
  CHECK(render(line) == 0);
  line[0].pose.theta_rad = 0.5;  // turning on the spot changes their pixels too
  CHECK(render(line) > 0);
  line[0].body.hat = true;  // so does a hat
  line[0].body.hat_height_m = 0.1;
  line[0].body.hat_radius_m = 0.12;
  CHECK(render(line) > 0);
  line[0].id = 9;  // another id: other clothes and labels
  CHECK(render(line) > 0);
  std::swap(line[0], line[1]);  // the same people listed in another order: traced again, exact
  CHECK(render(line) > 0);
  line.pop_back();  // one leaves: what they covered comes back
  CHECK(render(line) > 0);
  CHECK(render(line) == 0);
}

TEST_CASE("wall depth equals an independent 2-D cast for every pixel", "[renderer]") {
  // Thin walls, a pillar and a doorway, seen from several poses: the renderer's per-frame wall
  // table must agree with casting each pixel's ray through the grid.
  OccupancyMap map = lr::test::room_map(10.0, 8.0, -2.0, -4.0);
  lr::test::fill(map, 2.0, -1.0, 2.05, 0.3);  // a one-cell-thin wall
  lr::test::fill(map, 4.0, 1.0, 4.3, 1.3);    // a pillar
  lr::test::fill(map, 6.0, -4.0, 6.1, -0.5);  // a partition with a doorway
  lr::test::fill(map, 6.0, 0.5, 6.1, 4.0);
  const lr::StaticScene scene(map);
  lr::StereoRenderer renderer(no_noise());
  int checked = 0;
  for (const Pose2& robot :
       {Pose2{0.0, 0.0, 0.0}, Pose2{1.0, 0.5, 0.4}, Pose2{3.0, -2.0, 2.5}, Pose2{0.5, 3.0, -1.2}}) {
    const lr::HeadState head{0.3, 0.1};
    const lr::StereoFrame f = renderer.render(scene, {}, robot, head, 1);
    const lr::Transform3& X = f.X_WCL;
    for (int v = 0; v < f.depth.height; v += 3) {
      for (int u = 0; u < f.depth.width; u += 3) {
        const lr::Vec3 d = X.rotate({(u - 319.5) / 500.0, (v - 239.5) / 500.0, 1.0});
        const lr::Vec3& o = X.translation_m;
        // Only rays that stay within the wall height before the floor or ceiling.
        double t_max = 1e9;
        if (d.z < 0.0) t_max = -o.z / d.z;
        if (d.z > 0.0) t_max = (2.5 - o.z) / d.z;
        const lr::WallHit w = scene.cast_walls(o.x, o.y, d.x, d.y, t_max);
        const bool wall = lr::label_kind(f.labels.at(u, v)) == lr::SurfaceKind::kWall;
        REQUIRE(wall == w.hit);
        if (wall) CHECK(f.depth.at(u, v) == Approx(w.distance_m).epsilon(1e-5));
        ++checked;
      }
    }
  }
  CHECK(checked > 100000);
}

TEST_CASE("image noise has the configured sigma", "[renderer]") {
  const OccupancyMap map = lr::test::room_map(8.0, 8.0, -2.0, -4.0);
  const lr::StaticScene scene(map);
  lr::StereoCameraConfig noisy;
  noisy.noise_sigma = 4.0;
  lr::StereoRenderer clean_r(no_noise());
  lr::StereoRenderer noisy_r(noisy);
  const lr::StereoFrame clean = clean_r.render(scene, {}, Pose2{}, {}, 5);
  const lr::StereoFrame with = noisy_r.render(scene, {}, Pose2{}, {}, 5);
  for (const auto* pair : {&clean.left, &clean.right}) {
    const lr::Image8& c = *pair;
    const lr::Image8& n = pair == &clean.left ? with.left : with.right;
    double sum = 0.0, sum2 = 0.0;
    int count = 0;
    for (std::size_t i = 0; i < c.data.size(); ++i) {
      if (c.data[i] < 20 || c.data[i] > 235) continue;  // away from clipping
      const double d = static_cast<double>(n.data[i]) - c.data[i];
      sum += d;
      sum2 += d * d;
      ++count;
    }
    REQUIRE(count > 100000);
    const double mean = sum / count;
    const double sd = std::sqrt(sum2 / count - mean * mean);
    CHECK(std::abs(mean) < 0.1);
    // Rounding both images adds about 1/12 + 1/12 grey^2.
    CHECK(sd == Approx(std::sqrt(16.0 + 1.0 / 6.0)).epsilon(0.05));
  }
  // The clean image is textured everywhere: no flat 8x8 patch on walls and floor.
  int flat = 0, patches = 0;
  for (int v = 0; v + 8 <= clean.left.height; v += 8) {
    for (int u = 0; u + 8 <= clean.left.width; u += 8) {
      int lo = 255, hi = 0;
      for (int y = v; y < v + 8; ++y) {
        for (int x = u; x < u + 8; ++x) {
          lo = std::min<int>(lo, clean.left.at(x, y));
          hi = std::max<int>(hi, clean.left.at(x, y));
        }
      }
      ++patches;
      if (hi - lo < 4) ++flat;
    }
  }
  CHECK(flat < patches / 50);
}

TEST_CASE("supersampling and lower resolution", "[renderer]") {
  WallScene w;
  lr::StereoCameraConfig ss = no_noise();
  ss.supersample = 2;
  lr::StereoRenderer r2(ss);
  lr::StereoRenderer r1(no_noise());
  const lr::StereoFrame a = r1.render(w.scene, {}, Pose2{}, {}, 1);
  const lr::StereoFrame b = r2.render(w.scene, {}, Pose2{}, {}, 1);
  CHECK(a.depth.data == b.depth.data);  // depth and labels come from the pixel centre
  double diff = 0.0;
  for (std::size_t i = 0; i < a.left.data.size(); ++i)
    diff += std::abs(a.left.data[i] - b.left.data[i]);
  CHECK(diff / a.left.data.size() < 6.0);
  lr::StereoRenderer half(no_noise().scaled(0.5));
  const lr::StereoFrame c = half.render(w.scene, {}, Pose2{}, {}, 1);
  CHECK(c.left.width == 320);
  CHECK(c.intrinsics.fx_px == 250.0);
  CHECK(c.depth.at(160, 120) == Approx(4.0).margin(1e-4));
}
