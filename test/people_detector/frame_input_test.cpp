// camera/stereo samples checked and unpacked for the detector: good frames (also with padded
// rows) are copied out row by row; malformed ones are refused with a reason.
#include <catch2/catch.hpp>

#include <cmath>
#include <limits>
#include <memory>
#include <string>
#include <utility>

#include "frame_input.hpp"
#include "stereo_calibration.hpp"

namespace pd = lineup::people_detection;
namespace msg = lineup::msg;

namespace {

// A w x h frame with rows `step` bytes apart; pixel (u, v) of the left image is (u + 3 v) % 251.
std::unique_ptr<msg::StereoFrame> frame(std::uint32_t w, std::uint32_t h, std::uint32_t step) {
  auto f = std::make_unique<msg::StereoFrame>();
  f->header().seq(7);
  f->header().stamp_ns(123);
  f->left_width(w);
  f->left_height(h);
  f->left_step(step);
  f->right_width(w);
  f->right_height(h);
  f->right_step(step);
  lineup::test::rectified_calibration(f->left_calibration(), 400.0, (w - 1) / 2.0, (h - 1) / 2.0, 0.1,
                                      w, h, false);
  lineup::test::rectified_calibration(f->right_calibration(), 400.0, (w - 1) / 2.0, (h - 1) / 2.0,
                                      0.1, w, h, true);
  for (std::uint32_t v = 0; v < h && static_cast<std::size_t>(v) * step < 307200; ++v) {
    for (std::uint32_t u = 0; u < step && static_cast<std::size_t>(v) * step + u < 307200; ++u) {
      f->left()[static_cast<std::size_t>(v) * step + u] =
          static_cast<std::uint8_t>(u < w ? (u + 3 * v) % 251 : 255);
      f->right()[static_cast<std::size_t>(v) * step + u] = static_cast<std::uint8_t>(u < w ? 9 : 255);
    }
  }
  return f;
}

}  // namespace

TEST_CASE("a good frame is unpacked, padded rows included", "[frame_input]") {
  // (width, step): padded by 3 bytes, and unpadded.
  for (const auto& [w, step] : {std::pair{637u, 640u}, std::pair{640u, 640u}}) {
    auto f = frame(w, 480, step);
    pd::FrameInput in;
    REQUIRE(pd::unpack_stereo_frame(*f, in).empty());
    CHECK(in.width_px == static_cast<int>(w));
    CHECK(in.height_px == 480);
    REQUIRE(in.left.size() == static_cast<std::size_t>(w) * 480);
    bool same = true;
    for (std::uint32_t v = 0; v < 480; ++v) {
      for (std::uint32_t u = 0; u < w; ++u) {
        same = same && in.left[static_cast<std::size_t>(v) * w + u] == static_cast<std::uint8_t>((u + 3 * v) % 251) &&
               in.right[static_cast<std::size_t>(v) * w + u] == 9;
      }
    }
    CHECK(same);
    CHECK(in.geometry.focal_px == 400.0);
    CHECK(in.geometry.baseline_m == 0.1);
    CHECK(in.geometry.cx_px == Approx((w - 1) / 2.0));
    CHECK(in.seq == 7);
    CHECK(in.stamp_ns == 123);
  }
}

TEST_CASE("malformed frames are refused with a reason", "[frame_input]") {
  pd::FrameInput in;
  const double nan = std::numeric_limits<double>::quiet_NaN();
  auto check_refused = [&](msg::StereoFrame& f, const char* what) {
    const std::string reason = pd::unpack_stereo_frame(f, in);
    INFO("case: " << what << ", reason: " << reason);
    CHECK_FALSE(reason.empty());
  };
  auto f = frame(320, 240, 320);
  REQUIRE(pd::unpack_stereo_frame(*f, in).empty());

  f = frame(0, 0, 0);
  check_refused(*f, "0x0");
  f = frame(320, 240, 320);
  f->right_width(321);
  check_refused(*f, "mismatched left/right");
  f = frame(320, 240, 320);
  f->left_step(319);
  check_refused(*f, "step < width");
  f = frame(640, 480, 640);
  f->left_step(641);
  check_refused(*f, "step x height beyond the buffer");
  f = frame(640, 480, 640);
  f->left_height(4000);
  f->right_height(4000);
  check_refused(*f, "height beyond the buffer");
  f = frame(320, 240, 320);
  f->left_calibration().valid(0);
  check_refused(*f, "calibration not valid");
  f = frame(320, 240, 320);
  f->right_calibration().width(640);
  check_refused(*f, "calibration for another size");
  f = frame(320, 240, 320);
  f->left_calibration().K()[0] = nan;
  check_refused(*f, "NaN focal length");
  f = frame(320, 240, 320);
  f->left_calibration().K()[0] = -400;
  check_refused(*f, "negative focal length");
  f = frame(320, 240, 320);
  f->left_calibration().K()[4] = 300;
  check_refused(*f, "fx != fy");
  f = frame(320, 240, 320);
  f->left_calibration().K()[2] = 1000;
  check_refused(*f, "principal point outside");
  f = frame(320, 240, 320);
  f->left_calibration().D()[0] = 0.1;
  check_refused(*f, "distortion: not rectified");
  f = frame(320, 240, 320);
  f->left_calibration().baseline_m(0.0);
  check_refused(*f, "zero baseline");
  f = frame(320, 240, 320);
  f->left_calibration().baseline_m(std::numeric_limits<double>::infinity());
  check_refused(*f, "infinite baseline");
  f = frame(320, 240, 320);
  f->right_calibration().P()[3] = -400 * 0.5;
  check_refused(*f, "P[3] disagrees with the baseline");
  f = frame(320, 240, 320);
  f->right_calibration().K()[2] = 100;
  check_refused(*f, "left and right principal points differ");
}
