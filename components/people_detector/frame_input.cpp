#include "frame_input.hpp"

#include <cmath>
#include <cstring>

namespace lineup::people_detection {

namespace {

bool finite_positive(double v) { return std::isfinite(v) && v > 0.0; }

std::string check_calibration(const msg::CameraCalibration& c, const char* side, std::uint32_t w,
                              std::uint32_t h) {
  const std::string s = side;
  if (c.valid() != 1) return s + " calibration not valid";
  if (c.width() != w || c.height() != h) {
    return s + " calibration is for " + std::to_string(c.width()) + "x" +
           std::to_string(c.height()) + ", image is " + std::to_string(w) + "x" +
           std::to_string(h);
  }
  const auto& K = c.K();
  for (double k : K) {
    if (!std::isfinite(k)) return s + " calibration K not finite";
  }
  if (!finite_positive(K[0]) || !finite_positive(K[4])) return s + " calibration fx, fy not > 0";
  if (std::abs(K[0] - K[4]) > 1e-3 * K[0]) return s + " calibration fx != fy (not supported)";
  if (K[2] < 0.0 || K[2] > w || K[5] < 0.0 || K[5] > h) {
    return s + " calibration principal point outside the image";
  }
  for (double d : c.D()) {
    if (d != 0.0) return s + " calibration has distortion: images not rectified";
  }
  return {};
}

bool copy_image(const std::array<std::uint8_t, 307200>& src, std::uint32_t w, std::uint32_t h,
                std::uint32_t step, std::vector<std::uint8_t>& dst) {
  dst.resize(static_cast<std::size_t>(w) * h);
  for (std::uint32_t r = 0; r < h; ++r) {
    std::memcpy(dst.data() + static_cast<std::size_t>(r) * w,
                src.data() + static_cast<std::size_t>(r) * step, w);
  }
  return true;
}

}  // namespace

std::string unpack_stereo_frame(const msg::StereoFrame& f, FrameInput& out) {
  const std::uint32_t w = f.left_width(), h = f.left_height();
  if (w == 0 || h == 0) return "empty image (" + std::to_string(w) + "x" + std::to_string(h) + ")";
  if (f.right_width() != w || f.right_height() != h) {
    return "left " + std::to_string(w) + "x" + std::to_string(h) + " and right " +
           std::to_string(f.right_width()) + "x" + std::to_string(f.right_height()) + " differ";
  }
  const std::size_t capacity = f.left().size();
  if (f.left_step() < w || f.right_step() < w) return "step smaller than the width";
  if (static_cast<std::size_t>(f.left_step()) * h > capacity ||
      static_cast<std::size_t>(f.right_step()) * h > capacity) {
    return "step x height exceeds the image buffer";
  }
  std::string reason = check_calibration(f.left_calibration(), "left", w, h);
  if (reason.empty()) reason = check_calibration(f.right_calibration(), "right", w, h);
  if (!reason.empty()) return reason;
  const auto& lk = f.left_calibration().K();
  const auto& rk = f.right_calibration().K();
  if (std::abs(lk[0] - rk[0]) > 1e-3 * lk[0] || std::abs(lk[2] - rk[2]) > 0.5 ||
      std::abs(lk[5] - rk[5]) > 0.5) {
    return "left and right intrinsics differ: pair not rectified";
  }
  const double baseline = f.left_calibration().baseline_m();
  if (!finite_positive(baseline) || baseline > 10.0) return "baseline_m not in (0, 10] m";
  const double tx = f.right_calibration().P()[3];
  if (!std::isfinite(tx) || (tx != 0.0 && std::abs(-tx / lk[0] - baseline) > 0.01 * baseline)) {
    return "right P[3] disagrees with baseline_m";
  }
  out.width_px = static_cast<int>(w);
  out.height_px = static_cast<int>(h);
  copy_image(f.left(), w, h, f.left_step(), out.left);
  copy_image(f.right(), w, h, f.right_step(), out.right);
  out.geometry = StereoGeometry{lk[0], lk[2], lk[5], baseline};
  out.stamp_ns = f.header().stamp_ns();
  out.seq = f.header().seq();
  return {};
}

}  // namespace lineup::people_detection
