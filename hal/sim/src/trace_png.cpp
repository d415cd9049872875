// The only file of lineup_sim that includes OpenCV.
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>

#include "lineup/sim/geometry.hpp"
#include "lineup/sim/trace.hpp"

namespace lineup::sim {

namespace {

struct View {
  double x0_m, y0_m, x1_m, y1_m, ppm;
  cv::Point px(Vec2 p) const {
    return {static_cast<int>(std::lround((p.x_m - x0_m) * ppm)), static_cast<int>(std::lround((y1_m - p.y_m) * ppm))};
  }
  int len(double m) const { return std::max(1, static_cast<int>(std::lround(m * ppm))); }
};

cv::Scalar role_colour(Role r) {
  switch (r) {
    case Role::kInLine: return {190, 110, 20};     // blue
    case Role::kBystander: return {0, 140, 255};   // orange
    case Role::kAttendant: return {40, 150, 40};   // green
    case Role::kWalking: return {170, 60, 170};    // purple
  }
  return {0, 0, 0};
}

void draw_person(cv::Mat& img, const View& v, const Person& p, bool faint) {
  const cv::Scalar c = faint ? cv::Scalar(215, 215, 215) : role_colour(p.role);
  const double deg = -p.pose.theta_rad * 180.0 / std::numbers::pi;
  const cv::Point centre = v.px(position(p.pose));
  const cv::Size axes(v.len(0.5 * p.body.chest_depth_m), v.len(0.5 * p.body.shoulder_width_m));
  if (!faint) cv::ellipse(img, centre, axes, deg, 0, 360, c * 0.35 + cv::Scalar(166, 166, 166), cv::FILLED, cv::LINE_AA);
  cv::ellipse(img, centre, axes, deg, 0, 360, c, 2, cv::LINE_AA);
  const Vec2 head = to_world(p.pose, {p.body.head_forward_m, 0.0});
  cv::circle(img, v.px(head), v.len(p.body.hat ? p.body.hat_radius_m : p.body.head_radius_m), c, faint ? 1 : 2,
             cv::LINE_AA);
  cv::arrowedLine(img, centre, v.px(to_world(p.pose, {0.5, 0.0})), c, faint ? 1 : 2, cv::LINE_AA, 0, 0.3);
  if (!faint && p.line_index >= 0) {
    cv::putText(img, std::to_string(p.line_index), v.px(to_world(p.pose, {-0.05, -0.35})), cv::FONT_HERSHEY_SIMPLEX,
                0.45, c, 1, cv::LINE_AA);
  }
}

}  // namespace

std::pair<int, int> write_trace_png(const Trace& trace, const OccupancyMap& map, const Places& places,
                                    const std::filesystem::path& path, const TracePngOptions& o) {
  if (trace.samples.empty()) throw std::runtime_error(path.string() + ": the trace is empty");
  View v{0, 0, 0, 0, o.pixels_per_m};
  const double mx0 = map.origin.x_m;
  const double my0 = map.origin.y_m;
  const double mx1 = mx0 + map.width * map.resolution_m;
  const double my1 = my0 + map.height * map.resolution_m;
  if (o.region_m) {
    v.x0_m = (*o.region_m)[0];
    v.y0_m = (*o.region_m)[1];
    v.x1_m = (*o.region_m)[2];
    v.y1_m = (*o.region_m)[3];
  } else {
    double x0 = places.counter.centre.x_m, x1 = x0, y0 = places.counter.centre.y_m, y1 = y0;
    auto grow = [&](Vec2 p) {
      x0 = std::min(x0, p.x_m);
      x1 = std::max(x1, p.x_m);
      y0 = std::min(y0, p.y_m);
      y1 = std::max(y1, p.y_m);
    };
    for (const TraceSample& s : trace.samples) {
      grow(position(s.robot_pose));
      for (const Person& p : s.people) grow(position(p.pose));
    }
    constexpr double kMargin = 1.5;
    v.x0_m = std::max(mx0, std::floor(x0 - kMargin));
    v.y0_m = std::max(my0, std::floor(y0 - kMargin));
    v.x1_m = std::min(mx1, std::ceil(x1 + kMargin));
    v.y1_m = std::min(my1, std::ceil(y1 + kMargin));
  }
  const int width = static_cast<int>(std::lround((v.x1_m - v.x0_m) * v.ppm));
  const int height = static_cast<int>(std::lround((v.y1_m - v.y0_m) * v.ppm));
  if (width <= 0 || height <= 0 || width > 20000 || height > 20000) {
    throw std::runtime_error(path.string() + ": bad image region");
  }
  cv::Mat img(height, width, CV_8UC3, cv::Scalar(255, 255, 255));

  // 1 m grid under the map's obstacles.
  for (double x = std::ceil(v.x0_m); x <= v.x1_m; x += 1.0) {
    cv::line(img, v.px({x, v.y0_m}), v.px({x, v.y1_m}), cv::Scalar(225, 225, 225), 1);
  }
  for (double y = std::ceil(v.y0_m); y <= v.y1_m; y += 1.0) {
    cv::line(img, v.px({v.x0_m, y}), v.px({v.x1_m, y}), cv::Scalar(225, 225, 225), 1);
  }
  for (int r = 0; r < height; ++r) {
    auto* row = img.ptr<cv::Vec3b>(r);
    for (int c = 0; c < width; ++c) {
      const Vec2 p{v.x0_m + (c + 0.5) / v.ppm, v.y1_m - (r + 0.5) / v.ppm};
      const Cell cell = cell_of(map, p);
      if (!map.inside(cell.col, cell.row)) {
        row[c] = cv::Vec3b(190, 190, 190);
      } else if (const std::uint8_t occ = map.at(cell.col, cell.row); occ == kOccupied) {
        row[c] = cv::Vec3b(40, 40, 40);
      } else if (occ != kFree) {
        row[c] = cv::Vec3b(190, 190, 190);
      }
    }
  }
  // The counter.
  {
    std::vector<cv::Point> corners;
    for (auto [sx, sy] : {std::pair{1, 1}, {-1, 1}, {-1, -1}, {1, -1}}) {
      corners.push_back(v.px(to_world(places.counter.centre,
                                      {0.5 * sx * places.counter.size_x_m, 0.5 * sy * places.counter.size_y_m})));
    }
    cv::fillConvexPoly(img, corners, cv::Scalar(70, 110, 170), cv::LINE_AA);
    cv::polylines(img, corners, true, cv::Scalar(20, 40, 80), 2, cv::LINE_AA);
  }
  if (places.has("point_of_service")) {
    const Vec2 p = position(places.pose("point_of_service"));
    cv::drawMarker(img, v.px(p), cv::Scalar(120, 120, 120), cv::MARKER_TILTED_CROSS, v.len(0.2), 1, cv::LINE_AA);
  }

  if (o.draw_start) {
    for (const Person& p : trace.samples.front().people) draw_person(img, v, p, true);
  }
  // Odometry path, placed in the world by the start pose.
  const Pose2 start = trace.samples.front().robot_pose;
  if (o.draw_odometry) {
    for (std::size_t i = 1; i < trace.samples.size(); ++i) {
      const Vec2 a = position(compose(start, trace.samples[i - 1].odometry.pose));
      const Vec2 b = position(compose(start, trace.samples[i].odometry.pose));
      if ((i / 4) % 2 == 0) cv::line(img, v.px(a), v.px(b), cv::Scalar(150, 150, 150), 1, cv::LINE_AA);
    }
  }
  std::vector<cv::Point> robot_path;
  for (const TraceSample& s : trace.samples) robot_path.push_back(v.px(position(s.robot_pose)));
  cv::polylines(img, robot_path, false, cv::Scalar(30, 30, 220), 2, cv::LINE_AA);

  // The snapshot: by default the moment the robot joined the line (else the end of the run).
  std::size_t snap = trace.samples.size() - 1;
  if (o.snapshot_index) {
    snap = std::min(*o.snapshot_index, trace.samples.size() - 1);
  } else {
    for (std::size_t i = 0; i < trace.samples.size(); ++i) {
      if (trace.samples[i].robot_line_index >= 0) {
        snap = i;
        break;
      }
    }
  }
  const TraceSample& shot = trace.samples[snap];
  const TraceSample& last = trace.samples.back();
  for (const Person& p : shot.people) draw_person(img, v, p, false);
  // The robot: a black circle with its heading (as in the paper's Figure 8) at the snapshot;
  // thin circles at the start and the end.
  const double r_m = trace.robot_radius_m;
  cv::circle(img, v.px(position(start)), v.len(r_m), cv::Scalar(120, 120, 220), 1, cv::LINE_AA);
  cv::circle(img, v.px(position(last.robot_pose)), v.len(r_m), cv::Scalar(60, 60, 60), 1, cv::LINE_AA);
  const cv::Point rc = v.px(position(shot.robot_pose));
  cv::circle(img, rc, v.len(r_m), cv::Scalar(0, 0, 0), 2, cv::LINE_AA);
  cv::line(img, rc, v.px(to_world(shot.robot_pose, {r_m, 0.0})), cv::Scalar(0, 0, 0), 2, cv::LINE_AA);
  if (shot.bump_bits != 0) cv::circle(img, rc, v.len(r_m) + 3, cv::Scalar(0, 0, 255), 2, cv::LINE_AA);

  // Title and legend in a band above the map.
  cv::Mat band(44, width, CV_8UC3, cv::Scalar(255, 255, 255));
  char buf[200];
  std::snprintf(buf, sizeof buf, "%s  t = %.1f s (grey: %.1f s), end %.1f s, grid 1 m",
                trace.scenario.c_str(), static_cast<double>(shot.time_ns) * 1e-9,
                static_cast<double>(trace.samples.front().time_ns) * 1e-9, static_cast<double>(last.time_ns) * 1e-9);
  cv::putText(band, buf, {6, 16}, cv::FONT_HERSHEY_SIMPLEX, 0.42, cv::Scalar(0, 0, 0), 1, cv::LINE_AA);
  int x = 6;
  auto key = [&](const char* label, cv::Scalar c) {
    cv::putText(band, label, {x, 36}, cv::FONT_HERSHEY_SIMPLEX, 0.42, c, 1, cv::LINE_AA);
    int baseline = 0;
    x += cv::getTextSize(label, cv::FONT_HERSHEY_SIMPLEX, 0.42, 1, &baseline).width + 12;
  };
  key("in line (index)", role_colour(Role::kInLine));
  key("bystander", role_colour(Role::kBystander));
  key("attendant", role_colour(Role::kAttendant));
  key("walking", role_colour(Role::kWalking));
  key("robot path", cv::Scalar(30, 30, 220));
  key("odometry", cv::Scalar(150, 150, 150));
  cv::Mat out;
  cv::vconcat(band, img, out);
  img = out;

  std::error_code ec;
  if (path.has_parent_path()) std::filesystem::create_directories(path.parent_path(), ec);
  bool ok = false;
  try {
    ok = cv::imwrite(path.string(), img);
  } catch (const cv::Exception& e) {
    throw std::runtime_error(path.string() + ": cannot write PNG: " + e.what());
  }
  if (!ok) throw std::runtime_error(path.string() + ": cannot write PNG");
  return {img.cols, img.rows};
}

}  // namespace lineup::sim
