#include "plot.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <stdexcept>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "bench_people.hpp"

namespace lineup::bench::detection {

namespace {

constexpr int kWidth = 900;
constexpr int kPanelHeight = 260;
constexpr int kLeft = 80, kRight = 20, kTop = 30, kBottom = 40;

std::string fmt(double v) {
  if (std::abs(v) < 1e-9) v = 0.0;  // no "-0"
  char buf[32];
  std::snprintf(buf, sizeof buf, std::abs(v) >= 10 || v == std::round(v) ? "%.0f" : "%.1f", v);
  return buf;
}

// A "nice" tick step for a span.
double tick_step(double span) {
  const double raw = span / 5.0;
  const double p = std::pow(10.0, std::floor(std::log10(raw)));
  for (double m : {1.0, 2.0, 5.0, 10.0}) {
    if (raw <= m * p) return m * p;
  }
  return 10.0 * p;
}

void draw_panel(cv::Mat& img, int y0, const PlotPanel& panel, const std::string& x_label,
                bool last) {
  const auto& s = panel.series;
  double x_lo = s.x.empty() ? 0.0 : s.x.front(), x_hi = s.x.empty() ? 1.0 : s.x.back();
  if (x_hi <= x_lo) {
    x_lo -= 0.5;
    x_hi += 0.5;
  }
  const double pad = 0.05 * (x_hi - x_lo);
  x_lo -= pad;
  x_hi += pad;
  double y_lo = 0.0, y_hi = 0.0;
  for (std::size_t i = 0; i < s.ys.size(); ++i) {
    if (s.ys[i].empty()) continue;
    const double m = mean(s.ys[i]), sd = stddev(s.ys[i]);
    y_lo = std::min({y_lo, m - sd, median(s.ys[i])});
    y_hi = std::max({y_hi, m + sd, median(s.ys[i])});
  }
  if (panel.goal > 0.0) {
    y_hi = std::max(y_hi, panel.goal * 1.1);
    if (panel.goal_signed) y_lo = std::min(y_lo, -panel.goal * 1.1);
  }
  if (y_hi - y_lo < 1e-9) y_hi = y_lo + 1.0;
  const double ypad = 0.08 * (y_hi - y_lo);
  y_hi += ypad;
  if (y_lo < 0.0) y_lo -= ypad;

  const int px0 = kLeft, px1 = kWidth - kRight;
  const int py0 = y0 + kTop, py1 = y0 + kPanelHeight - kBottom;
  auto X = [&](double x) {
    return static_cast<int>(std::lround(px0 + (x - x_lo) / (x_hi - x_lo) * (px1 - px0)));
  };
  auto Y = [&](double y) {
    return static_cast<int>(std::lround(py1 - (y - y_lo) / (y_hi - y_lo) * (py1 - py0)));
  };
  const cv::Scalar black(0, 0, 0), grey(200, 200, 200), blue(180, 80, 20), red(30, 30, 200),
      green(40, 150, 40);
  const auto font = cv::FONT_HERSHEY_SIMPLEX;
  // Grid and ticks.
  const double ys = tick_step(y_hi - y_lo);
  for (double y = std::ceil(y_lo / ys) * ys; y <= y_hi; y += ys) {
    cv::line(img, {px0, Y(y)}, {px1, Y(y)}, grey, 1);
    cv::putText(img, fmt(y), {8, Y(y) + 5}, font, 0.45, black, 1, cv::LINE_AA);
  }
  for (double x : s.x) {
    cv::line(img, {X(x), py1}, {X(x), py1 + 5}, black, 1);
    cv::putText(img, fmt(x), {X(x) - 12, py1 + 20}, font, 0.45, black, 1, cv::LINE_AA);
  }
  if (y_lo < 0.0) cv::line(img, {px0, Y(0.0)}, {px1, Y(0.0)}, black, 1);
  if (panel.goal > 0.0) {
    for (double g : {panel.goal, panel.goal_signed ? -panel.goal : panel.goal}) {
      for (int x = px0; x < px1; x += 12) cv::line(img, {x, Y(g)}, {std::min(x + 6, px1), Y(g)}, green, 1);
    }
  }
  cv::rectangle(img, {px0, py0}, {px1, py1}, black, 1);
  cv::putText(img, panel.title + " (" + panel.y_label + "): mean +-1 sd (bars), median (dots)" +
                       (panel.goal > 0.0 ? ", goal (dashed)" : ""),
              {px0, y0 + 20}, font, 0.5, black, 1, cv::LINE_AA);
  // Means joined, sd bars, medians.
  cv::Point prev(-1, -1);
  for (std::size_t i = 0; i < s.x.size() && i < s.ys.size(); ++i) {
    if (s.ys[i].empty()) continue;
    const double m = mean(s.ys[i]), sd = stddev(s.ys[i]);
    const cv::Point p(X(s.x[i]), Y(m));
    cv::line(img, {p.x, Y(m - sd)}, {p.x, Y(m + sd)}, blue, 2);
    cv::line(img, {p.x - 5, Y(m - sd)}, {p.x + 5, Y(m - sd)}, blue, 2);
    cv::line(img, {p.x - 5, Y(m + sd)}, {p.x + 5, Y(m + sd)}, blue, 2);
    if (prev.x >= 0) cv::line(img, prev, p, blue, 1, cv::LINE_AA);
    cv::circle(img, {p.x, Y(median(s.ys[i]))}, 4, red, cv::FILLED, cv::LINE_AA);
    prev = p;
  }
  if (last) {
    cv::putText(img, x_label, {(px0 + px1) / 2 - 60, py1 + 36}, font, 0.5, black, 1, cv::LINE_AA);
  }
}

}  // namespace

void write_plot(const std::string& path, const std::string& x_label,
                const std::vector<PlotPanel>& panels) {
  const int n = static_cast<int>(panels.size());
  cv::Mat img(std::max(1, n) * kPanelHeight + 10, kWidth, CV_8UC3, cv::Scalar(255, 255, 255));
  for (int i = 0; i < n; ++i) {
    draw_panel(img, i * kPanelHeight, panels[static_cast<std::size_t>(i)], x_label, i == n - 1);
  }
  if (!cv::imwrite(path, img)) throw std::runtime_error("cannot write plot " + path);
}

}  // namespace lineup::bench::detection
