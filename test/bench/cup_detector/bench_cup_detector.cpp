// Cup detector cost per frame (process CPU time, one OpenCV thread asked), at the simulator's
// 160 x 120 holder image and at the 640 x 480 maximum of msg::MonoImage, and the share of the
// 5 Hz camera period it takes. Prints measured numbers only; no target is asserted.
//   lineup_bench_cup_detector [--frames N]
#include <CLI/CLI.hpp>
#include <opencv2/core.hpp>

#include <cstdio>
#include <ctime>
#include <vector>

#include "lineup/cup_detection/change_detector.hpp"
#include "lineup/sim/render/cup_holder.hpp"

int main(int argc, char** argv) {
  CLI::App app{"cup detector: CPU time per frame"};
  int frames = 200;
  app.add_option("--frames", frames, "frames per image size")->check(CLI::PositiveNumber);
  CLI11_PARSE(app, argc, argv);
  cv::setNumThreads(1);
  namespace cd = lineup::cup_detection;
  namespace lr = lineup::sim::render;
  constexpr double kPeriodMs = 200.0;  // 5 Hz
  for (int w : {160, 640}) {
    lr::CupHolderCameraConfig c;
    c.width_px = w;
    c.height_px = w * 3 / 4;
    c.focal_px = 140.0 * w / 160.0;
    std::vector<lr::Image8> images;
    for (int i = 0; i < 10; ++i)
      images.push_back(lr::render_cup_holder(i >= 7, static_cast<std::uint64_t>(i), c));
    cd::ChangeDetector d(cd::DetectorConfig{});
    auto feed = [&](const lr::Image8& im) {
      return d.process({im.width, im.height, im.width, im.data.data()});
    };
    for (int i = 0; i < 3; ++i) feed(images[static_cast<std::size_t>(i)]);
    const std::clock_t c0 = std::clock();
    int present = 0;
    for (int i = 0; i < frames; ++i)
      present += feed(images[3 + static_cast<std::size_t>(i % 7)]).cup_present ? 1 : 0;
    const double ms = 1000.0 * static_cast<double>(std::clock() - c0) / CLOCKS_PER_SEC / frames;
    std::printf(
        "%4d x %3d: %6.2f ms CPU per frame, %5.1f %% of the 5 Hz period (%d of %d frames with a "
        "cup)\n",
        w, w * 3 / 4, ms, 100.0 * ms / kPeriodMs, present, frames);
  }
  return 0;
}
