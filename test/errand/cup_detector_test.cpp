// The cup detector (lineup::cup_detection) on synthetic images: the simulator's cup-holder camera
// (hal/sim/render) and plain OpenCV scenes, with brightness changes, flicker, noise, transients
// and slow lighting drift.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <random>
#include <vector>

#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>

#include "lineup/cup_detection/change_detector.hpp"
#include "lineup/sim/render/cup_holder.hpp"

namespace cd = lineup::cup_detection;
namespace lr = lineup::sim::render;

namespace {

cv::Mat holder(bool cup, std::uint64_t seed, double noise_sigma = 2.0) {
  lr::CupHolderCameraConfig c;
  c.noise_sigma = noise_sigma;
  const lr::Image8 img = lr::render_cup_holder(cup, seed, c);
  return cv::Mat(img.height, img.width, CV_8UC1, const_cast<std::uint8_t*>(img.data.data()))
      .clone();
}

// gain * image + offset, saturated to 0..255.
cv::Mat lit(const cv::Mat& m, double gain, double offset = 0.0) {
  cv::Mat out;
  m.convertTo(out, CV_8U, gain, offset);
  return out;
}

cd::Result feed(cd::ChangeDetector& d, const cv::Mat& m) {
  return d.process({m.cols, m.rows, static_cast<int>(m.step), m.data});
}

// Feeds empty frames until the reference is valid.
void take_reference(cd::ChangeDetector& d, std::uint64_t& seed) {
  for (int i = 0; i < 20 && !d.reference_valid(); ++i) feed(d, holder(false, seed++));
  REQUIRE(d.reference_valid());
}

}  // namespace

TEST_CASE("a cup put into the holder is reported after the debounce frames, and its removal too") {
  cd::ChangeDetector d(cd::DetectorConfig{});
  std::uint64_t seed = 1;
  // While the reference is taken nothing is reported.
  const cd::Result first = feed(d, holder(false, seed++));
  CHECK_FALSE(first.reference_valid);
  take_reference(d, seed);
  for (int i = 0; i < 10; ++i) {
    const cd::Result r = feed(d, holder(false, seed++));
    CHECK_FALSE(r.cup_present);
    CHECK(r.change_score < 0.1);
  }
  // The cup: two frames are not enough (debounce 3), the third sets cup_present.
  cd::Result r = feed(d, holder(true, seed++));
  CHECK(r.change_score > 0.9);
  CHECK_FALSE(r.cup_present);
  CHECK(r.confidence > 0.9);
  CHECK_FALSE(feed(d, holder(true, seed++)).cup_present);
  r = feed(d, holder(true, seed++));
  CHECK(r.cup_present);
  CHECK(r.changed);
  for (int i = 0; i < 30; ++i) CHECK(feed(d, holder(true, seed++)).cup_present);
  // Taken out again.
  CHECK(feed(d, holder(false, seed++)).cup_present);
  CHECK(feed(d, holder(false, seed++)).cup_present);
  r = feed(d, holder(false, seed++));
  CHECK_FALSE(r.cup_present);
  CHECK(r.changed);
  CHECK(r.change_score < 0.1);
}

TEST_CASE("global brightness changes and flicker do not trigger; a cup under other lighting does") {
  cd::ChangeDetector d(cd::DetectorConfig{});
  std::uint64_t seed = 100;
  take_reference(d, seed);
  double max_score = 0.0;
  // Step changes of the lighting, darker and brighter (offsets as from auto exposure).
  for (const auto& [gain, offset] :
       std::vector<std::pair<double, double>>{{0.6, 0}, {1.35, 5}, {0.8, -10}, {1.2, 20}}) {
    for (int i = 0; i < 8; ++i) {
      const cd::Result r = feed(d, lit(holder(false, seed++), gain, offset));
      CHECK_FALSE(r.cup_present);
      max_score = std::max(max_score, r.change_score);
    }
  }
  // Flicker: every frame another brightness (mains lighting against the exposure).
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> flicker(0.7, 1.3);
  for (int i = 0; i < 60; ++i) {
    const cd::Result r = feed(d, lit(holder(false, seed++), flicker(rng)));
    CHECK_FALSE(r.cup_present);
    max_score = std::max(max_score, r.change_score);
  }
  INFO("largest change score without a cup: " << max_score);
  CHECK(max_score < 0.25);
  // The cup, in dim flickering light.
  bool present = false;
  for (int i = 0; i < 3; ++i)
    present = feed(d, lit(holder(true, seed++), 0.65 * flicker(rng))).cup_present;
  CHECK(present);
}

TEST_CASE("image noise does not trigger, also three times the camera's") {
  for (double sigma : {2.0, 6.0}) {
    INFO("noise sigma " << sigma);
    cd::ChangeDetector d(cd::DetectorConfig{});
    std::uint64_t seed = 500;
    for (int i = 0; i < 5; ++i) feed(d, holder(false, seed++, sigma));
    REQUIRE(d.reference_valid());
    double max_score = 0.0;
    for (int i = 0; i < 150; ++i) {
      const cd::Result r = feed(d, holder(false, seed++, sigma));
      CHECK_FALSE(r.cup_present);
      max_score = std::max(max_score, r.change_score);
    }
    CHECK(max_score < 0.25);
    // ... and the cup is still seen through it.
    for (int i = 0; i < 3; ++i) feed(d, holder(true, seed++, sigma));
    CHECK(d.cup_present());
  }
}

TEST_CASE("plain scenes: a small speck or a one-frame transient is not a cup; a new object is") {
  // A textured deck (blurred noise), 200 x 150.
  cv::Mat deck(150, 200, CV_8UC1);
  cv::randu(deck, 60, 200);
  cv::GaussianBlur(deck, deck, cv::Size(0, 0), 2.0);
  auto noisy = [&](const cv::Mat& m, int seed) {
    cv::Mat n(m.size(), CV_16S);
    cv::theRNG().state = static_cast<std::uint64_t>(seed);
    cv::randn(n, 0, 2.0);
    cv::Mat out;
    cv::Mat m16;
    m.convertTo(m16, CV_16S);
    cv::add(m16, n, m16);
    m16.convertTo(out, CV_8U);
    return out;
  };
  cv::Mat speck = deck.clone();
  cv::circle(speck, {40, 40}, 2, cv::Scalar(255), cv::FILLED);  // a crumb: 13 pixels
  cv::Mat object = deck.clone();
  cv::circle(object, {100, 75}, 22, cv::Scalar(230), cv::FILLED);
  cv::circle(object, {100, 75}, 15, cv::Scalar(180), 2);

  cd::ChangeDetector d(cd::DetectorConfig{});
  int seed = 1;
  for (int i = 0; i < 3; ++i) feed(d, noisy(deck, seed++));
  REQUIRE(d.reference_valid());
  for (int i = 0; i < 10; ++i) CHECK(feed(d, noisy(speck, seed++)).change_score < 0.5);
  CHECK_FALSE(d.cup_present());
  // A hand passing through one frame: the score jumps, the state does not.
  CHECK(feed(d, noisy(object, seed++)).change_score > 0.9);
  for (int i = 0; i < 5; ++i) feed(d, noisy(deck, seed++));
  CHECK_FALSE(d.cup_present());
  for (int i = 0; i < 3; ++i) feed(d, noisy(object, seed++));
  CHECK(d.cup_present());
}

TEST_CASE(
    "slow lighting drift is followed by re-referencing while the holder is empty and stable") {
  // A shadow over the right third of the view, deepening slowly over 300 frames (not a global
  // change: the brightness normalisation cannot take it out).
  auto drifted = [](const cv::Mat& m, double amount) {
    cv::Mat out = m.clone();
    const cv::Rect right(2 * m.cols / 3, 0, m.cols - 2 * m.cols / 3, m.rows);
    out(right).convertTo(out(right), CV_8U, 1.0 - amount);
    return out;
  };
  auto run = [&](int rereference_frames) {
    cd::DetectorConfig c;
    c.rereference_frames = rereference_frames;
    cd::ChangeDetector d(c);
    std::uint64_t seed = 900;
    take_reference(d, seed);
    int references = 0;
    bool false_alarm = false;
    for (int i = 0; i < 300; ++i) {
      const cd::Result r = feed(d, drifted(holder(false, seed++), 0.4 * i / 300.0));
      references += r.reference_taken ? 1 : 0;
      false_alarm |= r.cup_present;
    }
    // The cup still shows against the drifted reference.
    for (int i = 0; i < 3; ++i) feed(d, drifted(holder(true, seed++), 0.4));
    return std::make_tuple(false_alarm, references, d.cup_present());
  };
  const auto [alarm_fixed, refs_fixed, cup_fixed] = run(0);
  const auto [alarm, refs, cup] = run(20);
  CHECK(alarm_fixed);  // without re-referencing the drift would be taken for a cup
  CHECK(refs_fixed == 0);
  CHECK_FALSE(alarm);
  CHECK(refs >= 5);
  CHECK(cup);
}

TEST_CASE(
    "a requested reference restarts the detector; bad images and config are refused by name") {
  cd::ChangeDetector d(cd::DetectorConfig{});
  std::uint64_t seed = 40;
  take_reference(d, seed);
  for (int i = 0; i < 3; ++i) feed(d, holder(true, seed++));
  REQUIRE(d.cup_present());
  d.take_reference();  // the holder is empty now (as the errand says before ordering)
  CHECK_FALSE(d.cup_present());
  CHECK_FALSE(d.reference_valid());
  for (int i = 0; i < 3; ++i) feed(d, holder(false, seed++));
  CHECK(d.reference_valid());
  CHECK(feed(d, holder(false, seed++)).change_score < 0.1);
  // Another image size starts a new reference.
  cv::Mat small = holder(false, seed++)(cv::Rect(0, 0, 80, 60)).clone();
  CHECK_FALSE(feed(d, small).reference_valid);

  CHECK_THROWS_WITH(d.process({0, 0, 0, nullptr}), Catch::Contains("empty image"));
  std::vector<std::uint8_t> buf(100);
  CHECK_THROWS_WITH(d.process({10, 10, 5, buf.data()}), Catch::Contains("step"));
  cd::DetectorConfig c;
  c.release_threshold = 0.6;
  CHECK_THROWS_WITH(cd::ChangeDetector(c), Catch::Contains("release_threshold"));
  c = {};
  c.roi_x = 0.5;
  c.roi_width = 0.8;
  CHECK_THROWS_WITH(cd::ChangeDetector(c), Catch::Contains("roi_width"));
}
