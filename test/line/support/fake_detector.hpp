#pragma once
// TEST-ONLY STAND-IN for the people detector (components/people_detector is not in this tree
// yet): turns ground-truth people into what the stereo detector would report, in the robot frame,
// WITH NOISE: only people in the camera's field of view and depth range, nearer people hide those
// right behind them, a miss probability, position noise growing with distance and orientation
// noise that is worst from behind (paper, Figures 13-15). The real detector replaces it at
// integration. Used by the behaviour's closed-loop test and by the `fake_people_detector` test
// plugin of the integration test; never by the robot.
#include <cstdint>
#include <random>
#include <vector>

#include <lineup/line_model/geometry.hpp>
#include <lineup/stand_in_line/behavior.hpp>

namespace lineup::line::testing {

struct FakeDetectorConfig {
  double fov_rad = 1.13;          // 65 deg, the simulated camera
  double min_range_m = 1.1;        // the stereo detector: 80 % found at 1.1 m, 34 % at 1.0 m
  double max_range_m = 4.0;
  double miss_probability = 0.05;
  double position_sigma_m = 0.03;       // + position_sigma_per_m * distance
  double position_sigma_per_m = 0.015;
  double orientation_sigma_side_rad = 0.12;
  double orientation_sigma_back_rad = 0.35;
  double occlusion_rad = 0.10;    // a person within this bearing of a nearer one is hidden (at least;
                                  // wider when the nearer one is within 2 m: 0.2 m of their body)
};

struct TruePerson {
  Pose2 pose;  // world
  std::uint32_t id = 0;
};

class FakeDetector {
 public:
  explicit FakeDetector(FakeDetectorConfig config = {}, std::uint64_t seed = 1) : cfg_(config), rng_(seed) {}
  // X_WR: the robot's true pose; pan_rad: the head's pan (the camera sits on the robot's centre).
  std::vector<SeenPerson> detect(const std::vector<TruePerson>& people, const Pose2& X_WR, double pan_rad);

 private:
  FakeDetectorConfig cfg_;
  std::mt19937_64 rng_;
};

}  // namespace lineup::line::testing
