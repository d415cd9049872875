#include "lineup/people_detection/detector.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>
#include <optional>
#include <stdexcept>
#include <string>
#include <utility>

#include "blur.hpp"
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

// A slice point with the weight of its votes (1 for a cell of the distance map).
struct WPoint {
  double x = 0.0;
  double z = 0.0;
  float weight = 1.0f;
};

// One Hough fit: centre, orientation of the major axis and normalised score.
struct HoughFit {
  bool ok = false;
  double x = 0.0;
  double z = 0.0;
  double angle_rad = 0.0;
  double score = 0.0;
};

// Parabolic sub-step of a peak from its two neighbours, in [-0.5, 0.5].
double peak_offset(double lo, double mid, double hi) {
  const double den = lo - 2.0 * mid + hi;
  if (!(den < 0.0)) return 0.0;
  return std::clamp(0.5 * (lo - hi) / den, -0.5, 0.5);
}

// The rim of an ellipse of fixed semi-axes a >= b (a circle when a == b and planes == 1),
// sampled every ~cell along its perimeter, in each orientation plane: precomputed once per
// config, since it does not depend on the data.
struct HoughModel {
  double a = 0.0, b = 0.0, cell = 0.0, sigma = 0.0, sigma_cells = 0.0, margin = 0.0;
  int planes = 1;
  int n_phi = 0;
  // Per plane, per rim sample: the rim point e (cells), the outward normal n (unscaled) and
  // the vote weight (arc length in cells). Plane k's samples start at k * n_phi.
  std::vector<float> ex, ez, nx, nz, weight;
  std::vector<float> kernel;         // normalised Gaussian of sigma_cells
  std::vector<float> coarse_kernel;  // the same on a grid of 2 x 2 cells

  HoughModel() = default;
  HoughModel(double a_m, double b_m, int n_planes, double cell_m, double sigma_m)
      : a(a_m), b(b_m), cell(cell_m), sigma(sigma_m), planes(n_planes) {
    sigma_cells = sigma / cell;
    margin = a + 3.0 * sigma + 2.0 * cell;
    const int kr = std::max(1, static_cast<int>(std::ceil(3.0 * sigma_cells)));
    kernel.resize(static_cast<std::size_t>(2 * kr + 1));
    for (int k = -kr; k <= kr; ++k) {
      kernel[static_cast<std::size_t>(k + kr)] =
          static_cast<float>(std::exp(-0.5 * k * k / (sigma_cells * sigma_cells)));
    }
    const float ksum = std::accumulate(kernel.begin(), kernel.end(), 0.0f);
    for (auto& k : kernel) k /= ksum;
    const double sc = 0.5 * sigma_cells;
    const int kc = std::max(1, static_cast<int>(std::ceil(3.0 * sc)));
    coarse_kernel.resize(static_cast<std::size_t>(2 * kc + 1));
    for (int k = -kc; k <= kc; ++k) {
      coarse_kernel[static_cast<std::size_t>(k + kc)] =
          static_cast<float>(std::exp(-0.5 * k * k / (sc * sc)));
    }
    // Samples along the rim every ~cell (the blur of sigma >= cell closes the gaps).
    const double perimeter = kPi * (3.0 * (a + b) - std::sqrt((3.0 * a + b) * (a + 3.0 * b)));
    n_phi = std::max(32, static_cast<int>(std::ceil(perimeter / cell)));
    const double dphi = 2.0 * kPi / n_phi;
    const std::size_t n = static_cast<std::size_t>(planes) * static_cast<std::size_t>(n_phi);
    ex.resize(n);
    ez.resize(n);
    nx.resize(n);
    nz.resize(n);
    weight.resize(n);
    for (int k = 0; k < planes; ++k) {
      const double theta = k * kPi / planes;
      const double ux = std::cos(theta), uz = std::sin(theta);  // major axis
      const double vx = -uz, vz = ux;                           // minor axis
      for (int i = 0; i < n_phi; ++i) {
        const double phi = i * dphi;
        const double c = std::cos(phi), s = std::sin(phi);
        const std::size_t j = static_cast<std::size_t>(k) * static_cast<std::size_t>(n_phi) +
                              static_cast<std::size_t>(i);
        ex[j] = static_cast<float>((a * c * ux + b * s * vx) / cell);
        ez[j] = static_cast<float>((a * c * uz + b * s * vz) / cell);
        nx[j] = static_cast<float>(c / a * ux + s / b * vx);
        nz[j] = static_cast<float>(c / a * uz + s / b * vz);
        const double tx = -a * s * ux + b * c * vx;  // de/dphi
        const double tz = -a * s * uz + b * c * vz;
        weight[j] = static_cast<float>(std::hypot(tx, tz) * dphi / cell);
      }
    }
  }
};

// Scratch of the Hough fits, kept between frames.
struct HoughScratch {
  std::vector<float> votes, coarse, coarse_blurred, best;
  std::vector<float> gx, gz, px, pz, pw;
};

// The votes of a w x h plane blurred by the separable kernel, at one cell (zero outside).
double blurred_at(const std::vector<float>& votes, int w, int h, const std::vector<float>& kernel,
                  int x, int z) {
  const int r = static_cast<int>(kernel.size() / 2);
  const int x0 = std::max(0, x - r), x1 = std::min(w - 1, x + r);
  const int z0 = std::max(0, z - r), z1 = std::min(h - 1, z + r);
  double sum = 0.0;
  for (int zz = z0; zz <= z1; ++zz) {
    const float* row = votes.data() + static_cast<std::size_t>(zz) * static_cast<std::size_t>(w);
    float line = 0.0f;
    for (int xx = x0; xx <= x1; ++xx) line += row[xx] * kernel[static_cast<std::size_t>(xx - x + r)];
    sum += static_cast<double>(line) * kernel[static_cast<std::size_t>(zz - z + r)];
  }
  return sum;
}

// The paper's modified Hough transform. Each data point p votes, in every orientation plane, for
// the centres c = p - e(phi) of the ellipses through it, but only along the arc of those ellipses
// that the camera at the origin can see at p (outward normal towards the camera: n(phi) . p < 0),
// so the body always lies behind the data. Votes are weighted by arc length (and by the point's
// weight) and each plane is blurred by a Gaussian of sigma (the widened rims, heaviest at their
// centre line).
HoughFit hough_fit(const std::vector<WPoint>& pts, const HoughModel& m, HoughScratch& s) {
  HoughFit fit;
  if (pts.empty()) return fit;
  const double cell = m.cell;
  double min_x = pts[0].x, max_x = pts[0].x, min_z = pts[0].z, max_z = pts[0].z;
  double total_weight = 0.0;
  for (const auto& p : pts) {
    min_x = std::min(min_x, p.x);
    max_x = std::max(max_x, p.x);
    min_z = std::min(min_z, p.z);
    max_z = std::max(max_z, p.z);
    total_weight += p.weight;
  }
  const double x0 = min_x - m.margin;
  const double z0 = min_z - m.margin;
  const int w = static_cast<int>(std::ceil((max_x - min_x + 2.0 * m.margin) / cell)) + 1;
  const int h = static_cast<int>(std::ceil((max_z - min_z + 2.0 * m.margin) / cell)) + 1;
  const std::size_t plane_size = static_cast<std::size_t>(w) * static_cast<std::size_t>(h);
  s.votes.resize(plane_size);
  s.best.resize(plane_size);

  // Grid coordinates of the points, + 0.5 so that truncation rounds (they stay >= margin - a
  // cells away from the border, so every vote lands inside the plane).
  const std::size_t n = pts.size();
  s.gx.resize(n);
  s.gz.resize(n);
  s.px.resize(n);
  s.pz.resize(n);
  s.pw.resize(n);
  for (std::size_t i = 0; i < n; ++i) {
    s.gx[i] = static_cast<float>((pts[i].x - x0) / cell + 0.5);
    s.gz[i] = static_cast<float>((pts[i].z - z0) / cell + 0.5);
    s.px[i] = static_cast<float>(pts[i].x);
    s.pz[i] = static_cast<float>(pts[i].z);
    s.pw[i] = pts[i].weight;
  }

  // Per plane: the peak of the blurred votes, coarse to fine. The votes are summed into 2 x 2
  // cells and blurred there (a quarter of the cells, half the kernel); from the coarse peak a
  // hill climb on the exactly blurred 1-cell plane finds the peak cell.
  const int wc = (w + 1) / 2, hc = (h + 1) / 2;
  s.coarse.resize(static_cast<std::size_t>(wc) * static_cast<std::size_t>(hc));
  s.coarse_blurred.resize(s.coarse.size());
  auto exact = [&](const std::vector<float>& v, int x, int z) {
    return blurred_at(v, w, h, m.kernel, x, z);
  };
  std::vector<float> peaks(static_cast<std::size_t>(m.planes), 0.0f);
  int best = -1;
  int best_x = 0, best_z = 0;
  auto eval_plane = [&](int k) {
    std::fill(s.votes.begin(), s.votes.end(), 0.0f);
    const std::size_t j0 = static_cast<std::size_t>(k) * static_cast<std::size_t>(m.n_phi);
    // n(phi) . p = A cos phi + B sin phi = R cos(phi - phi0): the rim point at phi faces the
    // camera (n . p < 0) on the half of the rim phi0 + pi/2 < phi < phi0 + 3 pi / 2, a run of
    // samples; only the samples at its ends need the test itself.
    const double theta = k * kPi / m.planes;
    const double ux = std::cos(theta), uz = std::sin(theta);
    const double dphi = 2.0 * kPi / m.n_phi;
    const float* ex = m.ex.data() + j0;
    const float* ez = m.ez.data() + j0;
    const float* nxs = m.nx.data() + j0;
    const float* nzs = m.nz.data() + j0;
    const float* wt = m.weight.data() + j0;
    float* votes = s.votes.data();
    for (std::size_t i = 0; i < n; ++i) {
      const double A = (ux * s.px[i] + uz * s.pz[i]) / m.a;
      const double B = (-uz * s.px[i] + ux * s.pz[i]) / m.b;
      const double phi0 = std::atan2(B, A);
      const int first = static_cast<int>(std::floor((phi0 + 0.5 * kPi) / dphi));
      const int count = m.n_phi / 2 + 2;
      const float pgx = s.gx[i], pgz = s.gz[i], pw = s.pw[i], px = s.px[i], pz = s.pz[i];
      auto vote = [&](int r) {
        const int gx = static_cast<int>(pgx - ex[r]);
        const int gz = static_cast<int>(pgz - ez[r]);
        votes[static_cast<std::size_t>(gz) * static_cast<std::size_t>(w) +
              static_cast<std::size_t>(gx)] += wt[r] * pw;
      };
      auto vote_if_seen = [&](int r) {
        if (!(nxs[r] * px + nzs[r] * pz >= 0.0f)) vote(r);
      };
      // Samples q = 0 .. count from `first` on (wrapping): the first two and the last three are
      // tested, the run between them faces the camera. The order of the votes is kept.
      int r = ((first % m.n_phi) + m.n_phi) % m.n_phi;
      for (int q = 0; q < 2; ++q, r = r + 1 == m.n_phi ? 0 : r + 1) vote_if_seen(r);
      for (int left = count - 4; left > 0;) {
        const int run = std::min(left, m.n_phi - r);
        for (int e = r; e < r + run; ++e) vote(e);
        left -= run;
        r = r + run == m.n_phi ? 0 : r + run;
      }
      for (int q = 0; q < 3; ++q, r = r + 1 == m.n_phi ? 0 : r + 1) vote_if_seen(r);
    }
    std::fill(s.coarse.begin(), s.coarse.end(), 0.0f);
    for (int z = 0; z < h; ++z) {
      const float* row = s.votes.data() + static_cast<std::size_t>(z) * static_cast<std::size_t>(w);
      float* crow = s.coarse.data() + static_cast<std::size_t>(z / 2) * static_cast<std::size_t>(wc);
      for (int x2 = 0; x2 < w / 2; ++x2) crow[x2] += row[2 * x2] + row[2 * x2 + 1];
      if (w % 2 == 1) crow[w / 2] += row[w - 1];
    }
    detail::blur_plane(s.coarse.data(), s.coarse_blurred.data(), wc, hc, m.coarse_kernel);
    const auto it = std::max_element(s.coarse_blurred.begin(), s.coarse_blurred.end());
    if (!(*it > 0.0f)) return;
    const auto at = static_cast<int>(it - s.coarse_blurred.begin());
    int x = std::min(w - 1, 2 * (at % wc)), z = std::min(h - 1, 2 * (at / wc));
    double v = exact(s.votes, x, z);
    for (int step = 0; step < 2 * (w + h); ++step) {  // hill climb to a local maximum
      int bx = x, bz = z;
      double bv = v;
      for (int dz = -1; dz <= 1; ++dz) {
        for (int dx = -1; dx <= 1; ++dx) {
          const int xx = x + dx, zz = z + dz;
          if ((dx == 0 && dz == 0) || xx < 0 || zz < 0 || xx >= w || zz >= h) continue;
          const double e = exact(s.votes, xx, zz);
          if (e > bv) {
            bv = e;
            bx = xx;
            bz = zz;
          }
        }
      }
      if (bx == x && bz == z) break;
      x = bx;
      z = bz;
      v = bv;
    }
    peaks[static_cast<std::size_t>(k)] = static_cast<float>(v);
    if (best < 0 || v > peaks[static_cast<std::size_t>(best)]) {
      best = k;
      best_x = x;
      best_z = z;
      std::swap(s.votes, s.best);
      s.votes.resize(plane_size);
    }
  };
  // Orientation coarse to fine as well: every other plane first, then the two beside the best.
  if (m.planes >= 6 && m.planes % 2 == 0) {
    for (int k = 0; k < m.planes; k += 2) eval_plane(k);
    if (best >= 0) {
      const int b = best;
      eval_plane((b + 1) % m.planes);
      eval_plane((b + m.planes - 1) % m.planes);
    }
  } else {
    for (int k = 0; k < m.planes; ++k) eval_plane(k);
  }
  if (best < 0) return fit;
  const float peak = peaks[static_cast<std::size_t>(best)];
  if (!(peak > 0.0f)) return fit;
  const int gx = best_x, gz = best_z;
  auto val = [&](int x, int z) {
    if (x < 0 || z < 0 || x >= w || z >= h) return 0.0;
    return exact(s.best, x, z);
  };
  const double dx = peak_offset(val(gx - 1, gz), peak, val(gx + 1, gz));
  const double dz = peak_offset(val(gx, gz - 1), peak, val(gx, gz + 1));
  double dk = 0.0;
  const int planes = m.planes;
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
  fit.score = peak * std::sqrt(2.0 * kPi) * m.sigma_cells / total_weight;
  return fit;
}

// The points' total-least-squares line: the weighted RMS distance of the points from it (the
// square root of the smaller eigenvalue of their weighted covariance), its direction and the
// points' weighted mean. rms 0 for fewer than two points.
struct LineFit {
  double rms_m = 0.0;
  double dir_x = 1.0, dir_z = 0.0;  // unit
  double mean_x = 0.0, mean_z = 0.0;
};
LineFit fit_line(const std::vector<WPoint>& pts) {
  LineFit fit;
  double sw = 0.0, mx = 0.0, mz = 0.0;
  for (const WPoint& p : pts) {
    sw += p.weight;
    mx += p.weight * p.x;
    mz += p.weight * p.z;
  }
  if (pts.size() < 2 || !(sw > 0.0)) return fit;
  mx /= sw;
  mz /= sw;
  double sxx = 0.0, szz = 0.0, sxz = 0.0;
  for (const WPoint& p : pts) {
    const double dx = p.x - mx, dz = p.z - mz;
    sxx += p.weight * dx * dx;
    szz += p.weight * dz * dz;
    sxz += p.weight * dx * dz;
  }
  const double half_tr = 0.5 * (sxx + szz);
  const double disc = std::sqrt(std::max(0.0, half_tr * half_tr - (sxx * szz - sxz * sxz)));
  fit.rms_m = std::sqrt(std::max(0.0, (half_tr - disc) / sw));
  // The major axis of the covariance.
  const double angle = 0.5 * std::atan2(2.0 * sxz, sxx - szz);
  fit.dir_x = std::cos(angle);
  fit.dir_z = std::sin(angle);
  fit.mean_x = mx;
  fit.mean_z = mz;
  return fit;
}

// Seen in perspective, the bisector of the two lines of sight that graze a body symmetric about
// its centre misses that centre: toward the nearer of its sides (1.6 cm at 2 m for this file's
// default chest ellipse turned 45 degrees). For an ellipse (centre cx, cz in the level frame,
// semi-axes a, b, major axis at angle_rad from +x towards +z): the bisector's bearing less the
// centre's, rad; none when the camera lies inside it.
std::optional<double> tangent_bisector_bias(double cx, double cz, double a, double b, double angle_rad) {
  const double ca = std::cos(angle_rad), sa = std::sin(angle_rad);
  // The camera, from the centre, in the ellipse's axes scaled to a unit circle.
  const double pu = (-cx * ca - cz * sa) / a, pv = (cx * sa - cz * ca) / b;
  const double r = std::hypot(pu, pv);
  if (!(r > 1.0)) return std::nullopt;
  const double base = std::atan2(pv, pu), half = std::acos(1.0 / r);
  double sum = 0.0;
  for (const double t : {base + half, base - half}) {
    const double u = a * std::cos(t), v = b * std::sin(t);
    sum += std::atan2(cx + u * ca - v * sa, cz + u * sa + v * ca);
  }
  return 0.5 * sum - std::atan2(cx, cz);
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

const char* to_string(Rejection r) {
  switch (r) {
    case Rejection::kTopOutOfRange: return "top_out_of_range";
    case Rejection::kNoNeck: return "no_neck";
    case Rejection::kFewChestPoints: return "few_chest_points";
    case Rejection::kChestTooWide: return "chest_too_wide";
    case Rejection::kNeckWideForChest: return "neck_wide_for_chest";
    case Rejection::kHeadTooWide: return "head_too_wide";
    case Rejection::kNeckWideForHead: return "neck_wide_for_head";
    case Rejection::kFlatTop: return "flat_top";
    case Rejection::kChestScore: return "chest_score";
    case Rejection::kCutOff: return "cut_off";
    case Rejection::kChestTooNarrow: return "chest_too_narrow";
    case Rejection::kChestFlat: return "chest_flat";
    case Rejection::kNotFinite: return "not_finite";
    case Rejection::kOutlineHidden: return "outline_hidden";
    case Rejection::kHeadTooNarrow:
      return "head_too_narrow";
  }
  return "unknown";
}

void DetectorConfig::validate() const {
  const auto& d = disparity;
  require(d.matcher == MatcherKind::kSgbm || d.matcher == MatcherKind::kBm, "disparity.matcher",
          "sgbm or bm");
  require(d.num_disparities > 0 && d.num_disparities % 16 == 0 && d.num_disparities <= 512,
          "disparity.num_disparities", "a multiple of 16 in 16..512");
  const int bs_min = d.matcher == MatcherKind::kBm ? 5 : 1;
  require(d.block_size_px % 2 == 1 && d.block_size_px >= bs_min && d.block_size_px <= 21,
          "disparity.block_size_px", "odd, 1..21 (5..21 for bm)");
  require(d.row_step == 1 || d.row_step == 2, "disparity.row_step", "1 or 2");
  require(d.uniqueness_ratio_pct >= 0 && d.uniqueness_ratio_pct <= 100,
          "disparity.uniqueness_ratio_pct", "0..100");
  require(d.speckle_window_px >= 0, "disparity.speckle_window_px", ">= 0");
  require(d.speckle_range_px >= 0, "disparity.speckle_range_px", ">= 0");
  require(d.bm_texture_threshold >= 0, "disparity.bm_texture_threshold", ">= 0");
  require(d.bm_prefilter_cap >= 1 && d.bm_prefilter_cap <= 63, "disparity.bm_prefilter_cap", "1..63");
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
  require(head_min_cells >= 1, "head_min_cells", ">= 1");
  require(min_body_cells >= 1 && min_body_cells <= min_cluster_cells, "min_body_cells",
          "1..min_cluster_cells");
  require(std::isfinite(split_min_separation_m) && split_min_separation_m >= cell_m,
          "split_min_separation_m", ">= cell_m");
  require(std::isfinite(split_min_dip_m) && split_min_dip_m >= cell_m, "split_min_dip_m",
          ">= cell_m");
  require(std::isfinite(head_join_gap_m) && head_join_gap_m >= 0.0 && head_join_gap_m <= 0.5,
          "head_join_gap_m", "0..0.5 m");
  require(std::isfinite(head_join_depth_m) && head_join_depth_m >= 0.0 && head_join_depth_m <= 1.0,
          "head_join_depth_m", "0..1 m");
  require(std::isfinite(head_join_overhang_m) && head_join_overhang_m >= 0.0 && head_join_overhang_m <= 0.2,
          "head_join_overhang_m", "0..0.2 m");
  require(head_join_contact_cells >= 0, "head_join_contact_cells", ">= 0 (0: off)");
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
  require(std::isfinite(min_slice_width_m) && min_slice_width_m >= 0.0 && min_slice_width_m < max_slice_width_m,
          "min_slice_width_m", "0 m .. max_slice_width_m");
  require(std::isfinite(min_chest_line_rms_m) && min_chest_line_rms_m >= 0.0 && min_chest_line_rms_m <= 0.5,
          "min_chest_line_rms_m", "0..0.5 m");
  require(std::isfinite(min_chest_line_rms_any_m) && min_chest_line_rms_any_m >= 0.0 &&
              min_chest_line_rms_any_m <= 0.5,
          "min_chest_line_rms_any_m", "0..0.5 m");
  require(std::isfinite(flat_chest_facing_rad) && flat_chest_facing_rad >= 0.0 && flat_chest_facing_rad <= kPi / 2.0,
          "flat_chest_facing_rad", "0..pi/2");
  require(head_width_rows >= 1 && head_width_rows % 2 == 1, "head_width_rows", "odd, >= 1");
  require(finite_positive(max_head_width_m), "max_head_width_m", "> 0 m");
  require(std::isfinite(min_head_width_m) && min_head_width_m >= 0.0 &&
              min_head_width_m < max_head_width_m,
          "min_head_width_m", "0 .. max_head_width_m");
  require(std::isfinite(head_width_below_nose_m) && head_width_below_nose_m >= 0.0,
          "head_width_below_nose_m", ">= 0 m");
  require(finite_positive(max_neck_to_head_width), "max_neck_to_head_width", "> 0");
  require(std::isfinite(neck_to_head_tolerance_px) && neck_to_head_tolerance_px >= 0.0,
          "neck_to_head_tolerance_px", ">= 0 px");
  require(std::isfinite(wide_top_head_width_m) && wide_top_head_width_m >= 0.0,
          "wide_top_head_width_m", ">= 0 m");
  require(std::isfinite(wide_top_neck_to_head) && wide_top_neck_to_head >= 0.0,
          "wide_top_neck_to_head", ">= 0");
  require(finite_positive(max_neck_to_chest_width), "max_neck_to_chest_width", "> 0");
  require(std::isfinite(flat_top_head_width_m) && flat_top_head_width_m >= 0.0,
          "flat_top_head_width_m", ">= 0 m");
  require(std::isfinite(flat_top_neck_to_head) && flat_top_neck_to_head >= 0.0,
          "flat_top_neck_to_head", ">= 0");
  require(std::isfinite(hidden_outline_min_shoulder_step_m) &&
              hidden_outline_min_shoulder_step_m >= 0.0,
          "hidden_outline_min_shoulder_step_m", ">= 0 m");
  require(std::isfinite(range_cut_band_m) && range_cut_band_m >= 0.0 && range_cut_band_m <= 1.0,
          "range_cut_band_m", "0..1 m");
  require(std::isfinite(range_cut_run_m) && range_cut_run_m > 0.0 && range_cut_run_m <= 1.0,
          "range_cut_run_m", "> 0 and <= 1 m");
  require(finite_positive(chest_semi_minor_m) && std::isfinite(chest_semi_major_m) &&
              chest_semi_major_m >= chest_semi_minor_m && chest_semi_major_m <= 1.0,
          "chest_semi_major_m", ">= chest_semi_minor_m > 0 and <= 1 m");
  require(orientation_planes >= 1 && orientation_planes <= 180, "orientation_planes", "1..180");
  require(finite_positive(rim_sigma_m) && rim_sigma_m <= 0.1, "rim_sigma_m", "0..0.1 m");
  require(finite_positive(head_radius_m) && head_radius_m <= 0.3, "head_radius_m", "0..0.3 m");
  require(min_head_points >= 1, "min_head_points", ">= 1");
  require(std::isfinite(min_chest_score) && min_chest_score >= 0.0, "min_chest_score", ">= 0");
  require(std::isfinite(facing_head_band_m) && facing_head_band_m >= 0.0 &&
              facing_head_band_m <= 0.2,
          "facing_head_band_m", "0..0.2 m");
  require(std::isfinite(facing_chest_band_m) && facing_chest_band_m >= 0.0 &&
              facing_chest_band_m <= 0.3,
          "facing_chest_band_m", "0..0.3 m");
  require(finite_positive(facing_full_offset_m), "facing_full_offset_m", "> 0 m");
  require(std::isfinite(silhouette_lateral_max_m) && silhouette_lateral_max_m >= 0.0 && silhouette_lateral_max_m <= 0.5,
          "silhouette_lateral_max_m", "0..0.5 m");
  for (const auto& [w, name] : {std::pair{facing_hough_lateral_weight, "facing_hough_lateral_weight"},
                                std::pair{facing_hough_depth_weight, "facing_hough_depth_weight"},
                                std::pair{facing_silhouette_lateral_weight, "facing_silhouette_lateral_weight"},
                                std::pair{facing_silhouette_depth_weight, "facing_silhouette_depth_weight"}}) {
    require(std::isfinite(w) && w >= 0.0 && w <= 100.0, name, "0..100");
  }
  require(std::isfinite(facing_neck_step_m) && std::abs(facing_neck_step_m) <= 0.2, "facing_neck_step_m",
          "-0.2..0.2 m");
  require(std::isfinite(facing_neck_weight) && facing_neck_weight >= 0.0 && facing_neck_weight <= 100.0,
          "facing_neck_weight", "0..100");
  require(std::isfinite(size_reference_depth_m) && size_reference_depth_m >= 0.0 &&
              size_reference_depth_m <= max_depth_m,
          "size_reference_depth_m", "0..max_depth_m");
  require(std::isfinite(facing_appearance_weight) && facing_appearance_weight >= 0.0 &&
              facing_appearance_weight <= 100.0,
          "facing_appearance_weight", "0..100");
  require(std::isfinite(facing_appearance_log_ratio) && facing_appearance_log_ratio >= 0.0 &&
              facing_appearance_log_ratio <= 2.0,
          "facing_appearance_log_ratio", "0..2");
  require(facing_hough_lateral_weight + facing_hough_depth_weight > 0.0, "facing_hough_lateral_weight",
          "the Hough weights must not both be 0");
  require(top_margin_px >= 0 && top_margin_px <= 1000, "top_margin_px", "0..1000 px");
  require(std::isfinite(top_clear_min_fraction) && top_clear_min_fraction >= 0.0 &&
              top_clear_min_fraction <= 1.0,
          "top_clear_min_fraction", "0..1");
  require(top_clear_probe_px >= 1 && top_clear_probe_px <= 50, "top_clear_probe_px", "1..50 px");
}

struct PeopleDetector::Impl {
  DetectorConfig config;
  detail::DisparityMatcher matcher;
  DisparityImage disparity;
  HoughModel chest_model, head_model;
  // Distance map scratch, all on the padded grid (see run()), kept between frames.
  struct CellPoint {
    int cell;
    float depth;
  };
  std::vector<CellPoint> points;
  // Per cell, the nearest depth of the image's points just beyond max_depth_m (within
  // range_cut_band_m), 0: none; reset through `beyond_cells`.
  std::vector<float> beyond;
  std::vector<int> beyond_cells;
  std::vector<double> col_x;  // (u - cx) / f per image column
  std::vector<float> cell_min;
  std::vector<float> cell_sum;
  std::vector<int> cell_count;
  std::vector<float> raw;
  std::vector<float> map;
  std::vector<int> raw_lo, raw_hi;  // filled extent (ix) per row of `raw`, lo > hi: none
  // The smoothed map's filled cells in row-major order: the passes of the clustering visit these
  // alone, and the next frame empties just these cells of `map` (raw: the cells of `points`).
  struct FilledCell {
    int i;   // padded grid index
    int ix;  // column
    int ih;  // row
  };
  std::vector<FilledCell> filled_cells;
  std::vector<int> parent, phase1, size, label, root_cluster;
  std::vector<int> block_label;            // clustering: the component a block sees, -2 several
  std::vector<float> view_scale;           // clustering: size thresholds' factor, per root
  struct ScaledCluster {                   // clustering, tilted up: a cluster below min_cluster_cells
    int root;
    double depth_sum;
    int n;
    int top_ih;
  };
  std::vector<ScaledCluster> scaled;
  std::vector<std::uint8_t> block_check;   // clustering: 1 = far links needed in this block
  std::vector<int> col_top;                // per cluster and column: the highest row, -1 none
  std::vector<float> top_depths;           // body levels: depths of a cluster's top row
  std::vector<float> near_scratch;         // body levels: depths of a few rows of a cluster
  std::vector<double> col_sum;             // slices: per column, depth sum and cell count
  std::vector<int> col_n;
  struct Row {
    int min_ix = std::numeric_limits<int>::max();
    int max_ix = -1;
    int count = 0;
  };
  std::vector<Row> rows;  // per cluster and row: cluster * nh + ih
  HoughScratch hough;

  explicit Impl(DetectorConfig c)
      : config(std::move(c)),
        matcher(config.disparity),
        chest_model(config.chest_semi_major_m, config.chest_semi_minor_m,
                    config.orientation_planes, config.cell_m, config.rim_sigma_m),
        head_model(config.head_radius_m, config.head_radius_m, 1, config.cell_m,
                   config.rim_sigma_m) {}

  // left: the left image of the same size as disp, or null.
  void run(const DisparityImage& disp, const MonoImageView* left, const StereoGeometry& g,
           const CameraLevel& level, DetectionResult& result);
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
       left.height_px / (dc.downscale * (dc.downscale == 1 ? dc.row_step : 1)) < dc.block_size_px)) {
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
  impl_->run(impl_->disparity, &left, geometry, level, result);
  result.timings.total = Clock::now() - t0;
  return result;
}

DetectionResult PeopleDetector::detect(const DisparityImage& disparity,
                                       const StereoGeometry& geometry, const CameraLevel& level) {
  return detect_on(disparity, nullptr, geometry, level);
}

DetectionResult PeopleDetector::detect(const DisparityImage& disparity, const MonoImageView& left,
                                       const StereoGeometry& geometry, const CameraLevel& level) {
  return detect_on(disparity, &left, geometry, level);
}

DetectionResult PeopleDetector::detect_on(const DisparityImage& disparity,
                                          const MonoImageView* left, const StereoGeometry& geometry,
                                          const CameraLevel& level) {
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
  if (reason.empty() && left != nullptr) {
    reason = check_image(*left, "left");
    if (reason.empty() &&
        (left->width_px != disparity.width_px || left->height_px != disparity.height_px)) {
      reason = "left image and disparity image differ in size";
    }
  }
  if (!reason.empty()) {
    result.status = Status::kBadInput;
    result.reason = reason;
    return result;
  }
  impl_->run(disparity, left, geometry, level, result);
  result.timings.total = Clock::now() - t0;
  return result;
}

void PeopleDetector::Impl::run(const DisparityImage& disp, const MonoImageView* left,
                               const StereoGeometry& g, const CameraLevel& level,
                               DetectionResult& result) {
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
  // The grid is padded by pad cells of empty border on every side, so that neighbourhoods
  // (smoothing: 1 cell, clustering: link / cell) need no bounds checks. Cell (ix, ih) is
  // (ih + pad) * stride + ix + pad.
  const int rad = std::max(1, static_cast<int>(std::floor(c.cluster_link_m / cell)));
  const int pad = rad;
  const int stride = nx + 2 * pad;
  const std::size_t n_cells =
      static_cast<std::size_t>(stride) * static_cast<std::size_t>(nh + 2 * pad);
  auto idx = [&](int ix, int ih) { return (ih + pad) * stride + ix + pad; };
  auto x_of = [&](int ix) { return -c.max_lateral_m + (ix + 0.5) * cell; };
  auto h_of = [&](int ih) { return c.min_height_m + (ih + 0.5) * cell; };
  const auto nhs = static_cast<std::size_t>(nh);

  // 2. Distance map: each cell holds a depth (0 = empty).
  auto t = Clock::now();
  if (cell_min.size() != n_cells) {
    cell_min.assign(n_cells, std::numeric_limits<float>::infinity());
    cell_sum.assign(n_cells, 0.0f);
    cell_count.assign(n_cells, 0);
  }
  if (raw.size() != n_cells) {
    raw.assign(n_cells, 0.0f);  // all zero; after smoothing only the cells of `points` are reset
    map.assign(n_cells, 0.0f);  // likewise, the cells of `filled_cells` at the next frame
    filled_cells.clear();
  }
  const double beyond_band = c.reject_hidden_outline ? c.range_cut_band_m : 0.0;
  if (beyond.size() != n_cells) {
    beyond.assign(n_cells, 0.0f);
    beyond_cells.clear();
  }
  for (const int i : beyond_cells) beyond[static_cast<std::size_t>(i)] = 0.0f;
  beyond_cells.clear();
  const double far_depth = c.max_depth_m + beyond_band;
  raw_lo.assign(nhs, std::numeric_limits<int>::max());
  raw_hi.assign(nhs, -1);
  col_x.resize(static_cast<std::size_t>(W));
  for (int u = 0; u < W; ++u) col_x[static_cast<std::size_t>(u)] = (u - cx) / f;
  points.clear();
  for (int v = 0; v < H; ++v) {
    // Level frame: y_L = z (y_v cos t + sin t), z_L = z (cos t - y_v sin t), y_v = (v - cy) / f.
    const double yv = (v - cy) / f;
    const double ay = yv * ct + st;
    const double az = ct - yv * st;
    const float* row = disp.disparity_px.data() + static_cast<std::size_t>(v) * W;
    // min_depth_m <= z_L <= max_depth_m and the height limits (h - z a_y in [min_height_m,
    // max_height_m)) as a disparity window of this row, tested before the division (a little
    // wider, for rounding: the exact tests follow).
    if (!(az > 0.0)) continue;
    double dl = fb * az / far_depth;
    double dh = fb * az / c.min_depth_m;
    const double below = level.height_m - c.min_height_m;  // z a_y <= below
    const double above = c.max_height_m - level.height_m;  // -z a_y < above
    if (ay > 0.0) {
      if (below <= 0.0) continue;
      dl = std::max(dl, fb * ay / below);
    } else if (ay < 0.0) {
      if (above <= 0.0) continue;
      dl = std::max(dl, fb * -ay / above);
    }
    if (!(dl <= dh)) continue;
    const auto d_lo = static_cast<float>(0.999 * dl);
    const auto d_hi = static_cast<float>(1.001 * dh);
    for (int u = 0; u < W; ++u) {
      const float d = row[u];
      if (!(d >= d_lo && d <= d_hi)) continue;  // also drops NaN, <= 0 and infinity
      const double z = fb / d;  // equation (1): y_i = b f / d
      const double zl = z * az;
      if (zl < c.min_depth_m || zl > far_depth) continue;
      const double hgt = level.height_m - z * ay;
      if (hgt < c.min_height_m || hgt >= c.max_height_m) continue;
      const double x = col_x[static_cast<std::size_t>(u)] * z;
      if (std::abs(x) >= c.max_lateral_m) continue;
      const int ix = std::clamp(static_cast<int>((x + c.max_lateral_m) / cell), 0, nx - 1);
      const int ih = std::clamp(static_cast<int>((hgt - c.min_height_m) / cell), 0, nh - 1);
      const int ci = idx(ix, ih);
      if (zl > c.max_depth_m) {  // just beyond the range: marked for the range cut alone
        float& b = beyond[static_cast<std::size_t>(ci)];
        if (b == 0.0f) beyond_cells.push_back(ci);
        if (b == 0.0f || zl < b) b = static_cast<float>(zl);
        continue;
      }
      points.push_back({ci, static_cast<float>(zl)});
      auto& m = cell_min[static_cast<std::size_t>(ci)];
      m = std::min(m, static_cast<float>(zl));
      auto& lo = raw_lo[static_cast<std::size_t>(ih)];
      auto& hi = raw_hi[static_cast<std::size_t>(ih)];
      lo = std::min(lo, ix);
      hi = std::max(hi, ix);
    }
  }
  const auto merge_gap = static_cast<float>(c.cell_merge_gap_m);
  for (const CellPoint& p : points) {
    const auto cu = static_cast<std::size_t>(p.cell);
    if (p.depth - cell_min[cu] <= merge_gap) {
      cell_sum[cu] += p.depth;
      ++cell_count[cu];
    }
  }
  for (const CellPoint& p : points) {
    const auto cu = static_cast<std::size_t>(p.cell);
    if (cell_count[cu] > 0) {
      raw[cu] = cell_sum[cu] / static_cast<float>(cell_count[cu]);
      cell_sum[cu] = 0.0f;  // back to the empty state for the next frame
      cell_count[cu] = 0;
    }
  }
  for (const CellPoint& p : points) {
    cell_min[static_cast<std::size_t>(p.cell)] = std::numeric_limits<float>::infinity();
  }
  result.timings.distance_map = Clock::now() - t;

  // 3. Smoothing, over the rows' filled extents widened by one cell.
  t = Clock::now();
  for (const FilledCell& fc : filled_cells) map[static_cast<std::size_t>(fc.i)] = 0.0f;
  filled_cells.clear();
  const auto gap = static_cast<float>(c.smoothing_gap_m);
  const int around[8] = {-stride - 1, -stride, -stride + 1, -1, 1, stride - 1, stride, stride + 1};
  int filled = 0;
  for (int ih = 0; ih < nh; ++ih) {
    int lo = std::numeric_limits<int>::max(), hi = -1;
    for (int jh = std::max(0, ih - 1); jh <= std::min(nh - 1, ih + 1); ++jh) {
      lo = std::min(lo, raw_lo[static_cast<std::size_t>(jh)]);
      hi = std::max(hi, raw_hi[static_cast<std::size_t>(jh)]);
    }
    if (hi < 0) continue;
    lo = std::max(0, lo - 1);
    hi = std::min(nx - 1, hi + 1);
    const float* r = raw.data();
    for (int ix = lo; ix <= hi; ++ix) {
      const int i = idx(ix, ih);
      const float centre = r[i];
      float nb[8];
      int n_nb = 0;
      for (int k = 0; k < 8; ++k) {
        const float vj = r[i + around[k]];
        if (vj > 0.0f) nb[n_nb++] = vj;
      }
      if (n_nb == 0) continue;  // an isolated point is noise (and an empty cell stays empty)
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
      float out;
      if (centre > 0.0f) {
        out = n > 0 ? sum / static_cast<float>(n) : centre;
      } else {
        out = n >= c.fill_min_neighbours ? sum / static_cast<float>(n) : 0.0f;
      }
      if (out > 0.0f) {
        map[static_cast<std::size_t>(i)] = out;
        filled_cells.push_back({i, ix, ih});
        ++filled;
      }
    }
  }
  for (const CellPoint& p : points) raw[static_cast<std::size_t>(p.cell)] = 0.0f;
  result.map_cells = filled;
  result.timings.smoothing = Clock::now() - t;

  // 4. Clustering: union-find over cells within cluster_link_m in 3-D (the forward half of the
  // neighbourhood of radius link / cell). First the 8-neighbours; then the longer links, checked
  // only between cells the first pass left apart.
  t = Clock::now();
  if (parent.size() != n_cells) {
    parent.assign(n_cells, 0);
    phase1.assign(n_cells, 0);
    size.assign(n_cells, 0);
    label.assign(n_cells, -1);
    root_cluster.assign(n_cells, -1);
    view_scale.assign(n_cells, 1.0f);
  }
  struct Offset {
    int delta;
    float planar2;
  };
  std::vector<Offset> near_offsets, far_offsets;
  const double link2 = c.cluster_link_m * c.cluster_link_m;
  for (int dh = 0; dh <= rad; ++dh) {
    for (int dx = -rad; dx <= rad; ++dx) {
      if (dh == 0 && dx <= 0) continue;
      const double p2 = (dx * dx + dh * dh) * cell * cell;
      if (p2 > link2) continue;
      const Offset o{dh * stride + dx, static_cast<float>(p2)};
      (std::abs(dx) <= 1 && dh <= 1 ? near_offsets : far_offsets).push_back(o);
    }
  }
  const auto link2f = static_cast<float>(link2);
  auto for_filled = [&](auto&& fn) {
    for (const FilledCell& fc : filled_cells) fn(fc.i, fc.ix, fc.ih);
  };
  for_filled([&](int i, int, int) { parent[static_cast<std::size_t>(i)] = i; });
  auto link = [&](int i, const std::vector<Offset>& offsets, bool check_phase1) {
    const float zi = map[static_cast<std::size_t>(i)];
    for (const auto& o : offsets) {
      const int j = i + o.delta;
      const float zj = map[static_cast<std::size_t>(j)];
      if (zj <= 0.0f) continue;
      if (check_phase1 && phase1[static_cast<std::size_t>(i)] == phase1[static_cast<std::size_t>(j)]) {
        continue;  // already connected through the 8-neighbours
      }
      const float dz = zj - zi;
      if (o.planar2 + dz * dz > link2f) continue;
      const int ri = find_root(parent, i);
      const int rj = find_root(parent, j);
      if (ri != rj) parent[static_cast<std::size_t>(std::max(ri, rj))] = std::min(ri, rj);
    }
  };
  for_filled([&](int i, int, int) { link(i, near_offsets, false); });
  for_filled([&](int i, int, int) { phase1[static_cast<std::size_t>(i)] = find_root(parent, i); });
  if (!far_offsets.empty()) {
    // A far link can only join two different components of the first pass. Blocks of rad x rad
    // cells hold the one component they see (or -2 when they see several): a block whose 3 x 3
    // block neighbourhood (every cell within rad of its cells) sees no other component needs no
    // far check.
    const int nbx = (nx + rad - 1) / rad, nbh = (nh + rad - 1) / rad;
    block_label.assign(static_cast<std::size_t>(nbx) * static_cast<std::size_t>(nbh), -1);
    auto block_of = [&](int ix, int ih) {
      return static_cast<std::size_t>(ih / rad) * static_cast<std::size_t>(nbx) +
             static_cast<std::size_t>(ix / rad);
    };
    for_filled([&](int i, int ix, int ih) {
      int& b = block_label[block_of(ix, ih)];
      const int l = phase1[static_cast<std::size_t>(i)];
      if (b == -1) {
        b = l;
      } else if (b != l) {
        b = -2;
      }
    });
    block_check.assign(block_label.size(), 0);
    for (int bh = 0; bh < nbh; ++bh) {
      for (int bx = 0; bx < nbx; ++bx) {
        const int own = block_label[static_cast<std::size_t>(bh) * nbx + bx];
        if (own == -1) continue;
        bool check = own == -2;
        for (int dh = -1; dh <= 1 && !check; ++dh) {
          for (int dx = -1; dx <= 1 && !check; ++dx) {
            const int jh = bh + dh, jx = bx + dx;
            if (jh < 0 || jx < 0 || jh >= nbh || jx >= nbx) continue;
            const int other = block_label[static_cast<std::size_t>(jh) * nbx + jx];
            check = other != -1 && other != own;
          }
        }
        block_check[static_cast<std::size_t>(bh) * nbx + bx] = check ? 1 : 0;
      }
    }
    for_filled([&](int i, int ix, int ih) {
      if (block_check[block_of(ix, ih)] != 0) link(i, far_offsets, true);
    });
  }
  // Sizes, then cluster indices for the big ones.
  for_filled([&](int i, int, int) { size[static_cast<std::size_t>(i)] = 0; });
  for_filled([&](int i, int, int) { ++size[static_cast<std::size_t>(find_root(parent, i))]; });
  // The size thresholds were set for what a level camera sees of a person at
  // size_reference_depth_m and beyond. Nearer, the image's bottom row cuts off more of the lower
  // body (a level camera 1.2 m high sees down to 0.48 m at 1.5 m, to 0.72 m at 1 m), and a
  // camera tilted up sees less still. There the thresholds (min_body_cells, min_cluster_cells)
  // are scaled per cluster by the part of its height (its top down to the lowest height in view
  // at its mean depth) in view, against the level camera's view at that depth or
  // size_reference_depth_m, whichever is farther; never by less than a quarter nor more than 1.
  for_filled([&](int i, int, int) {
    if (parent[static_cast<std::size_t>(i)] == i) view_scale[static_cast<std::size_t>(i)] = 1.0f;
  });
  if (level.tilt_rad < 0.0 || c.size_reference_depth_m > c.min_depth_m) {
    const int lowest = std::min(c.head_min_cells, std::max(1, c.min_cluster_cells / 4));
    auto candidate = [&](std::size_t r) {
      return parent[r] == static_cast<int>(r) && size[r] >= lowest && size[r] < c.min_cluster_cells;
    };
    scaled.clear();
    for_filled([&](int i, int, int) {
      const auto iu = static_cast<std::size_t>(i);
      if (candidate(iu)) {
        root_cluster[iu] = static_cast<int>(scaled.size());
        scaled.push_back({i, 0.0, 0, -1});
      }
    });
    if (!scaled.empty()) {
      for_filled([&](int i, int, int ih) {
        const auto r = static_cast<std::size_t>(find_root(parent, i));
        if (!candidate(r)) return;
        ScaledCluster& sc = scaled[static_cast<std::size_t>(root_cluster[r])];
        sc.depth_sum += map[static_cast<std::size_t>(i)];
        ++sc.n;
        sc.top_ih = std::max(sc.top_ih, ih);
      });
      // Height of the lowest image row's ray at level depth z, for tilt (cos_t, sin_t).
      const double yv = (H - 1 - cy) / f;
      auto bottom_h = [&](double z, double cos_t, double sin_t) {
        const double ay = yv * cos_t + sin_t, az = cos_t - yv * sin_t;
        return az > 0.0 ? level.height_m - z * ay / az : c.min_height_m;
      };
      for (const ScaledCluster& sc : scaled) {
        const double z = sc.depth_sum / std::max(1, sc.n);
        const double top = h_of(sc.top_ih);
        const double seen_level =
            top -
            std::max(c.min_height_m, bottom_h(std::max(z, c.size_reference_depth_m), 1.0, 0.0));
        const double seen = top - std::max(c.min_height_m, bottom_h(z, ct, st));
        if (!(seen_level > 0.0)) continue;
        view_scale[static_cast<std::size_t>(sc.root)] =
            static_cast<float>(std::clamp(seen / seen_level, 0.25, 1.0));
      }
    }
  }
  // Heads resting on a body. Seen from the side, the shoulder and the arm are 10-20 cm nearer
  // the camera than the neck and the head, so the head and neck make a cluster of their own,
  // too small to be kept. A cluster of at least head_min_cells whose lowest row lies within
  // head_join_gap_m of the top row of a body (at least min_body_cells), above the top row's
  // extent (head_join_overhang_m beyond it at most) and within head_join_depth_m of its depth,
  // is joined to it; min_cluster_cells is then judged on the joined cluster.
  if (c.head_min_cells < c.min_body_cells) {
    struct Blob {
      int root = -1;
      int lo_ix = std::numeric_limits<int>::max(), hi_ix = -1;
      int lo_ih = std::numeric_limits<int>::max(), hi_ih = -1;
      // The end rows (lowest for a head, highest for a body): extent and depth sum.
      int end_lo_ix = std::numeric_limits<int>::max(), end_hi_ix = -1;
      double end_depth = 0.0;
      int end_count = 0;
      bool big = false;   // a body: at least min_body_cells (scaled)
      bool kept = false;  // kept alone: at least min_cluster_cells (scaled)
    };
    std::vector<Blob> blobs;
    for_filled([&](int i, int, int) {
      const auto iu = static_cast<std::size_t>(i);
      if (parent[iu] == i && size[iu] >= c.head_min_cells) {
        root_cluster[iu] = static_cast<int>(blobs.size());
        Blob b;
        b.root = i;
        b.big = size[iu] >= view_scale[iu] * c.min_body_cells;
        b.kept = size[iu] >= view_scale[iu] * c.min_cluster_cells;
        blobs.push_back(b);
      } else if (parent[iu] == i) {
        root_cluster[iu] = -1;
      }
    });
    bool any_small = false, any_big = false, any_dropped = false;
    for (const Blob& b : blobs) {
      (b.big ? any_big : any_small) = true;
      any_dropped = any_dropped || !b.kept;
    }
    if ((any_small && any_big) || (c.head_join_contact_cells > 0 && any_dropped && blobs.size() >= 2)) {
      // Each cell's blob (-1: none), once; `label` is scratch here until the clusters are
      // numbered below.
      for_filled([&](int i, int ix, int ih) {
        const int bi = root_cluster[static_cast<std::size_t>(find_root(parent, i))];
        label[static_cast<std::size_t>(i)] = bi;
        if (bi < 0) return;
        Blob& b = blobs[static_cast<std::size_t>(bi)];
        b.lo_ix = std::min(b.lo_ix, ix);
        b.hi_ix = std::max(b.hi_ix, ix);
        b.lo_ih = std::min(b.lo_ih, ih);
        b.hi_ih = std::max(b.hi_ih, ih);
      });
      const int end_rows = std::max(1, static_cast<int>(std::lround(0.03 / cell)));
      for_filled([&](int i, int ix, int ih) {
        const int bi = label[static_cast<std::size_t>(i)];
        if (bi < 0) return;
        Blob& b = blobs[static_cast<std::size_t>(bi)];
        if (b.big ? ih > b.hi_ih - end_rows : ih < b.lo_ih + end_rows) {
          b.end_lo_ix = std::min(b.end_lo_ix, ix);
          b.end_hi_ix = std::max(b.end_hi_ix, ix);
          b.end_depth += map[static_cast<std::size_t>(i)];
          ++b.end_count;
        }
      });
      const int gap_rows = static_cast<int>(std::lround(c.head_join_gap_m / cell));
      const int overhang = static_cast<int>(std::lround(c.head_join_overhang_m / cell));
      // Second way, when the first finds no body: a blob too small to be kept alone, resting on
      // another anywhere along its underside. Seen from the side with the arm split off as the
      // body, the rest of the torso goes with the head and reaches down beside the arm, so the
      // head blob's lowest rows are not where it meets the body; a spur on the body's top can
      // narrow its top rows away from the head; or both halves are too small alone. Cells of
      // the blob with another's cell at most head_join_gap_m below them (or up to kContactCells
      // above, beside them) and kContactCells to a side touch that one; at least
      // head_join_contact_cells of them, the blob's top above the other's and a mean depth step
      // across the contact of at most head_join_depth_m join it to the one it touches most.
      constexpr int kContactCells = 2;
      std::vector<int> contact_b(blobs.size(), -1);
      if (c.head_join_contact_cells > 0) {
        struct Contact {
          int b;          // the blob touched
          int n;          // cells of the blob too small alone touching it
          double dz_sum;  // the sum over those cells of the smallest depth step to it
        };
        std::vector<std::vector<Contact>> contacts(blobs.size());
        std::vector<Contact> near_bodies;  // of one cell
        for_filled([&](int i, int ix, int ih) {
          const int hb = label[static_cast<std::size_t>(i)];
          if (hb < 0 || blobs[static_cast<std::size_t>(hb)].kept) return;
          const float zi = map[static_cast<std::size_t>(i)];
          near_bodies.clear();
          for (int dh = -kContactCells; dh <= gap_rows; ++dh) {
            if (ih - dh < 0 || ih - dh >= nh) continue;
            for (int dx = -kContactCells; dx <= kContactCells; ++dx) {
              if (ix + dx < 0 || ix + dx >= nx) continue;
              const auto j = static_cast<std::size_t>(idx(ix + dx, ih - dh));
              if (!(map[j] > 0.0f)) continue;
              const int bj = label[j];
              if (bj < 0 || bj == hb) continue;
              const double dz = std::abs(static_cast<double>(map[j]) - static_cast<double>(zi));
              auto it = std::find_if(near_bodies.begin(), near_bodies.end(),
                                     [&](const Contact& k) { return k.b == bj; });
              if (it == near_bodies.end()) {
                near_bodies.push_back({bj, 1, dz});
              } else {
                it->dz_sum = std::min(it->dz_sum, dz);
              }
            }
          }
          auto& list = contacts[static_cast<std::size_t>(hb)];
          for (const Contact& nb : near_bodies) {
            auto it = std::find_if(list.begin(), list.end(), [&](const Contact& k) { return k.b == nb.b; });
            if (it == list.end()) {
              list.push_back(nb);
            } else {
              ++it->n;
              it->dz_sum += nb.dz_sum;
            }
          }
        });
        for (std::size_t hb = 0; hb < blobs.size(); ++hb) {
          int most = 0;
          for (const Contact& k : contacts[hb]) {
            const Blob& b = blobs[static_cast<std::size_t>(k.b)];
            if (blobs[hb].hi_ih <= b.hi_ih || k.n < c.head_join_contact_cells || k.n <= most) continue;
            if (k.dz_sum / k.n > c.head_join_depth_m) continue;
            most = k.n;
            contact_b[hb] = k.b;
          }
        }
      }
      for (Blob& h : blobs) {
        const double h_depth = h.end_depth / std::max(1, h.end_count);
        const int h_mid = (h.end_lo_ix + h.end_hi_ix) / 2;
        int best_b = -1;
        double best_dz = c.head_join_depth_m;
        for (std::size_t bi = 0; bi < blobs.size() && !h.big; ++bi) {
          const Blob& b = blobs[bi];
          if (!b.big || h.hi_ih <= b.hi_ih || std::abs(h.lo_ih - b.hi_ih) > gap_rows) continue;
          if (h_mid < b.end_lo_ix - overhang || h_mid > b.end_hi_ix + overhang) continue;
          const double dz = std::abs(h_depth - b.end_depth / std::max(1, b.end_count));
          if (dz <= best_dz) {
            best_dz = dz;
            best_b = static_cast<int>(bi);
          }
        }
        if (best_b < 0) best_b = contact_b[static_cast<std::size_t>(&h - blobs.data())];
        if (best_b < 0) continue;
        const int rb = find_root(parent, blobs[static_cast<std::size_t>(best_b)].root);
        const int rh = find_root(parent, h.root);
        const int lo = std::min(rb, rh), hi = std::max(rb, rh);
        parent[static_cast<std::size_t>(hi)] = lo;
        size[static_cast<std::size_t>(lo)] = size[static_cast<std::size_t>(rb)] +
                                             size[static_cast<std::size_t>(rh)];
        view_scale[static_cast<std::size_t>(lo)] = view_scale[static_cast<std::size_t>(rb)];
      }
    }
  }
  int n_clusters = 0;
  for_filled([&](int i, int, int) {
    const auto iu = static_cast<std::size_t>(i);
    if (parent[iu] == i) {
      root_cluster[iu] = size[iu] >= view_scale[iu] * c.min_cluster_cells ? n_clusters++ : -1;
    }
  });
  // Two people side by side, touching: one cluster with two heads. The cluster's top profile
  // (its highest row per column) has a peak per head; two peaks at least
  // split_min_separation_m apart, both higher than min_person_top_m, with the profile between
  // them dipping at least split_min_dip_m below the lower one, are split at the lowest column
  // between them (each part then goes through the person checks alone).
  const auto nxs = static_cast<std::size_t>(nx);
  col_top.assign(static_cast<std::size_t>(n_clusters) * nxs, -1);
  for_filled([&](int i, int ix, int ih) {
    const int k = root_cluster[static_cast<std::size_t>(find_root(parent, i))];
    if (k < 0) return;
    int& ct_ = col_top[static_cast<std::size_t>(k) * nxs + static_cast<std::size_t>(ix)];
    ct_ = std::max(ct_, ih);
  });
  const int n_whole = n_clusters;
  std::vector<std::vector<int>> splits(static_cast<std::size_t>(n_whole));
  std::vector<int> first_part(static_cast<std::size_t>(n_whole), -1);
  {
    const int sep = std::max(1, static_cast<int>(std::lround(c.split_min_separation_m / cell)));
    const int dip = std::max(1, static_cast<int>(std::lround(c.split_min_dip_m / cell)));
    const double min_top_rows = (c.min_person_top_m - c.min_height_m) / cell;
    std::vector<int> peaks;
    for (int k = 0; k < n_whole; ++k) {
      const int* prof = col_top.data() + static_cast<std::size_t>(k) * nxs;
      peaks.clear();
      for (int ix = 0; ix < nx; ++ix) {
        const int v = prof[ix];
        if (v < min_top_rows) continue;
        // A peak: the highest column within sep / 2 (the first of a plateau).
        bool peak = true;
        for (int j = std::max(0, ix - sep / 2); j <= std::min(nx - 1, ix + sep / 2) && peak; ++j) {
          peak = prof[j] < v || (prof[j] == v && j >= ix);
        }
        if (peak) peaks.push_back(ix);
      }
      for (std::size_t p = 0; p + 1 < peaks.size(); ++p) {
        const int a = peaks[p], b = peaks[p + 1];
        if (b - a < sep) continue;
        int low = a;
        for (int ix = a; ix <= b; ++ix) {
          if (prof[ix] < prof[low]) low = ix;
        }
        if (std::min(prof[a], prof[b]) - prof[low] >= dip) splits[static_cast<std::size_t>(k)].push_back(low);
      }
      if (!splits[static_cast<std::size_t>(k)].empty()) {
        first_part[static_cast<std::size_t>(k)] = n_clusters;
        n_clusters += static_cast<int>(splits[static_cast<std::size_t>(k)].size());
      }
    }
  }
  auto part_of = [&](int k, int ix) {
    if (k < 0 || first_part[static_cast<std::size_t>(k)] < 0) return k;
    const auto& sp = splits[static_cast<std::size_t>(k)];
    const int part = static_cast<int>(std::upper_bound(sp.begin(), sp.end(), ix - 1) - sp.begin());
    return part == 0 ? k : first_part[static_cast<std::size_t>(k)] + part - 1;
  };
  // Per cluster and row: extent and count.
  rows.assign(static_cast<std::size_t>(n_clusters) * nhs, Row{});
  std::vector<int> cells_of(static_cast<std::size_t>(n_clusters), 0);
  std::vector<double> sum_x_of(static_cast<std::size_t>(n_clusters), 0.0);
  std::vector<double> sum_z_of(static_cast<std::size_t>(n_clusters), 0.0);
  for_filled([&](int i, int ix, int ih) {
    const int k = part_of(root_cluster[static_cast<std::size_t>(find_root(parent, i))], ix);
    label[static_cast<std::size_t>(i)] = k;
    if (k < 0) return;
    Row& r = rows[static_cast<std::size_t>(k) * nhs + static_cast<std::size_t>(ih)];
    r.min_ix = std::min(r.min_ix, ix);
    r.max_ix = std::max(r.max_ix, ix);
    ++r.count;
    const auto ku = static_cast<std::size_t>(k);
    ++cells_of[ku];
    sum_x_of[ku] += x_of(ix);
    sum_z_of[ku] += map[static_cast<std::size_t>(i)];
  });
  result.clusters = n_clusters;
  result.timings.clustering = Clock::now() - t;

  // 5. Body levels per cluster, 6. Hough fits, 7. orientation.
  std::chrono::nanoseconds levels_time{0};
  std::chrono::nanoseconds hough_time{0};
  auto row_of = [&](int k, int ih) -> const Row& {
    return rows[static_cast<std::size_t>(k) * nhs + static_cast<std::size_t>(ih)];
  };
  // The cluster's cells within slice_half_height_m of a level.
  // With slice_column_mean, one point per column: the mean depth of its cells in the slice,
  // weighted by their number (fewer Hough votes, less depth noise). `cells` counts the cells.
  auto slice = [&](int k, double level_h, int& cells) {
    std::vector<WPoint> pts;
    cells = 0;
    const int ih0 = std::max(0, static_cast<int>(std::floor(
                                    (level_h - c.slice_half_height_m - c.min_height_m) / cell)));
    const int ih1 = std::min(nh - 1, static_cast<int>(std::floor(
                                         (level_h + c.slice_half_height_m - c.min_height_m) / cell)));
    int lo = std::numeric_limits<int>::max(), hi = -1;
    for (int ih = ih0; ih <= ih1; ++ih) {
      const Row& r = row_of(k, ih);
      if (r.count == 0) continue;
      lo = std::min(lo, r.min_ix);
      hi = std::max(hi, r.max_ix);
      for (int ix = r.min_ix; ix <= r.max_ix; ++ix) {
        const auto i = static_cast<std::size_t>(idx(ix, ih));
        if (!(map[i] > 0.0f && label[i] == k)) continue;
        ++cells;
        if (c.slice_column_mean) {
          col_sum[static_cast<std::size_t>(ix)] += map[i];
          ++col_n[static_cast<std::size_t>(ix)];
        } else {
          pts.push_back({x_of(ix), map[i], 1.0f});
        }
      }
    }
    if (c.slice_column_mean) {
      for (int ix = lo; ix <= hi; ++ix) {
        const auto u = static_cast<std::size_t>(ix);
        if (col_n[u] == 0) continue;
        pts.push_back({x_of(ix), col_sum[u] / col_n[u], static_cast<float>(col_n[u])});
        col_sum[u] = 0.0;
        col_n[u] = 0;
      }
    }
    return pts;
  };
  col_sum.assign(static_cast<std::size_t>(nx), 0.0);
  col_n.assign(static_cast<std::size_t>(nx), 0);
  // The map rows within band_m of a level (first, last; clamped to the map).
  auto band_rows = [&](double level_h, double band_m) {
    return std::pair<int, int>{
        std::max(0, static_cast<int>(std::floor((level_h - band_m - c.min_height_m) / cell))),
        std::min(nh - 1, static_cast<int>(std::floor((level_h + band_m - c.min_height_m) / cell)))};
  };
  // The midpoint of the cluster's outermost cells, averaged over the rows within band_m of a
  // level: the centre of a round body part seen from one side (its silhouette points are
  // where the line of sight grazes it), independent of its size.
  auto silhouette_mid = [&](int k, double level_h, double band_m, double& mx, double& mz) {
    const auto [ih0, ih1] = band_rows(level_h, band_m);
    double sx = 0.0, sz = 0.0;
    int n = 0;
    for (int ih = ih0; ih <= ih1; ++ih) {
      const Row& r = row_of(k, ih);
      if (r.count < 2) continue;
      sx += 0.5 * (x_of(r.min_ix) + x_of(r.max_ix));
      sz += 0.5 * (static_cast<double>(map[static_cast<std::size_t>(idx(r.min_ix, ih))]) +
                   static_cast<double>(map[static_cast<std::size_t>(idx(r.max_ix, ih))]));
      ++n;
    }
    if (n == 0) return false;
    mx = sx / n;
    mz = sz / n;
    return true;
  };
  // The bearing (atan2(x, z)) of the midpoint between the cluster's outermost cells, averaged
  // over the rows within band_m of a level: where the lines of sight graze the body on each side.
  // None when an outline is not the body's own in a third of those rows or more: cut by the
  // image's side, or by something nearer just beside it (someone in front hides that side).
  // The image's sides for an outline: the right one, and on the left the band of the matcher's
  // disparity range, where the left image has no match in the right one (with pad_left, only
  // the columns nearer the edge than the outline's own disparity, f b / z); a margin of a few
  // pixels (a 1 cm cell spans 2.5 px at 2 m, 5 px at 1 m).
  constexpr double kSideMarginPx = 6.0;
  const double u_left_px =
      static_cast<double>((c.disparity.min_disparity_px + c.disparity.num_disparities) * c.disparity.downscale) +
      kSideMarginPx;
  const double u_right_px = W - 1 - kSideMarginPx;
  // Something within this many pixels outside the outline, and this much nearer than it, hides
  // the body there. Between the two lies the strip of background that only one camera sees
  // (no disparity): f b (1 / z_near - 1 / z_far), 13 px for someone at 1.8 m before someone
  // at 2.9 m with f b = 60 px m.
  constexpr double kBesidePx = 24.0;
  constexpr double kNearerM = 0.10;
  // Whether the outline cell ix_edge (depth z_edge) of row ih has, beyond it on the side `step`
  // (-1: left, +1: right), the image's side or something nearer within kBesidePx: the cells
  // whose bearing lies in that sliver and whose depth lies between min_depth_m and z_edge -
  // kNearerM lie within the columns scanned.
  // hidden_by says what hides it: kNotHidden, kImageSide, or the label of the nearer cell (-1: a
  // cell of no cluster).
  constexpr int kNotHidden = -3, kImageSide = -2;
  // Cells labelled skip_label (a cluster's own, or kNotHidden for none) do not hide it.
  auto hidden_by = [&](int ix_edge, int step, int ih, double z_edge, int skip_label) {
    const double x_edge = x_of(ix_edge);
    const double u = cx + f * x_edge / z_edge;
    const double u_left_edge_px = c.disparity.pad_left ? fb / z_edge + kSideMarginPx : u_left_px;
    if (u < u_left_edge_px || u > u_right_px) return kImageSide;
    const double z_far = z_edge - kNearerM;
    if (z_far <= c.min_depth_m) return kNotHidden;
    const double t0 = x_edge / z_edge,
                 t1 = (u + step * kBesidePx - cx) / f;  // tangents of the sliver
    const double lo_t = std::min(t0, t1), hi_t = std::max(t0, t1);
    const double x_lo = std::min(lo_t * c.min_depth_m, lo_t * z_far);
    const double x_hi = std::max(hi_t * c.min_depth_m, hi_t * z_far);
    const int ix0 = std::max(0, static_cast<int>(std::floor((x_lo + c.max_lateral_m) / cell)));
    const int ix1 = std::min(nx - 1, static_cast<int>(std::floor((x_hi + c.max_lateral_m) / cell)));
    for (int ix = ix0; ix <= ix1; ++ix) {
      if (ix == ix_edge) continue;
      const auto i = static_cast<std::size_t>(idx(ix, ih));
      const double z = map[i];
      if (!(z > 0.0) || z > z_far || label[i] == skip_label) continue;
      const double tz = x_of(ix) / z;
      if (tz >= lo_t && tz <= hi_t) return label[i];
    }
    return kNotHidden;
  };
  // Whether the outline cell ix_edge (depth z_edge) of row ih runs along the range limit: within
  // range_cut_band_m of max_depth_m, with points just beyond it (marked in `beyond`, within
  // range_cut_band_m of its depth) in every column out to range_cut_run_m from it on the side
  // `step`, each within a row up or down.
  const int run_cells = std::max(1, static_cast<int>(std::lround(c.range_cut_run_m / cell)));
  auto range_cut = [&](int ix_edge, int step, int ih, double z_edge) {
    if (!(beyond_band > 0.0) || z_edge < c.max_depth_m - beyond_band) return false;
    for (int j = 1; j <= run_cells; ++j) {
      const int ix = ix_edge + step * j;
      if (ix < 0 || ix >= nx) return false;
      bool any = false;
      for (int jh = std::max(0, ih - 1); jh <= std::min(nh - 1, ih + 1) && !any; ++jh) {
        const double b = beyond[static_cast<std::size_t>(idx(ix, jh))];
        any = b > 0.0 && b - z_edge <= beyond_band;
      }
      if (!any) return false;
    }
    return true;
  };
  auto hidden = [&](int ix_edge, int step, int ih, double z_edge) {
    return hidden_by(ix_edge, step, ih, z_edge, kNotHidden) != kNotHidden;
  };
  // Which sides of a cluster's outline are not its own at a level (bit 1: left, 2: right): hidden
  // in a third of the rows within band_m of it or more (by the image's side or something nearer);
  // and on each side what hides it most often (hidden_by's codes).
  struct OutlineCut {
    int sides = 0;
    std::array<int, 2> by{kNotHidden, kNotHidden};
    std::array<double, 2> edge_m{0.0, 0.0};  // mean x of the outermost cells on each side
  };
  std::vector<std::pair<int, int>> cause_counts;  // (cause, rows), scratch
  auto outline_cut = [&](int k, double level_h, double band_m) {
    const auto [ih0, ih1] = band_rows(level_h, band_m);
    OutlineCut out;
    for (int side = 0; side < 2; ++side) {
      cause_counts.clear();
      int n = 0, cut = 0;
      double edge_sum = 0.0;
      for (int ih = ih0; ih <= ih1; ++ih) {
        const Row& r = row_of(k, ih);
        if (r.count < 2) continue;
        const int ix = side == 0 ? r.min_ix : r.max_ix;
        const double z = map[static_cast<std::size_t>(idx(ix, ih))];
        if (!(z > 0.0)) continue;
        ++n;
        edge_sum += x_of(ix);
        int by = hidden_by(ix, side == 0 ? -1 : 1, ih, z, k);  // not by its own nearer parts
        if (by == kNotHidden && range_cut(ix, side == 0 ? -1 : 1, ih, z)) by = -1;
        if (by == kNotHidden) continue;
        ++cut;
        auto it = std::find_if(cause_counts.begin(), cause_counts.end(),
                               [by](const auto& e) { return e.first == by; });
        if (it == cause_counts.end()) {
          cause_counts.emplace_back(by, 1);
        } else {
          ++it->second;
        }
      }
      if (n > 0) out.edge_m[static_cast<std::size_t>(side)] = edge_sum / n;
      if (n == 0 || 3 * cut < n) continue;
      out.sides |= 1 << side;
      out.by[static_cast<std::size_t>(side)] =
          std::max_element(cause_counts.begin(), cause_counts.end(),
                           [](const auto& a, const auto& b) { return a.second < b.second; })
              ->first;
    }
    return out;
  };
  auto silhouette_bearing = [&](int k, double level_h, double band_m, double& bearing) {
    const auto [ih0, ih1] = band_rows(level_h, band_m);
    double sum = 0.0;
    int n = 0, cut = 0;
    for (int ih = ih0; ih <= ih1; ++ih) {
      const Row& r = row_of(k, ih);
      if (r.count < 2) continue;
      const double z0 = map[static_cast<std::size_t>(idx(r.min_ix, ih))];
      const double z1 = map[static_cast<std::size_t>(idx(r.max_ix, ih))];
      if (!(z0 > 0.0) || !(z1 > 0.0)) continue;
      if (hidden(r.min_ix, -1, ih, z0) || hidden(r.max_ix, 1, ih, z1)) ++cut;
      sum += 0.5 * (std::atan2(x_of(r.min_ix), z0) + std::atan2(x_of(r.max_ix), z1));
      ++n;
    }
    if (n == 0 || 3 * cut >= n) return false;
    bearing = sum / n;
    return true;
  };
  // The depth of a surface facing the camera: the mean of the nearest quarter of the cluster's
  // cells in rows ih0..ih1 (0 when there are none).
  auto near_depth = [&](int k, int ih0, int ih1) {
    near_scratch.clear();
    for (int ih = std::max(0, ih0); ih <= std::min(nh - 1, ih1); ++ih) {
      const Row& r = row_of(k, ih);
      for (int ix = r.min_ix; ix <= r.max_ix; ++ix) {
        const auto i = static_cast<std::size_t>(idx(ix, ih));
        if (map[i] > 0.0f && label[i] == k) near_scratch.push_back(map[i]);
      }
    }
    if (near_scratch.empty()) return 0.0;
    const std::size_t n = std::max<std::size_t>(1, near_scratch.size() / 4);
    std::nth_element(near_scratch.begin(), near_scratch.begin() + static_cast<std::ptrdiff_t>(n - 1),
                     near_scratch.end());
    double sum = 0.0;
    for (std::size_t j = 0; j < n; ++j) {
      sum += near_scratch[j];
    }
    return sum / static_cast<double>(n);
  };
  // The appearance cue's image, when it is used and at hand.
  const std::uint8_t* gray_data =
      left != nullptr && c.facing_appearance_weight > 0.0 ? left->data.data() : nullptr;
  // The mean grey level of the left image's pixels that fell into the cluster's cells in rows
  // ih0..ih1 (within smoothing_gap_m of the cell's depth); < 0: none. The image is scanned only
  // where those rows and the cluster's extent and depths there can be seen.
  auto mean_gray = [&](int k, int ih0, int ih1) {
    ih0 = std::max(0, ih0);
    ih1 = std::min(nh - 1, ih1);
    int lo = std::numeric_limits<int>::max(), hi = -1;
    float z_min = std::numeric_limits<float>::infinity(), z_max = 0.0f;
    for (int ih = ih0; ih <= ih1; ++ih) {
      const Row& r = row_of(k, ih);
      for (int ix = r.min_ix; ix <= r.max_ix; ++ix) {
        const auto i = static_cast<std::size_t>(idx(ix, ih));
        if (!(map[i] > 0.0f && label[i] == k)) continue;
        lo = std::min(lo, ix);
        hi = std::max(hi, ix);
        z_min = std::min(z_min, map[i]);
        z_max = std::max(z_max, map[i]);
      }
    }
    if (hi < 0 || gray_data == nullptr) return -1.0;
    const double depth_gap = c.smoothing_gap_m;
    const double zl_near = std::max(c.min_depth_m, static_cast<double>(z_min) - depth_gap);
    const double zl_far = static_cast<double>(z_max) + depth_gap;
    const double h_lo = c.min_height_m + ih0 * cell, h_hi = c.min_height_m + (ih1 + 1) * cell;
    const double x_lo = x_of(lo) - 0.5 * cell, x_hi = x_of(hi) + 0.5 * cell;
    double sum = 0.0;
    int n = 0;
    for (int v = 0; v < H; ++v) {
      const double yv = (v - cy) / f;
      const double ay = yv * ct + st;
      const double az = ct - yv * st;
      if (!(az > 0.0)) continue;
      // The heights this row sees between the depths, and the columns of the extent there.
      const double za = zl_near / az, zb = zl_far / az;
      const double ha = level.height_m - za * ay, hb = level.height_m - zb * ay;
      if (std::max(ha, hb) < h_lo || std::min(ha, hb) >= h_hi) continue;
      const double u_lo = cx + f * std::min(x_lo / za, x_lo / zb);
      const double u_hi = cx + f * std::max(x_hi / za, x_hi / zb);
      const int u0 = std::max(0, static_cast<int>(std::floor(u_lo)));
      const int u1 = std::min(W - 1, static_cast<int>(std::ceil(u_hi)));
      const float* row = disp.disparity_px.data() + static_cast<std::size_t>(v) * W;
      const std::uint8_t* gray_row = gray_data + static_cast<std::size_t>(v) * W;
      for (int u = u0; u <= u1; ++u) {
        const float d = row[u];
        if (!(d > 0.0f) || !std::isfinite(d)) continue;
        const double z = fb / d;
        const double zl = z * az;
        const double hgt = level.height_m - z * ay;
        if (hgt < h_lo || hgt >= h_hi) continue;
        const double x = col_x[static_cast<std::size_t>(u)] * z;
        const int ix = static_cast<int>(std::floor((x + c.max_lateral_m) / cell));
        if (ix < lo || ix > hi) continue;
        const int ih = std::clamp(static_cast<int>((hgt - c.min_height_m) / cell), ih0, ih1);
        const auto i = static_cast<std::size_t>(idx(ix, ih));
        if (label[i] != k || !(std::abs(zl - map[i]) <= depth_gap)) continue;
        sum += gray_row[u];
        ++n;
      }
    }
    return n > 0 ? sum / n : -1.0;
  };
  result.rejected.clear();
  RejectedCluster rej;  // the measurements of the cluster being checked, so far
  auto reject = [&](Rejection why) {
    rej.reason = why;
    result.rejected.push_back(rej);
  };
  // The clusters taken for people so far, with their outlines' cuts (for the hidden-outline rule
  // after the loop) and their measurements (if that rule turns them down).
  struct Accepted {
    int label;
    std::array<OutlineCut, 3> cuts;  // chest, neck, nose levels
    RejectedCluster rej;
  };
  std::vector<Accepted> accepted;
  constexpr double kNeckBandM = 0.02;
  constexpr double kMaxShoulderStepM = 0.35;  // people of the accuracy grids: up to 0.32 m
  for (int k = 0; k < n_clusters; ++k) {
    t = Clock::now();
    rej = {};
    rej.cells = cells_of[static_cast<std::size_t>(k)];
    if (rej.cells > 0) {
      rej.x_m = sum_x_of[static_cast<std::size_t>(k)] / rej.cells;
      rej.z_m = sum_z_of[static_cast<std::size_t>(k)] / rej.cells;
    }
    int top = -1;
    for (int ih = nh - 1; ih >= 0; --ih) {
      if (row_of(k, ih).count > 0) {
        top = ih;
        break;
      }
    }
    if (top < 0) continue;
    const double top_h = h_of(top);
    rej.top_m = top_h;
    // Clipped by the top of the map (a wall or the ceiling) or out of the person range.
    if (top >= nh - 2 || top_h < c.min_person_top_m || top_h > c.max_person_top_m) {
      levels_time += Clock::now() - t;
      reject(Rejection::kTopOutOfRange);
      continue;
    }
    // Neck: the narrowest row (3-row mean of the extents) in the search window.
    const int from = top - static_cast<int>(std::lround(c.neck_search_from_m / cell));
    const int to = std::max(1, top - static_cast<int>(std::lround(c.neck_search_to_m / cell)));
    auto width = [&](int ih) {
      const Row& r = row_of(k, ih);
      return r.count >= 2 ? static_cast<double>(r.max_ix - r.min_ix + 1)
                          : std::numeric_limits<double>::infinity();
    };
    // The mean width of the rows within `half` of ih (infinite when one is out of the map or
    // has fewer than 2 cells).
    auto mean_width = [&](int ih, int half) {
      double sum = 0.0;
      for (int j = ih - half; j <= ih + half; ++j) {
        sum += j >= 0 && j < nh ? width(j) : std::numeric_limits<double>::infinity();
      }
      return sum / (2 * half + 1);
    };
    int neck = -1;
    double best_w = std::numeric_limits<double>::infinity();
    for (int ih = from; ih >= to; --ih) {
      const double w3 = mean_width(ih, 1);
      if (w3 < best_w) {
        best_w = w3;
        neck = ih;
      }
    }
    if (neck < 0) {
      levels_time += Clock::now() - t;
      reject(Rejection::kNoNeck);
      continue;
    }
    const double neck_h = h_of(neck);
    const double nose_h = 0.5 * (top_h + neck_h);
    const double chest_h = neck_h - c.chest_below_neck_m;
    int chest_cells = 0, head_cells = 0;
    const std::vector<WPoint> chest_pts = slice(k, chest_h, chest_cells);
    const std::vector<WPoint> head_pts = slice(k, nose_h, head_cells);
    levels_time += Clock::now() - t;
    if (chest_cells < c.min_slice_points) {
      reject(Rejection::kFewChestPoints);
      continue;
    }
    double sx0 = chest_pts[0].x, sx1 = chest_pts[0].x;
    for (const auto& p : chest_pts) {
      sx0 = std::min(sx0, p.x);
      sx1 = std::max(sx1, p.x);
    }
    const double chest_w = (sx1 - sx0) + cell;
    rej.chest_width_m = chest_w;
    if (sx1 - sx0 > c.max_slice_width_m) {
      reject(Rejection::kChestTooWide);
      continue;
    }
    if (chest_w < c.min_slice_width_m) {
      reject(Rejection::kChestTooNarrow);
      continue;
    }
    const LineFit line = fit_line(chest_pts);
    rej.chest_line_rms_m = line.rms_m;
    // Face-on: the line's angle to the line of sight through the slice's mean is at least
    // pi/2 - flat_chest_facing_rad.
    const double ray_m = std::hypot(line.mean_x, line.mean_z);
    const bool face_on = ray_m > 0.0 && std::abs(line.dir_x * line.mean_x + line.dir_z * line.mean_z) <
                                            ray_m * std::sin(c.flat_chest_facing_rad);
    if ((face_on && rej.chest_line_rms_m < c.min_chest_line_rms_m) ||
        rej.chest_line_rms_m < c.min_chest_line_rms_any_m) {
      reject(Rejection::kChestFlat);
      continue;
    }
    // Body shape: a head no wider than max_head_width_m on a neck clearly narrower than the
    // head and the chest. Furniture and walls of person height are as wide at the "neck" as
    // above and below it. Widths are row extents (the neck: the 3-row mean found above).
    const double neck_w = best_w * cell;
    rej.neck_width_m = neck_w;
    if (neck_w > c.max_neck_to_chest_width * chest_w) {
      reject(Rejection::kNeckWideForChest);
      continue;
    }
    double head_w = std::numeric_limits<double>::infinity();
    if (head_cells >= c.min_head_points) {
      // The head's width: the narrowest row from head_width_below_nose_m below the nose level
      // up to it (below a hat's brim).
      const int nose = static_cast<int>(std::floor((nose_h - c.min_height_m) / cell));
      const int head_from = std::max(
          neck + 1, nose - static_cast<int>(std::lround(c.head_width_below_nose_m / cell)));
      const int half = (c.head_width_rows - 1) / 2;
      for (int ih = head_from; ih <= nose; ++ih)
        head_w = std::min(head_w, mean_width(ih, half) * cell);
      if (std::isfinite(head_w)) rej.head_width_m = head_w;
      if (std::isfinite(head_w) && head_w > c.max_head_width_m) {
        reject(Rejection::kHeadTooWide);
        continue;
      }
      if (std::isfinite(head_w) && head_w < c.min_head_width_m) {
        reject(Rejection::kHeadTooNarrow);
        continue;
      }
      const double px_m = rej.z_m > 0.0 ? rej.z_m / f : 0.0;  // a pixel's width at the depth
      if (std::isfinite(head_w) &&
          neck_w > c.max_neck_to_head_width * head_w + c.neck_to_head_tolerance_px * px_m) {
        reject(Rejection::kNeckWideForHead);
        continue;
      }
      if (std::isfinite(head_w) && c.flat_top_head_width_m > 0.0 && c.flat_top_neck_to_head > 0.0 &&
          head_w >= c.flat_top_head_width_m && neck_w >= c.flat_top_neck_to_head * head_w) {
        reject(Rejection::kFlatTop);
        continue;
      }
      if (std::isfinite(head_w) && c.wide_top_head_width_m > 0.0 && c.wide_top_neck_to_head > 0.0 &&
          head_w >= c.wide_top_head_width_m && neck_w >= c.wide_top_neck_to_head * head_w) {
        reject(Rejection::kFlatTop);
        continue;
      }
    }

    t = Clock::now();
    const HoughFit chest = hough_fit(chest_pts, chest_model, hough);
    HoughFit head;
    if (head_cells >= c.min_head_points) {
      head = hough_fit(head_pts, head_model, hough);
    }
    hough_time += Clock::now() - t;
    rej.chest_score = chest.ok ? chest.score : 0.0;
    if (!chest.ok || !(chest.score >= c.min_chest_score)) {
      reject(Rejection::kChestScore);
      continue;
    }

    Detection det;
    det.x_m = chest.x;
    det.z_m = chest.z;
    if (c.silhouette_lateral_max_m > 0.0) {
      double bearing = 0.0;
      const double range_m = std::hypot(chest.x, chest.z);
      const std::optional<double> bias_rad =
          tangent_bisector_bias(chest.x, chest.z, c.chest_semi_major_m, c.chest_semi_minor_m, chest.angle_rad);
      if (bias_rad && silhouette_bearing(k, chest_h, c.facing_chest_band_m, bearing) && range_m > 0.0) {
        bearing -= *bias_rad;
        const double across_m = range_m * std::sin(bearing - std::atan2(chest.x, chest.z));
        if (std::abs(across_m) <= c.silhouette_lateral_max_m) {
          det.x_m = range_m * std::sin(bearing);
          det.z_m = range_m * std::cos(bearing);
        }
      }
    }
    const double yl = level.height_m - chest_h;
    det.p_C_x_m = det.x_m;
    det.p_C_y_m = yl * ct - det.z_m * st;
    det.p_C_z_m = yl * st + det.z_m * ct;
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
      // Two estimates of the head's offset from the chest along the minor axis: the Hough
      // centres (biased in depth by chests deeper or shallower than chest_semi_minor_m) and the
      // silhouette midpoints (size-free; across the line of sight as sharp as the image's edges,
      // along it the noisiest depths of all, those at the body's outline). Each is split into
      // its part across the line of sight and its part along it, weighted by how far each can
      // be trusted; the weighted sum picks the sign. The confidence is full when that sum says
      // facing_full_offset_m, and halved when the two estimates disagree.
      const double along_hough = (head.x - chest.x) * fx + (head.z - chest.z) * fz;
      double hmx = 0.0, hmz = 0.0, cmx = 0.0, cmz = 0.0;
      const bool sil = silhouette_mid(k, nose_h, c.facing_head_band_m, hmx, hmz) &&
                       silhouette_mid(k, chest_h, c.facing_chest_band_m, cmx, cmz);
      const double ray_n = std::hypot(chest.x, chest.z);
      const double rx = ray_n > 1e-9 ? chest.x / ray_n : 0.0;
      const double rz = ray_n > 1e-9 ? chest.z / ray_n : 1.0;
      const double f_lat = fx * rz - fz * rx;  // the minor axis across and along the line of sight
      const double f_dep = fx * rx + fz * rz;
      auto weighted = [&](double dx, double dz, double w_lat, double w_dep) {
        return w_lat * (dx * rz - dz * rx) * f_lat + w_dep * (dx * rx + dz * rz) * f_dep;
      };
      const double w_hough = weighted(head.x - chest.x, head.z - chest.z, c.facing_hough_lateral_weight,
                                      c.facing_hough_depth_weight);
      const double w_sil = sil ? weighted(hmx - cmx, hmz - cmz, c.facing_silhouette_lateral_weight,
                                          c.facing_silhouette_depth_weight)
                               : 0.0;
      const double along_sil = sil ? (hmx - cmx) * fx + (hmz - cmz) * fz : 0.0;
      // What the weighted sum is for a head offset of 1 m along this axis: its scale.
      const double scale =
          (c.facing_hough_lateral_weight + (sil ? c.facing_silhouette_lateral_weight : 0.0)) * f_lat * f_lat +
          (c.facing_hough_depth_weight + (sil ? c.facing_silhouette_depth_weight : 0.0)) * f_dep * f_dep +
          c.facing_neck_weight * std::abs(f_dep);
      const double toward = f_dep < 0.0 ? 1.0 : -1.0;  // the axis as it is points to the camera
      // The face stands out from the neck towards the camera (~6 cm), the back of the head
      // hardly (~1 cm): the step between the near surfaces of the nose rows and the neck rows,
      // less facing_neck_step_m, is evidence for a front view, as far as the axis faces the camera.
      const int nose_row = static_cast<int>(std::floor((nose_h - c.min_height_m) / cell));
      const double head_near = near_depth(k, nose_row - 2, nose_row + 2);
      const double neck_near = near_depth(k, neck - 1, neck + 1);
      double w_neck = 0.0;
      if (c.facing_neck_weight > 0.0 && head_near > 0.0 && neck_near > 0.0) {
        w_neck = toward * c.facing_neck_weight * (neck_near - head_near - c.facing_neck_step_m) * std::abs(f_dep);
      }
      // The face is skin like the neck, the back of the head hair: their grey levels' log ratio,
      // against facing_appearance_log_ratio and clamped to +-that (so that it never outweighs
      // a clear head offset near the camera, where a hat's brim or a face in shadow can mislead
      // it).
      const double head_gray =
          gray_data != nullptr ? mean_gray(k, nose_row - 2, nose_row + 2) : -1.0;
      const double neck_gray = gray_data != nullptr ? mean_gray(k, neck - 1, neck + 1) : -1.0;
      const bool appearance = head_gray > 0.0 && neck_gray > 0.0;
      double w_app = 0.0;
      if (c.facing_appearance_weight > 0.0 && appearance) {
        const double t_lr = c.facing_appearance_log_ratio;
        w_app = toward * c.facing_appearance_weight *
                std::clamp(t_lr - std::abs(std::log(head_gray / neck_gray)), -t_lr, t_lr) *
                std::abs(f_dep);
      }
      const double along = w_hough + w_sil + w_neck + w_app;
      {
        auto& q = det.facing_cues;
        const double hdx = head.x - chest.x, hdz = head.z - chest.z;
        q.hough_lat_m = toward * (hdx * rz - hdz * rx) * f_lat;
        q.hough_dep_m = toward * (hdx * rx + hdz * rz) * f_dep;
        q.silhouette = sil;
        if (sil) {
          q.silhouette_lat_m = toward * ((hmx - cmx) * rz - (hmz - cmz) * rx) * f_lat;
          q.silhouette_dep_m = toward * ((hmx - cmx) * rx + (hmz - cmz) * rz) * f_dep;
        }
        q.neck = head_near > 0.0 && neck_near > 0.0;
        q.neck_step_m = q.neck ? neck_near - head_near : 0.0;
        q.axis_lat = std::abs(f_lat);
        q.axis_dep = std::abs(f_dep);
        q.appearance = appearance;
        q.head_gray = appearance ? head_gray : 0.0;
        q.neck_gray = appearance ? neck_gray : 0.0;
      }
      det.head_offset_hough_m = toward * along_hough;
      det.head_offset_silhouette_m = toward * along_sil;
      if (along < 0.0) {
        fx = -fx;
        fz = -fz;
      }
      const double offset_m = scale > 1e-9 ? std::abs(along) / scale : 0.0;
      det.facing_confidence = std::clamp(offset_m / c.facing_full_offset_m, 0.0, 1.0);
      if (sil && w_hough * w_sil < 0.0) det.facing_confidence *= 0.5;
      // Front: the facing direction points towards the camera (at the origin).
      det.facing = (fx * -chest.x + fz * -chest.z) > 0.0 ? Facing::kFront : Facing::kBack;
    }
    det.facing_x = fx;
    det.facing_z = fz;
    det.orientation_rad = std::atan2(fx, fz);
    const double head_term = head.ok ? 0.5 + 0.5 * std::clamp(head.score, 0.0, 1.0) : 0.5;
    det.confidence = std::clamp(chest.score, 0.0, 1.0) * head_term;
    det.cluster_cells = cells_of[static_cast<std::size_t>(k)];
    det.head_width_m = std::isfinite(head_w) ? head_w : 0.0;
    det.neck_width_m = neck_w;
    det.chest_width_m = chest_w;
    det.chest_line_rms_m = rej.chest_line_rms_m;
    const std::array<OutlineCut, 3> cuts{outline_cut(k, chest_h, c.facing_chest_band_m),
                                         outline_cut(k, neck_h, kNeckBandM),
                                         outline_cut(k, nose_h, c.facing_head_band_m)};
    det.chest_cut = cuts[0].sides;
    det.neck_cut = cuts[1].sides;
    det.head_cut = cuts[2].sides;
    // How far the chest's outline stands out beyond the neck's on each side (shoulders).
    det.shoulder_step_m = {cuts[1].edge_m[0] - cuts[0].edge_m[0],
                           cuts[0].edge_m[1] - cuts[1].edge_m[1]};
    bool finite = true;
    for (double v : {det.x_m, det.z_m, det.p_C_y_m, det.p_C_z_m, det.orientation_rad,
                     det.confidence, det.head.x_m, det.head.z_m}) {
      finite = finite && std::isfinite(v);
    }
    // Cut off by the top of the image: the person's highest cells (at their median depth: the
    // matcher fattens the top edge towards the camera) project onto the top rows, so the body
    // levels above are not what they seem.
    double top_z = std::numeric_limits<double>::infinity();
    {
      top_depths.clear();
      const Row& r = row_of(k, top);
      for (int ix = r.min_ix; ix <= r.max_ix; ++ix) {
        const auto i = static_cast<std::size_t>(idx(ix, top));
        if (map[i] > 0.0f && label[i] == k) top_depths.push_back(map[i]);
      }
      if (!top_depths.empty()) {
        const auto mid = top_depths.begin() + static_cast<std::ptrdiff_t>(top_depths.size() / 2);
        std::nth_element(top_depths.begin(), mid, top_depths.end());
        top_z = *mid;
      }
    }
    const double top_y = level.height_m - top_h;  // level frame y (down)
    const double top_y_c = top_y * ct - top_z * st;
    const double top_z_c = top_y * st + top_z * ct;
    const double v_top = top_z_c > 0.0 ? cy + f * top_y_c / top_z_c : 0.0;  // image row
    bool cut_off = !(top_z_c > 0.0) || v_top < c.top_margin_px;
    if (cut_off && top_z_c > 0.0 && c.top_clear_min_fraction > 0.0) {
      // What the image shows just above the top: the background over a head (farther by a
      // quarter or more), or more of whatever the frame cut.
      const int v_probe = static_cast<int>(std::floor(v_top)) - c.top_clear_probe_px;
      const Row& r = row_of(k, top);
      const int u0 = std::max(0, static_cast<int>(std::ceil(cx + f * x_of(r.min_ix) / top_z_c)));
      const int u1 =
          std::min(W - 1, static_cast<int>(std::floor(cx + f * x_of(r.max_ix) / top_z_c)));
      if (v_probe >= 0 && v_probe < H && u0 <= u1) {
        const float d_far = static_cast<float>(0.8 * fb / top_z_c);
        const float* row = disp.disparity_px.data() + static_cast<std::size_t>(v_probe) * W;
        int farther = 0;
        for (int u = u0; u <= u1; ++u) farther += row[u] > 0.0f && row[u] < d_far ? 1 : 0;
        cut_off = farther < c.top_clear_min_fraction * (u1 - u0 + 1);
      }
    }
    if (!finite) {
      reject(Rejection::kNotFinite);
    } else if (cut_off) {
      reject(Rejection::kCutOff);
    } else {
      result.people.push_back(det);
      accepted.push_back({k, cuts, rej});
    }
  }
  // An outline hidden on one side at the chest, the neck and the nose levels alike, by the image's
  // side or by something that is not a person, does not show the body's shape: the narrower neck
  // and head that made it a person are where the hiding edge runs (furniture seen past a nearer
  // box or at the image's side: 22 of the 32 false persons of two accuracy grids' 1200 empty
  // rooms; none of their 944 people). Hidden by a person in front (people in a line) it stays.
  // Nearest first, so that what hides a cluster has been judged before it.
  if (c.reject_hidden_outline && !accepted.empty()) {
    std::vector<std::size_t> order(accepted.size());
    for (std::size_t i = 0; i < order.size(); ++i) order[i] = i;
    std::sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) {
      return result.people[a].z_m < result.people[b].z_m;
    });
    std::vector<char> keep(accepted.size(), 1);
    auto is_person = [&](int label_k) {
      for (std::size_t j = 0; j < accepted.size(); ++j) {
        if (accepted[j].label == label_k) return keep[j] != 0;
      }
      return false;
    };
    for (const std::size_t i : order) {
      const Accepted& a = accepted[i];
      const Detection& d = result.people[i];
      for (int side = 0; side < 2 && keep[i]; ++side) {
        if (!(a.cuts[0].sides & a.cuts[1].sides & a.cuts[2].sides & (1 << side))) continue;
        // Hidden by people: at two levels or more by someone taken for a person, at the others
        // perhaps by cells of no cluster (an arm split off and dropped).
        bool by_image_side = true;
        int by_person = 0, by_nothing_kept = 0;
        for (const OutlineCut& cut : a.cuts) {
          const int by = cut.by[static_cast<std::size_t>(side)];
          by_person += by >= 0 && is_person(by) ? 1 : 0;
          by_nothing_kept += by == -1 ? 1 : 0;
          by_image_side = by_image_side && by == kImageSide;
        }
        const bool by_people = by_person >= 2 && by_person + by_nothing_kept == 3;
        if (by_people) continue;
        // Cut by the image's side, the other side whole at the chest and the neck and showing
        // shoulders: a person half out of the image (the other side of furniture is as straight
        // as the cut one; a shoulder stands out from the neck by at most ~0.3 m).
        const int other = 1 - side;
        const bool other_whole = !((a.cuts[0].sides | a.cuts[1].sides) & (1 << other));
        const double step_m = d.shoulder_step_m[static_cast<std::size_t>(other)];
        if (by_image_side && other_whole && step_m >= c.hidden_outline_min_shoulder_step_m &&
            step_m <= kMaxShoulderStepM) {
          continue;
        }
        keep[i] = 0;
      }
    }
    std::vector<Detection> kept;
    kept.reserve(result.people.size());
    for (std::size_t i = 0; i < accepted.size(); ++i) {
      if (keep[i]) {
        kept.push_back(std::move(result.people[i]));
      } else {
        RejectedCluster r = accepted[i].rej;
        r.reason = Rejection::kOutlineHidden;
        result.rejected.push_back(r);
      }
    }
    result.people = std::move(kept);
  }
  result.timings.body_levels = levels_time;
  result.timings.hough = hough_time;
}

}  // namespace lineup::people_detection
