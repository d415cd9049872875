// The only file of the benchmarks that includes PCL (its people headers pull in VTK).
#include "pcl_people.hpp"

#include <chrono>
#include <cmath>

#include <pcl/filters/voxel_grid.h>
#include <pcl/people/head_based_subcluster.h>
#include <pcl/point_cloud.h>
#include <pcl/point_types.h>
#include <pcl/search/kdtree.h>
#include <pcl/segmentation/extract_clusters.h>

#include "bench_people.hpp"

namespace lineup::bench::detection {

struct PclPeopleDetector::Impl {
  pd::DetectorConfig limits;
  PclParams params;
};

PclPeopleDetector::PclPeopleDetector(const pd::DetectorConfig& limits, PclParams params)
    : impl_(std::make_unique<Impl>(Impl{limits, params})) {}
PclPeopleDetector::~PclPeopleDetector() = default;

PclResult PclPeopleDetector::detect(const pd::DisparityImage& disp, const pd::StereoGeometry& g,
                                    const pd::CameraLevel& level) {
  using Cloud = pcl::PointCloud<pcl::PointXYZ>;
  const auto wall0 = std::chrono::steady_clock::now();
  const double cpu0 = thread_cpu_ms();
  PclResult out;
  const pd::DetectorConfig& c = impl_->limits;
  const PclParams& p = impl_->params;
  const int W = disp.width_px, H = disp.height_px;
  const double f = g.focal_px;
  const double cx = g.cx_px < 0.0 ? (W - 1) / 2.0 : g.cx_px;
  const double cy = g.cy_px < 0.0 ? (H - 1) / 2.0 : g.cy_px;
  const double fb = f * g.baseline_m;
  const double ct = std::cos(level.tilt_rad), st = std::sin(level.tilt_rad);

  // The same points as the detector's distance map: camera frame, level-frame limits.
  Cloud::Ptr cloud(new Cloud);
  cloud->reserve(static_cast<std::size_t>(W) * static_cast<std::size_t>(H) / 4);
  for (int v = 0; v < H; ++v) {
    for (int u = 0; u < W; ++u) {
      const float d = disp.disparity_px[static_cast<std::size_t>(v) * W + u];
      if (!(d > 0.0f) || !std::isfinite(d)) continue;
      const double z = fb / d;
      const double x = (u - cx) * z / f;
      const double y = (v - cy) * z / f;
      const double zl = -y * st + z * ct;
      const double hgt = level.height_m - (y * ct + z * st);
      if (zl < c.min_depth_m || zl > c.max_depth_m || hgt < c.min_height_m ||
          hgt >= c.max_height_m || std::abs(x) >= c.max_lateral_m) {
        continue;
      }
      cloud->push_back(pcl::PointXYZ(static_cast<float>(x), static_cast<float>(y),
                                     static_cast<float>(z)));
    }
  }
  out.cloud_points = static_cast<int>(cloud->size());
  if (cloud->size() >= 3) {
    Cloud::Ptr voxels(new Cloud);
    pcl::VoxelGrid<pcl::PointXYZ> grid;
    grid.setInputCloud(cloud);
    const auto leaf = static_cast<float>(p.voxel_m);
    grid.setLeafSize(leaf, leaf, leaf);
    grid.filter(*voxels);

    auto tree = pcl::search::KdTree<pcl::PointXYZ>::Ptr(new pcl::search::KdTree<pcl::PointXYZ>);
    tree->setInputCloud(voxels);
    std::vector<pcl::PointIndices> clusters;
    pcl::EuclideanClusterExtraction<pcl::PointXYZ> ec;
    ec.setClusterTolerance(p.cluster_tolerance_m);
    ec.setMinClusterSize(p.min_cluster_points);
    ec.setMaxClusterSize(p.max_cluster_points);
    ec.setSearchMethod(tree);
    ec.setInputCloud(voxels);
    ec.extract(clusters);

    if (!clusters.empty()) {
      // The floor in the camera frame: height = h - (y cos t + z sin t).
      Eigen::VectorXf ground(4);
      ground << 0.0f, static_cast<float>(-ct), static_cast<float>(-st),
          static_cast<float>(level.height_m);
      pcl::people::HeadBasedSubclustering<pcl::PointXYZ> sub;
      sub.setInputCloud(voxels);
      sub.setGround(ground);
      sub.setInitialClusters(clusters);
      sub.setHeightLimits(static_cast<float>(p.min_person_height_m),
                          static_cast<float>(p.max_person_height_m));
      sub.setMinimumDistanceBetweenHeads(static_cast<float>(p.heads_min_distance_m));
      sub.setDimensionLimits(p.min_cluster_points, p.max_cluster_points);
      std::vector<pcl::people::PersonCluster<pcl::PointXYZ>> people;
      sub.subcluster(people);
      for (auto& person : people) {
        const Eigen::Vector3f& t = person.getTCenter();
        const lr::Vec3 l = level_of({t.x(), t.y(), t.z()}, level.tilt_rad);
        PclPerson pp;
        pp.x_m = l.x;
        pp.z_m = l.z;
        pp.height_m = person.getHeight();
        pp.points = person.getNumberPoints();
        if (std::isfinite(pp.x_m) && std::isfinite(pp.z_m)) out.people.push_back(pp);
      }
    }
  }
  out.cpu_ms = thread_cpu_ms() - cpu0;
  out.wall_ms = ms(std::chrono::steady_clock::now() - wall0);
  return out;
}

}  // namespace lineup::bench::detection
