#pragma once
// `lineup detect`: the people detector (lineup::people_detection) on a rectified stereo pair
// read from image files. Prints the detections (text or --json), and can write the disparity
// image and a top-down picture like the paper's Figure 8. See docs/components/people_detector.md.
//
//   lineup detect --left L.png --right R.png [--calib FILE] [--focal-px F] [--baseline-m B]
//                 [--cx-px X] [--cy-px Y] [--camera-height-m H] [--tilt-deg T]
//                 [--params FILE] [--json] [--disparity OUT.png] [--topdown OUT.png]

namespace CLI {
class App;
}

namespace lineup::cli {

// Adds the `detect` subcommand; it runs from its own callback (exit status through
// CLI::RuntimeError), so main() needs only this one call.
void add_detect_command(CLI::App& app);

}  // namespace lineup::cli
