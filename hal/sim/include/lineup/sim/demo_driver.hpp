#pragma once
// A demo driver that buys coffee by reading the world's GROUND TRUTH (who is in line, where the
// end is). It exists to exercise the simulator headless (lineup_sim_run, tests) and to draw
// traces; it is not the robot's behaviour, which must work from sensors alone.
//
// Phases: go beside the end of the line (or to the point of service), step into the slot behind
// the last member, keep the middle personal-space spacing to the one ahead while the line moves
// up, order at the head ("One coffee, please."), wait for the cup, drive back to the start.

#include <string>

#include "lineup/sim/world.hpp"

namespace lineup::sim {

class DemoDriver {
 public:
  enum class Phase { kApproach, kEnter, kInLine, kOrder, kWaitCup, kReturn, kDone };

  explicit DemoDriver(const World& world);
  // Call once per control tick: reads the world, commands the robot's velocity, may speak.
  void tick(World& world);
  Phase phase() const { return phase_; }
  static const char* name(Phase p);

 private:
  struct Goal {
    Vec2 p;
    double heading_rad = 0.0;
    bool use_heading = false;
  };
  // Velocity toward a goal; true when there (within 5 cm and, if asked, 3 degrees).
  bool drive_to(World& world, const Goal& g, double tolerance_m = 0.05);
  Slot end_slot(const World& world) const;

  Phase phase_ = Phase::kApproach;
  Pose2 home_;
  bool moving_up_ = false;
  double side_ = -1.0;  // which side of the line the robot approaches from (+1 left, -1 right)
};

}  // namespace lineup::sim
