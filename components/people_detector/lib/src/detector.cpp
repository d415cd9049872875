#include "lineup/people_detection/detector.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>
#include <stdexcept>
#include <string>
#include <utility>

#include "disparity.hpp"

namespace lineup::people_detection {

namespace {

constexpr double kPi = 3.14159265358979323846;
using Clock = std::chrono::steady_clock;

void require(bool ok, const char* field, const char* expected) {
  if (!ok) {
    throw std::invalid_argument(std::string("DetectorConfig.") + field + ": expected " + expected);
  }
}

bool finite_positive(double v) { return std::isfinite(v) && v > 0.0; }

struct Point2 {
  double x = 0.0;  // level frame x
  double z = 0.0;  // level frame z (forward)
};

// One Hough fit: centre, orientation of the major axis and normalised score.
struct HoughFit {
  bool ok = false;
  double x = 0.0;
  double z = 0.0;
  double angle_rad = 0.0;
  double score = 0.0;
};

// Separable Gaussian blur of a w x h float plane, in place (tmp is scratch).
void blur(std::vector<float>& plane, std::vector<float>& tmp, int w, int h,
          const std::vector<float>& kernel) {
  const int r = static_cast<int>(kernel.size() / 2);
  tmp.assign(plane.size(), 0.0f);
  for (int y = 0; y < h; ++y) {
    const float* in = plane.data() + static_cast<std::size_t>(y) * w;
    float* out = tmp.data() + static_cast<std::size_t>(y) * w;
    for (int x = 0; x < w; ++x) {
      const float v = in[x];
      if (v == 0.0f) continue;
      const int k0 = std::max(-r, -x);
      const int k1 = std::min(r, w - 1 - x);
      for (int k = k0; k <= k1; ++k) out[x + k] += v * kernel[static_cast<std::size_t>(k + r)];
    }
  }
  std::fill(plane.begin(), plane.end(), 0.0f);
  for (int y = 0; y < h; ++y) {
    const float* in = tmp.data() + static_cast<std::size_t>(y) * w;
    const int k0 = std::max(-r, -y);
    const int k1 = std::min(r, h - 1 - y);
    for (int k = k0; k <= k1; ++k) {
      float* out = plane.data() + static_cast<std::size_t>(y + k) * w;
      const float kk = kernel[static_cast<std::size_t>(k + r)];
      for (int x = 0; x < w; ++x) out[x] += in[x] * kk;
    }
  }
}

// Parabolic sub-step of a peak from its two neighbours, in [-0.5, 0.5].
double peak_offset(double lo, double mid, double hi) {
  const double den = lo - 2.0 * mid + hi;
  if (!(den < 0.0)) return 0.0;
  return std::clamp(0.5 * (lo - hi) / den, -0.5, 0.5);
}

// The paper's modified Hough transform for an ellipse of fixed semi-axes a >= b (a circle when
// a == b and planes == 1). Each data point p votes, in every orientation plane, for the centres
// c = p - e(phi) of the ellipses through it, but only along the arc of those ellipses that the
// camera at the origin can see at p (outward normal towards the camera: n(phi) . p < 0), so the
// body always lies behind the data. Votes are weighted by arc length and the planes blurred by a
// Gaussian of sigma (the widened rims, heaviest at their centre line).
HoughFit hough_fit(const std::vector<Point2>& pts, double a, double b, int planes, double cell,
                   double sigma, std::vector<float>& acc, std::vector<float>& tmp,
                   std::vector<float>& kernel) {
  HoughFit fit;
  if (pts.empty()) return fit;
  double min_x = pts[0].x, max_x = pts[0].x, min_z = pts[0].z, max_z = pts[0].z;
  for (const auto& p : pts) {
    min_x = std::min(min_x, p.x);
    max_x = std::max(max_x, p.x);
    min_z = std::min(min_z, p.z);
    max_z = std::max(max_z, p.z);
  }
  const double margin = a + 3.0 * sigma + 2.0 * cell;
  const double x0 = min_x - margin;
  const double z0 = min_z - margin;
  const int w = static_cast<int>(std::ceil((max_x - min_x + 2.0 * margin) / cell)) + 1;
  const int h = static_cast<int>(std::ceil((max_z - min_z + 2.0 * margin) / cell)) + 1;
  const std::size_t plane_size = static_cast<std::size_t>(w) * static_cast<std::size_t>(h);
  acc.assign(plane_size * static_cast<std::size_t>(planes), 0.0f);

  const double sigma_cells = sigma / cell;
  const int kr = std::max(1, static_cast<int>(std::ceil(3.0 * sigma_cells)));
  kernel.resize(static_cast<std::size_t>(2 * kr + 1));
  for (int k = -kr; k <= kr; ++k) {
    kernel[static_cast<std::size_t>(k + kr)] =
        static_cast<float>(std::exp(-0.5 * k * k / (sigma_cells * sigma_cells)));
  }
  const float ksum = std::accumulate(kernel.begin(), kernel.end(), 0.0f);
  for (auto& k : kernel) k /= ksum;

  // Samples along the rim every ~cell (the blur of sigma >= cell closes the gaps).
  const double perimeter = kPi * (3.0 * (a + b) - std::sqrt((3.0 * a + b) * (a + 3.0 * b)));
  const int n_phi = std::max(32, static_cast<int>(std::ceil(perimeter / cell)));
  const double dphi = 2.0 * kPi / n_phi;

  std::vector<float> peaks(static_cast<std::size_t>(planes), 0.0f);
  std::vector<std::size_t> peak_at(static_cast<std::size_t>(planes), 0);
  for (int k = 0; k < planes; ++k) {
    const double theta = k * kPi / planes;
    const double ux = std::cos(theta), uz = std::sin(theta);  // major axis
    const double vx = -uz, vz = ux;                           // minor axis
    float* plane = acc.data() + plane_size * static_cast<std::size_t>(k);
    for (int i = 0; i < n_phi; ++i) {
      const double phi = i * dphi;
      const double c = std::cos(phi), s = std::sin(phi);
      const double ex = a * c * ux + b * s * vx;
      const double ez = a * c * uz + b * s * vz;
      const double nx = c / a * ux + s / b * vx;
      const double nz = c / a * uz + s / b * vz;
      const double tx = -a * s * ux + b * c * vx;  // de/dphi
      const double tz = -a * s * uz + b * c * vz;
      const auto weight = static_cast<float>(std::hypot(tx, tz) * dphi / cell);
      for (const auto& p : pts) {
        if (nx * p.x + nz * p.z >= 0.0) continue;  // that rim point faces away from the camera
        const int gx = static_cast<int>(std::lround((p.x - ex - x0) / cell));
        const int gz = static_cast<int>(std::lround((p.z - ez - z0) / cell));
        if (gx < 0 || gz < 0 || gx >= w || gz >= h) continue;
        plane[static_cast<std::size_t>(gz) * w + gx] += weight;
      }
    }
    std::vector<float> view(plane, plane + plane_size);
    blur(view, tmp, w, h, kernel);
    std::copy(view.begin(), view.end(), plane);
    const auto it = std::max_element(view.begin(), view.end());
    peaks[static_cast<std::size_t>(k)] = *it;
    peak_at[static_cast<std::size_t>(k)] = static_cast<std::size_t>(it - view.begin());
  }
  const auto best_it = std::max_element(peaks.begin(), peaks.end());
  const int best = static_cast<int>(best_it - peaks.begin());
  const float peak = *best_it;
  if (!(peak > 0.0f)) return fit;
  const std::size_t at = peak_at[static_cast<std::size_t>(best)];
  const int gx = static_cast<int>(at % static_cast<std::size_t>(w));
  const int gz = static_cast<int>(at / static_cast<std::size_t>(w));
  const float* plane = acc.data() + plane_size * static_cast<std::size_t>(best);
  auto val = [&](int x, int z) {
    if (x < 0 || z < 0 || x >= w || z >= h) return 0.0;
    return static_cast<double>(plane[static_cast<std::size_t>(z) * w + x]);
  };
  const double dx = peak_offset(val(gx - 1, gz), peak, val(gx + 1, gz));
  const double dz = peak_offset(val(gx, gz - 1), peak, val(gx, gz + 1));
  double dk = 0.0;
  if (planes >= 3) {
    const auto lo = peaks[static_cast<std::size_t>((best + planes - 1) % planes)];
    const auto hi = peaks[static_cast<std::size_t>((best + 1) % planes)];
    dk = peak_offset(lo, peak, hi);
  }
  fit.ok = true;
  fit.x = x0 + (gx + dx) * cell;
  fit.z = z0 + (gz + dz) * cell;
  double angle = (best + dk) * kPi / planes;
  if (angle < 0.0) angle += kPi;
  if (angle >= kPi) angle -= kPi;
  fit.angle_rad = angle;
  // A curve of unit weight per cell, blurred, peaks at 1 / (sqrt(2 pi) sigma_cells): the score is
  // ~1 when every point lies on the best ellipse's visible rim.
  fit.score = peak * std::sqrt(2.0 * kPi) * sigma_cells / static_cast<double>(pts.size());
  return fit;
}

// Union-find over cell indices.
int find_root(std::vector<int>& parent, int i) {
  while (parent[static_cast<std::size_t>(i)] != i) {
    parent[static_cast<std::size_t>(i)] =
        parent[static_cast<std::size_t>(parent[static_cast<std::size_t>(i)])];
    i = parent[static_cast<std::size_t>(i)];
  }
  return i;
}

}  // namespace

void DetectorConfig::validate() const {
  const auto& d = disparity;
  require(d.matcher == MatcherKind::kSgbm || d.matcher == MatcherKind::kBm, "disparity.matcher",
          "sgbm or bm");
  require(d.num_disparities > 0 && d.num_disparities % 16 == 0 && d.num_disparities <= 512,
          "disparity.num_disparities", "a multiple of 16 in 16..512");
  const int bs_min = d.matcher == MatcherKind::kBm ? 5 : 1;
  require(d.block_size_px % 2 == 1 && d.block_size_px >= bs_min && d.block_size_px <= 21,
          "disparity.block_size_px", "odd, 1..21 (5..21 for bm)");
  require(d.uniqueness_ratio_pct >= 0 && d.uniqueness_ratio_pct <= 100,
          "disparity.uniqueness_ratio_pct", "0..100");
  require(d.speckle_window_px >= 0, "disparity.speckle_window_px", ">= 0");
  require(d.speckle_range_px >= 0, "disparity.speckle_range_px", ">= 0");
  require(d.sgbm_mode == SgbmMode::kSgbm || d.sgbm_mode == SgbmMode::kHh ||
              d.sgbm_mode == SgbmMode::kSgbm3Way || d.sgbm_mode == SgbmMode::kHh4,
          "disparity.sgbm_mode", "sgbm, hh, sgbm_3way or hh4");
  require(d.min_disparity_px >= 0 && d.min_disparity_px <= 256, "disparity.min_disparity_px",
          "0..256 px");
  require(d.downscale == 1 || d.downscale == 2, "disparity.downscale", "1 or 2");
  require(cell_m >= 0.002 && cell_m <= 0.05, "cell_m", "0.002..0.05 m");
  require(finite_positive(max_lateral_m) && max_lateral_m <= 20.0, "max_lateral_m",
          "0..20 m");
  require(std::isfinite(min_height_m) && std::isfinite(max_height_m) &&
              max_height_m > min_height_m + 0.5 && max_height_m <= 5.0,
          "max_height_m", "> min_height_m + 0.5 m and <= 5 m");
  require(finite_positive(min_depth_m) && std::isfinite(max_depth_m) &&
              max_depth_m > min_depth_m && max_depth_m <= 20.0,
          "max_depth_m", "> min_depth_m > 0 and <= 20 m");
  require(std::isfinite(cell_merge_gap_m) && cell_merge_gap_m >= 0.0, "cell_merge_gap_m",
          ">= 0 m");
  require(finite_positive(smoothing_gap_m), "smoothing_gap_m", "> 0 m");
  require(fill_min_neighbours >= 1 && fill_min_neighbours <= 9, "fill_min_neighbours",
          "1..8 (9 = never fill)");
  require(cluster_link_m >= cell_m && cluster_link_m <= 10.0 * cell_m, "cluster_link_m",
          "cell_m..10 cell_m");
  require(min_cluster_cells >= 1, "min_cluster_cells", ">= 1");
  require(std::isfinite(min_person_top_m) && std::isfinite(max_person_top_m) &&
              max_person_top_m > min_person_top_m,
          "max_person_top_m", "> min_person_top_m");
  require(finite_positive(neck_search_from_m) && std::isfinite(neck_search_to_m) &&
              neck_search_to_m > neck_search_from_m,
          "neck_search_to_m", "> neck_search_from_m > 0");
  require(finite_positive(chest_below_neck_m), "chest_below_neck_m", "> 0 m");
  require(std::isfinite(slice_half_height_m) && slice_half_height_m >= 0.0,
          "slice_half_height_m", ">= 0 m");
  require(min_slice_points >= 3, "min_slice_points", ">= 3");
  require(finite_positive(max_slice_width_m), "max_slice_width_m", "> 0 m");
  require(finite_positive(chest_semi_minor_m) && std::isfinite(chest_semi_major_m) &&
              chest_semi_major_m >= chest_semi_minor_m && chest_semi_major_m <= 1.0,
          "chest_semi_major_m", ">= chest_semi_minor_m > 0 and <= 1 m");
  require(orientation_planes >= 1 && orientation_planes <= 180, "orientation_planes", "1..180");
  require(finite_positive(rim_sigma_m) && rim_sigma_m <= 0.1, "rim_sigma_m", "0..0.1 m");
  require(finite_positive(head_radius_m) && head_radius_m <= 0.3, "head_radius_m", "0..0.3 m");
  require(min_head_points >= 1, "min_head_points", ">= 1");
  require(std::isfinite(min_chest_score) && min_chest_score >= 0.0, "min_chest_score", ">= 0");
}

struct PeopleDetector::Impl {
  DetectorConfig config;
  detail::DisparityMatcher matcher;
  DisparityImage disparity;
  // Distance map scratch.
  std::vector<int> pixel_cell;
  std::vector<float> pixel_depth;
  std::vector<float> cell_min;
  std::vector<float> cell_sum;
  std::vector<int> cell_count;
  std::vector<float> map;
  std::vector<int> parent;
  std::vector<int> label;
  std::vector<float> acc, tmp, kernel;

  explicit Impl(DetectorConfig c) : config(std::move(c)), matcher(config.disparity) {}

  void run(const DisparityImage& disp, const StereoGeometry& g, const CameraLevel& level,
           DetectionResult& result);
};

PeopleDetector::PeopleDetector(DetectorConfig config) {
  config.validate();
  impl_ = std::make_unique<Impl>(std::move(config));
}
PeopleDetector::~PeopleDetector() = default;
PeopleDetector::PeopleDetector(PeopleDetector&&) noexcept = default;
PeopleDetector& PeopleDetector::operator=(PeopleDetector&&) noexcept = default;

const DetectorConfig& PeopleDetector::config() const { return impl_->config; }

namespace {

std::string check_image(const MonoImageView& im, const char* name) {
  if (im.width_px <= 0 || im.height_px <= 0) return std::string(name) + " image is empty";
  if (im.width_px > 16384 || im.height_px > 16384) return std::string(name) + " image too large";
  if (im.data.size() !=
      static_cast<std::size_t>(im.width_px) * static_cast<std::size_t>(im.height_px)) {
    return std::string(name) + " image data size does not match width x height";
  }
  return {};
}

std::string check_geometry(const StereoGeometry& g, const CameraLevel& level) {
  if (!finite_positive(g.focal_px)) return "focal_px must be finite and > 0";
  if (!finite_positive(g.baseline_m)) return "baseline_m must be finite and > 0";
  if (!std::isfinite(g.cx_px) || !std::isfinite(g.cy_px)) return "principal point not finite";
  if (!std::isfinite(level.height_m) || !std::isfinite(level.tilt_rad) ||
      std::abs(level.tilt_rad) > 1.5) {
    return "camera level: height_m finite, |tilt_rad| <= 1.5 expected";
  }
  return {};
}

}  // namespace

DisparityImage PeopleDetector::compute_disparity(const MonoImageView& left,
                                                 const MonoImageView& right,
                                                 DetectionResult* result) {
  DisparityImage out;
  std::string reason = check_image(left, "left");
  if (reason.empty()) reason = check_image(right, "right");
  if (reason.empty() &&
      (left.width_px != right.width_px || left.height_px != right.height_px)) {
    reason = "left and right images differ in size";
  }
  const auto& dc = impl_->config.disparity;
  if (reason.empty() &&
      (left.width_px / dc.downscale <= dc.min_disparity_px + dc.num_disparities + dc.block_size_px ||
       left.height_px / dc.downscale < dc.block_size_px)) {
    reason = "images too small for num_disparities and block_size_px";
  }
  if (!reason.empty()) {
    if (result != nullptr) {
      result->status = Status::kBadInput;
      result->reason = reason;
    }
    return out;
  }
  if (!impl_->matcher.compute(left, right, out, reason)) {
    if (result != nullptr) {
      result->status = Status::kMatcherFailed;
      result->reason = reason;
    }
    return {};
  }
  return out;
}

DetectionResult PeopleDetector::detect(const MonoImageView& left, const MonoImageView& right,
                                       const StereoGeometry& geometry, const CameraLevel& level) {
  DetectionResult result;
  const auto t0 = Clock::now();
  const std::string reason = check_geometry(geometry, level);
  if (!reason.empty()) {
    result.status = Status::kBadInput;
    result.reason = reason;
    return result;
  }
  impl_->disparity = compute_disparity(left, right, &result);
  const auto t1 = Clock::now();
  result.timings.disparity = t1 - t0;
  if (result.status != Status::kOk) return result;
  impl_->run(impl_->disparity, geometry, level, result);
  result.timings.total = Clock::now() - t0;
  return result;
}

DetectionResult PeopleDetector::detect(const DisparityImage& disparity,
                                       const StereoGeometry& geometry, const CameraLevel& level) {
  DetectionResult result;
  const auto t0 = Clock::now();
  std::string reason = check_geometry(geometry, level);
  if (reason.empty() &&
      (disparity.width_px <= 0 || disparity.height_px <= 0 || disparity.width_px > 16384 ||
       disparity.height_px > 16384 ||
       disparity.disparity_px.size() != static_cast<std::size_t>(disparity.width_px) *
                                            static_cast<std::size_t>(disparity.height_px))) {
    reason = "disparity image empty or its data size does not match width x height";
  }
  if (!reason.empty()) {
    result.status = Status::kBadInput;
    result.reason = reason;
    return result;
  }
  impl_->run(disparity, geometry, level, result);
  result.timings.total = Clock::now() - t0;
  return result;
}

void PeopleDetector::Impl::run(const DisparityImage& disp, const StereoGeometry& g,
                               const CameraLevel& level, DetectionResult& result) {
  const DetectorConfig& c = config;
  const int W = disp.width_px;
  const int H = disp.height_px;
  const double f = g.focal_px;
  const double cx = g.cx_px < 0.0 ? (W - 1) / 2.0 : g.cx_px;
  const double cy = g.cy_px < 0.0 ? (H - 1) / 2.0 : g.cy_px;
  const double fb = f * g.baseline_m;
  const double ct = std::cos(level.tilt_rad);
  const double st = std::sin(level.tilt_rad);
  const double cell = c.cell_m;
  const int nx = static_cast<int>(std::ceil(2.0 * c.max_lateral_m / cell));
  const int nh = static_cast<int>(std::ceil((c.max_height_m - c.min_height_m) / cell));
  const std::size_t n_cells = static_cast<std::size_t>(nx) * static_cast<std::size_t>(nh);
  auto x_of = [&](int ix) { return -c.max_lateral_m + (ix + 0.5) * cell; };
  auto h_of = [&](int ih) { return c.min_height_m + (ih + 0.5) * cell; };

  // 2. Distance map: cell (ix, ih) = ih * nx + ix holds a depth (0 = empty).
  auto t = Clock::now();
  const std::size_t n_px = static_cast<std::size_t>(W) * static_cast<std::size_t>(H);
  pixel_cell.assign(n_px, -1);
  pixel_depth.assign(n_px, 0.0f);
  cell_min.assign(n_cells, std::numeric_limits<float>::infinity());
  for (int v = 0; v < H; ++v) {
    for (int u = 0; u < W; ++u) {
      const std::size_t i = static_cast<std::size_t>(v) * W + u;
      const float d = disp.disparity_px[i];
      if (!(d > 0.0f) || !std::isfinite(d)) continue;
      const double z = fb / d;  // equation (1): y_i = b f / d
      const double x = (u - cx) * z / f;
      const double y = (v - cy) * z / f;
      const double yl = y * ct + z * st;
      const double zl = -y * st + z * ct;
      const double hgt = level.height_m - yl;
      if (zl < c.min_depth_m || zl > c.max_depth_m || hgt < c.min_height_m ||
          hgt >= c.max_height_m || std::abs(x) >= c.max_lateral_m) {
        continue;
      }
      const int ix = std::clamp(static_cast<int>((x + c.max_lateral_m) / cell), 0, nx - 1);
      const int ih = std::clamp(static_cast<int>((hgt - c.min_height_m) / cell), 0, nh - 1);
      const int ci = ih * nx + ix;
      pixel_cell[i] = ci;
      pixel_depth[i] = static_cast<float>(zl);
      auto& m = cell_min[static_cast<std::size_t>(ci)];
      m = std::min(m, static_cast<float>(zl));
    }
  }
  cell_sum.assign(n_cells, 0.0f);
  cell_count.assign(n_cells, 0);
  for (std::size_t i = 0; i < n_px; ++i) {
    const int ci = pixel_cell[i];
    if (ci < 0) continue;
    const auto cu = static_cast<std::size_t>(ci);
    if (pixel_depth[i] - cell_min[cu] <= static_cast<float>(c.cell_merge_gap_m)) {
      cell_sum[cu] += pixel_depth[i];
      ++cell_count[cu];
    }
  }
  std::vector<float>& raw = cell_min;  // reused: the raw map
  for (std::size_t i = 0; i < n_cells; ++i) {
    raw[i] = cell_count[i] > 0 ? cell_sum[i] / static_cast<float>(cell_count[i]) : 0.0f;
  }
  result.timings.distance_map = Clock::now() - t;

  // 3. Smoothing.
  t = Clock::now();
  map.assign(n_cells, 0.0f);
  const auto gap = static_cast<float>(c.smoothing_gap_m);
  int filled = 0;
  for (int ih = 0; ih < nh; ++ih) {
    for (int ix = 0; ix < nx; ++ix) {
      const std::size_t i = static_cast<std::size_t>(ih) * nx + ix;
      const float centre = raw[i];
      float nb[8];
      int n_nb = 0;
      for (int dh = -1; dh <= 1; ++dh) {
        const int jh = ih + dh;
        if (jh < 0 || jh >= nh) continue;
        for (int dx = -1; dx <= 1; ++dx) {
          const int jx = ix + dx;
          if ((dx == 0 && dh == 0) || jx < 0 || jx >= nx) continue;
          const float vj = raw[static_cast<std::size_t>(jh) * nx + jx];
          if (vj > 0.0f) nb[n_nb++] = vj;
        }
      }
      if (n_nb == 0) {
        map[i] = 0.0f;  // an isolated point is noise
        continue;
      }
      // Reference: the cell itself, or for a hole the nearest neighbour (the front surface).
      const float ref = centre > 0.0f ? centre : *std::min_element(nb, nb + n_nb);
      float sum = 0.0f;
      int n = 0;
      for (int k = 0; k < n_nb; ++k) {
        if (std::abs(nb[k] - ref) <= gap) {
          sum += nb[k];
          ++n;
        }
      }
      if (centre > 0.0f) {
        map[i] = n > 0 ? sum / static_cast<float>(n) : centre;
      } else {
        map[i] = n >= c.fill_min_neighbours ? sum / static_cast<float>(n) : 0.0f;
      }
      if (map[i] > 0.0f) ++filled;
    }
  }
  result.map_cells = filled;
  result.timings.smoothing = Clock::now() - t;

  // 4. Clustering: union-find over cells within cluster_link_m in 3-D (a forward half of the
  // neighbourhood of radius link / cell).
  t = Clock::now();
  parent.resize(n_cells);
  std::iota(parent.begin(), parent.end(), 0);
  const int rad = std::max(1, static_cast<int>(std::floor(c.cluster_link_m / cell)));
  struct Offset {
    int dx, dh;
    double planar2;
  };
  std::vector<Offset> offsets;
  const double link2 = c.cluster_link_m * c.cluster_link_m;
  for (int dh = 0; dh <= rad; ++dh) {
    for (int dx = -rad; dx <= rad; ++dx) {
      if (dh == 0 && dx <= 0) continue;
      const double p2 = (dx * dx + dh * dh) * cell * cell;
      if (p2 <= link2) offsets.push_back({dx, dh, p2});
    }
  }
  for (int ih = 0; ih < nh; ++ih) {
    for (int ix = 0; ix < nx; ++ix) {
      const int i = ih * nx + ix;
      const float zi = map[static_cast<std::size_t>(i)];
      if (zi <= 0.0f) continue;
      for (const auto& o : offsets) {
        const int jx = ix + o.dx;
        const int jh = ih + o.dh;
        if (jx < 0 || jx >= nx || jh >= nh) continue;
        const int j = jh * nx + jx;
        const float zj = map[static_cast<std::size_t>(j)];
        if (zj <= 0.0f) continue;
        const double dz = zj - zi;
        if (o.planar2 + dz * dz > link2) continue;
        const int ri = find_root(parent, i);
        const int rj = find_root(parent, j);
        if (ri != rj) parent[static_cast<std::size_t>(std::max(ri, rj))] = std::min(ri, rj);
      }
    }
  }
  // Sizes, then cluster indices for the big ones.
  std::vector<int> size(n_cells, 0);
  label.assign(n_cells, -1);
  for (std::size_t i = 0; i < n_cells; ++i) {
    if (map[i] > 0.0f) ++size[static_cast<std::size_t>(find_root(parent, static_cast<int>(i)))];
  }
  std::vector<int> root_to_cluster(n_cells, -1);
  int n_clusters = 0;
  for (std::size_t i = 0; i < n_cells; ++i) {
    if (size[i] >= c.min_cluster_cells && parent[i] == static_cast<int>(i)) {
      root_to_cluster[i] = n_clusters++;
    }
  }
  // Per cluster and row: extent and count.
  struct Row {
    int min_ix = std::numeric_limits<int>::max();
    int max_ix = -1;
    int count = 0;
  };
  std::vector<std::vector<Row>> rows(static_cast<std::size_t>(n_clusters),
                                     std::vector<Row>(static_cast<std::size_t>(nh)));
  std::vector<int> cells_of(static_cast<std::size_t>(n_clusters), 0);
  for (int ih = 0; ih < nh; ++ih) {
    for (int ix = 0; ix < nx; ++ix) {
      const auto i = static_cast<std::size_t>(ih) * nx + ix;
      if (map[i] <= 0.0f) continue;
      const int k =
          root_to_cluster[static_cast<std::size_t>(find_root(parent, static_cast<int>(i)))];
      if (k < 0) continue;
      label[i] = k;
      Row& r = rows[static_cast<std::size_t>(k)][static_cast<std::size_t>(ih)];
      r.min_ix = std::min(r.min_ix, ix);
      r.max_ix = std::max(r.max_ix, ix);
      ++r.count;
      ++cells_of[static_cast<std::size_t>(k)];
    }
  }
  result.clusters = n_clusters;
  result.timings.clustering = Clock::now() - t;

  // 5. Body levels per cluster, 6. Hough fits, 7. orientation.
  std::chrono::nanoseconds levels_time{0};
  std::chrono::nanoseconds hough_time{0};
  auto slice = [&](int k, double level_h) {
    std::vector<Point2> pts;
    const int ih0 = std::max(0, static_cast<int>(std::floor(
                                    (level_h - c.slice_half_height_m - c.min_height_m) / cell)));
    const int ih1 = std::min(nh - 1, static_cast<int>(std::floor(
                                         (level_h + c.slice_half_height_m - c.min_height_m) / cell)));
    for (int ih = ih0; ih <= ih1; ++ih) {
      const Row& r = rows[static_cast<std::size_t>(k)][static_cast<std::size_t>(ih)];
      if (r.count == 0) continue;
      for (int ix = r.min_ix; ix <= r.max_ix; ++ix) {
        const auto i = static_cast<std::size_t>(ih) * nx + ix;
        if (label[i] == k) pts.push_back({x_of(ix), map[i]});
      }
    }
    return pts;
  };
  for (int k = 0; k < n_clusters; ++k) {
    t = Clock::now();
    const auto& cr = rows[static_cast<std::size_t>(k)];
    int top = -1;
    for (int ih = nh - 1; ih >= 0; --ih) {
      if (cr[static_cast<std::size_t>(ih)].count > 0) {
        top = ih;
        break;
      }
    }
    if (top < 0) continue;
    const double top_h = h_of(top);
    // Clipped by the top of the map (a wall or the ceiling) or out of the person range.
    if (top >= nh - 2 || top_h < c.min_person_top_m || top_h > c.max_person_top_m) {
      levels_time += Clock::now() - t;
      continue;
    }
    // Neck: the narrowest row (3-row mean of the extents) in the search window.
    const int from = top - static_cast<int>(std::lround(c.neck_search_from_m / cell));
    const int to = std::max(1, top - static_cast<int>(std::lround(c.neck_search_to_m / cell)));
    auto width = [&](int ih) {
      const Row& r = cr[static_cast<std::size_t>(ih)];
      return r.count >= 2 ? static_cast<double>(r.max_ix - r.min_ix + 1)
                          : std::numeric_limits<double>::infinity();
    };
    int neck = -1;
    double best_w = std::numeric_limits<double>::infinity();
    for (int ih = from; ih >= to; --ih) {
      if (ih + 1 >= nh) continue;
      const double w3 = (width(ih - 1) + width(ih) + width(ih + 1)) / 3.0;
      if (w3 < best_w) {
        best_w = w3;
        neck = ih;
      }
    }
    if (neck < 0) {
      levels_time += Clock::now() - t;
      continue;
    }
    const double neck_h = h_of(neck);
    const double nose_h = 0.5 * (top_h + neck_h);
    const double chest_h = neck_h - c.chest_below_neck_m;
    std::vector<Point2> chest_pts = slice(k, chest_h);
    std::vector<Point2> head_pts = slice(k, nose_h);
    levels_time += Clock::now() - t;
    if (static_cast<int>(chest_pts.size()) < c.min_slice_points) continue;
    double sx0 = chest_pts[0].x, sx1 = chest_pts[0].x;
    for (const auto& p : chest_pts) {
      sx0 = std::min(sx0, p.x);
      sx1 = std::max(sx1, p.x);
    }
    if (sx1 - sx0 > c.max_slice_width_m) continue;

    t = Clock::now();
    const HoughFit chest =
        hough_fit(chest_pts, c.chest_semi_major_m, c.chest_semi_minor_m, c.orientation_planes,
                  cell, c.rim_sigma_m, acc, tmp, kernel);
    HoughFit head;
    if (static_cast<int>(head_pts.size()) >= c.min_head_points) {
      head = hough_fit(head_pts, c.head_radius_m, c.head_radius_m, 1, cell, c.rim_sigma_m, acc,
                       tmp, kernel);
    }
    hough_time += Clock::now() - t;
    if (!chest.ok || !(chest.score >= c.min_chest_score)) continue;

    Detection det;
    det.x_m = chest.x;
    det.z_m = chest.z;
    const double yl = level.height_m - chest_h;
    det.p_C_x_m = chest.x;
    det.p_C_y_m = yl * ct - chest.z * st;
    det.p_C_z_m = yl * st + chest.z * ct;
    det.height_m = top_h;
    det.neck_height_m = neck_h;
    det.chest_height_m = chest_h;
    det.chest = {chest.x, chest.z, c.chest_semi_major_m, c.chest_semi_minor_m, chest.angle_rad,
                 chest.score};
    // The minor axis, then its sign from the head's offset.
    double fx = -std::sin(chest.angle_rad);
    double fz = std::cos(chest.angle_rad);
    if (head.ok) {
      det.head = {true, head.x, head.z, c.head_radius_m, head.score};
      const double along = (head.x - chest.x) * fx + (head.z - chest.z) * fz;
      if (along < 0.0) {
        fx = -fx;
        fz = -fz;
      }
      // Full confidence at an offset of 3 cm (the head juts ~3 cm forward).
      det.facing_confidence = std::clamp(std::abs(along) / 0.03, 0.0, 1.0);
      // Front: the facing direction points towards the camera (at the origin).
      det.facing = (fx * -chest.x + fz * -chest.z) > 0.0 ? Facing::kFront : Facing::kBack;
    }
    det.facing_x = fx;
    det.facing_z = fz;
    det.orientation_rad = std::atan2(fx, fz);
    const double head_term = head.ok ? 0.5 + 0.5 * std::clamp(head.score, 0.0, 1.0) : 0.5;
    det.confidence = std::clamp(chest.score, 0.0, 1.0) * head_term;
    det.cluster_cells = cells_of[static_cast<std::size_t>(k)];
    bool finite = true;
    for (double v : {det.x_m, det.z_m, det.p_C_y_m, det.p_C_z_m, det.orientation_rad,
                     det.confidence, det.head.x_m, det.head.z_m}) {
      finite = finite && std::isfinite(v);
    }
    if (finite) result.people.push_back(det);
  }
  result.timings.body_levels = levels_time;
  result.timings.hough = hough_time;
}

}  // namespace lineup::people_detection
