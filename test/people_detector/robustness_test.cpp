// Robustness of the people detector on rendered scenes (issue 4): empty scenes, all-invalid
// disparity, a person partly hidden by another, people touching in the image, very near and
// far people, hats, tall and short people, and garbage input sizes. Never a crash, never a
// non-finite value in a detection; where a person is plainly in view, a detection near them.
// Detections are checked in the robot frame (the simulator's default head mount), so these
// scenes also exercise LevelToRobot end to end.
//
// Tolerances: a person in plain view is matched within 0.12 m (the library's own worst case,
// test/people_detection/detector_test.cpp), and no detection may lie farther than 0.35 m from
// every person (about a chest half-width: a detection "between" two people is a false one).
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <cstdio>
#include <limits>
#include <random>
#include <string>
#include <vector>

#include <lineup/core/parameters.hpp>

#include "lineup/people_detection/detector.hpp"
#include "lineup/people_detection/detector_params.hpp"
#include "lineup/people_detection/head_mount.hpp"
#include "lineup/sim/render/stereo_renderer.hpp"
#include "scenes.hpp"

namespace pd = lineup::people_detection;
namespace lr = lineup::sim::render;
using lineup::sim::Person;
using lineup::sim::Pose2;

namespace {

constexpr double kPi = 3.14159265358979323846;

struct Outcome {
  pd::DetectionResult result;
  std::vector<pd::RobotFrameDetection> robot;  // one per result.people entry
};

void require_finite(const pd::DetectionResult& res) {
  for (const auto& d : res.people) {
    for (double v : {d.x_m, d.z_m, d.p_C_x_m, d.p_C_y_m, d.p_C_z_m, d.height_m, d.neck_height_m,
                     d.chest_height_m, d.orientation_rad, d.facing_x, d.facing_z,
                     d.facing_confidence, d.confidence, d.chest.x_m, d.chest.z_m,
                     d.chest.angle_rad, d.chest.score, d.head.x_m, d.head.z_m, d.head.score}) {
      REQUIRE(std::isfinite(v));
    }
    REQUIRE(d.confidence >= 0.0);
    REQUIRE(d.confidence <= 1.0);
  }
}

// Renders the people around a robot at the origin facing +x and detects them in the robot frame.
struct Scene {
  lr::StereoRenderer renderer{lr::StereoCameraConfig{}};
  // Textured walls 8 m ahead and 4 m to the sides: a real background, beyond the 4 m range.
  lr::StaticScene room{lr::test::room_map(10.0, 8.0, -2.0, -4.0)};
  pd::PeopleDetector detector{pd::DetectorConfig{}};
  lr::StereoFrame frame;

  Outcome run(const std::vector<Person>& people, double pan_rad = 0.0, double tilt_rad = 0.0,
              std::uint64_t seed = 1) {
    renderer.render(room, people, Pose2{0.0, 0.0, 0.0}, lr::HeadState{pan_rad, tilt_rad}, seed,
                    frame);
    const pd::MonoImageView l{frame.left.width, frame.left.height, frame.left.data};
    const pd::MonoImageView r{frame.right.width, frame.right.height, frame.right.data};
    const pd::StereoGeometry g{frame.intrinsics.fx_px, frame.intrinsics.cx_px,
                               frame.intrinsics.cy_px, frame.baseline_m};
    const pd::HeadMount mount;  // the renderer's default StereoMount
    const pd::HeadAngles head{pan_rad, tilt_rad};
    Outcome o;
    o.result = detector.detect(l, r, g, pd::camera_level(mount, head, frame.baseline_m));
    require_finite(o.result);
    const pd::LevelToRobot to_robot(mount, head, frame.baseline_m);
    for (const auto& d : o.result.people) o.robot.push_back(to_robot.transform(d));
    return o;
  }
};

double distance(const pd::RobotFrameDetection& d, const Person& p) {
  return std::hypot(d.position.x_m - p.pose.x_m, d.position.y_m - p.pose.y_m);
}

// Distance from the person to the nearest detection (infinity when none).
double nearest(const Outcome& o, const Person& p) {
  double best = std::numeric_limits<double>::infinity();
  for (const auto& d : o.robot) best = std::min(best, distance(d, p));
  return best;
}

// Every detection lies within `gate` of some person.
bool all_near_someone(const Outcome& o, const std::vector<Person>& people, double gate = 0.35) {
  for (const auto& d : o.robot) {
    double best = std::numeric_limits<double>::infinity();
    for (const auto& p : people) best = std::min(best, distance(d, p));
    if (best > gate) return false;
  }
  return true;
}

Person facing_robot(std::uint32_t id, double x, double y, std::uint32_t seed) {
  return lr::test::person(id, x, y, std::atan2(-y, -x), seed);
}

void report(const char* what, const Outcome& o, const std::vector<Person>& people) {
  std::printf("[robust] %s: %zu people placed, %d clusters, %zu detected;", what, people.size(),
              o.result.clusters, o.result.people.size());
  for (const auto& p : people) std::printf(" id %u %.2f m", p.id, nearest(o, p));
  for (std::size_t i = 0; i < o.robot.size(); ++i) {
    std::printf(" | det (%.2f, %.2f) top %.2f conf %.2f", o.robot[i].position.x_m,
                o.robot[i].position.y_m, o.result.people[i].height_m, o.result.people[i].confidence);
  }
  std::printf("\n");
}

}  // namespace

TEST_CASE("empty scenes give no person, whatever the head does", "[robustness]") {
  Scene s;
  for (const auto& [pan, tilt] : {std::pair{0.0, 0.0}, std::pair{0.6, 0.3}, std::pair{-1.0, -0.3},
                                  std::pair{2.5, 0.45}}) {
    const Outcome o = s.run({}, pan, tilt);
    INFO("pan " << pan << " tilt " << tilt);
    CHECK(o.result.status == pd::Status::kOk);
    CHECK(o.result.people.empty());
  }
}

TEST_CASE("all-invalid disparity: black, uniform and uncorrelated pairs", "[robustness]") {
  pd::PeopleDetector det;
  const pd::StereoGeometry g{500.0, -1.0, -1.0, 0.12};
  std::vector<std::uint8_t> black(640 * 480, 0), grey(640 * 480, 128), a(640 * 480),
      b(640 * 480);
  std::mt19937 rng(4);
  for (auto& v : a) v = static_cast<std::uint8_t>(rng());
  for (auto& v : b) v = static_cast<std::uint8_t>(rng());
  const pd::MonoImageView vb{640, 480, black}, vg{640, 480, grey}, va{640, 480, a},
      vbb{640, 480, b};
  for (const auto& [l, r, what] : {std::tuple{vb, vb, "black"}, std::tuple{vg, vg, "grey"},
                                   std::tuple{va, vbb, "uncorrelated noise"},
                                   std::tuple{vb, va, "black and noise"}}) {
    INFO(what);
    const auto res = det.detect(l, r, g);
    CHECK(res.status == pd::Status::kOk);
    require_finite(res);
    CHECK(res.people.empty());
  }
  // A disparity image with nothing valid in it, of every flavour.
  pd::DisparityImage d{640, 480, std::vector<float>(640 * 480, 0.0f)};
  for (float v : {0.0f, -1.0f, std::nanf(""), -std::numeric_limits<float>::infinity(),
                  std::numeric_limits<float>::denorm_min(), 1e-30f}) {
    std::fill(d.disparity_px.begin(), d.disparity_px.end(), v);
    const auto res = det.detect(d, g);
    INFO("disparity " << v);
    CHECK(res.status == pd::Status::kOk);
    CHECK(res.people.empty());
  }
}

TEST_CASE("a person partly hidden by another", "[robustness]") {
  Scene s;
  for (double offset : {0.15, 0.25, 0.35}) {
    const std::vector<Person> people{facing_robot(1, 2.0, 0.0, 11),
                                     facing_robot(2, 3.0, offset, 12)};
    const Outcome o = s.run(people);
    report(("hidden, offset " + std::to_string(offset)).c_str(), o, people);
    INFO("offset " << offset);
    CHECK(nearest(o, people[0]) <= 0.12);  // the one in front, in plain view
    CHECK(all_near_someone(o, people));
    CHECK(o.result.people.size() <= 2);
  }
}

TEST_CASE("people touching in the image", "[robustness]") {
  Scene s;
  // One just behind another's shoulder so that their outlines overlap in the image, and two
  // seen from the side, 0.5 m apart, their outlines touching.
  const std::vector<std::vector<Person>> scenes{
      {facing_robot(1, 2.2, 0.30, 23), facing_robot(2, 2.7, -0.05, 24)},
      {lr::test::person(1, 2.4, 0.25, -kPi / 2, 25), lr::test::person(2, 2.4, -0.25, -kPi / 2, 26)}};
  int n = 0;
  for (const auto& people : scenes) {
    const Outcome o = s.run(people);
    report(("touching " + std::to_string(n++)).c_str(), o, people);
    CHECK(o.result.status == pd::Status::kOk);
    CHECK(all_near_someone(o, people));
    for (const auto& p : people) CHECK(nearest(o, p) <= 0.2);
  }
}

// Two people side by side facing the robot, shoulders touching: their points form one cluster
// with two heads; the detector splits it at the dip of its top profile between the heads
// (split_min_separation_m, split_min_dip_m) and finds both.
TEST_CASE("side by side with shoulders touching: both found", "[robustness]") {
  Scene s;
  const std::vector<Person> people{facing_robot(1, 2.5, 0.23, 21), facing_robot(2, 2.5, -0.23, 22)};
  const Outcome o = s.run(people);
  report("shoulders touching", o, people);
  CHECK(all_near_someone(o, people));
  CHECK(nearest(o, people[0]) <= 0.12);
  CHECK(nearest(o, people[1]) <= 0.12);
  SECTION("without the split the merged cluster gives nobody") {
    pd::DetectorConfig c;
    c.split_min_dip_m = 2.0;  // never split
    s.detector = pd::PeopleDetector(c);
    const Outcome merged = s.run(people);
    report("shoulders touching, no split", merged, people);
    CHECK(merged.result.people.empty());
  }
}

TEST_CASE("very near (< 1 m) and far (> 4 m) people", "[robustness]") {
  Scene s;
  SECTION("near: never a crash; with the disparity range to see them, nothing false") {
    // The default 80 px of disparity reach down to f b / 80 = 0.75 m: nearer surfaces alias to
    // wrong disparities, and a false detection may result (reported, not checked). With 128 px
    // (0.47 m) the near person is seen, but the head is above the image: the top-margin guard
    // drops them.
    pd::DetectorConfig wide;
    wide.disparity.num_disparities = 128;
    for (double x : {0.45, 0.6, 0.8, 0.95}) {
      const std::vector<Person> people{facing_robot(1, x, 0.0, 31)};
      s.detector = pd::PeopleDetector(pd::DetectorConfig{});
      const Outcome o80 = s.run(people);
      report(("near, 80 px " + std::to_string(x)).c_str(), o80, people);
      CHECK(o80.result.status == pd::Status::kOk);
      s.detector = pd::PeopleDetector(wide);
      const Outcome o = s.run(people);
      report(("near, 128 px " + std::to_string(x)).c_str(), o, people);
      CHECK(o.result.status == pd::Status::kOk);
      CHECK(all_near_someone(o, people));
    }
    s.detector = pd::PeopleDetector(pd::DetectorConfig{});
    const std::vector<Person> people{facing_robot(1, 1.3, 0.1, 32)};
    const Outcome o = s.run(people);
    report("near 1.3", o, people);
    CHECK(nearest(o, people[0]) <= 0.12);
  }
  SECTION("far: beyond max_depth_m (4 m) nobody is reported") {
    for (double x : {4.4, 5.0, 6.0}) {
      const std::vector<Person> people{facing_robot(1, x, 0.2, 33)};
      const Outcome o = s.run(people);
      report(("far " + std::to_string(x)).c_str(), o, people);
      CHECK(o.result.status == pd::Status::kOk);
      CHECK(o.result.people.empty());
    }
  }
}

TEST_CASE("hats, tall and short people", "[robustness]") {
  Scene s;
  struct Case {
    const char* what;
    double height_m, hat_height_m, hat_radius_m, x_m, y_m;
  };
  for (const Case& c : {Case{"top hat", 1.80, 0.22, 0.11, 2.5, 0.2},
                        Case{"wide brim", 1.75, 0.08, 0.22, 3.0, -0.3},
                        Case{"cap", 1.70, 0.05, 0.12, 2.0, 0.0},
                        Case{"tall 1.98 m", 1.98, 0.0, 0.0, 2.6, 0.1},
                        Case{"tall 1.98 m with hat", 1.98, 0.12, 0.15, 3.2, -0.2},
                        Case{"short 1.45 m", 1.45, 0.0, 0.0, 2.0, -0.1},
                        Case{"child 1.30 m", 1.30, 0.0, 0.0, 1.8, 0.2}}) {
    Person p = facing_robot(1, c.x_m, c.y_m, 41);
    p.body.height_m = c.height_m;
    p.body.hat = c.hat_height_m > 0.0;
    p.body.hat_height_m = c.hat_height_m;
    p.body.hat_radius_m = c.hat_radius_m;
    const Outcome o = s.run({p});
    report(c.what, o, {p});
    INFO(c.what);
    REQUIRE(nearest(o, p) <= 0.12);
    CHECK(o.result.people.size() == 1);
    // The top of the hat (or the head) is the highest point, within 8 cm: the matcher fattens
    // the near edge into the background above it by up to about a block (7 px: 4.5 cm at
    // 3.2 m), plus the 1 cm cells and smoothing (measured: 6.5 cm for the 1.98 m with a hat at
    // 3.2 m, <= 4 cm elsewhere).
    CHECK(o.result.people[0].height_m == Approx(c.height_m + c.hat_height_m).margin(0.08));
  }
}

// With the head tilted down, the view upwards shrinks: a tilt of 0.3 rad leaves 8 degrees above
// the horizon, too little for a head at 1.6 m (then the top-margin guard drops that person).
TEST_CASE("a turned and tilted head: people still found, in the robot frame", "[robustness]") {
  Scene s;
  const std::vector<Person> people{facing_robot(1, 1.6, 1.5, 51), facing_robot(2, 2.4, -1.6, 52)};
  for (const auto& [pan, tilt, who] :
       {std::tuple{0.75, 0.15, 0}, std::tuple{-0.6, -0.1, 1}, std::tuple{-0.6, 0.2, 1}}) {
    const Outcome o = s.run(people, pan, tilt);
    report(("pan " + std::to_string(pan) + " tilt " + std::to_string(tilt)).c_str(), o, people);
    CHECK(nearest(o, people[static_cast<std::size_t>(who)]) <= 0.12);
    CHECK(all_near_someone(o, people));
  }
}

TEST_CASE("garbage input sizes are refused or survived, never a crash or NaN", "[robustness]") {
  pd::PeopleDetector det;
  const pd::StereoGeometry g{500.0, -1.0, -1.0, 0.12};
  std::mt19937 rng(9);
  auto noise = [&](std::size_t n) {
    std::vector<std::uint8_t> v(n);
    for (auto& x : v) x = static_cast<std::uint8_t>(rng());
    return v;
  };
  const auto big = noise(700 * 500);
  auto view = [&](int w, int h, std::size_t n) {
    return pd::MonoImageView{w, h, std::span<const std::uint8_t>(big.data(), n)};
  };
  struct Case {
    const char* what;
    pd::MonoImageView left, right;
    bool must_refuse;
  };
  // Just too narrow and just wide enough for the default matcher's disparity range and block.
  const pd::DisparityConfig& dc = det.config().disparity;
  const int edge = dc.min_disparity_px + dc.num_disparities + dc.block_size_px;
  const auto narrow = static_cast<std::size_t>(edge) * 60, wide = static_cast<std::size_t>(edge + 1) * 7;
  const std::size_t vga = 640 * 480;
  for (const Case& c : {
           Case{"0x0", view(0, 0, 0), view(0, 0, 0), true},
           Case{"1x1", view(1, 1, 1), view(1, 1, 1), true},
           Case{"narrower than the disparity range", view(edge, 60, narrow), view(edge, 60, narrow), true},
           Case{"data shorter than w x h", view(640, 480, vga - 1), view(640, 480, vga), true},
           Case{"data longer than w x h (a padded step)", view(640, 480, vga + 640),
                view(640, 480, vga + 640), true},
           Case{"mismatched left/right", view(320, 240, 76800), view(320, 241, 77120), true},
           Case{"negative width", view(-640, 480, vga), view(-640, 480, vga), true},
           Case{"huge claimed size", view(20000, 1, 20000), view(20000, 1, 20000), true},
           Case{"odd 641x479", view(641, 479, 641 * 479), view(641, 479, 641 * 479), false},
           Case{"odd 333x211", view(333, 211, 333 * 211), view(333, 211, 333 * 211), false},
           Case{"just wide enough, 7 rows", view(edge + 1, 7, wide), view(edge + 1, 7, wide), false},
           Case{"tall and thin 100x480", view(100, 480, 48000), view(100, 480, 48000), false},
       }) {
    INFO(c.what);
    const auto res = det.detect(c.left, c.right, g);
    if (c.must_refuse) {
      CHECK(res.status == pd::Status::kBadInput);
      CHECK_FALSE(res.reason.empty());
      CHECK(res.people.empty());
    } else {
      CHECK(res.status != pd::Status::kBadInput);
      require_finite(res);
    }
  }
  // Disparity images of garbage sizes.
  for (const auto& [w, h, n] : {std::tuple{0, 0, 0}, std::tuple{5, 5, 24}, std::tuple{-3, 4, 12},
                                std::tuple{1, 1, 1}, std::tuple{3, 100000, 300000}}) {
    pd::DisparityImage d{w, h, std::vector<float>(static_cast<std::size_t>(n), 30.0f)};
    const auto res = det.detect(d, g);
    INFO(w << "x" << h << " with " << n << " values");
    require_finite(res);
    CHECK(res.people.empty());
  }
}

TEST_CASE("the component's parameters: row pairs and 3 px blocks by default, StereoBM its own", "[robustness]") {
  auto load = [](const std::string& yaml) {
    lineup::Parameters p("people_detector", yaml);
    return pd::detector_config_from(p);
  };
  const pd::DetectorConfig sgbm = load("{}");
  CHECK(sgbm.disparity.matcher == pd::MatcherKind::kSgbm);
  CHECK(sgbm.disparity.row_step == 2);
  CHECK(sgbm.disparity.block_size_px == 3);
  CHECK(sgbm.head_join_contact_cells == 10);
  // StereoBM's blocks are 5 px at least: with no block given it matches every row with 7 px.
  const pd::DetectorConfig bm = load("{matcher: bm}");
  CHECK(bm.disparity.block_size_px == 7);
  CHECK(bm.disparity.row_step == 1);
  CHECK_NOTHROW(pd::PeopleDetector(bm));
  const pd::DetectorConfig bm9 = load("{matcher: bm, block_size_px: 9, disparity_row_step: 2}");
  CHECK(bm9.disparity.block_size_px == 9);
  CHECK(bm9.disparity.row_step == 2);
  const pd::DetectorConfig every = load("{disparity_row_step: 1, block_size_px: 7}");
  CHECK(every.disparity.row_step == 1);
  CHECK(every.disparity.block_size_px == 7);
  // The flat-chest check: degrees in the config, radians in the detector; a bad value is named.
  CHECK(sgbm.min_chest_line_rms_m == Approx(0.006));
  CHECK(sgbm.flat_chest_facing_rad == Approx(20.0 * std::numbers::pi / 180.0));
  const pd::DetectorConfig flat = load("{flat_chest_facing_deg: 45, min_chest_line_rms_m: 0}");
  CHECK(flat.flat_chest_facing_rad == Approx(std::numbers::pi / 4.0));
  CHECK(flat.min_chest_line_rms_m == 0.0);
  try {
    load("{flat_chest_facing_deg: 120}");
    FAIL("an out-of-range flat_chest_facing_deg was accepted");
  } catch (const std::exception& e) {
    CHECK(std::string(e.what()).find("flat_chest_facing_deg") != std::string::npos);
  }
  // The position across the line of sight from the chest outline: on by default, 0 turns it off.
  CHECK(sgbm.silhouette_lateral_max_m == Approx(0.10));
  CHECK(load("{silhouette_lateral_max_m: 0}").silhouette_lateral_max_m == 0.0);
  try {
    load("{silhouette_lateral_max_m: -0.1}");
    FAIL("a negative silhouette_lateral_max_m was accepted");
  } catch (const std::exception& e) {
    CHECK(std::string(e.what()).find("silhouette_lateral_max_m") != std::string::npos);
  }
}
