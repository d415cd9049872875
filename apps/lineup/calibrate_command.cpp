#include "calibrate_command.hpp"

#include <CLI/CLI.hpp>

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include <lineup/hal/camera/calibration_file.hpp>
#include <lineup/hal/camera/replay.hpp>
#include <lineup/hal/camera/stereo_calibration.hpp>

namespace lineup::cli {

namespace {

namespace fs = std::filesystem;
namespace cam = lineup::hal::camera;

struct CalibrateOptions {
  std::string dir, board = "9x6", out;
  std::vector<std::string> left, right;
  double square_m = 0.025;
};

// left*.png and right*.png in `dir`, matched by what follows "left" / "right".
void pairs_in_dir(const std::string& dir, std::vector<std::string>& left, std::vector<std::string>& right) {
  std::vector<std::string> lefts;
  for (const auto& e : fs::directory_iterator(dir)) {
    const auto name = e.path().filename().string();
    if (e.is_regular_file() && name.rfind("left", 0) == 0) lefts.push_back(name);
  }
  std::sort(lefts.begin(), lefts.end());
  for (const auto& l : lefts) {
    const auto r = "right" + l.substr(4);
    if (!fs::is_regular_file(fs::path(dir) / r)) throw std::runtime_error(dir + ": " + l + " has no " + r);
    left.push_back((fs::path(dir) / l).string());
    right.push_back((fs::path(dir) / r).string());
  }
  if (left.empty()) throw std::runtime_error(dir + ": no left*.png / right*.png pairs");
}

int run_calibrate(CalibrateOptions o) {
  cam::Chessboard board;
  if (std::sscanf(o.board.c_str(), "%dx%d", &board.inner_cols, &board.inner_rows) != 2)
    throw std::runtime_error("--board '" + o.board + "': expected COLSxROWS of inner corners, e.g. 9x6");
  board.square_m = o.square_m;
  if (!o.dir.empty()) pairs_in_dir(o.dir, o.left, o.right);
  if (o.left.size() != o.right.size())
    throw std::runtime_error(std::to_string(o.left.size()) + " left and " + std::to_string(o.right.size()) +
                             " right images: give them in pairs");
  std::vector<cam::LabelledPair> pairs;
  for (std::size_t i = 0; i < o.left.size(); ++i)
    pairs.push_back({fs::path(o.left[i]).filename().string() + " + " + fs::path(o.right[i]).filename().string(),
                     cam::read_mono(o.left[i]), cam::read_mono(o.right[i])});
  const auto r = cam::calibrate_stereo(pairs, board);
  cam::save_calibration_file(o.out, r.file);
  for (const auto& s : r.skipped) std::printf("skipped %s\n", s.c_str());
  const auto k = cam::rectified(r.file);
  std::printf("pairs used: %zu of %zu\n", r.pairs_used, pairs.size());
  std::printf("reprojection error (RMS): %.4f px (left alone %.4f, right alone %.4f)\n", r.file.rms_px,
              r.left_rms_px, r.right_rms_px);
  std::printf("left: fx %.2f fy %.2f cx %.2f cy %.2f px\n", r.file.K1[0], r.file.K1[4], r.file.K1[2], r.file.K1[5]);
  std::printf("rectified: %ux%u fx %.2f fy %.2f cx %.2f cy %.2f px, baseline %.4f m\n", k.width, k.height, k.fx_px,
              k.fy_px, k.cx_px, k.cy_px, k.baseline_m);
  std::printf("wrote %s\n", o.out.c_str());
  return 0;
}

}  // namespace

void add_calibrate_command(CLI::App& app) {
  auto o = std::make_shared<CalibrateOptions>();
  auto* cmd = app.add_subcommand(
      "calibrate", "stereo calibration from chessboard image pairs: writes the stereo cameras' calibration file");
  auto* dir = cmd->add_option("--dir", o->dir, "directory of left*.png and right*.png pairs")->check(CLI::ExistingDirectory);
  auto* left = cmd->add_option("--left", o->left, "left images")->check(CLI::ExistingFile);
  cmd->add_option("--right", o->right, "right images, in the order of --left")->check(CLI::ExistingFile)->needs(left);
  dir->excludes(left);
  cmd->add_option("--board", o->board, "inner corners, COLSxROWS (default 9x6)");
  cmd->add_option("--square-m", o->square_m, "side of one square, m (default 0.025)")->check(CLI::PositiveNumber);
  cmd->add_option("--out", o->out, "calibration file to write (OpenCV YAML)")->required();
  cmd->callback([o] {
    int rc = 1;
    try {
      if (o->dir.empty() && o->left.empty()) throw std::runtime_error("give --dir or --left/--right");
      rc = run_calibrate(*o);
    } catch (const std::exception& e) {
      std::fprintf(stderr, "lineup calibrate: %s\n", e.what());
      rc = 1;
    }
    std::fflush(stdout);
    if (rc != 0) throw CLI::RuntimeError(rc);
  });
}

}  // namespace lineup::cli
