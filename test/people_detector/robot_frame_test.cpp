// The detector's level frame to the robot frame through the pan-tilt head, checked against the
// simulator's own camera model (hal/sim/render/camera.hpp), and the nearest-neighbour tracker.
#include <catch2/catch.hpp>

#include <cmath>
#include <limits>
#include <vector>

#include "lineup/people_detection/head_mount.hpp"
#include "lineup/people_detection/tracker.hpp"
#include "lineup/sim/render/camera.hpp"

namespace pd = lineup::people_detection;
namespace lr = lineup::sim::render;

namespace {

constexpr double kPi = 3.14159265358979323846;

// The level frame L of detector.hpp from the camera frame C and the tilt.
lr::Vec3 level_of(const lr::Vec3& p_C, double tilt_rad) {
  const double c = std::cos(tilt_rad), s = std::sin(tilt_rad);
  return {p_C.x, p_C.y * c + p_C.z * s, -p_C.y * s + p_C.z * c};
}

}  // namespace

TEST_CASE("level frame to robot frame agrees with the simulator's camera model", "[robot_frame]") {
  const double baseline = 0.12;
  for (const auto& [mount_fwd, mount_up, lateral, pan_x] :
       {std::tuple{0.0, 0.0, 0.0, 0.0}, std::tuple{0.05, 0.08, -0.02, 0.10}}) {
    const pd::HeadMount m{pan_x, -0.03, 1.25, mount_fwd, lateral, mount_up};
    const lr::StereoMount sm{m.pan_axis_x_m, m.pan_axis_y_m, m.tilt_axis_z_m,
                             m.camera_forward_m, m.camera_up_m};
    for (double pan : {0.0, 0.4, -1.2, 2.5}) {
      for (double tilt : {0.0, 0.2, -0.3}) {
        // The simulator has no lateral offset of the pair: move its pan axis instead.
        lr::StereoMount sm2 = sm;
        sm2.pan_axis_x_m = pan_x - std::sin(pan) * lateral;
        sm2.pan_axis_y_m = m.pan_axis_y_m + std::cos(pan) * lateral;
        const lr::Transform3 X_RC = lr::left_camera_in_world(sm2, baseline, {0.0, 0.0, 0.0},
                                                             lr::HeadState{pan, tilt});
        const pd::CameraLevel level = pd::camera_level(m, {pan, tilt}, baseline);
        INFO("pan " << pan << " tilt " << tilt << " fwd " << mount_fwd);
        CHECK(level.height_m == Approx(X_RC.translation_m.z).margin(1e-9));
        CHECK(level.tilt_rad == tilt);
        const pd::LevelToRobot to_robot(m, {pan, tilt}, baseline);
        // A point in front of the camera, at 1.1 m above the floor.
        for (const auto& p_C : {lr::Vec3{0.3, 0.1, 2.5}, lr::Vec3{-0.8, 0.3, 1.2}}) {
          const lr::Vec3 p_R = X_RC.apply(p_C);
          const lr::Vec3 p_L = level_of(p_C, tilt);
          CHECK(level.height_m - p_L.y == Approx(p_R.z).margin(1e-9));
          const pd::FloorPoint f = to_robot.point(p_L.x, p_L.z);
          CHECK(f.x_m == Approx(p_R.x).margin(1e-9));
          CHECK(f.y_m == Approx(p_R.y).margin(1e-9));
        }
        // A facing direction: along the camera's horizontal +x (right in the image) is
        // orientation +pi/2 in L, and the robot's heading of the camera's x axis.
        const lr::Vec3 x_R = X_RC.rotate({1.0, 0.0, 0.0});
        CHECK(std::remainder(to_robot.heading(kPi / 2) - std::atan2(x_R.y, x_R.x), 2 * kPi) ==
              Approx(0.0).margin(1e-9));
        // Facing away from the camera (orientation 0) is the head's pan.
        CHECK(std::remainder(to_robot.heading(0.0) - pan, 2 * kPi) == Approx(0.0).margin(1e-9));
        // Major axis along L's x: the camera's right-left line, an axis in [0, pi).
        const double a = to_robot.axis(0.0);
        CHECK(a >= 0.0);
        CHECK(a < kPi);
        CHECK(std::sin(a - std::atan2(x_R.y, x_R.x)) == Approx(0.0).margin(1e-9));
      }
    }
  }
}

TEST_CASE("a Detection turned into the robot frame", "[robot_frame]") {
  pd::Detection d;
  d.x_m = 0.5;
  d.z_m = 2.0;
  d.chest_height_m = 1.1;
  d.orientation_rad = kPi;  // faces the camera
  d.chest.angle_rad = 0.0;
  d.head = {true, 0.5, 1.97, 0.09, 0.8};
  const pd::LevelToRobot t(pd::HeadMount{}, {0.0, 0.0}, 0.12);
  const auto r = t.transform(d);
  CHECK(r.position.x_m == Approx(2.0));
  CHECK(r.position.y_m == Approx(0.06 - 0.5));
  CHECK(r.chest_height_m == 1.1);
  CHECK(std::abs(std::remainder(r.theta_rad - kPi, 2 * kPi)) < 1e-9);  // faces the robot
  CHECK(r.chest_angle_rad == Approx(kPi / 2));
  CHECK(r.head.x_m == Approx(1.97));
  CHECK(r.range_m == Approx(std::hypot(2.0, 0.44)));
  d.head.found = false;
  const auto r2 = t.transform(d);
  CHECK(r2.head.x_m == r2.position.x_m);
  CHECK(r2.head.y_m == r2.position.y_m);
}

TEST_CASE("tracker: ids stay while people move within the gate", "[tracker]") {
  pd::Tracker tr(pd::TrackerConfig{0.5, 1});
  std::vector<pd::FloorPoint> a{{2.0, 0.0}, {3.0, 1.0}};
  const auto ids0 = tr.update(a);
  REQUIRE(ids0.size() == 2);
  CHECK(ids0[0] == 1);
  CHECK(ids0[1] == 2);
  // Moved a little, reported in the other order.
  std::vector<pd::FloorPoint> b{{3.1, 0.9}, {2.1, 0.1}};
  const auto ids1 = tr.update(b);
  CHECK(ids1[0] == 2);
  CHECK(ids1[1] == 1);
  // The nearer of two candidates wins; the other starts a new track.
  std::vector<pd::FloorPoint> c{{2.15, 0.1}, {2.4, 0.1}, {3.1, 0.9}};
  const auto ids2 = tr.update(c);
  CHECK(ids2[0] == 1);
  CHECK(ids2[1] == 3);
  CHECK(ids2[2] == 2);
  // A jump beyond the gate is a new person.
  std::vector<pd::FloorPoint> d{{2.15, 0.8}};
  const auto ids3 = tr.update(d);
  CHECK(ids3[0] == 4);
}

TEST_CASE("tracker: a track survives max_missed empty updates, then ends", "[tracker]") {
  pd::Tracker tr(pd::TrackerConfig{0.5, 2});
  std::vector<pd::FloorPoint> one{{1.0, 1.0}};
  CHECK(tr.update(one)[0] == 1);
  CHECK(tr.update({}).empty());
  CHECK(tr.update({}).empty());
  CHECK(tr.tracks() == 1);
  CHECK(tr.update(one)[0] == 1);  // back after 2 misses
  for (int i = 0; i < 3; ++i) tr.update({});
  CHECK(tr.tracks() == 0);
  CHECK(tr.update(one)[0] == 2);
}

TEST_CASE("tracker: non-finite positions get id 0 and no track; bad config throws",
          "[tracker]") {
  pd::Tracker tr;
  const double nan = std::numeric_limits<double>::quiet_NaN();
  std::vector<pd::FloorPoint> p{{nan, 1.0}, {1.0, std::numeric_limits<double>::infinity()},
                                {1.0, 1.0}};
  const auto ids = tr.update(p);
  CHECK(ids[0] == 0);
  CHECK(ids[1] == 0);
  CHECK(ids[2] == 1);
  CHECK(tr.tracks() == 1);
  CHECK_THROWS_WITH(pd::Tracker(pd::TrackerConfig{0.0, 1}), Catch::Contains("gate_m"));
  CHECK_THROWS_WITH(pd::Tracker(pd::TrackerConfig{nan, 1}), Catch::Contains("gate_m"));
  CHECK_THROWS_WITH(pd::Tracker(pd::TrackerConfig{0.5, -1}), Catch::Contains("max_missed"));
}

TEST_CASE("tracker: the robot's own motion is taken out before association", "[tracker]") {
  // Two people standing still; the robot turns by 0.4 rad and steps 0.1 m forward between two
  // frames, so they seem to move by ~1 m: beyond the gate without the odometry, within it with.
  const std::vector<pd::FloorPoint> world{{2.5, 0.5}, {3.0, -0.6}};
  const double x = 0.1, y = 0.0, th = 0.4;
  std::vector<pd::FloorPoint> seen;
  for (const auto& p : world) {
    const double dx = p.x_m - x, dy = p.y_m - y;
    seen.push_back({std::cos(th) * dx + std::sin(th) * dy, -std::sin(th) * dx + std::cos(th) * dy});
  }
  pd::Tracker with(pd::TrackerConfig{0.3, 1}), without(pd::TrackerConfig{0.3, 1});
  const auto a = with.update(world);
  without.update(world);
  with.robot_moved(x, y, th);
  const auto b = with.update(seen);
  const auto c = without.update(seen);
  CHECK(b == a);
  CHECK(c[0] != a[0]);
  CHECK(c[1] != a[1]);
  // Non-finite motion changes nothing.
  with.robot_moved(std::nan(""), 0.0, 0.0);
  CHECK(with.update(seen) == a);
}
