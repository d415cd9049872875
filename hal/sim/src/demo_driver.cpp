#include "lineup/sim/demo_driver.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace lineup::sim {

namespace {
constexpr double kPi = std::numbers::pi;
constexpr double kBeside_m = 1.2;  // how far to the side of the line the robot approaches
}  // namespace

DemoDriver::DemoDriver(const World& world) : home_(world.robot().pose()) {
  // Approach from the side of the line the robot starts on.
  const LinePath& path = world.line_path();
  const double s = path.project(position(home_));
  const Vec2 d = unit(path.direction_at(s));
  side_ = cross(d, position(home_) - path.at(s)) >= 0.0 ? 1.0 : -1.0;
}

const char* DemoDriver::name(Phase p) {
  switch (p) {
    case Phase::kApproach: return "approach";
    case Phase::kEnter: return "enter";
    case Phase::kInLine: return "in_line";
    case Phase::kOrder: return "order";
    case Phase::kWaitCup: return "wait_cup";
    case Phase::kReturn: return "return";
    case Phase::kDone: return "done";
  }
  return "?";
}

Slot DemoDriver::end_slot(const World& world) const {
  const Pose2 pos = world.places().pose("point_of_service");
  const auto& line = world.line();
  // The last member that is not the robot itself.
  for (auto it = line.rbegin(); it != line.rend(); ++it) {
    if (it->is_robot) continue;
    const Person* p = world.person(it->id);
    const double s = world.line_path().project(position(p->pose));
    return place_behind(world.line_path(), world.scenario().personal_space, p->pose, s, 0.5, 0.0);
  }
  Slot head;
  head.pose = pos;
  return head;
}

bool DemoDriver::drive_to(World& world, const Goal& g, double tolerance_m) {
  const Pose2 r = world.robot().pose();
  const Vec2 e = g.p - position(r);
  const double dist = norm(e);
  const double vmax = world.robot().params().limits.max_speed_mps;
  if (dist > tolerance_m) {
    double bearing = wrap_angle(heading_to(position(r), g.p) - r.theta_rad);
    // Close to the goal, back up rather than turn around.
    double dir = 1.0;
    if (dist < 0.5 && std::abs(bearing) > 0.5 * kPi) {
      bearing = wrap_angle(bearing + kPi);
      dir = -1.0;
    }
    if (std::abs(bearing) > 0.35) {
      world.command_velocity(0.0, std::clamp(2.0 * bearing, -0.8, 0.8));
    } else {
      world.command_velocity(dir * std::min(vmax, 0.6 * dist + 0.02), std::clamp(2.0 * bearing, -0.8, 0.8));
    }
    return false;
  }
  if (g.use_heading) {
    const double he = wrap_angle(g.heading_rad - r.theta_rad);
    if (std::abs(he) > 0.05) {
      world.command_velocity(0.0, std::clamp(2.0 * he, -0.8, 0.8));
      return false;
    }
  }
  world.command_velocity(0.0, 0.0);
  return true;
}

void DemoDriver::tick(World& world) {
  if (world.bump_bits() != 0) {
    // Back off a little from whatever was hit.
    world.command_velocity(-0.05, 0.0);
    return;
  }
  switch (phase_) {
    case Phase::kApproach: {
      if (world.robot_line_index() >= 0) {
        phase_ = Phase::kInLine;
        break;
      }
      const Slot slot = end_slot(world);
      const double dir = world.line_path().direction_at(slot.s_m);
      const Vec2 beside = position(slot.pose) + (side_ * kBeside_m) * unit(dir + 0.5 * kPi);
      if (drive_to(world, {beside, 0.0, false}, 0.15)) phase_ = Phase::kEnter;
      break;
    }
    case Phase::kEnter: {
      if (world.robot_line_index() >= 0) {
        phase_ = Phase::kInLine;
        break;
      }
      const Slot slot = end_slot(world);
      const double dir = world.line_path().direction_at(slot.s_m);
      const Vec2 beside = position(slot.pose) + (side_ * kBeside_m) * unit(dir + 0.5 * kPi);
      // The end moved away (someone joined): go beside the new end first.
      if (norm(position(world.robot().pose()) - beside) > 1.0 && norm(position(world.robot().pose()) - position(slot.pose)) > 1.0) {
        phase_ = Phase::kApproach;
        break;
      }
      drive_to(world, {position(slot.pose), slot.pose.theta_rad, true});
      break;
    }
    case Phase::kInLine: {
      const int k = world.robot_line_index();
      if (k < 0) {
        phase_ = Phase::kApproach;
        break;
      }
      const Pose2 pos = world.places().pose("point_of_service");
      if (k == 0) {
        if (drive_to(world, {position(pos), pos.theta_rad, true})) phase_ = Phase::kOrder;
        break;
      }
      const Person* ahead = world.person(world.line()[static_cast<std::size_t>(k - 1)].id);
      const double s = world.line_path().project(position(ahead->pose));
      const Slot slot = place_behind(world.line_path(), world.scenario().personal_space, ahead->pose, s, 0.5, 0.0);
      const double gap = norm(position(slot.pose) - position(world.robot().pose()));
      if (!moving_up_ && gap > 0.15) moving_up_ = true;
      if (moving_up_ && drive_to(world, {position(slot.pose), heading_to(position(world.robot().pose()), position(ahead->pose)), false})) {
        moving_up_ = false;
      }
      if (!moving_up_) world.command_velocity(0.0, 0.0);
      break;
    }
    case Phase::kOrder:
      world.hear("One coffee, please.");
      phase_ = Phase::kWaitCup;
      break;
    case Phase::kWaitCup:
      world.command_velocity(0.0, 0.0);
      if (world.cup_in_holder()) {
        world.hear("Thank you! Please put it on my tab.");
        phase_ = Phase::kReturn;
      }
      break;
    case Phase::kReturn: {
      // Leave the counter sideways first, then head home.
      const Pose2 pos = world.places().pose("point_of_service");
      const LinePath& path = world.line_path();
      const Vec2 away = position(pos) + (side_ * 1.5) * unit(path.direction_at(0.0) + 0.5 * kPi);
      if (world.robot_line_index() >= 0) {
        drive_to(world, {away, 0.0, false});
      } else if (drive_to(world, {position(home_), home_.theta_rad, true}, 0.1)) {
        phase_ = Phase::kDone;
      }
      break;
    }
    case Phase::kDone:
      world.command_velocity(0.0, 0.0);
      break;
  }
}

}  // namespace lineup::sim
