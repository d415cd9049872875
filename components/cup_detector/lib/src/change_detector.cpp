#include "lineup/cup_detection/change_detector.hpp"

#include <algorithm>
#include <cmath>
#include <deque>
#include <limits>
#include <stdexcept>
#include <string>
#include <vector>

#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>

namespace lineup::cup_detection {

void DetectorConfig::validate() const {
  auto bad = [](const std::string& field, const std::string& expected) {
    throw std::invalid_argument("cup detector config: " + field + " must be " + expected);
  };
  auto unit = [&](double v, const char* field) {
    if (!(v >= 0.0 && v <= 1.0)) bad(field, "in [0, 1]");
  };
  unit(roi_x, "roi_x");
  unit(roi_y, "roi_y");
  if (!(roi_width > 0.0 && roi_x + roi_width <= 1.0 + 1e-9))
    bad("roi_width", "> 0 with roi_x + roi_width <= 1");
  if (!(roi_height > 0.0 && roi_y + roi_height <= 1.0 + 1e-9))
    bad("roi_height", "> 0 with roi_y + roi_height <= 1");
  if (!(blur_sigma_px >= 0.0 && blur_sigma_px <= 20.0)) bad("blur_sigma_px", "in [0, 20]");
  if (!(noise_floor > 0.0 && noise_floor <= 50.0)) bad("noise_floor", "in (0, 50]");
  if (!(residual_k >= 1.0 && residual_k <= 50.0)) bad("residual_k", "in [1, 50]");
  if (!(full_score_fraction > 0.0 && full_score_fraction <= 1.0))
    bad("full_score_fraction", "in (0, 1]");
  if (!(threshold > 0.0 && threshold <= 1.0)) bad("threshold", "in (0, 1]");
  if (!(release_threshold >= 0.0 && release_threshold < threshold))
    bad("release_threshold", "in [0, threshold)");
  if (debounce_frames < 1 || debounce_frames > 1000) bad("debounce_frames", "in [1, 1000]");
  if (reference_frames < 1 || reference_frames > 100) bad("reference_frames", "in [1, 100]");
  if (rereference_frames < 0) bad("rereference_frames", ">= 0");
}

struct ChangeDetector::Impl {
  DetectorConfig cfg;
  cv::Mat reference;    // CV_32F, ROI size
  cv::Mat accumulator;  // while taking a reference
  int accumulated = 0;
  std::deque<cv::Mat> recent;  // the last quiet frames (for re-referencing)
  int image_width = 0, image_height = 0;
  bool valid = false;
  bool present = false;
  int beyond = 0;  // consecutive frames across the threshold of the other state
  int quiet = 0;   // consecutive empty frames below release_threshold
  std::uint32_t evaluated = 0;

  void restart_reference() {
    valid = false;
    accumulated = 0;
    accumulator.release();
    recent.clear();
    present = false;
    beyond = 0;
    quiet = 0;
    evaluated = 0;
  }

  cv::Rect roi_for(int w, int h) const {
    int x0 = static_cast<int>(std::lround(cfg.roi_x * w));
    int y0 = static_cast<int>(std::lround(cfg.roi_y * h));
    int rw = static_cast<int>(std::lround(cfg.roi_width * w));
    int rh = static_cast<int>(std::lround(cfg.roi_height * h));
    x0 = std::clamp(x0, 0, w - 1);
    y0 = std::clamp(y0, 0, h - 1);
    rw = std::clamp(rw, 1, w - x0);
    rh = std::clamp(rh, 1, h - y0);
    return {x0, y0, rw, rh};
  }

  // Fits ref ~ gain * cur + offset robustly; returns the residuals' robust sigma.
  double fit(const cv::Mat& cur, double& gain, double& offset) const {
    const int n = cur.rows * cur.cols;
    const int stride =
        std::max(1, static_cast<int>(std::ceil(std::sqrt(n / 3000.0))));  // ~3000 samples
    std::vector<float> xs, ys;
    xs.reserve(static_cast<std::size_t>(n / stride + 1));
    ys.reserve(xs.capacity());
    for (int r = 0; r < cur.rows; r += stride) {
      const float* x = cur.ptr<float>(r);
      const float* y = reference.ptr<float>(r);
      for (int c = 0; c < cur.cols; c += stride) {
        if (x[c] >= 250.0f || x[c] <= 3.0f) continue;  // saturated: gain unknown there
        xs.push_back(x[c]);
        ys.push_back(y[c]);
      }
    }
    gain = 1.0;
    offset = 0.0;
    if (xs.size() < 16) return cfg.noise_floor;
    // Least median of squares over a grid of gains (the offset for each gain: the median
    // difference), so that up to half of the ROI may have changed without pulling the fit to a
    // compromise; then least squares on the inliers.
    auto median_inplace = [](std::vector<float>& v) {  // reorders v
      std::nth_element(v.begin(), v.begin() + static_cast<std::ptrdiff_t>(v.size() / 2), v.end());
      return static_cast<double>(v[v.size() / 2]);
    };
    auto median = [&](std::vector<float> v) { return median_inplace(v); };
    std::vector<float> tmp;
    tmp.reserve(xs.size());
    double best_cost = std::numeric_limits<double>::infinity();
    // The cost of gain g over every `step`-th sample (each try is two selections over them).
    auto try_gain = [&](double g, std::size_t step) {
      tmp.clear();
      for (std::size_t i = 0; i < xs.size(); i += step) tmp.push_back(static_cast<float>(ys[i] - g * xs[i]));
      const double b = median_inplace(tmp);  // the order of tmp does not matter below
      for (float& t : tmp) t = static_cast<float>(std::abs(t - b));
      const double cost = median_inplace(tmp);
      if (cost < best_cost) {
        best_cost = cost;
        gain = g;
        offset = b;
      }
    };
    // Coarse (0.2 .. 5 in steps of 5^(1/8)) over every fourth sample, which only centres the
    // search; then fine around the best over all of them (the least squares below refine it
    // further). Per 160 x 120 frame: 0.74 ms with the coarse steps over all samples, 0.50 ms
    // (lineup_bench_cup_detector).
    constexpr std::size_t kCoarseStep = 4;
    for (int k = -8; k <= 8; ++k) try_gain(std::pow(5.0, k / 8.0), kCoarseStep);
    const double coarse = gain;
    best_cost = std::numeric_limits<double>::infinity();  // the fine costs are over all samples
    for (int k = -4; k <= 4; ++k) try_gain(coarse * std::pow(5.0, k / 40.0), 1);
    std::vector<float> abs_r(xs.size());
    auto residuals = [&] {
      for (std::size_t i = 0; i < xs.size(); ++i) {
        abs_r[i] = static_cast<float>(std::abs(gain * xs[i] + offset - ys[i]));
      }
      return std::max(cfg.noise_floor, 1.4826 * median(abs_r));
    };
    double sigma = residuals();
    for (int it = 0; it < 3; ++it) {
      double sx = 0, sy = 0, sxx = 0, sxy = 0, m = 0;
      for (std::size_t i = 0; i < xs.size(); ++i) {
        if (abs_r[i] >= 2.5 * sigma) continue;
        sx += xs[i];
        sy += ys[i];
        sxx += static_cast<double>(xs[i]) * xs[i];
        sxy += static_cast<double>(xs[i]) * ys[i];
        m += 1;
      }
      if (m < 16) break;
      const double var = sxx / m - (sx / m) * (sx / m);
      const double cov = sxy / m - (sx / m) * (sy / m);
      if (var > 1.0) {
        gain = std::clamp(cov / var, 0.2, 5.0);
        offset = sy / m - gain * sx / m;
      } else {  // a flat scene: brightness offset only
        offset = sy / m - gain * sx / m;
      }
      sigma = residuals();
    }
    return sigma;
  }
};

ChangeDetector::ChangeDetector(DetectorConfig config) : impl_(std::make_unique<Impl>()) {
  config.validate();
  impl_->cfg = config;
}
ChangeDetector::~ChangeDetector() = default;
ChangeDetector::ChangeDetector(ChangeDetector&&) noexcept = default;
ChangeDetector& ChangeDetector::operator=(ChangeDetector&&) noexcept = default;

bool ChangeDetector::cup_present() const { return impl_->present; }
bool ChangeDetector::reference_valid() const { return impl_->valid; }
const DetectorConfig& ChangeDetector::config() const { return impl_->cfg; }
void ChangeDetector::take_reference() { impl_->restart_reference(); }

Result ChangeDetector::process(const ImageView& image) {
  if (image.data == nullptr || image.width <= 0 || image.height <= 0) {
    throw std::invalid_argument("cup detector: empty image");
  }
  if (image.step < image.width)
    throw std::invalid_argument("cup detector: image step smaller than its width");
  Impl& s = *impl_;
  const DetectorConfig& cfg = s.cfg;
  if (image.width != s.image_width || image.height != s.image_height) {
    s.image_width = image.width;
    s.image_height = image.height;
    s.restart_reference();
  }
  const cv::Mat full(image.height, image.width, CV_8UC1, const_cast<std::uint8_t*>(image.data),
                     static_cast<std::size_t>(image.step));
  cv::Mat cur;
  full(s.roi_for(image.width, image.height)).convertTo(cur, CV_32F);
  if (cfg.blur_sigma_px > 0.0) cv::GaussianBlur(cur, cur, cv::Size(0, 0), cfg.blur_sigma_px);

  Result out;
  if (!s.valid) {
    if (s.accumulated == 0) s.accumulator = cv::Mat::zeros(cur.size(), CV_32F);
    s.accumulator += cur;
    if (++s.accumulated >= cfg.reference_frames) {
      s.reference = s.accumulator / static_cast<double>(s.accumulated);
      s.valid = true;
      s.accumulated = 0;
      out.reference_taken = true;
    }
    out.reference_valid = s.valid;
    return out;
  }

  double gain = 1.0, offset = 0.0;
  const double sigma = s.fit(cur, gain, offset);
  cv::Mat residual = cur * gain + offset - s.reference;
  cv::Mat changed = cv::abs(residual) > cfg.residual_k * sigma;  // CV_8U, 255 where changed
  cv::morphologyEx(changed, changed, cv::MORPH_OPEN,
                   cv::getStructuringElement(cv::MORPH_RECT, {3, 3}));
  const double fraction =
      static_cast<double>(cv::countNonZero(changed)) / static_cast<double>(changed.total());
  const double score = std::clamp(fraction / cfg.full_score_fraction, 0.0, 1.0);
  ++s.evaluated;

  // Debounce with hysteresis.
  const bool across = s.present ? score < cfg.release_threshold : score > cfg.threshold;
  s.beyond = across ? s.beyond + 1 : 0;
  if (s.beyond >= cfg.debounce_frames) {
    s.present = !s.present;
    s.beyond = 0;
    out.changed = true;
  }

  // Empty and stable for long enough: follow slow lighting drift with a new reference.
  if (!s.present && score < cfg.release_threshold) {
    ++s.quiet;
    s.recent.push_back(cur);
    while (static_cast<int>(s.recent.size()) > cfg.reference_frames) s.recent.pop_front();
  } else {
    s.quiet = 0;
    s.recent.clear();
  }
  out.cup_present = s.present;
  out.reference_valid = true;
  out.change_score = score;
  out.confidence = std::clamp(
      0.5 + (score - cfg.threshold) / (2.0 * (cfg.threshold - cfg.release_threshold)), 0.0, 1.0);
  out.gain = gain;
  out.offset = offset;
  out.frames_evaluated = s.evaluated;
  if (cfg.rereference_frames > 0 && s.quiet >= cfg.rereference_frames) {
    cv::Mat sum = cv::Mat::zeros(cur.size(), CV_32F);
    for (const auto& m : s.recent) sum += m;
    s.reference = sum / static_cast<double>(s.recent.size());
    s.quiet = 0;
    s.recent.clear();
    s.evaluated = 0;
    out.reference_taken = true;
  }
  return out;
}

}  // namespace lineup::cup_detection
