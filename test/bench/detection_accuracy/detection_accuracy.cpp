// Benchmark: accuracy of the stereo people detector in the simulator's renderer, against the
// paper's Figures 13-15, and beside PCL's people module on the same point clouds.
//
//   lineup_bench_detection_accuracy [--out DIR] [--distances 1,1.5,...] [--offsets -0.7,0,0.7]
//       [--orientations 8] [--shapes 5] [--trials 5] [--empty-frames 200] [--matcher default]
//       [--no-pcl] [--quick]
//
// Grid: every shape x trial at every distance (chest centre, metres ahead), lateral offset (a
// fraction of the half-width of the view at that distance, less the person's half-width) and
// view angle (0 = the person faces the camera, 180 = we see the back). A trial has its own
// clothing texture, image noise and pose jitter (+-2 cm, +-3 degrees). Writes DIR/trials.csv,
// DIR/empty.csv and DIR/error_vs_{distance,offset,view}.png, and prints each goal of issue 4 with
// the measured value and MET / NOT MET. Exit code 1 when the benchmark breaks (nobody detected, a
// NaN), never for a goal.
#include <CLI/CLI.hpp>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <limits>
#include <fstream>
#include <map>
#include <string>
#include <vector>

#include <opencv2/core/utility.hpp>

#include "bench_people.hpp"
#include "furnished_room.hpp"
#include "lineup/sim/render/image_io.hpp"
#include "lineup/sim/render/stereo_renderer.hpp"
#include "pcl_people.hpp"
#include "plot.hpp"
#include "scenes.hpp"

namespace det = lineup::bench::detection;
namespace pd = lineup::people_detection;
namespace lr = lineup::sim::render;
using lineup::sim::Person;
using lineup::sim::Pose2;

namespace {

constexpr double kDeg = 180.0 / det::kPi;

struct Trial {
  int shape = 0, trial = 0;
  double distance_m = 0.0, offset = 0.0, lateral_m = 0.0, view_deg = 0.0;
  det::Truth truth;
  bool in_view = true;  // no pixel of the person on the image border
  bool detected = false;
  int detections = 0, false_persons = 0;
  pd::Detection d;
  double depth_err_m = 0.0, horiz_err_m = 0.0, pos_err_m = 0.0, orient_err_deg = 0.0;
  bool facing_right = false;
  bool pcl_detected = false;
  double pcl_x_m = 0.0, pcl_z_m = 0.0, pcl_err_m = 0.0;
  int pcl_false = 0;
  double cpu_disparity_ms = 0.0, cpu_ours_ms = 0.0, cpu_pcl_ms = 0.0;
  // Not detected: why, by the rejected cluster nearest the truth (miss_m away; "far_cluster:"
  // before the reason when that is more than 0.5 m), else no_cluster.
  std::string miss_reason;
  pd::RejectedCluster miss;
  double miss_m = 0.0;
  int clusters = 0;
};

bool touches_border(const lr::StereoFrame& f, std::uint32_t id) {
  const auto& L = f.labels;
  auto is_person = [&](int u, int v) {
    const lr::Label l = L.at(u, v);
    return lr::label_kind(l) == lr::SurfaceKind::kPerson && lr::label_index(l) == (id & 0xffffu);
  };
  for (int u = 0; u < L.width; ++u) {
    if (is_person(u, 0)) return true;
  }
  for (int v = 0; v < L.height; ++v) {
    if (is_person(0, v) || is_person(L.width - 1, v)) return true;
  }
  return false;
}

const char* facing_name(pd::Facing f) {
  return f == pd::Facing::kFront ? "front" : f == pd::Facing::kBack ? "back" : "unknown";
}

std::vector<double> parse_list(const std::string& s, const char* what) {
  std::vector<double> out;
  std::size_t pos = 0;
  while (pos < s.size()) {
    std::size_t end = s.find(',', pos);
    if (end == std::string::npos) end = s.size();
    const std::string item = s.substr(pos, end - pos);
    try {
      out.push_back(std::stod(item));
    } catch (const std::exception&) {
      throw CLI::ValidationError(what, "not a number: '" + item + "'");
    }
    pos = end + 1;
  }
  if (out.empty()) throw CLI::ValidationError(what, "empty list");
  return out;
}

struct Goal {
  std::string text;
  double value;
  double limit;
  bool at_most;
  std::string unit;
  int samples;
};

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"Accuracy of the stereo people detector in the simulator, beside PCL's people"};
  std::string out_dir = "detection_accuracy_out";
  std::string distances_s = "1,1.5,2,2.5,3,3.5,4";
  std::string offsets_s = "-0.7,0,0.7";
  int orientations = 8, shapes = 5, trials = 5, empty_frames = 200;
  std::string matcher = "default";
  bool no_pcl = false, quick = false;
  app.add_option("--out", out_dir, "directory for trials.csv, empty.csv and the PNG plots");
  app.add_option("--distances", distances_s, "distances of the chest centre, m, comma-separated");
  app.add_option("--offsets", offsets_s,
                 "lateral offsets as fractions (-1..1) of the usable half-width of the view");
  app.add_option("--orientations", orientations, "view angles over 360 degrees")
      ->check(CLI::Range(1, 360));
  app.add_option("--shapes", shapes, "body shapes used, 1..5")->check(CLI::Range(1, 5));
  app.add_option("--trials", trials, "trials per shape and pose")->check(CLI::Range(1, 1000));
  app.add_option("--empty-frames", empty_frames, "frames of empty rooms with furniture")
      ->check(CLI::Range(0, 100000));
  CLI::Option* matcher_opt =
      app.add_option("--matcher", matcher, "disparity configuration (see lineup_bench_detection_speed)");
  std::string params_file;
  app.add_option("--params", params_file,
                 "detector parameters, a YAML map with the people_detector component's keys "
                 "(--matcher, when given too, replaces its disparity settings)");
  app.add_flag("--no-pcl", no_pcl, "skip PCL's people module");
  double tilt_deg = 0.0;
  app.add_option("--tilt-deg", tilt_deg,
                 "head tilt, degrees (> 0 looks down, < 0 up)")
      ->check(CLI::Range(-30.0, 30.0));
  std::string dump_dir;
  app.add_option("--dump-misses", dump_dir,
                 "write the stereo pair of every missed person in view, and of every empty "
                 "frame with a false person, to this directory (miss_<trial>_{left,right}.png, "
                 "false_<frame>_{left,right}.png; for lineup detect --topdown)");
  app.add_flag("--quick", quick, "smoke run: a tiny grid");
  CLI11_PARSE(app, argc, argv);
  if (quick) {
    distances_s = "2,3";
    offsets_s = "0";
    orientations = 4;
    shapes = 2;
    trials = 1;
    empty_frames = 3;
  }
  std::vector<double> distances, offsets;
  try {
    distances = parse_list(distances_s, "--distances");
    offsets = parse_list(offsets_s, "--offsets");
  } catch (const CLI::Error& e) {
    return app.exit(e);
  }
  pd::DetectorConfig config;
  if (!det::load_params(params_file, config)) return 2;
  if ((params_file.empty() || matcher_opt->count() > 0) && !det::apply_matcher_name(matcher, config.disparity)) {
    std::fprintf(stderr, "--matcher: unknown configuration '%s'\n", matcher.c_str());
    return 2;
  }
  std::filesystem::create_directories(out_dir);
  cv::setNumThreads(1);
  const double tilt_rad = tilt_deg / kDeg;

  lr::StereoCameraConfig cam;
  lr::StereoRenderer renderer{cam};
  // The detector's tests' room: walls 8 m ahead and 4 m to the sides (beyond the 4 m range).
  const lr::StaticScene room{lr::test::room_map(10.0, 8.0, -2.0, -4.0)};
  pd::PeopleDetector detector(config);
  det::PclPeopleDetector pcl(config);
  const double tan_half_fov = (cam.width_px / 2.0) / cam.focal_px;

  std::vector<Trial> all;
  lr::StereoFrame frame;
  bool broken = false;
  std::uint64_t frame_seed = 1;
  for (int shape = 0; shape < shapes; ++shape) {
    for (int trial = 0; trial < trials; ++trial) {
      for (double dist : distances) {
        for (double off : offsets) {
          for (int k = 0; k < orientations; ++k) {
            Trial t;
            t.shape = shape;
            t.trial = trial;
            t.distance_m = dist;
            t.offset = off;
            t.view_deg = 360.0 * k / orientations;
            det::Rng rng(frame_seed * 7919 + 13);
            const double usable = std::max(0.0, dist * tan_half_fov - 0.3);
            t.lateral_m = off * usable;
            Person p;
            p.id = 1;
            p.body = det::body_of(shape, static_cast<std::uint32_t>(1000 * trial + 37 * k + 5));
            // Camera x right = world -y (robot at the origin facing +x).
            p.pose.x_m = dist + rng.uniform(-0.02, 0.02);
            p.pose.y_m = -t.lateral_m + rng.uniform(-0.02, 0.02);
            const double to_camera = std::atan2(-p.pose.y_m, -p.pose.x_m);
            p.pose.theta_rad = to_camera + t.view_deg / kDeg + rng.uniform(-3.0, 3.0) / kDeg;
            const Person people[] = {p};
            renderer.render(room, people, Pose2{0.0, 0.0, 0.0}, lr::HeadState{0.0, tilt_rad},
                            frame_seed++, frame);
            t.truth = det::truth_of(p, frame, tilt_rad);
            t.in_view = !touches_border(frame, p.id);
            const det::FrameInput in = det::input_of(frame, tilt_rad);
            double c0 = det::thread_cpu_ms();
            const pd::DisparityImage disp = detector.compute_disparity(in.left, in.right);
            t.cpu_disparity_ms = det::thread_cpu_ms() - c0;
            c0 = det::thread_cpu_ms();
            const pd::DetectionResult res = detector.detect(disp, in.left, in.geometry, in.level);
            t.cpu_ours_ms = det::thread_cpu_ms() - c0;
            if (res.status != pd::Status::kOk) broken = true;
            t.detections = static_cast<int>(res.people.size());
            const int i = det::nearest(res.people, t.truth, 0.3);
            t.false_persons = t.detections - (i >= 0 ? 1 : 0);
            if (i >= 0) {
              t.detected = true;
              t.d = res.people[static_cast<std::size_t>(i)];
              t.depth_err_m = t.d.z_m - t.truth.z_m;
              t.horiz_err_m = t.d.x_m - t.truth.x_m;
              t.pos_err_m = std::hypot(t.depth_err_m, t.horiz_err_m);
              t.orient_err_deg = det::angle_error(t.d.orientation_rad, t.truth.orientation_rad) * kDeg;
              t.facing_right = t.d.facing != pd::Facing::kUnknown &&
                               (t.d.facing == pd::Facing::kFront) == t.truth.front;
              for (double v : {t.d.x_m, t.d.z_m, t.d.orientation_rad, t.d.confidence}) {
                if (!std::isfinite(v)) broken = true;
              }
            } else {
              if (!dump_dir.empty() && t.in_view) {
                std::filesystem::create_directories(dump_dir);
                const std::string stem = dump_dir + "/miss_" + std::to_string(all.size());
                lr::write_png(frame.left, stem + "_left.png");
                lr::write_png(frame.right, stem + "_right.png");
              }
              t.miss_reason = "no_cluster";
              t.clusters = res.clusters;
              double best_m = std::numeric_limits<double>::infinity();
              for (const pd::RejectedCluster& r : res.rejected) {
                const double e_m = std::hypot(r.x_m - t.truth.x_m, r.z_m - t.truth.z_m);
                if (e_m < best_m) {
                  best_m = e_m;
                  t.miss = r;
                  t.miss_m = e_m;
                  t.miss_reason = std::string(e_m > 0.5 ? "far_cluster:" : "") + pd::to_string(r.reason);
                }
              }
            }
            if (!no_pcl) {
              const det::PclResult pr = pcl.detect(disp, in.geometry, in.level);
              t.cpu_pcl_ms = pr.cpu_ms;
              const int j = det::nearest(pr.people, t.truth, 0.3);
              t.pcl_false = static_cast<int>(pr.people.size()) - (j >= 0 ? 1 : 0);
              if (j >= 0) {
                t.pcl_detected = true;
                t.pcl_x_m = pr.people[static_cast<std::size_t>(j)].x_m;
                t.pcl_z_m = pr.people[static_cast<std::size_t>(j)].z_m;
                t.pcl_err_m = std::hypot(t.pcl_x_m - t.truth.x_m, t.pcl_z_m - t.truth.z_m);
              }
            }
            all.push_back(t);
          }
        }
      }
    }
    std::fprintf(stderr, "shape %d/%d done (%zu trials)\n", shape + 1, shapes, all.size());
  }

  // Empty rooms with furniture.
  int empty_false = 0, empty_pcl_false = 0;
  {
    std::ofstream csv(out_dir + "/empty.csv");
    csv << "frame,boxes,detections,pcl_detections\n";
    // Every false person with its shape measurements and the box nearest to it.
    std::ofstream fcsv(out_dir + "/false_persons.csv");
    fcsv << "frame,det_x_m,det_z_m,height_m,head_width_m,neck_width_m,chest_width_m,chest_line_rms_m,chest_score,"
            "head_found,head_score,cluster_cells,confidence,chest_cut,neck_cut,head_cut,step_left_m,step_right_m,"
            "box_length_m,box_depth_m,"
            "box_height_m,box_distance_m,box_yaw_to_view_deg,box_offset_m\n";
    det::Rng rng(424242);
    for (int i = 0; i < empty_frames; ++i) {
      Pose2 robot;
      const lr::StaticScene scene = det::furnished_room(rng, robot);
      renderer.render(scene, {}, robot, lr::HeadState{0.0, tilt_rad}, frame_seed++, frame);
      const det::FrameInput in = det::input_of(frame, tilt_rad);
      const pd::DisparityImage disp = detector.compute_disparity(in.left, in.right);
      const pd::DetectionResult res = detector.detect(disp, in.left, in.geometry, in.level);
      int pcl_n = 0;
      if (!no_pcl) pcl_n = static_cast<int>(pcl.detect(disp, in.geometry, in.level).people.size());
      for (const pd::Detection& d : res.people) {
        // From the level frame (the left camera's, turned by the tilt) into the world.
        const lr::Vec3 w = frame.X_WCL.apply(det::level_of({d.x_m, 0.0, d.z_m}, -tilt_rad));
        const lineup::sim::Vec2 p{w.x, w.y};
        const lr::Box* best = nullptr;
        double best_m = 1e9;
        for (const lr::Box& b : scene.boxes()) {
          const double m = lineup::geom::norm(lineup::geom::position(b.pose) - p);
          if (m < best_m) {
            best_m = m;
            best = &b;
          }
        }
        fcsv << i << ',' << d.x_m << ',' << d.z_m << ',' << d.height_m << ',' << d.head_width_m << ','
             << d.neck_width_m << ',' << d.chest_width_m << ',' << d.chest_line_rms_m << ',' << d.chest.score
             << ',' << d.head.found
             << ',' << d.head.score << ',' << d.cluster_cells << ',' << d.confidence << ',' << d.chest_cut << ','
             << d.neck_cut << ',' << d.head_cut << ',' << d.shoulder_step_m[0] << ',' << d.shoulder_step_m[1];
        if (best) {
          const double view = lineup::geom::heading_to(lineup::geom::position(robot), lineup::geom::position(best->pose));
          fcsv << ',' << best->length_m << ',' << best->depth_m << ',' << best->height_m << ','
               << lineup::geom::norm(lineup::geom::position(best->pose) - lineup::geom::position(robot)) << ','
               << lineup::geom::wrap_angle(best->pose.theta_rad - view) * kDeg << ',' << best_m;
        } else {
          fcsv << ",,,,,,";
        }
        fcsv << '\n';
      }
      if (!dump_dir.empty() && !res.people.empty()) {
        std::filesystem::create_directories(dump_dir);
        const std::string stem = dump_dir + "/false_" + std::to_string(i);
        lr::write_png(frame.left, stem + "_left.png");
        lr::write_png(frame.right, stem + "_right.png");
      }
      empty_false += static_cast<int>(res.people.size());
      empty_pcl_false += pcl_n;
      csv << i << ',' << scene.boxes().size() << ',' << res.people.size() << ',' << pcl_n << '\n';
    }
  }

  // The CSV of every trial.
  {
    std::ofstream csv(out_dir + "/trials.csv");
    csv << "shape,shape_name,trial,distance_m,offset,lateral_m,view_deg,truth_x_m,truth_z_m,"
           "truth_orientation_deg,truth_view_cos,in_view,detected,detections,false_persons,det_x_m,"
           "det_z_m,depth_err_m,horiz_err_m,pos_err_m,orient_err_deg,facing,truth_facing,"
           "facing_right,confidence,pcl_detected,pcl_x_m,pcl_z_m,pcl_err_m,pcl_false,"
           "cpu_disparity_ms,cpu_ours_ms,cpu_pcl_ms,height_m,head_width_m,neck_width_m,"
           "chest_width_m,chest_line_rms_m,chest_score,head_found,head_score,cluster_cells,"
           "head_offset_hough_m,head_offset_silhouette_m,cue_hough_lat_m,cue_hough_dep_m,cue_sil,"
           "cue_sil_lat_m,cue_sil_dep_m,cue_neck,cue_neck_step_m,cue_axis_lat,cue_axis_dep,cue_app,"
           "cue_head_gray,cue_neck_gray,chest_cut,neck_cut,head_cut,step_left_m,step_right_m,"
           "miss_reason,miss_top_m,miss_cells,miss_chest_width_m,miss_neck_width_m,"
           "miss_head_width_m,"
           "miss_chest_score,miss_m,clusters\n";
    for (const Trial& t : all) {
      csv << t.shape << ',' << det::kShapes[static_cast<std::size_t>(t.shape)].name << ','
          << t.trial << ',' << t.distance_m << ',' << t.offset << ',' << t.lateral_m << ','
          << t.view_deg << ',' << t.truth.x_m << ',' << t.truth.z_m << ','
          << t.truth.orientation_rad * kDeg << ',' << t.truth.view_cos << ',' << t.in_view << ','
          << t.detected << ',' << t.detections << ',' << t.false_persons << ',' << t.d.x_m << ','
          << t.d.z_m << ',' << t.depth_err_m << ',' << t.horiz_err_m << ',' << t.pos_err_m << ','
          << t.orient_err_deg << ',' << (t.detected ? facing_name(t.d.facing) : "") << ','
          << (t.truth.front ? "front" : "back") << ',' << t.facing_right << ',' << t.d.confidence
          << ',' << t.pcl_detected << ',' << t.pcl_x_m << ',' << t.pcl_z_m << ',' << t.pcl_err_m
          << ',' << t.pcl_false << ',' << t.cpu_disparity_ms << ',' << t.cpu_ours_ms << ','
          << t.cpu_pcl_ms << ',' << t.d.height_m << ',' << t.d.head_width_m << ','
          << t.d.neck_width_m << ',' << t.d.chest_width_m << ',' << t.d.chest_line_rms_m << ','
          << t.d.chest.score << ',' << t.d.head.found << ',' << t.d.head.score << ','
          << t.d.cluster_cells << ',' << t.d.head_offset_hough_m << ','
          << t.d.head_offset_silhouette_m << ',' << t.d.facing_cues.hough_lat_m << ','
          << t.d.facing_cues.hough_dep_m << ',' << t.d.facing_cues.silhouette << ','
          << t.d.facing_cues.silhouette_lat_m << ',' << t.d.facing_cues.silhouette_dep_m << ','
          << t.d.facing_cues.neck << ',' << t.d.facing_cues.neck_step_m << ','
          << t.d.facing_cues.axis_lat << ',' << t.d.facing_cues.axis_dep << ','
          << t.d.facing_cues.appearance << ',' << t.d.facing_cues.head_gray << ','
          << t.d.facing_cues.neck_gray << ',' << t.d.chest_cut << ',' << t.d.neck_cut << ','
          << t.d.head_cut << ',' << t.d.shoulder_step_m[0] << ',' << t.d.shoulder_step_m[1] << ','
          << t.miss_reason << ',' << t.miss.top_m << ',' << t.miss.cells << ','
          << t.miss.chest_width_m << ',' << t.miss.neck_width_m << ',' << t.miss.head_width_m << ','
          << t.miss.chest_score << ',' << t.miss_m << ',' << t.clusters << '\n';
    }
  }

  // Plots: errors against distance, offset and view angle.
  auto panels_by = [&](auto key) {
    std::map<double, std::vector<double>> depth, horiz, orient;
    for (const Trial& t : all) {
      if (!t.detected || !t.in_view) continue;
      depth[key(t)].push_back(100.0 * t.depth_err_m);
      horiz[key(t)].push_back(100.0 * t.horiz_err_m);
      orient[key(t)].push_back(t.orient_err_deg);
    }
    auto series = [](const std::map<double, std::vector<double>>& m) {
      det::PlotSeries s;
      for (const auto& [x, ys] : m) {
        s.x.push_back(x);
        s.ys.push_back(ys);
      }
      return s;
    };
    return std::vector<det::PlotPanel>{
        {"depth error (detected - true)", "cm", series(depth), 3.0, true},
        {"horizontal error (detected - true)", "cm", series(horiz), 2.0, true},
        {"orientation error |detected - true|", "deg", series(orient), 10.0, false}};
  };
  try {
    det::write_plot(out_dir + "/error_vs_distance.png", "distance of the chest centre (m)",
                    panels_by([](const Trial& t) { return t.distance_m; }));
    det::write_plot(out_dir + "/error_vs_offset.png", "lateral offset (m, + = right in the image)",
                    panels_by([](const Trial& t) { return std::round(t.truth.x_m * 10.0) / 10.0; }));
    det::write_plot(out_dir + "/error_vs_view.png", "view angle (deg, 0 = facing the camera, 180 = back)",
                    panels_by([](const Trial& t) { return t.view_deg; }));
  } catch (const std::exception& e) {
    std::fprintf(stderr, "%s\n", e.what());
    return 2;
  }

  // Goals.
  std::vector<double> depth3, horiz, orient, orient_back, pos, pcl_pos, ours_ms, pcl_ms;
  int in_view = 0, detected = 0, pcl_detected = 0, fb = 0, fb_right = 0, clipped = 0,
      clipped_detected = 0, grid_false = 0, grid_pcl_false = 0;
  for (const Trial& t : all) {
    ours_ms.push_back(t.cpu_ours_ms);
    pcl_ms.push_back(t.cpu_pcl_ms);
    grid_false += t.false_persons;
    grid_pcl_false += t.pcl_false;
    if (!t.in_view) {
      ++clipped;
      clipped_detected += t.detected;
      continue;
    }
    ++in_view;
    if (t.pcl_detected) {
      ++pcl_detected;
      pcl_pos.push_back(t.pcl_err_m);
    }
    if (!t.detected) continue;
    ++detected;
    pos.push_back(t.pos_err_m);
    if (t.distance_m <= 3.0 + 1e-9) depth3.push_back(std::abs(t.depth_err_m));
    horiz.push_back(std::abs(t.horiz_err_m));
    orient.push_back(t.orient_err_deg);
    if (t.truth.view_cos <= -0.7) orient_back.push_back(t.orient_err_deg);
    if (std::abs(t.truth.view_cos) >= 0.7) {
      ++fb;
      fb_right += t.facing_right;
    }
  }
  const double rate = in_view > 0 ? 100.0 * detected / in_view : 0.0;
  const double fb_pct = fb > 0 ? 100.0 * fb_right / fb : 0.0;
  const double fp100 = empty_frames > 0 ? 100.0 * empty_false / empty_frames : 0.0;
  std::printf("detection accuracy: %zu trials (%d shapes x %d trials x %zu distances x %zu offsets "
              "x %d views), matcher %s, tilt %.1f deg; %d fully in view, %d clipped by the image border "
              "(%d of those detected); %d empty frames\n",
              all.size(), shapes, trials, distances.size(), offsets.size(), orientations,
              matcher.c_str(), tilt_deg, in_view, clipped, clipped_detected, empty_frames);
  const std::vector<Goal> goals = {
      {"median depth error up to 3 m", 100.0 * det::median(depth3), 3.0, true, "cm",
       static_cast<int>(depth3.size())},
      {"median horizontal error", 100.0 * det::median(horiz), 2.0, true, "cm",
       static_cast<int>(horiz.size())},
      {"median orientation error, all views", det::median(orient), 10.0, true, "deg",
       static_cast<int>(orient.size())},
      {"median orientation error, back views", det::median(orient_back), 20.0, true, "deg",
       static_cast<int>(orient_back.size())},
      {"front and back told apart", fb_pct, 95.0, false, "%", fb},
      {"unoccluded people within 4 m detected", rate, 98.0, false, "%", in_view},
      {"false persons per 100 frames of walls and furniture", fp100, 1.0, true, "", empty_frames},
  };
  for (const Goal& g : goals) {
    const bool met = std::isfinite(g.value) && (g.at_most ? g.value <= g.limit : g.value >= g.limit);
    std::printf("  GOAL %-52s %7.2f %-3s (goal %s %g, n = %d)  %s\n", g.text.c_str(), g.value,
                g.unit.c_str(), g.at_most ? "<=" : ">=", g.limit, g.samples,
                met ? "MET" : "NOT MET");
  }
  std::printf("  also: false persons in the %zu people frames: %d; mean |depth error| up to 3 m "
              "%.2f cm; p90 position error %.2f cm\n",
              all.size(), grid_false, 100.0 * det::mean(depth3), 100.0 * det::quantile(pos, 0.9));
  {
    // Why the people in view were missed: the check that turned down the cluster nearest them.
    std::map<std::string, int> why;
    for (const Trial& t : all) {
      if (t.in_view && !t.detected) ++why[t.miss_reason];
    }
    if (!why.empty()) {
      std::printf("  missed people in view, by reason:");
      for (const auto& [reason, n] : why) std::printf(" %s %d;", reason.c_str(), n);
      std::printf("\n");
    }
  }
  if (!no_pcl) {
    const double pcl_rate = in_view > 0 ? 100.0 * pcl_detected / in_view : 0.0;
    std::printf("PCL people (HeadBasedSubclustering) on the same clouds, vs ours:\n");
    std::printf("  detection rate      ours %6.2f %%  PCL %6.2f %%  ratio ours/PCL %.3f\n", rate,
                pcl_rate, pcl_rate > 0 ? rate / pcl_rate : 0.0);
    std::printf("  median position err ours %6.2f cm PCL %6.2f cm ratio PCL/ours %.2f\n",
                100.0 * det::median(pos), 100.0 * det::median(pcl_pos),
                det::median(pcl_pos) / det::median(pos));
    std::printf("  time after disparity ours %5.2f ms PCL %5.2f ms ratio PCL/ours %.2f "
                "(median thread CPU)\n",
                det::median(ours_ms), det::median(pcl_ms), det::median(pcl_ms) / det::median(ours_ms));
    std::printf("  false persons: empty frames ours %d PCL %d; people frames ours %d PCL %d\n",
                empty_false, empty_pcl_false, grid_false, grid_pcl_false);
    std::printf("  orientation: ours median %.1f deg, PCL none\n", det::median(orient));
  }
  std::printf("wrote %s/trials.csv, empty.csv, error_vs_distance.png, error_vs_offset.png, "
              "error_vs_view.png\n",
              out_dir.c_str());
  if (detected == 0 || broken) {
    std::printf("BENCHMARK BROKEN: nobody detected, a NaN, or a bad status\n");
    return 1;
  }
  return 0;
}
