#include "detect_command.hpp"

#include <yaml-cpp/yaml.h>
#include <lineup/core/parameters.hpp>
#include <lineup/people_detection/detector.hpp>
#include <lineup/people_detection/detector_params.hpp>

#include <CLI/CLI.hpp>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

namespace lineup::cli {

namespace {

namespace pd = lineup::people_detection;
constexpr double kPi = 3.14159265358979323846;

struct DetectOptions {
  std::string left, right, calib, params, disparity_out, topdown_out;
  std::optional<double> focal_px, baseline_m, cx_px, cy_px, camera_height_m, tilt_deg;
  bool json = false;
};

// The geometry of the pair: flags over the calib file over the simulated camera's defaults.
struct Geometry {
  pd::StereoGeometry stereo;
  pd::CameraLevel level;
  bool defaulted = false;  // focal length or baseline not given anywhere
};

Geometry geometry_of(const DetectOptions& o) {
  std::optional<double> focal, baseline, cx, cy, height, tilt_deg;
  if (!o.calib.empty()) {
    YAML::Node n;
    try {
      n = YAML::LoadFile(o.calib);
    } catch (const YAML::Exception& e) {
      throw std::runtime_error(o.calib + ": " + e.what());
    }
    if (!n.IsMap()) throw std::runtime_error(o.calib + ": expected a YAML map");
    for (const auto& kv : n) {
      const auto key = kv.first.as<std::string>();
      double v = 0.0;
      try {
        v = kv.second.as<double>();
      } catch (const YAML::Exception&) {
        throw std::runtime_error(o.calib + ": " + key + ": must be a number");
      }
      if (!std::isfinite(v)) throw std::runtime_error(o.calib + ": " + key + ": must be finite");
      if (key == "focal_px") {
        focal = v;
      } else if (key == "baseline_m") {
        baseline = v;
      } else if (key == "cx_px") {
        cx = v;
      } else if (key == "cy_px") {
        cy = v;
      } else if (key == "camera_height_m") {
        height = v;
      } else if (key == "tilt_deg") {
        tilt_deg = v;
      } else {
        throw std::runtime_error(o.calib + ": " + key +
                                 ": unknown key (expected focal_px, baseline_m, cx_px, cy_px, "
                                 "camera_height_m, tilt_deg)");
      }
    }
  }
  auto pick = [](const std::optional<double>& flag, const std::optional<double>& file) {
    return flag ? flag : file;
  };
  focal = pick(o.focal_px, focal);
  baseline = pick(o.baseline_m, baseline);
  cx = pick(o.cx_px, cx);
  cy = pick(o.cy_px, cy);
  height = pick(o.camera_height_m, height);
  tilt_deg = pick(o.tilt_deg, tilt_deg);
  Geometry g;
  g.defaulted = !focal || !baseline;
  if (focal) g.stereo.focal_px = *focal;
  if (baseline) g.stereo.baseline_m = *baseline;
  if (cx) g.stereo.cx_px = *cx;
  if (cy) g.stereo.cy_px = *cy;
  if (!(g.stereo.focal_px > 0.0)) throw std::runtime_error("focal_px must be > 0");
  if (!(g.stereo.baseline_m > 0.0)) throw std::runtime_error("baseline_m must be > 0");
  if (height) g.level.height_m = *height;
  if (tilt_deg) g.level.tilt_rad = *tilt_deg * kPi / 180.0;
  return g;
}

cv::Mat read_mono(const std::string& path) {
  cv::Mat m = cv::imread(path, cv::IMREAD_GRAYSCALE);
  if (m.empty()) throw std::runtime_error(path + ": cannot be read as an image");
  if (!m.isContinuous()) m = m.clone();
  return m;
}

pd::MonoImageView view_of(const cv::Mat& m) {
  return {m.cols, m.rows,
          std::span<const std::uint8_t>(m.data, static_cast<std::size_t>(m.total()))};
}

const char* facing_name(pd::Facing f) {
  switch (f) {
    case pd::Facing::kFront:
      return "front";
    case pd::Facing::kBack:
      return "back";
    default:
      return "unknown";
  }
}

const char* status_name(pd::Status s) {
  switch (s) {
    case pd::Status::kOk:
      return "ok";
    case pd::Status::kBadInput:
      return "bad_input";
    default:
      return "matcher_failed";
  }
}

std::string num(double v) {
  if (!std::isfinite(v)) return "null";
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.6g", v);
  return buf;
}

std::string quoted(const std::string& s) {
  std::string out = "\"";
  for (char ch : s) {
    if (ch == '"' || ch == '\\') {
      out += '\\';
      out += ch;
    } else if (static_cast<unsigned char>(ch) < 0x20) {
      char buf[8];
      std::snprintf(buf, sizeof buf, "\\u%04x", ch);
      out += buf;
    } else {
      out += ch;
    }
  }
  return out + "\"";
}

double ms(std::chrono::nanoseconds d) { return static_cast<double>(d.count()) * 1e-6; }

std::string to_json(const pd::DetectionResult& r, const cv::Size& size) {
  std::string s = "{\"status\":" + quoted(status_name(r.status));
  if (!r.reason.empty()) s += ",\"reason\":" + quoted(r.reason);
  s += ",\"frame\":\"level\",\"width_px\":" + std::to_string(size.width) +
       ",\"height_px\":" + std::to_string(size.height) + ",\"clusters\":" +
       std::to_string(r.clusters) + ",\"map_cells\":" + std::to_string(r.map_cells);
  const auto& t = r.timings;
  s += ",\"timings_ms\":{\"disparity\":" + num(ms(t.disparity)) +
       ",\"distance_map\":" + num(ms(t.distance_map)) + ",\"smoothing\":" + num(ms(t.smoothing)) +
       ",\"clustering\":" + num(ms(t.clustering)) + ",\"body_levels\":" +
       num(ms(t.body_levels)) + ",\"hough\":" + num(ms(t.hough)) + ",\"total\":" +
       num(ms(t.total)) + "}";
  s += ",\"people\":[";
  for (std::size_t i = 0; i < r.people.size(); ++i) {
    const auto& d = r.people[i];
    if (i > 0) s += ",";
    s += "{\"x_m\":" + num(d.x_m) + ",\"z_m\":" + num(d.z_m) +
         ",\"range_m\":" + num(std::hypot(d.x_m, d.z_m)) +
         ",\"orientation_rad\":" + num(d.orientation_rad) + ",\"facing\":" +
         quoted(facing_name(d.facing)) + ",\"facing_confidence\":" + num(d.facing_confidence) +
         ",\"confidence\":" + num(d.confidence) + ",\"height_m\":" + num(d.height_m) +
         ",\"neck_height_m\":" + num(d.neck_height_m) +
         ",\"chest_height_m\":" + num(d.chest_height_m) +
         ",\"p_C_m\":[" + num(d.p_C_x_m) + "," + num(d.p_C_y_m) + "," + num(d.p_C_z_m) + "]" +
         ",\"chest\":{\"semi_major_m\":" + num(d.chest.semi_major_m) +
         ",\"semi_minor_m\":" + num(d.chest.semi_minor_m) +
         ",\"angle_rad\":" + num(d.chest.angle_rad) + ",\"score\":" + num(d.chest.score) + "}" +
         ",\"head\":{\"found\":" + (d.head.found ? "true" : "false") +
         ",\"x_m\":" + num(d.head.x_m) + ",\"z_m\":" + num(d.head.z_m) +
         ",\"radius_m\":" + num(d.head.radius_m) + ",\"score\":" + num(d.head.score) + "}" +
         ",\"cluster_cells\":" + std::to_string(d.cluster_cells) + "}";
  }
  s += "],\"rejected\":[";
  for (std::size_t i = 0; i < r.rejected.size(); ++i) {
    const auto& c = r.rejected[i];
    if (i > 0) s += ",";
    s += "{\"reason\":" + quoted(pd::to_string(c.reason)) + ",\"x_m\":" + num(c.x_m) +
         ",\"z_m\":" + num(c.z_m) + ",\"top_m\":" + num(c.top_m) +
         ",\"cells\":" + std::to_string(c.cells) + ",\"chest_width_m\":" + num(c.chest_width_m) +
         ",\"neck_width_m\":" + num(c.neck_width_m) + ",\"head_width_m\":" + num(c.head_width_m) +
         ",\"chest_line_rms_m\":" + num(c.chest_line_rms_m) + ",\"chest_score\":" + num(c.chest_score) + "}";
  }
  return s + "]}";
}

void print_text(const pd::DetectionResult& r) {
  std::printf("status %s%s%s: %zu people (%d clusters), %.1f ms (disparity %.1f ms)\n",
              status_name(r.status), r.reason.empty() ? "" : ": ", r.reason.c_str(),
              r.people.size(), r.clusters, ms(r.timings.total), ms(r.timings.disparity));
  if (!r.people.empty()) {
    std::printf("%3s %8s %8s %8s %9s %8s %6s %6s\n", "#", "x_m", "z_m", "range_m", "orient_deg",
                "facing", "conf", "top_m");
  }
  for (std::size_t i = 0; i < r.people.size(); ++i) {
    const auto& d = r.people[i];
    std::printf("%3zu %8.3f %8.3f %8.3f %9.1f %8s %6.2f %6.2f\n", i, d.x_m, d.z_m,
                std::hypot(d.x_m, d.z_m), d.orientation_rad * 180.0 / kPi, facing_name(d.facing),
                d.confidence, d.height_m);
  }
  for (const auto& c : r.rejected) {
    std::printf("  not a person: cluster of %d cells at x %.3f z %.3f m, top %.2f m: %s\n",
                c.cells, c.x_m, c.z_m, c.top_m, pd::to_string(c.reason));
  }
}

void write_image(const std::string& path, const cv::Mat& m) {
  bool ok = false;
  try {
    ok = cv::imwrite(path, m);
  } catch (const cv::Exception& e) {
    throw std::runtime_error(path + ": cannot be written: " + e.what());
  }
  if (!ok) throw std::runtime_error(path + ": cannot be written");
}

// Disparity as grey: 0 (invalid) black, num_disparities white.
cv::Mat disparity_picture(const pd::DisparityImage& d, int num_disparities) {
  cv::Mat out(d.height_px, d.width_px, CV_8UC1, cv::Scalar(0));
  const double scale = 255.0 / std::max(1, num_disparities);
  for (int v = 0; v < d.height_px; ++v) {
    auto* row = out.ptr<std::uint8_t>(v);
    for (int u = 0; u < d.width_px; ++u) {
      const float px = d.disparity_px[static_cast<std::size_t>(v) * d.width_px + u];
      if (px > 0.0f && std::isfinite(px)) {
        row[u] = cv::saturate_cast<std::uint8_t>(px * scale);
      }
    }
  }
  return out;
}

// The paper's Figure 8: the stereo points between the floor and ceiling limits seen from above
// (level frame: x right, z forward; the camera at the bottom centre), the fitted chest ellipses
// and head circles, and orientation arrows. 1 m grid, 100 px per metre.
cv::Mat topdown_picture(const pd::DisparityImage& disp, const pd::StereoGeometry& g,
                        const pd::CameraLevel& level, const pd::DetectorConfig& c,
                        const pd::DetectionResult& r) {
  constexpr double ppm = 100.0;
  const double x_half = c.max_lateral_m;
  const double z_max = c.max_depth_m + 0.5;
  const int w = static_cast<int>(std::ceil(2.0 * x_half * ppm));
  const int h = static_cast<int>(std::ceil(z_max * ppm)) + 20;
  auto to_px = [&](double x, double z) {
    return cv::Point2d((x + x_half) * ppm, (z_max - z) * ppm);
  };
  cv::Mat counts(h, w, CV_32FC1, cv::Scalar(0));
  const double f = g.focal_px, fb = g.focal_px * g.baseline_m;
  const double cx = g.cx_px < 0 ? (disp.width_px - 1) / 2.0 : g.cx_px;
  const double cy = g.cy_px < 0 ? (disp.height_px - 1) / 2.0 : g.cy_px;
  const double ct = std::cos(level.tilt_rad), st = std::sin(level.tilt_rad);
  for (int v = 0; v < disp.height_px; ++v) {
    for (int u = 0; u < disp.width_px; ++u) {
      const float d = disp.disparity_px[static_cast<std::size_t>(v) * disp.width_px + u];
      if (!(d > 0.0f) || !std::isfinite(d)) continue;
      const double z = fb / d, x = (u - cx) * z / f, y = (v - cy) * z / f;
      const double zl = -y * st + z * ct, hgt = level.height_m - (y * ct + z * st);
      if (hgt < c.min_height_m || hgt >= c.max_height_m || zl > z_max || zl < 0.0) continue;
      const cv::Point2d p = to_px(x, zl);
      const int pu = static_cast<int>(p.x), pv = static_cast<int>(p.y);
      if (pu >= 0 && pv >= 0 && pu < w && pv < h) counts.at<float>(pv, pu) += 1.0f;
    }
  }
  cv::Mat img(h, w, CV_8UC3, cv::Scalar(255, 255, 255));
  for (int m = 0; m <= static_cast<int>(z_max); ++m) {
    cv::line(img, to_px(-x_half, m), to_px(x_half, m), cv::Scalar(225, 225, 225), 1);
  }
  for (int m = -static_cast<int>(x_half); m <= static_cast<int>(x_half); ++m) {
    cv::line(img, to_px(m, 0), to_px(m, z_max), cv::Scalar(225, 225, 225), 1);
  }
  // Field of view.
  const double half_fov = std::atan2(std::max(cx, disp.width_px - 1 - cx), f);
  cv::line(img, to_px(0, 0), to_px(z_max * std::tan(half_fov), z_max), cv::Scalar(200, 200, 255), 1);
  cv::line(img, to_px(0, 0), to_px(-z_max * std::tan(half_fov), z_max), cv::Scalar(200, 200, 255), 1);
  for (int v = 0; v < h; ++v) {
    for (int u = 0; u < w; ++u) {
      const float n = counts.at<float>(v, u);
      if (n > 0.0f) {
        const auto grey = cv::saturate_cast<std::uint8_t>(200.0 - 30.0 * std::log2(1.0 + n));
        img.at<cv::Vec3b>(v, u) = cv::Vec3b(grey, grey, grey);
      }
    }
  }
  cv::circle(img, to_px(0, 0), 5, cv::Scalar(0, 0, 0), cv::FILLED);
  for (const auto& d : r.people) {
    const cv::Point2d centre = to_px(d.chest.x_m, d.chest.z_m);
    const cv::Size2d axes(d.chest.semi_major_m * ppm, d.chest.semi_minor_m * ppm);
    cv::ellipse(img, cv::RotatedRect(centre, cv::Size2f(static_cast<float>(2 * axes.width),
                                                        static_cast<float>(2 * axes.height)),
                                     static_cast<float>(-d.chest.angle_rad * 180.0 / kPi)),
                cv::Scalar(0, 0, 220), 2, cv::LINE_AA);
    if (d.head.found) {
      cv::circle(img, to_px(d.head.x_m, d.head.z_m), static_cast<int>(d.head.radius_m * ppm),
                 cv::Scalar(220, 120, 0), 2, cv::LINE_AA);
    }
    const cv::Scalar arrow = d.facing == pd::Facing::kUnknown ? cv::Scalar(0, 160, 255)
                                                              : cv::Scalar(0, 140, 0);
    cv::arrowedLine(img, centre, to_px(d.x_m + 0.45 * d.facing_x, d.z_m + 0.45 * d.facing_z),
                    arrow, 2, cv::LINE_AA, 0, 0.25);
  }
  return img;
}

int run_detect(const DetectOptions& o) {
  const Geometry geo = geometry_of(o);
  if (geo.defaulted) {
    std::fprintf(stderr,
                 "lineup detect: no focal length or baseline given (--calib, --focal-px, "
                 "--baseline-m): using the simulated camera's %.1f px, %.3f m\n",
                 geo.stereo.focal_px, geo.stereo.baseline_m);
  }
  const pd::DetectorConfig config = pd::detector_config_from_file(o.params);
  const cv::Mat left = read_mono(o.left);
  const cv::Mat right = read_mono(o.right);
  pd::PeopleDetector detector(config);
  pd::DetectionResult result;
  const auto t0 = std::chrono::steady_clock::now();
  const pd::DisparityImage disp = detector.compute_disparity(view_of(left), view_of(right), &result);
  const auto t1 = std::chrono::steady_clock::now();
  if (result.status == pd::Status::kOk) {
    result = detector.detect(disp, view_of(left), geo.stereo, geo.level);
    result.timings.disparity = t1 - t0;
    result.timings.total += t1 - t0;
  }
  if (o.json) {
    std::printf("%s\n", to_json(result, left.size()).c_str());
  } else {
    print_text(result);
  }
  if (result.status != pd::Status::kOk) return 1;
  if (!o.disparity_out.empty()) {
    write_image(o.disparity_out, disparity_picture(disp, config.disparity.num_disparities));
  }
  if (!o.topdown_out.empty()) {
    write_image(o.topdown_out, topdown_picture(disp, geo.stereo, geo.level, config, result));
  }
  return 0;
}

}  // namespace

void add_detect_command(CLI::App& app) {
  auto o = std::make_shared<DetectOptions>();
  auto* cmd = app.add_subcommand(
      "detect", "detect people on a rectified stereo pair of image files (no DDS)");
  cmd->add_option("--left", o->left, "left image (rectified, any format OpenCV reads)")
      ->required()
      ->check(CLI::ExistingFile);
  cmd->add_option("--right", o->right, "right image")->required()->check(CLI::ExistingFile);
  cmd->add_option("--calib", o->calib,
                  "YAML with focal_px, baseline_m, cx_px, cy_px, camera_height_m, tilt_deg")
      ->check(CLI::ExistingFile);
  auto opt = [&](const char* name, std::optional<double>& v, const char* what) {
    cmd->add_option_function<double>(name, [&v](const double& x) { v = x; }, what);
  };
  opt("--focal-px", o->focal_px, "focal length fx = fy, px (default 500)");
  opt("--baseline-m", o->baseline_m, "stereo baseline, m (default 0.12)");
  opt("--cx-px", o->cx_px, "principal point x, px (default: image centre)");
  opt("--cy-px", o->cy_px, "principal point y, px (default: image centre)");
  opt("--camera-height-m", o->camera_height_m, "left optical centre above the floor, m (1.2)");
  opt("--tilt-deg", o->tilt_deg, "camera tilt, degrees, > 0 looks down (0)");
  cmd->add_option("--params", o->params,
                  "YAML map of detector parameters (docs/components/people_detector.md)")
      ->check(CLI::ExistingFile);
  cmd->add_flag("--json", o->json, "print the result as one JSON object");
  cmd->add_option("--disparity", o->disparity_out, "write the disparity image (PNG)");
  cmd->add_option("--topdown", o->topdown_out, "write a top-down picture like Figure 8 (PNG)");
  cmd->callback([o] {
    int rc = 1;
    try {
      rc = run_detect(*o);
    } catch (const std::exception& e) {
      std::fprintf(stderr, "lineup detect: %s\n", e.what());
      rc = 1;
    }
    std::fflush(stdout);
    if (rc != 0) throw CLI::RuntimeError(rc);
  });
}

}  // namespace lineup::cli
