#pragma once
// Error-bar plots for the accuracy benchmark (OpenCV drawing): per x value, the mean with a bar
// of +-1 standard deviation, and the median as a dot, like the paper's Figures 13-15.

#include <string>
#include <vector>

namespace lineup::bench::detection {

struct PlotSeries {
  std::vector<double> x;                 // one per group, increasing
  std::vector<std::vector<double>> ys;   // the samples of each group
};

struct PlotPanel {
  std::string title;    // e.g. "depth error"
  std::string y_label;  // e.g. "cm"
  PlotSeries series;
  double goal = 0.0;    // drawn as a dashed line when > 0 (and its negative when signed)
  bool goal_signed = false;
};

// Panels stacked vertically in one PNG; x_label under the last. Throws std::runtime_error when
// the file cannot be written.
void write_plot(const std::string& path, const std::string& x_label,
                const std::vector<PlotPanel>& panels);

}  // namespace lineup::bench::detection
