// Stereo calibration on synthetic chessboard pairs rendered with a known camera pair
// (cv::projectPoints of the board's outline, cv::warpPerspective of its texture): the recovered
// focal length, principal point and baseline, a low reprojection error, and `lineup calibrate`
// writing a file the stereo backends load.
#include <catch2/catch.hpp>

#include <opencv2/calib3d.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include <array>
#include <cstdio>
#include <filesystem>

#include "lineup/hal/camera/calibration_file.hpp"
#include "lineup/hal/camera/stereo_calibration.hpp"
#include "mono_frames.hpp"
#include "support/temp_dir.hpp"

namespace fs = std::filesystem;
using namespace lineup::hal::camera;
using lineup::test::frame_of;

namespace {

constexpr double kF = 500.0, kCx = 319.5, kCy = 239.5, kBaseline = 0.12, kSquare = 0.04;
constexpr int kW = 640, kH = 480, kCols = 9, kRows = 6;

// The board's texture: (kCols+1) x (kRows+1) squares of kSq px with a white margin of kSq.
constexpr int kSq = 40;
cv::Mat texture() {
  cv::Mat t((kRows + 3) * kSq, (kCols + 3) * kSq, CV_8UC1, cv::Scalar(255));
  for (int r = 0; r <= kRows; ++r)
    for (int c = 0; c <= kCols; ++c)
      if ((r + c) % 2 == 0) t(cv::Rect((c + 1) * kSq, (r + 1) * kSq, kSq, kSq)).setTo(0);
  return t;
}

// Board point (m, in the board plane; origin at the first inner corner) of texture coordinate
// (u, v) (pixel centres at integers).
cv::Point3f board_point(double u, double v) {
  return {static_cast<float>((u + 0.5 - 2 * kSq) * kSquare / kSq), static_cast<float>((v + 0.5 - 2 * kSq) * kSquare / kSq),
          0.0f};
}

// The board seen by a pinhole camera (no distortion) at board pose (rvec, tvec) in its frame;
// rendered at twice the resolution and averaged down, against a grey background.
cv::Mat render(const cv::Mat& tex, const cv::Vec3d& rvec, const cv::Vec3d& tvec) {
  const cv::Matx33d K2(2 * kF, 0, 2 * kCx + 0.5, 0, 2 * kF, 2 * kCy + 0.5, 0, 0, 1);
  const std::vector<cv::Point3f> outline = {board_point(-0.5, -0.5), board_point(tex.cols - 0.5, -0.5),
                                            board_point(tex.cols - 0.5, tex.rows - 0.5),
                                            board_point(-0.5, tex.rows - 0.5)};
  std::vector<cv::Point2f> image;
  cv::projectPoints(outline, rvec, tvec, K2, cv::noArray(), image);
  const std::vector<cv::Point2f> corners = {{-0.5f, -0.5f},
                                            {tex.cols - 0.5f, -0.5f},
                                            {tex.cols - 0.5f, tex.rows - 0.5f},
                                            {-0.5f, tex.rows - 0.5f}};
  cv::Mat big, out;
  cv::warpPerspective(tex, big, cv::getPerspectiveTransform(corners, image), cv::Size(2 * kW, 2 * kH),
                      cv::INTER_LINEAR, cv::BORDER_CONSTANT, cv::Scalar(110));
  cv::resize(big, out, cv::Size(kW, kH), 0, 0, cv::INTER_AREA);
  return out;
}

// Pairs of the board in front of the left camera at varied tilts and distances; the right
// camera is kBaseline along the left one's +x (x_right = x_left - (kBaseline, 0, 0)).
std::vector<std::pair<cv::Mat, cv::Mat>> board_pairs() {
  const cv::Mat tex = texture();
  const cv::Point3d centre(kCols * kSquare / 2 - kSquare / 2, kRows * kSquare / 2 - kSquare / 2, 0);
  struct Pose {
    double rx, ry, rz, x, y, z;
  };
  const std::array<Pose, 10> poses = {{{0.0, 0.0, 0.0, 0.06, 0.0, 1.0},
                                       {0.35, 0.0, 0.05, 0.06, 0.02, 1.1},
                                       {-0.35, 0.0, -0.05, 0.04, -0.02, 1.0},
                                       {0.0, 0.4, 0.0, 0.08, 0.0, 1.2},
                                       {0.0, -0.4, 0.1, 0.03, 0.03, 1.0},
                                       {0.25, 0.3, 0.0, 0.10, 0.05, 1.3},
                                       {-0.25, -0.3, 0.0, 0.0, -0.05, 0.9},
                                       {0.3, -0.25, -0.1, 0.12, -0.04, 1.2},
                                       {-0.2, 0.35, 0.2, 0.05, 0.06, 1.1},
                                       {0.1, 0.1, 0.3, 0.06, 0.0, 0.85}}};
  std::vector<std::pair<cv::Mat, cv::Mat>> out;
  for (const auto& p : poses) {
    const cv::Vec3d rvec(p.rx, p.ry, p.rz);
    cv::Matx33d R;
    cv::Rodrigues(rvec, R);
    const cv::Vec3d c = R * cv::Vec3d(centre.x, centre.y, centre.z);
    const cv::Vec3d t_left = cv::Vec3d(p.x, p.y, p.z) - c;
    const cv::Vec3d t_right = t_left - cv::Vec3d(kBaseline, 0, 0);
    out.emplace_back(render(tex, rvec, t_left), render(tex, rvec, t_right));
  }
  return out;
}

}  // namespace

TEST_CASE("stereo calibration recovers the focal length and baseline of synthetic chessboard pairs") {
  std::vector<LabelledPair> pairs;
  int i = 0;
  for (const auto& [l, r] : board_pairs()) pairs.push_back({"pair " + std::to_string(i++), frame_of(l), frame_of(r)});
  const auto res = calibrate_stereo(pairs, {kCols, kRows, kSquare});
  WARN("calibration: " << res.pairs_used << " pairs, RMS " << res.file.rms_px << " px, fx " << res.file.K1[0]
                       << ", cx " << res.file.K1[2] << ", T " << res.file.T[0] << " " << res.file.T[1] << " "
                       << res.file.T[2] << ", rectified fx " << res.file.P1[0] << " baseline "
                       << rectified(res.file).baseline_m);
  CHECK(res.pairs_used == pairs.size());
  CHECK(res.file.rms_px < 0.3);
  CHECK(res.file.K1[0] == Approx(kF).epsilon(0.01));
  CHECK(res.file.K1[4] == Approx(kF).epsilon(0.01));
  CHECK(res.file.K2[0] == Approx(kF).epsilon(0.01));
  CHECK(std::abs(res.file.K1[2] - kCx) < 3.0);
  CHECK(std::abs(res.file.K1[5] - kCy) < 3.0);
  CHECK(res.file.T[0] == Approx(-kBaseline).epsilon(0.01));
  CHECK(std::abs(res.file.T[1]) < 0.002);
  CHECK(std::abs(res.file.T[2]) < 0.005);  // 3 mm measured: it trades off against cx (2 px off)
  const auto k = rectified(res.file);
  CHECK(k.baseline_m == Approx(kBaseline).epsilon(0.01));
  CHECK(k.fx_px == Approx(kF).epsilon(0.05));
  CHECK(k.width == 640);
}

TEST_CASE("stereo calibration refuses pairs without a board, saying why") {
  const cv::Mat blank(kH, kW, CV_8UC1, cv::Scalar(128));
  std::vector<LabelledPair> pairs;
  for (int i = 0; i < 4; ++i) pairs.push_back({"blank " + std::to_string(i), frame_of(blank), frame_of(blank)});
  REQUIRE_THROWS_WITH(calibrate_stereo(pairs, {kCols, kRows, kSquare}),
                      Catch::Contains("found in both images of 0 pairs, at least 4 are needed") &&
                          Catch::Contains("blank 3: chessboard not found in the left image"));
}

TEST_CASE("lineup calibrate writes the calibration file the stereo backends load and prints the error") {
  const lineup::test::TempDir tmp("calibrate");
  const auto& dir = tmp.path();
  int i = 0;
  for (const auto& [l, r] : board_pairs()) {
    char name[32];
    std::snprintf(name, sizeof name, "_%02d.png", i++);
    cv::imwrite((dir / ("left" + std::string(name))).string(), l);
    cv::imwrite((dir / ("right" + std::string(name))).string(), r);
  }
  const auto out = dir / "stereo.yaml";
  const std::string cmd = std::string(LINEUP_CLI) + " calibrate --dir '" + dir.string() +
                          "' --board 9x6 --square-m 0.04 --out '" + out.string() + "' 2>&1";
  std::string text;
  FILE* p = ::popen(cmd.c_str(), "r");
  REQUIRE(p);
  char buf[512];
  while (std::fgets(buf, sizeof buf, p)) text += buf;
  const int status = ::pclose(p);
  INFO(text);
  CHECK(status == 0);
  CHECK_THAT(text, Catch::Contains("pairs used: 10 of 10") && Catch::Contains("reprojection error (RMS): 0."));
  const auto c = load_calibration_file(out.string());
  CHECK(rectified(c).baseline_m == Approx(kBaseline).epsilon(0.01));

  // Swapped sides: refused (the right camera would be on the left).
  const std::string swapped = std::string(LINEUP_CLI) + " calibrate --left " + (dir / "right_00.png").string() + " " +
                              (dir / "right_01.png").string() + " " + (dir / "right_02.png").string() + " " +
                              (dir / "right_03.png").string() + " --right " + (dir / "left_00.png").string() + " " +
                              (dir / "left_01.png").string() + " " + (dir / "left_02.png").string() + " " +
                              (dir / "left_03.png").string() + " --square-m 0.04 --out " + (dir / "x.yaml").string() +
                              " 2>&1";
  text.clear();
  p = ::popen(swapped.c_str(), "r");
  REQUIRE(p);
  while (std::fgets(buf, sizeof buf, p)) text += buf;
  CHECK(::pclose(p) != 0);
  CHECK_THAT(text, Catch::Contains("left and right swapped?"));
}
