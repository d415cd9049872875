#pragma once
// `lineup calibrate`: stereo calibration from chessboard image pairs. Writes the calibration
// file that the stereo backends (`v4l2`, `replay`) rectify with (docs/hal/cameras.md) and
// prints the reprojection error.
//
//   lineup calibrate (--dir DIR | --left L1 L2 ... --right R1 R2 ...) --board 9x6
//                    --square-m 0.025 --out stereo_calibration.yaml

namespace CLI {
class App;
}

namespace lineup::cli {

void add_calibrate_command(CLI::App& app);

}  // namespace lineup::cli
