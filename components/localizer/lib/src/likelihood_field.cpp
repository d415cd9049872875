#include "lineup/localizer/likelihood_field.hpp"

#include <algorithm>
#include <stdexcept>

#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>

namespace lineup::localizer {

LikelihoodField::LikelihoodField(const map::OccupancyMap& map, double max_distance_m)
    : width_(map.width),
      height_(map.height),
      resolution_m_(map.resolution_m),
      inv_resolution_(1.0 / map.resolution_m),
      origin_x_m_(map.origin.x_m),
      origin_y_m_(map.origin.y_m),
      max_distance_m_(max_distance_m) {
  if (width_ <= 0 || height_ <= 0 || map.occupancy.size() != static_cast<std::size_t>(width_) * height_) {
    throw std::invalid_argument("likelihood field: map '" + map.name + "' has no cells");
  }
  if (!(max_distance_m > 0.0)) throw std::invalid_argument("likelihood field: max_distance_m must be > 0");
  // Free cells non-zero, blocked cells zero; a one-cell border of zeros makes the outside blocked.
  cv::Mat free_mask(height_ + 2, width_ + 2, CV_8U, cv::Scalar(0));
  for (int row = 0; row < height_; ++row) {
    for (int col = 0; col < width_; ++col) {
      if (!map::blocked(map, {col, row})) free_mask.at<std::uint8_t>(row + 1, col + 1) = 255;
    }
  }
  cv::Mat blocked_mask;
  cv::bitwise_not(free_mask, blocked_mask);
  cv::Mat to_blocked, to_free;
  cv::distanceTransform(free_mask, to_blocked, cv::DIST_L2, cv::DIST_MASK_PRECISE, CV_32F);
  cv::distanceTransform(blocked_mask, to_free, cv::DIST_L2, cv::DIST_MASK_PRECISE, CV_32F);
  distance_m_.resize(static_cast<std::size_t>(width_) * height_);
  // Distances are between cell centres; the wall face is half a cell nearer than the cell centre.
  const double half_cell = 0.5 * resolution_m_;
  for (int row = 0; row < height_; ++row) {
    for (int col = 0; col < width_; ++col) {
      const double out = to_blocked.at<float>(row + 1, col + 1) * resolution_m_;
      const double in = to_free.at<float>(row + 1, col + 1) * resolution_m_;
      const double d = out > 0.0 ? std::min(max_distance_m_, out - half_cell) : -std::min(max_distance_m_, in - half_cell);
      distance_m_[static_cast<std::size_t>(row) * width_ + col] = static_cast<float>(d);
    }
  }
}

double LikelihoodField::interpolated_signed_distance_m(geom::Vec2 p_M) const {
  const double u = (p_M.x_m - origin_x_m_) * inv_resolution_ - 0.5;
  const double v = (p_M.y_m - origin_y_m_) * inv_resolution_ - 0.5;
  const int c0 = static_cast<int>(std::floor(u));
  const int r0 = static_cast<int>(std::floor(v));
  const double fu = u - c0;
  const double fv = v - r0;
  auto at = [&](int c, int r) -> double {
    if (c < 0 || r < 0 || c >= width_ || r >= height_) return -max_distance_m_;
    return distance_m_[static_cast<std::size_t>(r) * width_ + c];
  };
  const double bottom = (1.0 - fu) * at(c0, r0) + fu * at(c0 + 1, r0);
  const double top = (1.0 - fu) * at(c0, r0 + 1) + fu * at(c0 + 1, r0 + 1);
  return (1.0 - fv) * bottom + fv * top;
}

double LikelihoodField::trace_m(geom::Vec2 origin_M, double direction_rad, double max_range_m) const {
  constexpr double kTolerance_m = 0.005;
  const double c = std::cos(direction_rad);
  const double s = std::sin(direction_rad);
  double t = 0.0;
  for (int steps = 0; steps < 200 && t <= max_range_m; ++steps) {
    const double d = interpolated_signed_distance_m({origin_M.x_m + t * c, origin_M.y_m + t * s});
    if (d < kTolerance_m) return t;
    t += d;
  }
  return -1.0;
}

std::vector<geom::Vec2> LikelihoodField::free_positions(double clearance_m) const {
  std::vector<geom::Vec2> out;
  for (int row = 0; row < height_; ++row) {
    for (int col = 0; col < width_; ++col) {
      const double d = distance_m_[static_cast<std::size_t>(row) * width_ + col];
      if (d > 0.0 && d >= clearance_m) {
        out.push_back({origin_x_m_ + (col + 0.5) * resolution_m_, origin_y_m_ + (row + 0.5) * resolution_m_});
      }
    }
  }
  return out;
}

}  // namespace lineup::localizer
