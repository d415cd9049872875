#include "lineup/people_detection/detector_params.hpp"

#include <lineup/core/parameters.hpp>

#include <fstream>
#include <numbers>
#include <sstream>
#include <stdexcept>
#include <string>

namespace lineup::people_detection {

namespace {

constexpr double kDegToRad = std::numbers::pi / 180.0;

// "DetectorConfig.disparity.block_size_px: expected ..." -> "block_size_px".
std::string key_of(const std::string& what, const char* prefix) {
  std::string key = what;
  const std::string p = prefix;
  if (key.rfind(p, 0) == 0) key = key.substr(p.size());
  if (key.rfind("disparity.", 0) == 0) key = key.substr(10);
  const auto colon = key.find(':');
  return colon == std::string::npos ? std::string("config") : key.substr(0, colon);
}

}  // namespace

DetectorConfig detector_config_from(Parameters& p) {
  DetectorConfig c;
  auto& d = c.disparity;
  const auto matcher = p.get<std::string>("matcher", "sgbm", "stereo matcher: sgbm or bm");
  if (matcher == "sgbm") {
    d.matcher = MatcherKind::kSgbm;
  } else if (matcher == "bm") {
    d.matcher = MatcherKind::kBm;
    // StereoBM's own defaults: its blocks are 5 px at least, and row pairs were never measured
    // with it.
    d.block_size_px = 7;
    d.row_step = 1;
  } else {
    p.fail("matcher", "must be sgbm or bm (got '" + matcher + "')");
  }
  const auto mode = p.get<std::string>("sgbm_mode", "sgbm",
                                      "StereoSGBM paths: sgbm (5), hh (8), sgbm_3way (3, faster), hh4");
  if (mode == "sgbm") {
    d.sgbm_mode = SgbmMode::kSgbm;
  } else if (mode == "hh") {
    d.sgbm_mode = SgbmMode::kHh;
  } else if (mode == "sgbm_3way") {
    d.sgbm_mode = SgbmMode::kSgbm3Way;
  } else if (mode == "hh4") {
    d.sgbm_mode = SgbmMode::kHh4;
  } else {
    p.fail("sgbm_mode", "must be sgbm, hh, sgbm_3way or hh4 (got '" + mode + "')");
  }
  d.num_disparities = p.get_in_range<int>("num_disparities", d.num_disparities, 16, 512,
                                          "disparity search range, px (multiple of 16)");
  d.block_size_px = p.get_in_range<int>("block_size_px", d.block_size_px, 1, 21,
                                        "matching block, px (odd; bm: 5..21)");
  d.uniqueness_ratio_pct = p.get_in_range<int>("uniqueness_ratio_pct", d.uniqueness_ratio_pct, 0,
                                               100, "matcher uniqueness margin, %");
  d.speckle_window_px = p.get_in_range<int>("speckle_window_px", d.speckle_window_px, 0, 10000,
                                            "speckle filter region, px (0 = off)");
  d.speckle_range_px = p.get_in_range<int>("speckle_range_px", d.speckle_range_px, 0, 64,
                                           "speckle filter disparity range, px");
  d.bm_texture_threshold = p.get_in_range<int>("bm_texture_threshold", d.bm_texture_threshold, 0,
                                               100000, "bm: least block texture, else invalid (0 = off)");
  d.bm_prefilter_cap = p.get_in_range<int>("bm_prefilter_cap", d.bm_prefilter_cap, 1, 63,
                                           "bm: prefilter clip level");
  d.row_step = p.get_in_range<int>("disparity_row_step", d.row_step, 1, 2,
                                   "match every row (1) or row pairs averaged (2, half the work)");
  d.pad_left = p.get<bool>("disparity_pad_left", d.pad_left,
                           "pad the pair on the left so the matcher's band keeps its disparities");
  d.disp12_max_diff_px = p.get_in_range<int>("disp12_max_diff_px", d.disp12_max_diff_px, -1, 64,
                                             "left-right consistency, px (-1 = off)");

  c.cell_m = p.get_in_range<double>("cell_m", c.cell_m, 0.002, 0.05,
                                    "distance map and Hough grid cell, m");
  c.max_lateral_m = p.get_in_range<double>("max_lateral_m", c.max_lateral_m, 0.1, 20.0,
                                           "distance map half width, m");
  c.min_height_m = p.get_in_range<double>("min_height_m", c.min_height_m, -1.0, 4.0,
                                          "points below this height are floor, m");
  c.max_height_m = p.get_in_range<double>("max_height_m", c.max_height_m, 0.5, 5.0,
                                          "points above this height are ceiling, m");
  c.min_depth_m = p.get_in_range<double>("min_depth_m", c.min_depth_m, 0.05, 20.0,
                                         "nearest forward distance kept, m");
  c.max_depth_m = p.get_in_range<double>("max_depth_m", c.max_depth_m, 0.1, 20.0,
                                         "farthest forward distance kept, m");
  c.cell_merge_gap_m = p.get_in_range<double>("cell_merge_gap_m", c.cell_merge_gap_m, 0.0, 1.0,
                                              "pixels of a cell within this of its nearest are averaged, m");
  c.smoothing_gap_m = p.get_in_range<double>("smoothing_gap_m", c.smoothing_gap_m, 0.001, 1.0,
                                             "smoothing ignores neighbours across a larger gap, m");
  c.fill_min_neighbours = p.get_in_range<int>("fill_min_neighbours", c.fill_min_neighbours, 1, 9,
                                              "agreeing neighbours that fill a hole (9 = never)");
  c.cluster_link_m = p.get_in_range<double>("cluster_link_m", c.cluster_link_m, 0.002, 0.5,
                                            "3-D distance that links two cells into a cluster, m");
  c.min_cluster_cells = p.get_in_range<int>("min_cluster_cells", c.min_cluster_cells, 1, 1000000,
                                            "smaller clusters are dropped, cells");
  c.min_body_cells = p.get_in_range<int>("min_body_cells", c.min_body_cells, 1, 1000000,
                                        "a cluster this big takes a head resting on it, cells");
  c.size_reference_depth_m =
      p.get_in_range<double>("size_reference_depth_m", c.size_reference_depth_m, 0.0, 10.0,
                             "depth from which the cluster size thresholds hold unscaled, m (0: "
                             "scaled only when tilted up)");
  c.head_min_cells = p.get_in_range<int>("head_min_cells", c.head_min_cells, 1, 1000000,
                                         "smallest cluster joined to the body below it as a head, cells");
  c.head_join_gap_m = p.get_in_range<double>("head_join_gap_m", c.head_join_gap_m, 0.0, 0.5,
                                             "head cluster's bottom within this of the body's top, m");
  c.head_join_depth_m = p.get_in_range<double>("head_join_depth_m", c.head_join_depth_m, 0.0, 1.0,
                                               "... and within this of its depth there, m");
  c.head_join_overhang_m = p.get_in_range<double>("head_join_overhang_m", c.head_join_overhang_m, 0.0, 0.2,
                                                  "... its middle at most this beyond the body's top extent, m");
  c.head_join_contact_cells = p.get_in_range<int>(
      "head_join_contact_cells", c.head_join_contact_cells, 0, 1000000,
      "or a cluster too small alone touching another along this many cells joins it (0: off), cells");
  c.split_min_separation_m = p.get_in_range<double>(
      "split_min_separation_m", c.split_min_separation_m, 0.002, 2.0,
      "two head peaks of a cluster at least this far apart split it, m");
  c.split_min_dip_m = p.get_in_range<double>("split_min_dip_m", c.split_min_dip_m, 0.002, 3.0,
                                             "... when the top profile dips this far between them, m");
  c.min_person_top_m = p.get_in_range<double>("min_person_top_m", c.min_person_top_m, 0.1, 4.0,
                                              "lowest head top of a person, m");
  c.max_person_top_m = p.get_in_range<double>("max_person_top_m", c.max_person_top_m, 0.2, 5.0,
                                              "highest head top of a person, m");
  c.neck_search_from_m = p.get_in_range<double>("neck_search_from_m", c.neck_search_from_m, 0.01,
                                                2.0, "neck searched from this far below the top, m");
  c.neck_search_to_m = p.get_in_range<double>("neck_search_to_m", c.neck_search_to_m, 0.02, 2.0,
                                              "... to this far below the top, m");
  c.chest_below_neck_m = p.get_in_range<double>("chest_below_neck_m", c.chest_below_neck_m, 0.01,
                                                1.0, "chest slice below the neck, m");
  c.slice_half_height_m = p.get_in_range<double>("slice_half_height_m", c.slice_half_height_m,
                                                 0.0, 0.5, "half height of the chest and nose slices, m");
  c.slice_column_mean = p.get<bool>("slice_column_mean", c.slice_column_mean,
                                    "Hough on one point per slice column (mean depth) instead of every cell");
  c.min_slice_points = p.get_in_range<int>("min_slice_points", c.min_slice_points, 3, 100000,
                                           "fewest chest slice points for a detection");
  c.max_slice_width_m = p.get_in_range<double>("max_slice_width_m", c.max_slice_width_m, 0.05,
                                               5.0, "a wider chest slice is not a person, m");
  c.min_slice_width_m = p.get_in_range<double>("min_slice_width_m", c.min_slice_width_m, 0.0, 1.0,
                                               "nor a narrower one, m");
  c.min_chest_line_rms_m = p.get_in_range<double>(
      "min_chest_line_rms_m", c.min_chest_line_rms_m, 0.0, 0.5,
      "nor a straight one facing the camera: RMS distance of the chest slice from its best-fit line, m (0: off)");
  c.flat_chest_facing_rad =
      p.get_in_range<double>("flat_chest_facing_deg", c.flat_chest_facing_rad / kDegToRad, 0.0, 90.0,
                             "... with that line within this of square to the line of sight, degrees") *
      kDegToRad;
  c.min_chest_line_rms_any_m = p.get_in_range<double>(
      "min_chest_line_rms_any_m", c.min_chest_line_rms_any_m, 0.0, 0.5,
      "a chest slice this near a straight line (RMS, m), at any angle, is a plane (0: off)");
  c.head_width_below_nose_m = p.get_in_range<double>(
      "head_width_below_nose_m", c.head_width_below_nose_m, 0.0, 0.5,
      "head width: the narrowest row this far below the nose level up to it, m");
  c.head_width_rows = p.get_in_range<int>("head_width_rows", c.head_width_rows, 1, 9,
                                          "rows averaged for the head width (1: the narrowest row; "
                                          "3: the narrowest 3-row mean, as the neck)");
  c.max_head_width_m = p.get_in_range<double>("max_head_width_m", c.max_head_width_m, 0.01, 5.0,
                                              "a wider head is not a head, m");
  c.min_head_width_m = p.get_in_range<double>("min_head_width_m", c.min_head_width_m, 0.0, 5.0,
                                              "a narrower head is not a head, m (0: off)");
  c.max_neck_to_head_width = p.get_in_range<double>(
      "max_neck_to_head_width", c.max_neck_to_head_width, 0.01, 100.0,
      "neck width at most this times the head width");
  c.neck_to_head_tolerance_px =
      p.get_in_range<double>("neck_to_head_tolerance_px", c.neck_to_head_tolerance_px, 0.0, 50.0,
                             "... plus this many pixels' width at the cluster's depth, px");
  c.max_neck_to_chest_width = p.get_in_range<double>(
      "max_neck_to_chest_width", c.max_neck_to_chest_width, 0.01, 100.0,
      "neck width at most this times the chest slice width");
  c.flat_top_head_width_m = p.get_in_range<double>(
      "flat_top_head_width_m", c.flat_top_head_width_m, 0.0, 5.0,
      "a head this wide (m) on a neck of at least flat_top_neck_to_head of it is a block's top (0: off)");
  c.flat_top_neck_to_head = p.get_in_range<double>(
      "flat_top_neck_to_head", c.flat_top_neck_to_head, 0.0, 100.0,
      "see flat_top_head_width_m (0: off)");
  c.wide_top_head_width_m =
      p.get_in_range<double>("wide_top_head_width_m", c.wide_top_head_width_m, 0.0, 5.0,
                             "a head at least this wide on a neck of at least "
                             "wide_top_neck_to_head of it is a block's top, m (0: off)");
  c.wide_top_neck_to_head = p.get_in_range<double>("wide_top_neck_to_head", c.wide_top_neck_to_head,
                                                   0.0, 10.0, "see wide_top_head_width_m (0: off)");
  c.reject_hidden_outline = p.get<bool>("reject_hidden_outline", c.reject_hidden_outline,
                                        "reject a cluster whose outline is hidden on one side at "
                                        "chest, neck and nose, not by a person");
  c.hidden_outline_min_shoulder_step_m = p.get_in_range<double>(
      "hidden_outline_min_shoulder_step_m", c.hidden_outline_min_shoulder_step_m, 0.0, 1.0,
      "... unless the other side's chest outline stands this far (m) beyond the neck's");
  c.range_cut_band_m = p.get_in_range<double>(
      "range_cut_band_m", c.range_cut_band_m, 0.0, 1.0,
      "an outline within this of max_depth_m that continues beyond it is cut by the range "
      "limit, m (0: off)");
  c.range_cut_run_m = p.get_in_range<double>(
      "range_cut_run_m", c.range_cut_run_m, 0.001, 1.0,
      "... when the points beyond it reach this far sideways from the outline, m");
  c.chest_semi_major_m = p.get_in_range<double>("chest_semi_major_m", c.chest_semi_major_m, 0.01,
                                                1.0, "chest ellipse semi-major axis, m");
  c.chest_semi_minor_m = p.get_in_range<double>("chest_semi_minor_m", c.chest_semi_minor_m, 0.01,
                                                1.0, "chest ellipse semi-minor axis, m");
  c.orientation_planes = p.get_in_range<int>("orientation_planes", c.orientation_planes, 1, 180,
                                             "Hough orientation planes over 180 degrees");
  c.rim_sigma_m = p.get_in_range<double>("rim_sigma_m", c.rim_sigma_m, 0.001, 0.1,
                                         "Gaussian widening of the Hough rims, m");
  c.head_radius_m = p.get_in_range<double>("head_radius_m", c.head_radius_m, 0.01, 0.3,
                                           "head circle radius, m");
  c.min_head_points = p.get_in_range<int>("min_head_points", c.min_head_points, 1, 100000,
                                          "fewest nose slice points for a head fit");
  c.min_chest_score = p.get_in_range<double>("min_chest_score", c.min_chest_score, 0.0, 10.0,
                                             "lowest normalised chest Hough peak");
  c.facing_head_band_m = p.get_in_range<double>(
      "facing_head_band_m", c.facing_head_band_m, 0.0, 0.2,
      "front/back: head silhouette rows within this of the nose level, m");
  c.facing_chest_band_m = p.get_in_range<double>(
      "facing_chest_band_m", c.facing_chest_band_m, 0.0, 0.3,
      "front/back: chest silhouette rows within this of the chest level, m");
  // Front/back: the weights of the head offsets across and along the line of sight.
  struct Weight {
    const char* key;
    double DetectorConfig::*field;
    const char* what;
  };
  for (const Weight& w :
       {Weight{"facing_hough_lateral_weight", &DetectorConfig::facing_hough_lateral_weight,
               "front/back: weight of the Hough head offset across the line of sight"},
        Weight{"facing_hough_depth_weight", &DetectorConfig::facing_hough_depth_weight,
               "front/back: weight of the Hough head offset along the line of sight"},
        Weight{"facing_silhouette_lateral_weight", &DetectorConfig::facing_silhouette_lateral_weight,
               "front/back: weight of the silhouette head offset across the line of sight"},
        Weight{"facing_silhouette_depth_weight", &DetectorConfig::facing_silhouette_depth_weight,
               "front/back: weight of the silhouette head offset along the line of sight"}}) {
    c.*w.field = p.get_in_range<double>(w.key, c.*w.field, 0.0, 100.0, w.what);
  }
  c.facing_neck_step_m = p.get_in_range<double>(
      "facing_neck_step_m", c.facing_neck_step_m, -0.2, 0.2,
      "front/back: step from the neck's near surface to the head's that counts for neither, m");
  c.facing_neck_weight = p.get_in_range<double>(
      "facing_neck_weight", c.facing_neck_weight, 0.0, 100.0,
      "front/back: weight of the face-to-neck step (0: not used)");
  c.facing_appearance_weight = p.get_in_range<double>(
      "facing_appearance_weight", c.facing_appearance_weight, 0.0, 100.0,
      "front/back: weight of the head's grey level against the neck's (0: not used)");
  c.facing_appearance_log_ratio = p.get_in_range<double>(
      "facing_appearance_log_ratio", c.facing_appearance_log_ratio, 0.0, 2.0,
      "front/back: |ln(head grey / neck grey)| that counts for neither front nor back");
  c.facing_full_offset_m = p.get_in_range<double>(
      "facing_full_offset_m", c.facing_full_offset_m, 0.001, 1.0,
      "head offset (weighted estimate) of full facing confidence, m");
  c.silhouette_lateral_max_m = p.get_in_range<double>(
      "silhouette_lateral_max_m", c.silhouette_lateral_max_m, 0.0, 0.5,
      "position across the line of sight from the chest silhouette when within this of the Hough "
      "centre's, m (0: the Hough centre)");
  c.top_margin_px = p.get_in_range<int>("top_margin_px", c.top_margin_px, 0, 1000,
                                        "a person whose top is this near the image top is cut off, px");
  c.top_clear_min_fraction =
      p.get_in_range<double>("top_clear_min_fraction", c.top_clear_min_fraction, 0.0, 1.0,
                             "a top within top_margin_px of the image's edge is kept when this "
                             "fraction of the row above it is farther background (0: off)");
  c.top_clear_probe_px = p.get_in_range<int>("top_clear_probe_px", c.top_clear_probe_px, 1, 50,
                                             "how far above the top that row lies, px");
  try {
    c.validate();
  } catch (const std::invalid_argument& e) {
    p.fail(key_of(e.what(), "DetectorConfig."), e.what());
  }
  return c;
}

HeadMount head_mount_from(Parameters& p) {
  HeadMount m;
  m.pan_axis_x_m = p.get_in_range<double>("pan_axis_x_m", m.pan_axis_x_m, -2.0, 2.0,
                                          "pan axis forward of the base centre, m");
  m.pan_axis_y_m = p.get_in_range<double>("pan_axis_y_m", m.pan_axis_y_m, -2.0, 2.0,
                                          "pan axis left of the base centre, m");
  m.tilt_axis_z_m = p.get_in_range<double>("tilt_axis_z_m", m.tilt_axis_z_m, 0.1, 3.0,
                                           "tilt axis above the floor, m");
  m.camera_forward_m = p.get_in_range<double>("camera_forward_m", m.camera_forward_m, -1.0, 1.0,
                                              "midpoint of the optical centres ahead of the tilt axis, m");
  m.camera_lateral_m = p.get_in_range<double>("camera_lateral_m", m.camera_lateral_m, -1.0, 1.0,
                                              "... to the left of the pan axis, m");
  m.camera_up_m = p.get_in_range<double>("camera_up_m", m.camera_up_m, -1.0, 1.0,
                                         "... above the tilt axis, m");
  return m;
}

TrackerConfig tracker_config_from(Parameters& p) {
  TrackerConfig t;
  t.gate_m = p.get_in_range<double>("track_gate_m", t.gate_m, 0.01, 10.0,
                                    "farthest move between frames that keeps a track id, m");
  t.max_missed = p.get_in_range<int>("track_max_missed", t.max_missed, 0, 1000,
                                     "frames without a detection before a track ends");
  return t;
}

DetectorConfig detector_config_from_file(const std::string& path) {
  if (path.empty()) return {};
  std::ifstream in(path);
  if (!in) throw std::runtime_error(path + ": cannot be read");
  std::stringstream text;
  text << in.rdbuf();
  Parameters p(path, text.str());
  DetectorConfig c = detector_config_from(p);
  (void)head_mount_from(p);
  (void)tracker_config_from(p);
  p.check_all_declared();
  return c;
}

}  // namespace lineup::people_detection
