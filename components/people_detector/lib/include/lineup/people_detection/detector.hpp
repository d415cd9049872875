#pragma once
// Stereo people detection (paper, Section 3.1 and Table 1): position and body orientation of
// every person in view, from a rectified mono8 stereo pair. A plain library: no middleware.
//
// Pipeline, one stage per entry in StageTimings:
//   1. disparity     OpenCV StereoSGBM or StereoBM on the rectified pair (DisparityConfig).
//   2. distance map  the paper's equation (1). Our reading of it: x_i (horizontal) and z_i
//                    (vertical) span a front-view grid of 1 cm cells, and each cell holds ONE
//                    depth y_i ("only one data point (y_i) exists in each x_i-z_i grid", Figure 6:
//                    "only one data point is available in the y_i (depth) direction"). So the map
//                    is a metric range image, not a top-down occupancy picture: cell (x, h) holds
//                    the forward distance of the nearest surface seen there. We use the pinhole
//                    form x = (u - cx) z / f (the paper's "(y_i + f)" measures from the image
//                    plane; the f is negligible beside metres), a level frame (camera frame turned
//                    by the tilt so that its y is vertical) and heights above the floor.
//                    Per cell: the mean depth of the pixels within cell_merge_gap_m of the nearest.
//   3. smoothing     each cell becomes the mean of its 8 neighbours, ignoring neighbours whose
//                    depth differs by more than smoothing_gap_m from the cell's (keeps the edges
//                    of overlapping people); empty cells with >= fill_min_neighbours consistent
//                    neighbours are filled. Points beyond max_depth_m never enter the map.
//   4. clustering    cells within cluster_link_m of each other in 3-D are connected
//                    (union-find on the grid); clusters below min_cluster_cells are dropped.
//   5. body levels   head top = highest cell, neck = narrowest row below it, nose midway,
//                    chest chest_below_neck_m below the neck; clusters too low or clipped by the
//                    top of the grid (walls) are dropped.
//   6. hough         chest ellipse of fixed semi-axes: orientation_planes planes over 180 degrees,
//                    cell_m grid, each data point votes for the centres of the ellipses through
//                    it along the arc the camera can see (cut at the tangents from the camera),
//                    rims widened by a Gaussian of rim_sigma_m (weight falls off from the rim's
//                    centre). The head circle the same way, in one plane.
//   7. orientation   the facing direction is the ellipse's minor axis, its sign chosen so that
//                    the head centre lies ahead of the chest centre. The position: the ellipse
//                    centre's range, on the bearing of the chest outline's midpoint (corrected
//                    for perspective) unless that outline is cut (silhouette_lateral_max_m).
//
// Frames: the camera optical frame C has x right, y down, z forward. The level frame L shares its
// origin and x axis and is turned by the tilt (> 0 looks down) so that its y points straight down
// and its z forward along the floor. With tilt 0, L = C. Orientations are angles in L's x-z
// plane: orientation_rad = atan2(facing_x, facing_z), 0 = facing away from the camera (its back
// is seen), +pi/2 = facing +x (right in the image), +-pi = facing the camera.

#include <array>
#include <chrono>
#include <cstdint>
#include <memory>
#include <span>
#include <string>
#include <vector>

namespace lineup::people_detection {

enum class MatcherKind : std::uint8_t { kSgbm, kBm };

// OpenCV's StereoSGBM modes: kSgbm 5 paths, kHh the full 8 paths, kSgbm3Way and kHh4 the faster
// variants (see docs/detection_benchmarks.md for what each costs here).
enum class SgbmMode : std::uint8_t { kSgbm, kHh, kSgbm3Way, kHh4 };

struct DisparityConfig {
  MatcherKind matcher = MatcherKind::kSgbm;
  // px, a positive multiple of 16. 80: down to 0.75 m at f b = 60 px m (64 reached 0.94 m: a
  // person at 1 m, their front at ~0.85 m, aliased to wrong disparities, and so did someone just
  // in front of the robot); with pad_left, the full accuracy grid finds 46 more of the
  // 120 people of its 1 m row, and its frames with a person hold 3 false ones instead of 48, at
  // no measured cost in time (docs/detection_benchmarks.md, 2026-12-25).
  int num_disparities = 80;
  // odd, 1..21 (StereoBM: 5..21, set it: 3 is too small for it). 3 with row_step 2 tells fronts
  // from backs better than 7 with every row, at half the matcher's time; the near side views it
  // split are joined by head_join_contact_cells (docs/detection_benchmarks.md, 2026-12-24).
  int block_size_px = 3;
  int uniqueness_ratio_pct = 10;   // 0..100
  int speckle_window_px = 100;     // 0 = no speckle filter
  int speckle_range_px = 2;        // px
  int disp12_max_diff_px = 1;      // left-right check; < 0 = off
  SgbmMode sgbm_mode = SgbmMode::kSgbm;  // StereoSGBM only
  // StereoBM only: blocks whose summed prefiltered texture is below this are left invalid
  // (0 keeps every block), and the prefilter's clip level (1..63).
  int bm_texture_threshold = 10;
  int bm_prefilter_cap = 31;
  // Smallest disparity searched, px (in the matched pair's pixels); the range searched is
  // min_disparity_px .. min_disparity_px + num_disparities - 1. 0 reaches to infinity.
  int min_disparity_px = 0;
  // 1: match the full pair; 2: match the pair downscaled by 2 (area mean), then scale the
  // disparity back up (nearest, values x 2) to the input size. num_disparities,
  // min_disparity_px and block_size_px are then in half-size pixels.
  int downscale = 1;
  // 1: match every row; 2: match the pair with each two rows averaged into one (area mean,
  // full width), then give both rows that disparity. Disparities keep their full horizontal
  // resolution (depth is unchanged); the matcher's work halves. block_size_px is then in
  // matched rows (a block covers twice its height in image rows). Applies with downscale 1.
  int row_step = 2;
  // StereoSGBM and StereoBM leave the image's left min_disparity_px + num_disparities columns
  // without disparity (a left pixel's candidates there reach past the right image's edge), though
  // only the columns nearer the edge than the true disparity lack a match (80 px against 30 for
  // someone at 2 m). true: both images get that many columns of their edge pixels added on the
  // left before matching and the result is cropped back, so that the band keeps the disparities
  // it has; the matcher's work grows by the band's share of the width.
  bool pad_left = true;
};

struct DetectorConfig {
  DisparityConfig disparity;

  // Distance map.
  double cell_m = 0.01;           // grid cell edge (x and height), and Hough grid
  double max_lateral_m = 2.5;     // |x| beyond this is outside the map
  double min_height_m = 0.20;     // points lower than this above the floor are dropped (floor)
  double max_height_m = 2.30;     // ... higher than this (ceiling)
  double min_depth_m = 0.5;       // forward distance range kept
  double max_depth_m = 4.0;
  double cell_merge_gap_m = 0.05;  // pixels of a cell within this of its nearest are averaged

  // Smoothing.
  double smoothing_gap_m = 0.10;  // neighbours deeper or nearer than this are ignored
  int fill_min_neighbours = 4;    // empty cell filled when this many neighbours agree (1..8)

  // Clustering.
  double cluster_link_m = 0.05;    // 3-D distance that connects two cells
  int min_cluster_cells = 1500;    // smaller clusters are dropped (a person is ~6000 cells)
  // A smaller cluster (a head seen from the side: the shoulder is 10-20 cm nearer the camera
  // than the head) of at least head_min_cells cells whose lowest row lies within
  // head_join_gap_m of the top row of a body (a cluster of at least min_body_cells), above its
  // extent, and within head_join_depth_m of its depth there, is joined to it; the joined cluster
  // is kept if it reaches min_cluster_cells (a slim person seen from the side at 1.5 m: a body
  // of ~1300 cells, the arm split off, and a head of ~400). head_min_cells >= min_body_cells:
  // never.
  int head_min_cells = 150;
  int min_body_cells = 1000;
  // min_cluster_cells and min_body_cells hold for what a level camera sees of a person at this
  // depth and beyond; nearer (or with the camera tilted up) they are scaled by the part of the
  // cluster's height in view against that (a short person seen from the side at 1 m: the image's
  // bottom cuts the body at 0.75 m, ~1100 cells). 0: only a camera tilted up scales them.
  double size_reference_depth_m = 1.5;
  double head_join_gap_m = 0.08;
  double head_join_depth_m = 0.35;
  // The head's middle may lie this far beyond the body's top extent: with the arm split off, the
  // top rows left are the inner shoulder only (a broad person seen from the side at 1.3 m: the
  // neck 2 cm beyond them, the head lost).
  double head_join_overhang_m = 0.04;
  // Or, when no body lies under it so: a cluster too small to be kept alone (below
  // min_cluster_cells, scaled) that touches another (their cells within 2 cm sideways, from 2 cm
  // above to head_join_gap_m below) along at least head_join_contact_cells of its cells, its top
  // above the other's and the mean depth step across the contact within head_join_depth_m,
  // joins the one it touches most. With the arm split off as the body, the rest of a torso seen
  // from the side goes with the head and reaches down beside the arm. 0: off.
  int head_join_contact_cells = 10;
  // A cluster whose top profile (highest row per column) has two peaks above min_person_top_m
  // at least split_min_separation_m apart, with a dip of at least split_min_dip_m between
  // them (two heads: people touching side by side), is split at the dip.
  double split_min_separation_m = 0.25;
  double split_min_dip_m = 0.12;

  // Body levels.
  double min_person_top_m = 1.20;   // highest point above the floor: lower is not a person
  double max_person_top_m = 2.20;   // higher is not a person (and max_height_m clips walls)
  double neck_search_from_m = 0.12;  // neck searched from this far below the top ...
  double neck_search_to_m = 0.55;    // ... to this far (hats included)
  double chest_below_neck_m = 0.20;
  double slice_half_height_m = 0.015;  // chest and nose slices: rows within this of the level
  // The Hough fits take one point per column of a slice (its cells' mean depth, weighted by
  // their number) instead of every cell.
  bool slice_column_mean = true;
  int min_slice_points = 12;           // fewer points in the chest slice: no detection
  double max_slice_width_m = 0.9;      // a wider chest slice is not a person
  // Nor a narrower one: a body seen from the side is its chest's depth wide (0.17 m the least
  // seen on the accuracy grids); a quarter of the false persons in furnished rooms were slivers
  // 4-9 cm wide at the furniture's edges.
  double min_slice_width_m = 0.12;
  // Nor a straight one facing the camera: seen from the front or the back a chest slice is an
  // arc (the chest's front or back, the arms further back at its sides), a face of furniture
  // a line. A slice whose points (weighted) lie within min_chest_line_rms_m RMS of their
  // best-fit line, that line within flat_chest_facing_rad of square to the line of sight, is a
  // flat face. With their line within 30 degrees of square, the accuracy grids' people were at
  // least 1.49 cm from it; but a person in line seen from beside the line measured 0.56-0.95 cm,
  // their line 29 degrees from square (people_detector_sim_test), so the check keeps to 20
  // degrees and 0.6 cm. min_chest_line_rms_m 0: no such check.
  double min_chest_line_rms_m = 0.006;
  double flat_chest_facing_rad = 0.3490658503988659;  // 20 degrees (config: flat_chest_facing_deg)
  // At any angle to the line of sight, a chest slice within min_chest_line_rms_any_m RMS of its
  // line is a plane (the accuracy grids' people measured 4.1 mm and more, side views at 3.5-4 m;
  // furniture 0-3.5 mm). 0: no such check.
  double min_chest_line_rms_any_m = 0.003;
  // Body shape (against furniture and walls of person height, which are as wide at the "neck"
  // as above and below it). Widths are the cluster's extents across the rows: the head's
  // narrowest row (head_width_rows) from head_width_below_nose_m below the nose level up to it
  // (below a hat's brim), the neck (3-row mean), the chest slice.
  double head_width_below_nose_m = 0.03;
  // Rows averaged for the head's width: 1, the narrowest single row; 3, the narrowest 3-row mean
  // (the neck's own measure).
  int head_width_rows = 3;
  double max_head_width_m = 0.35;       // a wider head is not a head
  // ... nor a narrower one (the accuracy grids' people: 0.117 m and more up to 3 m, 1 % under
  // 0.08 m at 4 m, where a cell is 1.25 px; furniture's slivers seen far off: 0.03-0.08 m). 0: off
  double min_head_width_m = 0.08;
  double max_neck_to_head_width = 1.0;  // neck width <= this x head width ...
  // ... + this many pixels' width at the cluster's depth (z / f each): the widths' noise grows
  // with the distance, a far head's rows are a few pixels wide apart from the neck's.
  double neck_to_head_tolerance_px = 3.0;
  double max_neck_to_chest_width = 0.8;  // neck width <= this x chest slice width
  // A flat top: a "head" at least flat_top_head_width_m wide with a neck at least
  // flat_top_neck_to_head of its width is the top of a block (a pillar, a coat stand, a shelf),
  // not a head above shoulders (people's heads measure up to ~0.24 m; hats and stout bodies up
  // to 0.34 m, but their necks are narrower). 0 for either: no such check.
  double flat_top_head_width_m = 0.235;
  double flat_top_neck_to_head = 0.8;
  // A wide top: a "head" at least wide_top_head_width_m wide with a neck at least
  // wide_top_neck_to_head of its width (people's heads of 0.25-0.34 m, stout bodies and hats on
  // the accuracy grids, stand on necks of under 0.7 of it). 0 for either: no such check.
  double wide_top_head_width_m = 0.25;
  double wide_top_neck_to_head = 0.7;
  // Nor a cluster whose outline on one side is hidden at the chest, neck and nose levels alike
  // (in a third of each level's rows or more), by the image's side or by something nearer that
  // is not a person: its widths are the hiding edge's, not a body's (rejection outline_hidden).
  // Hidden by a person in front, as in a line, it is kept.
  bool reject_hidden_outline = true;
  // ... unless its other side, whole at the chest and the neck, shows shoulders: the chest's
  // outline at least this far beyond the neck's (people in two accuracy grids: 99.5 % of them on
  // their more stepped side; furniture's uncut side mostly under 3 cm).
  double hidden_outline_min_shoulder_step_m = 0.04;
  // The range limit cuts an outline too: an outline cell within range_cut_band_m of max_depth_m
  // with, outside it on its side, points of the image beyond max_depth_m but within
  // range_cut_band_m of it and of the cell's depth in every cell column out to range_cut_run_m
  // (each within a row up or down), is where the map's far end runs, not the body's side (a
  // wall or a shelf slanting away past 4 m). Such rows count as hidden for the rule above, by
  // no person. A person at 4 m, their sides at the limit, shows 1-3 cm of such points beside
  // the outline (the matcher's spill); 3 cm lost one of 600 at 4 m. range_cut_band_m 0: off.
  double range_cut_band_m = 0.10;
  double range_cut_run_m = 0.04;

  // Hough transform.
  double chest_semi_major_m = 0.28;  // fixed ellipse: half the shoulder width plus the arms
  double chest_semi_minor_m = 0.12;  // (half the chest depth)
  int orientation_planes = 12;       // over 180 degrees (12: 15 degree steps)
  double rim_sigma_m = 0.025;        // Gaussian widening of the rims (standard deviation)
  double head_radius_m = 0.09;
  int min_head_points = 5;           // fewer in the nose slice: head not found, facing unknown
  double min_chest_score = 0.25;     // normalised Hough peak (1 = all points on one rim)
  // Front and back: the head's offset from the chest along the minor axis, from the Hough
  // centres and from the midpoints of the cluster's outermost cells (the silhouette) over the
  // rows within these of the nose and chest levels.
  double facing_head_band_m = 0.03;
  double facing_chest_band_m = 0.05;
  // Each offset split across the line of sight (lateral) and along it (depth), weighted: the
  // silhouette's lateral part is the sharpest (image edges), its depth part the noisiest (depths
  // at the outline); the Hough centres' depth is biased by the chest's depth. On the reduced
  // accuracy grid these weights tell front from back in 93 % of views, equal weights in 89 %.
  double facing_hough_lateral_weight = 1.0;
  double facing_hough_depth_weight = 1.0;
  double facing_silhouette_lateral_weight = 4.0;
  double facing_silhouette_depth_weight = 0.25;
  // The face stands out from the neck towards the camera (~6 cm), the back of the head hardly
  // (~1 cm): the step between the near surfaces of the nose and neck rows, less this, counts for
  // a front view with this weight (times how far the minor axis points at the camera).
  double facing_neck_step_m = 0.03;
  double facing_neck_weight = 0.5;
  // The face is skin like the neck; the back of the head is hair. With the left image at hand
  // (detect() on the image pair, or on a disparity image with its left image), the mean grey
  // level of the cluster's nose rows against its neck rows: facing_appearance_log_ratio less
  // |ln(head / neck)|, clamped to +-facing_appearance_log_ratio, counts for a front view with
  // this weight (times how far the minor axis points at the camera; 0: not used). It fails
  // where hair and skin are as bright (by the simulator's shade ranges, some 12 % of its
  // people) or a hat's band falls on the nose rows; the clamp keeps it from outweighing a clear
  // head offset.
  double facing_appearance_weight = 0.25;
  double facing_appearance_log_ratio = 0.25;
  double facing_full_offset_m = 0.03;  // head offset (the weighted estimate) of full facing confidence

  // Position across the line of sight. The Hough centre of a fixed ellipse is biased by bodies
  // wider, deeper or shallower than it, most in diagonal views. The bearing of the midpoint of
  // the chest rows' outermost cells (within facing_chest_band_m of the chest level; the line of
  // sight grazes the body there) is size-free for a body symmetric about its centre. It replaces
  // the Hough centre's bearing (the range stays the Hough's) when the two lie within
  // silhouette_lateral_max_m of each other across the line of sight (further: the outline is cut,
  // e.g. by someone nearer). 0: the Hough centre alone.
  double silhouette_lateral_max_m = 0.10;

  // Robustness guards.
  int top_margin_px = 3;  // a person whose top projects this close to the image's top edge (or
                          // above it) is cut off by the frame: dropped (walls seen by a tilted
                          // camera, people too near for their head to be in view)
  // ... unless the image shows what lies above that top: at least this fraction of the pixels
  // of the row top_clear_probe_px above it, across the top's columns, lie clearly farther (the
  // background over a head; a wall cut by the frame continues there). 0: no such look.
  double top_clear_min_fraction = 0.5;
  int top_clear_probe_px = 1;

  // Throws std::invalid_argument naming the field and the expected range.
  void validate() const;
};

// A mono8 image, row-major, no padding: pixel (u, v) is data[v * width_px + u].
struct MonoImageView {
  int width_px = 0;
  int height_px = 0;
  std::span<const std::uint8_t> data;
};

// Disparity in pixels, row-major like MonoImageView; <= 0 or non-finite = invalid.
struct DisparityImage {
  int width_px = 0;
  int height_px = 0;
  std::vector<float> disparity_px;
};

// The rectified pair's geometry (both cameras share it; the right is baseline_m along +x).
struct StereoGeometry {
  double focal_px = 500.0;
  double cx_px = -1.0;  // < 0: (width - 1) / 2
  double cy_px = -1.0;  // < 0: (height - 1) / 2
  double baseline_m = 0.12;
};

// Where the left camera's optical centre is relative to the floor.
struct CameraLevel {
  double height_m = 1.20;  // above the floor
  double tilt_rad = 0.0;   // > 0 looks down
};

enum class Facing : std::uint8_t {
  kUnknown = 0,  // head not found: the facing direction is the minor axis with an arbitrary sign
  kFront = 1,    // the person faces the camera (within 90 degrees): we see the front
  kBack = 2,     // we see the back
};

struct ChestEllipse {
  double x_m = 0.0;  // centre, level frame
  double z_m = 0.0;
  double semi_major_m = 0.0;
  double semi_minor_m = 0.0;
  double angle_rad = 0.0;  // major axis from L's +x towards +z, [0, pi)
  double score = 0.0;      // normalised Hough peak, ~0..1
};

struct HeadCircle {
  bool found = false;
  double x_m = 0.0;  // centre, level frame
  double z_m = 0.0;
  double radius_m = 0.0;
  double score = 0.0;
};

struct Detection {
  double x_m = 0.0;  // chest ellipse centre in the level frame (x right, z forward)
  double z_m = 0.0;
  double p_C_x_m = 0.0;  // the same point (at chest height) in the camera frame
  double p_C_y_m = 0.0;
  double p_C_z_m = 0.0;
  double height_m = 0.0;        // highest point above the floor (hat included)
  double neck_height_m = 0.0;
  double chest_height_m = 0.0;
  double orientation_rad = 0.0;  // atan2(facing_x, facing_z), (-pi, pi]
  double facing_x = 0.0;         // unit facing direction in L's x-z plane
  double facing_z = 1.0;
  Facing facing = Facing::kUnknown;
  double facing_confidence = 0.0;  // 0..1, from the head offset along the minor axis
  ChestEllipse chest;
  HeadCircle head;
  double confidence = 0.0;  // 0..1
  int cluster_cells = 0;
  // Body-shape measurements behind the person checks (row extents in the distance map).
  double head_width_m = 0.0;   // narrowest row just below the nose level (0: too few head points)
  double neck_width_m = 0.0;   // the neck row (3-row mean)
  double chest_width_m = 0.0;  // the chest slice
  double chest_line_rms_m = 0.0;  // the chest slice's RMS distance from its best-fit line
  // Sides of the outline that are not the body's own (bit 1: left, 2: right; cut by the image's
  // side or by something nearer beside it) at the chest, the neck and the nose levels.
  int chest_cut = 0, neck_cut = 0, head_cut = 0;
  // How far the chest's outline stands out beyond the neck's, left and right (the shoulders).
  std::array<double, 2> shoulder_step_m{0.0, 0.0};
  // The head's offset from the chest towards the camera-facing side of the minor axis (> 0: the
  // head juts towards the camera, a front view), from the Hough centres and from the silhouettes.
  double head_offset_hough_m = 0.0;
  double head_offset_silhouette_m = 0.0;
  // The terms of the front/back decision, each signed so that > 0 says "front" (for studying the
  // weights offline; the benchmark writes them): the Hough and silhouette offsets split across the
  // line of sight (lat) and along it (dep), each already multiplied by the minor axis' own part
  // in that direction; the neck step (near surface of the neck rows less that of the nose rows,
  // 0 when either is missing) and the axis' part along the line of sight (|f_dep|) it is scaled by.
  struct FacingCues {
    double hough_lat_m = 0.0, hough_dep_m = 0.0;
    double silhouette_lat_m = 0.0, silhouette_dep_m = 0.0;
    bool silhouette = false;
    double neck_step_m = 0.0;
    bool neck = false;
    double axis_lat = 0.0, axis_dep = 0.0;  // |f_lat| and |f_dep|
    bool appearance = false;                // grey levels of both rows known
    double head_gray = 0.0, neck_gray = 0.0;  // mean grey level (0-255) of the nose and neck rows
  } facing_cues;
};

struct StageTimings {
  std::chrono::nanoseconds disparity{0};
  std::chrono::nanoseconds distance_map{0};
  std::chrono::nanoseconds smoothing{0};
  std::chrono::nanoseconds clustering{0};
  std::chrono::nanoseconds body_levels{0};
  std::chrono::nanoseconds hough{0};
  std::chrono::nanoseconds total{0};
};

enum class Status : std::uint8_t { kOk = 0, kBadInput = 1, kMatcherFailed = 2 };

// Why a cluster of at least min_cluster_cells was not taken for a person: the first check of
// stages 5-6 it failed.
enum class Rejection : std::uint8_t {
  kTopOutOfRange = 0,  // top outside min/max_person_top_m, or at the top of the map
  kNoNeck,             // no row in the neck search window
  kFewChestPoints,     // chest slice below min_slice_points
  kChestTooWide,       // chest slice wider than max_slice_width_m
  kChestTooNarrow,     // chest slice narrower than min_slice_width_m
  kChestFlat,          // chest slice straight and facing the camera (min_chest_line_rms_m)
  kNeckWideForChest,   // neck wider than max_neck_to_chest_width x chest
  kHeadTooWide,        // head wider than max_head_width_m
  kNeckWideForHead,    // neck wider than max_neck_to_head_width x head
  kFlatTop,            // a wide head on a neck nearly as wide (flat_top_*): a block's top
  kChestScore,         // no chest fit, or its score below min_chest_score
  kCutOff,             // its top touches the top of the image (top_margin_px)
  kNotFinite,          // a non-finite value in the detection (never published)
  kOutlineHidden,      // one side of the outline hidden at chest, neck and nose, not by a person
  kHeadTooNarrow,      // head narrower than min_head_width_m
};
const char* to_string(Rejection r);

struct RejectedCluster {
  Rejection reason = Rejection::kTopOutOfRange;
  double x_m = 0.0;  // mean of the cluster's cells, level frame (x right, z forward)
  double z_m = 0.0;
  double top_m = 0.0;  // highest cell above the floor
  int cells = 0;
  // Filled as far as the checks got (0 before): widths of the chest slice, neck and head.
  double chest_width_m = 0.0;
  double neck_width_m = 0.0;
  double head_width_m = 0.0;
  double chest_score = 0.0;
  double chest_line_rms_m = 0.0;  // RMS distance of the chest slice from its best-fit line
};

struct DetectionResult {
  Status status = Status::kOk;
  std::string reason;  // why, when status != kOk
  std::vector<Detection> people;
  StageTimings timings;
  int clusters = 0;      // clusters above min_cluster_cells, before the person checks
  std::vector<RejectedCluster> rejected;  // the clusters the person checks turned down
  int map_cells = 0;     // filled cells of the smoothed distance map
};

// Not thread-safe: one detector per thread (it keeps its matcher and scratch buffers).
class PeopleDetector {
 public:
  // Throws std::invalid_argument for an invalid config.
  explicit PeopleDetector(DetectorConfig config = {});
  ~PeopleDetector();
  PeopleDetector(const PeopleDetector&) = delete;
  PeopleDetector& operator=(const PeopleDetector&) = delete;
  PeopleDetector(PeopleDetector&&) noexcept;
  PeopleDetector& operator=(PeopleDetector&&) noexcept;

  const DetectorConfig& config() const;

  // Bad input (empty or mismatched images, too small for the matcher, non-finite or
  // non-positive geometry) is a value: status kBadInput and no people, never an exception.
  DetectionResult detect(const MonoImageView& left, const MonoImageView& right,
                         const StereoGeometry& geometry, const CameraLevel& level = {});
  // Stages 2-7 on a disparity image (left camera).
  DetectionResult detect(const DisparityImage& disparity, const StereoGeometry& geometry,
                         const CameraLevel& level = {});
  // The same with the left image the disparity belongs to (same size), for the appearance cue.
  DetectionResult detect(const DisparityImage& disparity, const MonoImageView& left,
                         const StereoGeometry& geometry, const CameraLevel& level = {});

  // Stage 1 alone (empty image with status in `result` on bad input).
  DisparityImage compute_disparity(const MonoImageView& left, const MonoImageView& right,
                                   DetectionResult* result = nullptr);

 private:
  DetectionResult detect_on(const DisparityImage& disparity, const MonoImageView* left,
                            const StereoGeometry& geometry, const CameraLevel& level);
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace lineup::people_detection
