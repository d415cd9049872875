#pragma once
// The library a user would pick instead: PCL 1.13's people module (pcl/people), run on the same
// point cloud our detector's distance map is built from (the same disparity, the same depth,
// height and lateral limits). PCL's ground-based pipeline without its HOG person classifier
// (which needs a trained model and colour): voxel grid, ground removal, Euclidean clustering,
// then HeadBasedSubclustering into PersonClusters. It gives positions and heights, no
// orientation. This header holds no PCL type: only pcl_people.cpp includes PCL.

#include <memory>
#include <vector>

#include "lineup/people_detection/detector.hpp"

namespace lineup::bench::detection {

struct PclParams {
  double voxel_m = 0.06;              // PCL's ground-based app default
  double cluster_tolerance_m = 0.12;  // 2 voxels, as that app does
  int min_cluster_points = 30;        // per voxelised cluster (app defaults at 6 cm voxels)
  int max_cluster_points = 5000;
  double min_person_height_m = 1.3;  // HeadBasedSubclustering defaults
  double max_person_height_m = 2.3;
  double heads_min_distance_m = 0.3;
};

struct PclPerson {
  double x_m = 0.0;  // PersonCluster::getTCenter(), in the detector's level frame
  double z_m = 0.0;
  double height_m = 0.0;
  int points = 0;
};

struct PclResult {
  std::vector<PclPerson> people;
  double wall_ms = 0.0;  // cloud from disparity to person clusters
  double cpu_ms = 0.0;   // thread CPU time of the same
  int cloud_points = 0;  // before the voxel grid
};

class PclPeopleDetector {
 public:
  // `limits` gives the point-cloud filter (the same as the detector's distance map).
  PclPeopleDetector(const people_detection::DetectorConfig& limits, PclParams params = {});
  ~PclPeopleDetector();
  PclPeopleDetector(const PclPeopleDetector&) = delete;
  PclPeopleDetector& operator=(const PclPeopleDetector&) = delete;

  PclResult detect(const people_detection::DisparityImage& disparity,
                   const people_detection::StereoGeometry& geometry,
                   const people_detection::CameraLevel& level);

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace lineup::bench::detection
