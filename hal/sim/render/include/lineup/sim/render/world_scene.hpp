#pragma once
// The static scene of a simulated world: the map's walls plus the counter from its places.
// Header-only glue for code that links both lineup_sim and lineup_sim_render (the simulator
// component and its benchmark), so that both render exactly the same scene.
#include <utility>
#include <vector>

#include "lineup/sim/render/scene.hpp"
#include "lineup/sim/world.hpp"

namespace lineup::sim::render {

inline std::vector<Box> counter_boxes(const Places& places) {
  std::vector<Box> boxes;
  if (places.counter.size_x_m > 0.0 && places.counter.size_y_m > 0.0) {
    Box counter;
    counter.pose = places.counter.centre;
    counter.length_m = places.counter.size_x_m;
    counter.depth_m = places.counter.size_y_m;
    counter.height_m = places.counter_height_m;
    counter.texture_seed = 11;
    boxes.push_back(counter);
  }
  return boxes;
}

inline StaticScene scene_of(const World& world) {
  return StaticScene(world.map(), counter_boxes(world.places()));
}

}  // namespace lineup::sim::render
