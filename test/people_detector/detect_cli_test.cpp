// `lineup detect` on a rendered pair written to PNG files: the JSON names every person where
// they stand (level frame: x right, z forward, within the library's 12 cm), the disparity and
// top-down pictures are written, and bad input is refused with a message and exit status 1.
#include <catch2/catch.hpp>
#include <yaml-cpp/yaml.h>

#include <sys/wait.h>

#include <array>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include <opencv2/imgcodecs.hpp>

#include "lineup/sim/render/image_io.hpp"
#include "lineup/sim/render/stereo_renderer.hpp"
#include "scenes.hpp"

namespace lr = lineup::sim::render;
namespace fs = std::filesystem;
using lineup::sim::Person;

namespace {

constexpr double kPi = 3.14159265358979323846;

struct Run {
  int status = -1;
  std::string out;
};

// Runs the tool with `args`; stdout in out, stderr appended after it.
Run run(const std::string& args) {
  Run r;
  const std::string cmd = std::string(LINEUP_CLI_BIN) + " " + args + " 2>&1";
  FILE* p = ::popen(cmd.c_str(), "r");
  REQUIRE(p != nullptr);
  std::array<char, 4096> buf{};
  std::size_t n = 0;
  while ((n = std::fread(buf.data(), 1, buf.size(), p)) > 0) r.out.append(buf.data(), n);
  const int st = ::pclose(p);
  r.status = WIFEXITED(st) ? WEXITSTATUS(st) : -1;
  return r;
}

struct Pair {
  fs::path dir, left, right;
  std::vector<Person> people;
};

Pair render_pair() {
  Pair pr;
  pr.dir = fs::path(LINEUP_TEST_WORK_DIR) / "detect_cli";
  fs::create_directories(pr.dir);
  pr.left = pr.dir / "left.png";
  pr.right = pr.dir / "right.png";
  pr.people = {lr::test::person(1, 2.2, 0.4, kPi, 61), lr::test::person(2, 3.0, -0.5, kPi / 2, 62)};
  lr::StereoRenderer renderer{lr::StereoCameraConfig{}};
  const lr::StaticScene room{lr::test::room_map(10.0, 8.0, -2.0, -4.0)};
  const lr::StereoFrame f =
      renderer.render(room, pr.people, {0.0, 0.0, 0.0}, lr::HeadState{0.0, 0.0}, 3);
  lr::write_png(f.left, pr.left.string());
  lr::write_png(f.right, pr.right.string());
  return pr;
}

}  // namespace

TEST_CASE("lineup detect --json finds the rendered people", "[detect_cli]") {
  const Pair pr = render_pair();
  const fs::path disp = pr.dir / "disparity.png", top = pr.dir / "topdown.png";
  fs::remove(disp);
  fs::remove(top);
  const Run r = run("detect --left " + pr.left.string() + " --right " + pr.right.string() +
                    " --focal-px 500 --baseline-m 0.12 --camera-height-m 1.2 --json --disparity " +
                    disp.string() + " --topdown " + top.string());
  INFO(r.out);
  REQUIRE(r.status == 0);
  const YAML::Node j = YAML::Load(r.out);
  REQUIRE(j["status"].as<std::string>() == "ok");
  CHECK(j["frame"].as<std::string>() == "level");
  CHECK(j["width_px"].as<int>() == 640);
  const YAML::Node people = j["people"];
  REQUIRE(people.IsSequence());
  CHECK(people.size() == pr.people.size());
  for (const auto& p : pr.people) {
    // The robot at the origin facing +x: the left camera is 0.06 m to the left, so the level
    // frame has x = -(y - 0.06) and z = x.
    const double x_L = -(p.pose.y_m - 0.06), z_L = p.pose.x_m;
    double best = 1e9;
    for (const auto& d : people) {
      best = std::min(best, std::hypot(d["x_m"].as<double>() - x_L, d["z_m"].as<double>() - z_L));
      CHECK(std::isfinite(d["orientation_rad"].as<double>()));
      CHECK(d["confidence"].as<double>() > 0.0);
      CHECK(d["chest"]["semi_major_m"].as<double>() > 0.0);
    }
    INFO("person " << p.id);
    CHECK(best <= 0.12);
  }
  CHECK(j["timings_ms"]["total"].as<double>() > 0.0);
  const cv::Mat d = cv::imread(disp.string(), cv::IMREAD_UNCHANGED);
  REQUIRE_FALSE(d.empty());
  CHECK(d.cols == 640);
  CHECK(d.rows == 480);
  CHECK(cv::countNonZero(d) > 640 * 480 / 4);
  const cv::Mat t = cv::imread(top.string(), cv::IMREAD_COLOR);
  REQUIRE_FALSE(t.empty());
  CHECK(t.cols == 500);  // 2 x max_lateral_m (2.5 m) at 100 px/m
  // Red chest ellipses are drawn.
  cv::Mat red;
  cv::inRange(t, cv::Scalar(0, 0, 180), cv::Scalar(60, 60, 255), red);
  CHECK(cv::countNonZero(red) > 100);

  // The same through a calib file and a params file, in text form.
  const fs::path calib = pr.dir / "calib.yaml", params = pr.dir / "params.yaml";
  std::ofstream(calib) << "focal_px: 500\nbaseline_m: 0.12\ncx_px: 319.5\ncy_px: 239.5\n"
                          "camera_height_m: 1.2\ntilt_deg: 0\n";
  std::ofstream(params) << "matcher: sgbm\nsgbm_mode: sgbm_3way\nmax_depth_m: 2.6\n";
  const Run r2 = run("detect --left " + pr.left.string() + " --right " + pr.right.string() +
                     " --calib " + calib.string() + " --params " + params.string());
  INFO(r2.out);
  CHECK(r2.status == 0);
  CHECK(r2.out.find("status ok: 1 people") != std::string::npos);  // the far one is cut off
  // The body-shape keys are read: a head no wider than 5 cm refuses everybody.
  std::ofstream(params)
      << "max_head_width_m: 0.05\nmin_head_width_m: 0\nsplit_min_dip_m: 0.2\nhead_min_cells: 300\n";
  const Run r3 = run("detect --left " + pr.left.string() + " --right " + pr.right.string() +
                     " --calib " + calib.string() + " --params " + params.string());
  INFO(r3.out);
  CHECK(r3.status == 0);
  CHECK(r3.out.find("status ok: 0 people") != std::string::npos);
  CHECK(r3.out.find("not a person: cluster of") != std::string::npos);
  CHECK(r3.out.find(": head_too_wide") != std::string::npos);
  // In JSON, each turned-down cluster with its reason.
  const Run r4 = run("detect --json --left " + pr.left.string() + " --right " + pr.right.string() +
                     " --calib " + calib.string() + " --params " + params.string());
  INFO(r4.out);
  REQUIRE(r4.status == 0);
  const YAML::Node j4 = YAML::Load(r4.out);
  REQUIRE(j4["rejected"].IsSequence());
  CHECK(j4["rejected"].size() == pr.people.size());
  for (const auto& c : j4["rejected"]) {
    CHECK(c["reason"].as<std::string>() == "head_too_wide");
    CHECK(c["head_width_m"].as<double>() > 0.05);
    CHECK(c["cells"].as<int>() > 0);
  }
  CHECK(j["rejected"].IsSequence());
  CHECK(j["rejected"].size() == 0);
}

TEST_CASE("lineup detect refuses bad input with a clear message", "[detect_cli]") {
  const Pair pr = render_pair();
  const std::string pair = " --left " + pr.left.string() + " --right " + pr.right.string();
  SECTION("mismatched image sizes") {
    const fs::path small = pr.dir / "small.png";
    cv::imwrite(small.string(), cv::Mat(240, 320, CV_8UC1, cv::Scalar(7)));
    const Run r = run("detect --json --left " + pr.left.string() + " --right " + small.string());
    INFO(r.out);
    CHECK(r.status == 1);
    CHECK(r.out.find("\"status\":\"bad_input\"") != std::string::npos);
    CHECK(r.out.find("differ in size") != std::string::npos);
  }
  SECTION("not an image") {
    const fs::path junk = pr.dir / "junk.png";
    std::ofstream(junk) << "not a png";
    const Run r = run("detect --left " + junk.string() + " --right " + pr.right.string());
    INFO(r.out);
    CHECK(r.status == 1);
    CHECK(r.out.find(junk.string() + ": cannot be read") != std::string::npos);
  }
  SECTION("unknown calib key, bad parameter") {
    const fs::path calib = pr.dir / "bad_calib.yaml", params = pr.dir / "bad_params.yaml";
    std::ofstream(calib) << "focal_px: 500\nbaseline: 0.12\n";
    const Run r = run("detect" + pair + " --calib " + calib.string());
    INFO(r.out);
    CHECK(r.status == 1);
    CHECK(r.out.find("bad_calib.yaml: baseline: unknown key") != std::string::npos);
    std::ofstream(params) << "num_disparities: 60\n";
    const Run r2 = run("detect" + pair + " --params " + params.string());
    INFO(r2.out);
    CHECK(r2.status == 1);
    CHECK(r2.out.find("num_disparities") != std::string::npos);
    std::ofstream(params) << "max_depht_m: 3\n";
    const Run r3 = run("detect" + pair + " --params " + params.string());
    INFO(r3.out);
    CHECK(r3.status == 1);
    CHECK(r3.out.find("max_depht_m") != std::string::npos);
    std::ofstream(params) << "sgbm_mode: 3way\n";
    const Run r4 = run("detect" + pair + " --params " + params.string());
    INFO(r4.out);
    CHECK(r4.status == 1);
    CHECK(r4.out.find("'sgbm_mode' must be sgbm, hh, sgbm_3way or hh4") != std::string::npos);
  }
}
