#include "lineup/hal/camera/calibration_file.hpp"

#include <opencv2/calib3d.hpp>
#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>

#include <cmath>
#include <filesystem>
#include <stdexcept>

namespace lineup::hal::camera {

namespace {

std::vector<double> flat(const cv::Mat& m) {
  cv::Mat d;
  m.convertTo(d, CV_64F);
  d = d.reshape(1, 1);
  return std::vector<double>(d.begin<double>(), d.end<double>());
}

cv::Mat mat(const std::vector<double>& v, int rows) {
  return cv::Mat(v, true).reshape(1, rows);
}

}  // namespace

namespace {

[[noreturn]] void fail_in(const std::string& path, const std::string& key, const std::string& why) {
  throw std::runtime_error(path + (key.empty() ? "" : ": key '" + key + "'") + ": " + why);
}

StereoCalibrationFile parse_calibration_file(const std::string& path) {
  auto fail = [&](const std::string& key, const std::string& why) { fail_in(path, key, why); };
  if (!std::filesystem::is_regular_file(path)) fail("", "no such file");
  cv::FileStorage fs;
  try {
    fs.open(path, cv::FileStorage::READ | cv::FileStorage::FORMAT_YAML);
  } catch (const cv::Exception& e) {
    fail("", std::string("not an OpenCV YAML file: ") + e.what());
  }
  if (!fs.isOpened()) fail("", "cannot be read as OpenCV YAML");
  StereoCalibrationFile c;
  auto integer = [&](const char* key) {
    const auto n = fs[key];
    if (n.empty() || !n.isInt()) fail(key, "missing or not an integer");
    return static_cast<int>(n);
  };
  auto matrix = [&](const char* key, int rows, int cols_min, int cols_max) {
    cv::Mat m;
    const auto n = fs[key];
    if (n.empty()) fail(key, "missing");
    try {
      n >> m;
    } catch (const cv::Exception&) {
      m = cv::Mat();
    }
    if (m.empty() || m.rows != rows || m.cols < cols_min || m.cols > cols_max || m.channels() != 1)
      fail(key, "expected a " + std::to_string(rows) + "x" + std::to_string(cols_min) +
                    (cols_max != cols_min ? ".." + std::to_string(cols_max) : std::string()) + " matrix");
    const auto v = flat(m);
    for (double x : v)
      if (!std::isfinite(x)) fail(key, "has a value that is not finite");
    return v;
  };
  c.image_width = integer("image_width");
  c.image_height = integer("image_height");
  if (c.image_width <= 0 || c.image_height <= 0) fail("image_width", "image size must be positive");
  c.K1 = matrix("K1", 3, 3, 3);
  c.D1 = matrix("D1", 1, 4, 14);
  c.K2 = matrix("K2", 3, 3, 3);
  c.D2 = matrix("D2", 1, 4, 14);
  c.R = matrix("R", 3, 3, 3);
  c.T = matrix("T", 3, 1, 1);
  c.R1 = matrix("R1", 3, 3, 3);
  c.R2 = matrix("R2", 3, 3, 3);
  c.P1 = matrix("P1", 3, 4, 4);
  c.P2 = matrix("P2", 3, 4, 4);
  if (const auto n = fs["rms_px"]; !n.empty()) c.rms_px = static_cast<double>(n);
  if (c.P1[0] <= 0 || c.P1[5] <= 0) fail("P1", "focal lengths must be positive");
  if (c.P2[3] >= 0) fail("P2", "P2[0][3] = -fx * baseline must be negative (right camera along +x of the left)");
  return c;
}

}  // namespace

StereoCalibrationFile load_calibration_file(const std::string& path) {
  try {
    return parse_calibration_file(path);
  } catch (const cv::Exception& e) {  // OpenCV's own checks of the YAML structure
    fail_in(path, "", std::string("not a calibration file: ") + e.err);
  }
}

void save_calibration_file(const std::string& path, const StereoCalibrationFile& c) {
  cv::FileStorage fs(path, cv::FileStorage::WRITE | cv::FileStorage::FORMAT_YAML);
  if (!fs.isOpened()) throw std::runtime_error(path + ": cannot be written");
  fs << "image_width" << c.image_width << "image_height" << c.image_height;
  fs << "K1" << mat(c.K1, 3) << "D1" << mat(c.D1, 1) << "K2" << mat(c.K2, 3) << "D2" << mat(c.D2, 1);
  fs << "R" << mat(c.R, 3) << "T" << mat(c.T, 3);
  fs << "R1" << mat(c.R1, 3) << "R2" << mat(c.R2, 3) << "P1" << mat(c.P1, 3) << "P2" << mat(c.P2, 3);
  fs << "rms_px" << c.rms_px;
  fs << "baseline_m" << rectified(c).baseline_m;  // for readers; the loader derives it from P2
}

StereoCalibration rectified(const StereoCalibrationFile& c) {
  StereoCalibration k;
  k.width = static_cast<std::uint32_t>(c.image_width);
  k.height = static_cast<std::uint32_t>(c.image_height);
  k.fx_px = c.P1.at(0);
  k.cx_px = c.P1.at(2);
  k.fy_px = c.P1.at(5);
  k.cy_px = c.P1.at(6);
  k.baseline_m = -c.P2.at(3) / c.P2.at(0);
  k.valid = true;
  return k;
}

struct Rectifier::Impl {
  cv::Mat map1[2], map2[2];
  cv::Size size;
  StereoCalibration calibration;
};

Rectifier::Rectifier(const StereoCalibrationFile& c) : impl_(std::make_unique<Impl>()) {
  impl_->size = cv::Size(c.image_width, c.image_height);
  impl_->calibration = rectified(c);
  cv::initUndistortRectifyMap(mat(c.K1, 3), mat(c.D1, 1), mat(c.R1, 3), mat(c.P1, 3), impl_->size, CV_16SC2,
                              impl_->map1[0], impl_->map2[0]);
  cv::initUndistortRectifyMap(mat(c.K2, 3), mat(c.D2, 1), mat(c.R2, 3), mat(c.P2, 3), impl_->size, CV_16SC2,
                              impl_->map1[1], impl_->map2[1]);
}

Rectifier::~Rectifier() = default;

void Rectifier::rectify(bool left_side, MonoFrame& raw) const {
  if (static_cast<int>(raw.width) != impl_->size.width || static_cast<int>(raw.height) != impl_->size.height)
    throw std::invalid_argument("image " + std::to_string(raw.width) + "x" + std::to_string(raw.height) +
                                " is not the calibration's " + std::to_string(impl_->size.width) + "x" +
                                std::to_string(impl_->size.height));
  const cv::Mat in(impl_->size, CV_8UC1, raw.data.data(), raw.step);
  cv::Mat out;
  const int s = left_side ? 0 : 1;
  cv::remap(in, out, impl_->map1[s], impl_->map2[s], cv::INTER_LINEAR, cv::BORDER_CONSTANT, cv::Scalar(0));
  raw.step = raw.width;
  raw.data.assign(out.data, out.data + out.total());
}

const StereoCalibration& Rectifier::calibration() const { return impl_->calibration; }

}  // namespace lineup::hal::camera
