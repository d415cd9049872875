// The key property of the renderer: OpenCV stereo matching on a rendered pair finds the rendered
// depth. StereoSGBM (64 disparities, 7x7 blocks) on 640x480, f = 500 px, B = 0.12 m.
//
// Set LINEUP_RENDER_DUMP_DIR to write the images, depth, labels and disparity as PNG files.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

#include <opencv2/calib3d.hpp>
#include <opencv2/core.hpp>

#include "lineup/sim/render/image_io.hpp"
#include "lineup/sim/render/stereo_renderer.hpp"
#include "scenes.hpp"

namespace lr = lineup::sim::render;
using lineup::sim::OccupancyMap;
using lineup::sim::Person;
using lineup::sim::Pose2;

namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr int kNumDisparities = 64;
constexpr int kBlock = 7;

cv::Mat sgbm_disparity(const lr::StereoFrame& f) {
  const cv::Mat left(f.left.height, f.left.width, CV_8UC1,
                     const_cast<std::uint8_t*>(f.left.data.data()));
  const cv::Mat right(f.right.height, f.right.width, CV_8UC1,
                      const_cast<std::uint8_t*>(f.right.data.data()));
  auto sgbm =
      cv::StereoSGBM::create(0, kNumDisparities, kBlock, 8 * kBlock * kBlock, 32 * kBlock * kBlock,
                             1, 63, 10, 100, 2, cv::StereoSGBM::MODE_SGBM);
  cv::Mat disp16;
  sgbm->compute(left, right, disp16);
  return disp16;  // CV_16S, disparity * 16; negative = invalid
}

struct Stats {
  int pixels = 0;  // labelled pixels in the matchable part of the image
  int valid = 0;   // ... with a valid disparity
  std::vector<double> rel_err;
  std::vector<double> abs_err_m;
  std::vector<double> abs_err_px;  // disparity

  double valid_fraction() const { return pixels ? static_cast<double>(valid) / pixels : 0.0; }
  static double percentile(std::vector<double> v, double p) {
    if (v.empty()) return NAN;
    const auto k = static_cast<std::size_t>(p * (v.size() - 1));
    std::nth_element(v.begin(), v.begin() + static_cast<std::ptrdiff_t>(k), v.end());
    return v[k];
  }
  double median_rel() const { return percentile(rel_err, 0.5); }
  double p90_rel() const { return percentile(rel_err, 0.9); }
  double median_abs() const { return percentile(abs_err_m, 0.5); }
  double median_px() const { return percentile(abs_err_px, 0.5); }
};

template <typename Pred>
Stats compare(const lr::StereoFrame& f, const cv::Mat& disp16, Pred in_class, double max_depth_m) {
  Stats s;
  const double fb = f.intrinsics.fx_px * f.baseline_m;
  for (int v = 0; v < f.depth.height; ++v) {
    // The leftmost numDisparities columns cannot be matched over the whole range.
    for (int u = kNumDisparities; u < f.depth.width; ++u) {
      if (!in_class(f.labels.at(u, v))) continue;
      const double z = f.depth.at(u, v);
      if (!std::isfinite(z) || z > max_depth_m) continue;
      ++s.pixels;
      const short d16 = disp16.at<short>(v, u);
      if (d16 <= 0) continue;
      ++s.valid;
      const double z_stereo = fb * 16.0 / d16;
      s.rel_err.push_back(std::abs(z_stereo - z) / z);
      s.abs_err_m.push_back(std::abs(z_stereo - z));
      s.abs_err_px.push_back(std::abs(d16 / 16.0 - fb / z));
    }
  }
  return s;
}

void dump(const std::string& name, const lr::StereoFrame& f, const cv::Mat& disp16) {
  const char* dir = std::getenv("LINEUP_RENDER_DUMP_DIR");
  if (dir == nullptr) return;
  const std::string base = std::string(dir) + "/" + name;
  lr::write_png(f.left, base + "_left.png");
  lr::write_png(f.right, base + "_right.png");
  lr::write_png(lr::depth_to_image8(f.depth, 8.0), base + "_depth.png");
  lr::write_png(lr::labels_to_image8(f.labels), base + "_labels.png");
  lr::Image8 d;
  d.resize(disp16.cols, disp16.rows);
  for (int v = 0; v < disp16.rows; ++v) {
    for (int u = 0; u < disp16.cols; ++u) {
      const int x = disp16.at<short>(v, u);
      d.at(u, v) =
          static_cast<std::uint8_t>(x <= 0 ? 0 : std::min(255, x * 255 / (16 * kNumDisparities)));
    }
  }
  lr::write_png(d, base + "_disparity.png");
}

void report(const char* what, const Stats& s) {
  std::printf(
      "[stereo] %-18s pixels %6d  valid %5.1f%%  |dz|/z median %.2f%% p90 %.2f%%  "
      "|dz| median %.1f mm  |dd| median %.3f px\n",
      what, s.pixels, 100.0 * s.valid_fraction(), 100.0 * s.median_rel(), 100.0 * s.p90_rel(),
      1000.0 * s.median_abs(), s.median_px());
}

bool is_person(lr::Label l) { return lr::label_kind(l) == lr::SurfaceKind::kPerson; }
bool is_wall(lr::Label l) { return lr::label_kind(l) == lr::SurfaceKind::kWall; }
bool is_floor(lr::Label l) { return lr::label_kind(l) == lr::SurfaceKind::kFloor; }

// An 8 m x 8 m room (inner wall faces at x = -1.9 m and 5.9 m, y = +-3.9 m) with the counter.
struct Room {
  OccupancyMap map = lr::test::room_map(8.0, 8.0, -2.0, -4.0);
  lr::StaticScene scene{map, {lr::Box{{4.6, 1.3, 0.0}, 1.6, 0.6, 1.0, 5}}};
};

}  // namespace

TEST_CASE("StereoSGBM on a rendered pair with three people finds the rendered depth", "[stereo]") {
  Room room;
  std::vector<Person> people{lr::test::person(1, 1.6, -0.5, kPi, 21),       // facing us
                             lr::test::person(2, 2.6, 0.5, kPi / 2.0, 22),  // sideways
                             lr::test::person(3, 3.7, -0.1, 0.2, 23)};      // back view
  people[1].body.hat = true;
  people[1].body.hat_height_m = 0.1;
  people[1].body.hat_radius_m = 0.17;
  people[2].body.height_m = 1.85;
  people[2].body.shoulder_width_m = 0.5;
  lr::StereoRenderer renderer{lr::StereoCameraConfig{}};  // default noise, sigma 2
  const lr::StereoFrame f =
      renderer.render(room.scene, people, Pose2{0.0, 0.0, 0.0}, {0.0, 0.05}, 7);
  const cv::Mat disp = sgbm_disparity(f);
  dump("three_people", f, disp);

  const Stats on_people = compare(f, disp, is_person, 8.0);
  const Stats on_walls = compare(f, disp, is_wall, 8.0);
  const Stats on_floor = compare(f, disp, is_floor, 8.0);
  report("people", on_people);
  report("walls", on_walls);
  report("floor", on_floor);
  for (std::uint32_t id : {1u, 2u, 3u}) {
    const Stats one = compare(
        f, disp, [id](lr::Label l) { return is_person(l) && lr::label_index(l) == id; }, 8.0);
    report(("person " + std::to_string(id)).c_str(), one);
    CHECK(one.valid_fraction() > 0.75);
    CHECK(one.median_rel() < 0.02);
  }
  REQUIRE(on_people.pixels > 10000);
  CHECK(on_people.valid_fraction() > 0.80);
  CHECK(on_people.median_rel() < 0.015);  // stated tolerance: median depth error below 1.5%
  CHECK(on_people.p90_rel() < 0.06);
  REQUIRE(on_walls.pixels > 10000);
  CHECK(on_walls.valid_fraction() > 0.80);
  CHECK(on_walls.median_rel() < 0.02);
}

TEST_CASE("the two cameras are consistent to a small fraction of a pixel", "[stereo]") {
  // A frontal wall at a depth of integer disparity (where SGBM's sub-pixel fit has no bias):
  // any error in the renderer's stereo geometry would show as a disparity offset.
  for (double d_true : {10.0, 20.0}) {
    CAPTURE(d_true);
    const double z = 500.0 * 0.12 / d_true;
    OccupancyMap m = lr::test::room_map(20.0, 20.0, z - 10.0, -10.0, 0);  // a cell face at x = z
    lr::test::fill(m, z, -10.0, z + 0.5, 10.0);
    const lr::StaticScene scene(m);
    lr::StereoRenderer renderer{lr::StereoCameraConfig{}};
    const lr::StereoFrame f = renderer.render(scene, {}, Pose2{}, {}, 3);
    const cv::Mat disp = sgbm_disparity(f);
    double sum = 0.0;
    int n = 0;
    for (int v = 100; v < 220; ++v) {
      for (int u = 100; u < 600; ++u) {
        const short d16 = disp.at<short>(v, u);
        if (!is_wall(f.labels.at(u, v)) || d16 <= 0) continue;
        sum += d16 / 16.0 - 500.0 * 0.12 / f.depth.at(u, v);
        ++n;
      }
    }
    REQUIRE(n > 30000);
    std::printf("[stereo] wall at %.2f m (disparity %.0f px): mean SGBM disparity error %+.4f px\n",
                z, d_true, sum / n);
    CHECK(std::abs(sum / n) < 1.0 / 32.0);  // half of SGBM's 1/16 px output step
  }
}

TEST_CASE("an empty room gives valid disparity on walls and floor", "[stereo]") {
  Room room;
  lr::StereoRenderer renderer{lr::StereoCameraConfig{}};
  const lr::StereoFrame f = renderer.render(room.scene, {}, Pose2{0.5, -0.5, 0.4}, {0.0, 0.1}, 8);
  const cv::Mat disp = sgbm_disparity(f);
  dump("empty_room", f, disp);
  const Stats on_walls = compare(f, disp, is_wall, 10.0);
  const Stats on_floor = compare(f, disp, is_floor, 4.0);
  report("empty: walls", on_walls);
  report("empty: floor < 4 m", on_floor);
  REQUIRE(on_walls.pixels > 10000);
  CHECK(on_walls.valid_fraction() > 0.80);
  CHECK(on_walls.median_rel() < 0.02);
  REQUIRE(on_floor.pixels > 10000);
  CHECK(on_floor.valid_fraction() > 0.70);
  CHECK(on_floor.median_rel() < 0.02);
}
