#pragma once
// The detection accuracy bench's empty rooms, shared with the detector's tests: rooms of walls
// and furniture with nobody in them, drawn from a seeded generator (the bench draws frame i as
// the i-th room from Rng(424242)).

#include <cmath>
#include <cstdint>
#include <vector>

#include "bench_people.hpp"
#include "lineup/sim/render/stereo_renderer.hpp"
#include "lineup/sim/types.hpp"
#include "scenes.hpp"

namespace lineup::bench::detection {

// Rooms of walls and furniture, nobody in them: the robot at a random place, boxes of counter,
// table, shelf, cabinet, pillar and coat-stand sizes in front of it (within 1-4.5 m).
inline lr::StaticScene furnished_room(Rng& rng, sim::Pose2& robot) {
  const double w = rng.uniform(5.0, 8.0), h = rng.uniform(4.0, 7.0);
  auto map = lr::test::room_map(w, h, 0.0, 0.0);
  struct Kind {
    double l, d, h;
  };
  const Kind kinds[] = {{1.8, 0.6, 1.05}, {1.2, 0.8, 0.75}, {0.9, 0.35, 1.8},
                        {0.8, 0.5, 1.2},  {0.4, 0.4, 2.5},  {0.3, 0.3, 1.75}};
  robot = {rng.uniform(0.6, 1.5), rng.uniform(1.0, h - 1.0), rng.uniform(-0.4, 0.4)};
  std::vector<lr::Box> boxes;
  const int n = 2 + static_cast<int>(rng.next() % 4);
  for (int i = 0; i < n; ++i) {
    const Kind& k = kinds[rng.next() % 6];
    const double r = rng.uniform(1.0, 4.5), a = robot.theta_rad + rng.uniform(-0.5, 0.5);
    lr::Box b;
    b.pose = {robot.x_m + r * std::cos(a), robot.y_m + r * std::sin(a), rng.uniform(0.0, kPi)};
    b.length_m = k.l;
    b.depth_m = k.d;
    b.height_m = k.h;
    b.texture_seed = static_cast<std::uint32_t>(rng.next() % 1000);
    boxes.push_back(b);
  }
  return lr::StaticScene(map, boxes);
}

}  // namespace lineup::bench::detection
