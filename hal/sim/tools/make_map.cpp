// lineup_make_map <dir>: writes the standard floor plan, xavier_floor.{yaml,pgm,places.yaml}.
#include <cstdio>
#include <exception>

#include "lineup/sim/map_generator.hpp"

int main(int argc, char** argv) {
  if (argc != 2) {
    std::fprintf(stderr, "usage: %s <output directory>\n", argv[0]);
    return 2;
  }
  try {
    lineup::sim::save_floor(lineup::sim::make_xavier_floor(), argv[1]);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "lineup_make_map: %s\n", e.what());
    return 1;
  }
  return 0;
}
