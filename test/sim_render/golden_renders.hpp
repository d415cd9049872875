#pragma once
// Fixed renders that must never change by a single grey level, depth bit or label: the cases of
// the golden-image test (render_golden_test.cpp). Cameras placed anew for every render (nothing
// cached between them), people of all clothing patterns with and without hats, boxes, walls, a
// pillar, a doorway, a head tilted up and down and panned, people close to and behind the
// cameras, an open map whose rays leave the grid, a scene without a map, supersampling and a
// smaller image.

#include <cstdint>
#include <cstring>
#include <string>
#include <vector>

#include "lineup/sim/render/stereo_renderer.hpp"
#include "scenes.hpp"

namespace lineup::sim::render::test {

// FNV-1a over the bytes of a buffer, continuing from h.
inline std::uint64_t fnv1a(const void* data, std::size_t n,
                           std::uint64_t h = 0xcbf29ce484222325ull) {
  const auto* p = static_cast<const unsigned char*>(data);
  for (std::size_t i = 0; i < n; ++i) {
    h ^= p[i];
    h *= 0x100000001b3ull;
  }
  return h;
}

struct FrameHashes {
  std::uint64_t left = 0;
  std::uint64_t right = 0;
  std::uint64_t geometry = 0;  // depth and labels of the left camera
};

inline FrameHashes hash_frame(const StereoFrame& f) {
  FrameHashes h;
  h.left = fnv1a(f.left.data.data(), f.left.data.size());
  h.right = fnv1a(f.right.data.data(), f.right.data.size());
  h.geometry = fnv1a(f.depth.data.data(), f.depth.data.size() * sizeof(float));
  h.geometry = fnv1a(f.labels.data.data(), f.labels.data.size() * sizeof(Label), h.geometry);
  return h;
}

struct GoldenCase {
  std::string name;
  int scene = 0;  // index into golden_scenes()
  std::vector<Person> people;
  Pose2 robot;
  HeadState head;
  std::uint64_t seed = 0;
  StereoCameraConfig config;
};

// 0: a 10 m x 8 m room with a pillar, a one-cell-thin wall, a doorway and two boxes (one turned).
// 1: the same map with open sides (outside the grid is free), no ceiling.
// 2: no map at all: floor, ceiling and one box.
inline std::vector<StaticScene> golden_scenes() {
  OccupancyMap room = room_map(10.0, 8.0, -2.0, -4.0, 3);
  fill(room, 4.0, 1.0, 4.4, 1.4);     // pillar
  fill(room, 2.0, -3.0, 2.05, -1.5);  // thin wall
  fill(room, 6.0, -4.0, 6.1, -0.5);   // partition with a doorway
  fill(room, 6.0, 0.6, 6.1, 4.0);
  fill(room, -2.0, -0.5, -1.85, 0.5, 0);  // an opening in the back wall
  const std::vector<Box> boxes{Box{{5.3, 0.0, 1.5707963267948966}, 2.0, 0.7, 1.0, 3},
                               Box{{3.0, -1.6, 0.4}, 0.8, 0.5, 0.75, 9}};
  OccupancyMap open = room_map(10.0, 8.0, -2.0, -4.0, 0);
  fill(open, 4.0, 1.0, 4.4, 1.4);
  fill(open, 6.0, -4.0, 6.1, -0.5);
  SceneStyle open_style;
  open_style.ceiling = false;
  open_style.outside_is_wall = false;
  open_style.texture_seed = 21;
  open_style.floor_tile_m = 0.6;
  std::vector<StaticScene> scenes;
  scenes.emplace_back(room, boxes);
  scenes.emplace_back(open, boxes, open_style);
  scenes.emplace_back(std::vector<Box>{Box{{3.0, 0.5, 0.2}, 1.0, 0.6, 1.1, 4}}, SceneStyle{});
  return scenes;
}

// Six people: ids and seeds give all three shirt patterns; two hats (one with a brim), one tall,
// one short, one turned away.
inline std::vector<Person> golden_people() {
  std::vector<Person> people;
  const double xs[6] = {1.8, 2.6, 3.3, 4.6, 2.2, 5.6};
  const double ys[6] = {0.2, -0.4, 0.6, -0.2, 1.4, 1.9};
  const double th[6] = {3.0, 2.2, -2.8, 1.0, -1.3, 0.3};
  for (int i = 0; i < 6; ++i) {
    Person p = person(static_cast<std::uint32_t>(i + 1), xs[i], ys[i], th[i],
                      static_cast<std::uint32_t>(40 + 7 * i));
    p.body.height_m = 1.55 + 0.07 * i;
    p.body.shoulder_width_m = 0.40 + 0.02 * (i % 3);
    p.body.head_forward_m = 0.01 * (i % 4);
    if (i == 1) {
      p.body.hat = true;
      p.body.hat_height_m = 0.12;
      p.body.hat_radius_m = 0.16;  // brim
    }
    if (i == 3) {
      p.body.hat = true;
      p.body.hat_height_m = 0.08;
      p.body.hat_radius_m = 0.0;  // no brim
    }
    people.push_back(p);
  }
  return people;
}

inline std::vector<GoldenCase> golden_cases() {
  std::vector<GoldenCase> cases;
  const std::vector<Person> six = golden_people();
  const std::vector<Person> three(six.begin(), six.begin() + 3);
  StereoCameraConfig plain;
  plain.background_cache = false;
  StereoCameraConfig clean = plain;
  clean.noise_sigma = 0.0;
  cases.push_back({"room_empty_level", 0, {}, {0.0, 0.0, 0.05}, {0.0, 0.0}, 1, plain});
  cases.push_back({"room_six_tilt_down", 0, six, {0.2, 0.1, 0.02}, {0.05, 0.08}, 2, plain});
  cases.push_back({"room_three_tilt_up", 0, three, {0.6, -0.3, 0.1}, {-0.1, -0.14}, 3, clean});
  cases.push_back({"room_six_panned", 0, six, {0.0, -1.0, 0.3}, {0.45, 0.1}, 4, plain});
  // Looking steeply down with a person almost at the cameras (bounds straddle the image plane)
  // and one behind them.
  std::vector<Person> near{person(7, 1.15, 0.05, 3.1, 70), person(8, -0.8, 0.0, 0.0, 71)};
  near.insert(near.end(), three.begin(), three.end());
  cases.push_back({"room_near_steep", 0, near, {0.8, 0.0, 0.0}, {0.0, 0.6}, 5, plain});
  // Turned towards the opening in the back wall and the thin wall, past the pillar.
  cases.push_back({"room_back_opening", 0, six, {3.0, 0.3, 3.0}, {0.2, -0.05}, 6, plain});
  cases.push_back({"open_six", 1, six, {0.0, 0.5, -0.2}, {-0.3, 0.02}, 7, plain});
  // Outside the grid, looking in and up (no ceiling: background above the walls).
  cases.push_back({"open_outside", 1, three, {-3.0, 0.0, 0.0}, {0.0, -0.3}, 8, plain});
  cases.push_back({"no_map", 2, three, {0.0, 0.0, 0.1}, {0.0, 0.1}, 9, plain});
  StereoCameraConfig ss = plain;
  ss.supersample = 2;
  ss = ss.scaled(0.5);
  cases.push_back({"room_six_ss2_half", 0, six, {0.2, 0.1, 0.02}, {0.05, 0.08}, 10, ss});
  return cases;
}

}  // namespace lineup::sim::render::test
