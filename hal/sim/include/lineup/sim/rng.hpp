#pragma once
// Seeded random numbers for the simulator. The distributions are written out here (not taken from
// <random>'s distribution classes, whose algorithms differ between standard libraries) so that a
// scenario and seed give the same draws wherever the engine std::mt19937_64 is the same.

#include <cmath>
#include <cstdint>
#include <numbers>
#include <random>

namespace lineup::sim {

class Rng {
 public:
  explicit Rng(std::uint64_t seed) : engine_(seed) {}

  // An independent stream for one part of the world (people, odometry, sonar, ...), so that
  // drawing more sonar samples does not change what the people do.
  static Rng stream(std::uint64_t seed, std::uint64_t stream_id) {
    return Rng(splitmix64(seed ^ splitmix64(stream_id + 0x9E3779B97F4A7C15ULL)));
  }

  std::uint64_t next() { return engine_(); }

  // Uniform in [0, 1) with 53 random bits.
  double uniform01() { return static_cast<double>(engine_() >> 11) * 0x1.0p-53; }
  double uniform(double lo, double hi) { return lo + (hi - lo) * uniform01(); }
  bool bernoulli(double p) { return uniform01() < p; }

  // Gaussian by Box-Muller; two uniforms per draw, no cached second value (simpler to reason
  // about which draw came from where). sigma == 0 consumes no draws and returns the mean.
  double normal(double mean, double sigma) {
    if (sigma == 0.0) return mean;
    const double u1 = 1.0 - uniform01();  // (0, 1]
    const double u2 = uniform01();
    return mean + sigma * std::sqrt(-2.0 * std::log(u1)) * std::cos(2.0 * std::numbers::pi * u2);
  }

 private:
  static std::uint64_t splitmix64(std::uint64_t x) {
    x += 0x9E3779B97F4A7C15ULL;
    x = (x ^ (x >> 30)) * 0xBF58476D1CE4E5B9ULL;
    x = (x ^ (x >> 27)) * 0x94D049BB133111EBULL;
    return x ^ (x >> 31);
  }

  std::mt19937_64 engine_;
};

}  // namespace lineup::sim
