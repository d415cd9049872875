#include "lineup/sim/world.hpp"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <limits>
#include <numbers>
#include <stdexcept>

#include "lineup/sim/body.hpp"

namespace lineup::sim {

namespace {

constexpr double kPi = std::numbers::pi;
constexpr double kArrive_m = 1e-3;  // walkers snap to their goal within this

std::string at_xy(Vec2 p) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "(%.2f, %.2f)", p.x_m, p.y_m);
  return buf;
}

Ellipse chest(const Person& p) {
  return Ellipse{position(p.pose), p.pose.theta_rad, 0.5 * p.body.chest_depth_m, 0.5 * p.body.shoulder_width_m};
}

bool ellipses_overlap(const Ellipse& a, const Ellipse& b) {
  if (contains(a, b.centre) || contains(b, a.centre)) return true;
  const Pose2 X_WA{a.centre.x_m, a.centre.y_m, a.theta_rad};
  constexpr int kN = 48;
  for (int i = 0; i < kN; ++i) {
    const double t = 2.0 * kPi * i / kN;
    if (contains(b, to_world(X_WA, {a.a_m * std::cos(t), a.b_m * std::sin(t)}))) return true;
  }
  return false;
}

std::int64_t to_ns(double s) { return static_cast<std::int64_t>(std::llround(s * 1e9)); }

}  // namespace

World::World(const Scenario& s)
    : scenario_(s),
      people_rng_(Rng::stream(s.seed, 1)),
      sonar_rng_(Rng::stream(s.seed, 2)),
      laser_rng_(Rng::stream(s.seed, 3)),
      robot_(s.robot.params, s.robot.start, Rng::stream(s.seed, 4)) {
  step_ns_ = std::max<std::int64_t>(1, to_ns(s.step_s));
  limit_ns_ = to_ns(s.time_limit_s);
  const auto& places = scenario_.places;
  const Pose2 pos = places.pose("point_of_service");
  const double dir = s.line.direction_rad.value_or(wrap_angle(pos.theta_rad + kPi));
  if (!s.line.polyline.empty()) {
    std::vector<Vec2> pts{position(pos)};
    pts.insert(pts.end(), s.line.polyline.begin(), s.line.polyline.end());
    path_ = LinePath::polyline(std::move(pts));
  } else {
    // The bend per person becomes a curvature over the nominal spacing of a forward-facing line.
    const double r_back = s.personal_space.radius_m(kPi);
    const double r_front = s.personal_space.radius_m(0.0);
    const double nominal_m = 0.5 * (std::max(r_back, r_front) + r_back + r_front);
    path_ = LinePath::arc(position(pos), dir, s.line.bend_rad_per_person / nominal_m);
  }
  robot_service_s_ = people_rng_.uniform(s.service.robot_time_s.first, s.service.robot_time_s.second);
  build_people();

  const Circle robot = robot_.footprint();
  std::vector<Vec2> contacts;
  if (circle_hits_map(scenario_.map, robot, &contacts)) {
    throw std::runtime_error(s.file + ": robot.start: inside a wall at " + at_xy(position(s.robot.start)));
  }
  for (const Person& p : people_) {
    if (overlaps(robot, body_footprint(p))) {
      throw std::runtime_error(s.file + ": robot.start: overlaps person " + std::to_string(p.id) + " at " +
                               at_xy(position(p.pose)));
    }
  }
  log("scenario " + s.name + " starts with " + std::to_string(line_.size()) + " in line");
}

World::Agent World::draw_line_agent(int index) {
  const LineSpec& l = scenario_.line;
  Agent a;
  const double u = people_rng_.uniform01();
  switch (l.spacing) {
    case SpacingPolicy::kClosest: a.spacing_fraction = 0.0; break;
    case SpacingPolicy::kMiddle: a.spacing_fraction = 0.5; break;
    case SpacingPolicy::kFarthest: a.spacing_fraction = 1.0; break;
    case SpacingPolicy::kUniform: a.spacing_fraction = u; break;
  }
  const double pick = people_rng_.uniform01();
  const bool left = people_rng_.bernoulli(0.5);
  Facing f = Facing::kForward;
  if (index >= 0 && static_cast<std::size_t>(index) < l.facings.size()) {
    f = l.facings[static_cast<std::size_t>(index)];
  } else if (pick < l.backwards_probability) {
    f = Facing::kBackwards;
  } else if (pick < l.backwards_probability + l.sideways_probability) {
    f = Facing::kSideways;
  }
  double base = 0.0;
  switch (f) {
    case Facing::kForward: base = 0.0; break;
    case Facing::kLeft: base = 0.5 * kPi; break;
    case Facing::kRight: base = -0.5 * kPi; break;
    case Facing::kSideways: base = left ? 0.5 * kPi : -0.5 * kPi; break;
    case Facing::kBackwards: base = kPi; break;
  }
  a.facing_offset_rad = wrap_angle(base + people_rng_.normal(0.0, l.orientation_sigma_rad));
  a.reaction_s = people_rng_.uniform(scenario_.walking.reaction_s.first, scenario_.walking.reaction_s.second);
  a.service_s = people_rng_.uniform(scenario_.service.time_s.first, scenario_.service.time_s.second);
  return a;
}

std::uint32_t World::add_person(const Pose2& pose, const BodyShape& body, Role role, const Agent& agent) {
  Person p;
  p.id = next_id_++;
  p.pose = pose;
  p.body = body;
  p.role = role;
  people_.push_back(p);
  agents_.push_back(agent);
  return p.id;
}

void World::check_clear(const Person& p, const std::string& entry) const {
  if (ellipse_hits_map(scenario_.map, body_footprint(p))) {
    throw std::runtime_error(scenario_.file + ": " + entry + ": inside a wall at " + at_xy(position(p.pose)));
  }
}

void World::build_people() {
  const Scenario& s = scenario_;
  const Pose2 pos = s.places.pose("point_of_service");

  // The attendant, behind the counter.
  {
    Agent a;
    a.activity = Activity::kStatic;
    const BodyShape body = draw_body(s.bodies, {}, people_rng_);
    add_person(s.places.pose("attendant"), body, Role::kAttendant, a);
    check_clear(people_.back(), "attendant (" + s.places_path.string() + ")");
  }

  // The line, from the point of service.
  for (int i = 0; i < s.line.count; ++i) {
    Agent a = draw_line_agent(i);
    if (i == 0 && s.service.first_time_s) {
      a.service_s = people_rng_.uniform(s.service.first_time_s->first, s.service.first_time_s->second);
    }
    const BodyOverride o = static_cast<std::size_t>(i) < s.line.bodies.size() ? s.line.bodies[static_cast<std::size_t>(i)]
                                                                             : BodyOverride{};
    const BodyShape body = draw_body(s.bodies, o, people_rng_);
    if (line_.empty()) {
      a.target = {pos.x_m, pos.y_m, wrap_angle(pos.theta_rad + a.facing_offset_rad)};
      a.target_s_m = 0.0;
    } else {
      const Agent& ahead = agents_.back();
      const Slot slot = place_behind(path_, s.personal_space, ahead.target, ahead.target_s_m, a.spacing_fraction,
                                     a.facing_offset_rad);
      a.target = slot.pose;
      a.target_s_m = slot.s_m;
    }
    a.activity = Activity::kStanding;
    const std::uint32_t id = add_person(a.target, body, Role::kInLine, a);
    check_clear(people_.back(), "line[" + std::to_string(i) + "]");
    line_.push_back({false, id});
  }
  refresh_line_indices();

  // Bystanders near the line.
  for (std::size_t j = 0; j < s.bystanders.size(); ++j) {
    const BystanderSpec& b = s.bystanders[j];
    Pose2 ref = pos;
    double ref_s = 0.0;
    if (!line_.empty()) {
      const Agent& ra = agents_[index_of((b.near == BystanderNear::kHead ? line_.front() : line_.back()).id)];
      ref = ra.target;
      ref_s = ra.target_s_m;
    }
    const double dir = path_.direction_at(ref_s);
    const bool left_draw = people_rng_.bernoulli(0.5);
    const double side = b.side == BystanderSide::kLeft ? 1.0 : b.side == BystanderSide::kRight ? -1.0 : (left_draw ? 1.0 : -1.0);
    const double off = people_rng_.uniform(b.offset_m.first, b.offset_m.second);
    const double along = people_rng_.uniform(b.along_m.first, b.along_m.second);
    const double random_heading = people_rng_.uniform(-kPi, kPi);
    const double noise = people_rng_.normal(0.0, s.line.orientation_sigma_rad);
    const Vec2 p = position(ref) + along * unit(dir) + (side * off) * unit(dir + 0.5 * kPi);
    double heading = 0.0;
    switch (b.facing) {
      case BystanderFacing::kLine: heading = heading_to(p, position(ref)); break;
      case BystanderFacing::kAway: heading = heading_to(p, position(ref)) + kPi; break;
      case BystanderFacing::kAlong: heading = dir + kPi; break;
      case BystanderFacing::kRandom: heading = random_heading; break;
    }
    Agent a;
    a.activity = Activity::kStatic;
    const BodyShape body = draw_body(s.bodies, b.body, people_rng_);
    add_person({p.x_m, p.y_m, wrap_angle(heading + noise)}, body, Role::kBystander, a);
    const std::string entry = "bystanders[" + std::to_string(j) + "]";
    check_clear(people_.back(), entry);
    for (std::size_t k = 0; k + 1 < people_.size(); ++k) {
      if (ellipses_overlap(chest(people_.back()), chest(people_[k]))) {
        throw std::runtime_error(s.file + ": " + entry + ": at " + at_xy(p) + " overlaps person " +
                                 std::to_string(people_[k].id));
      }
    }
  }

  // People placed by hand.
  for (std::size_t j = 0; j < s.people.size(); ++j) {
    Agent a;
    a.activity = Activity::kStatic;
    const BodyShape body = draw_body(s.bodies, s.people[j].body, people_rng_);
    add_person(s.people[j].pose, body, Role::kBystander, a);
    const std::string entry = "people[" + std::to_string(j) + "]";
    check_clear(people_.back(), entry);
    for (std::size_t k = 0; k + 1 < people_.size(); ++k) {
      if (ellipses_overlap(chest(people_.back()), chest(people_[k]))) {
        throw std::runtime_error(s.file + ": " + entry + ": at " + at_xy(position(s.people[j].pose)) +
                                 " overlaps person " + std::to_string(people_[k].id));
      }
    }
  }

  // Late joiners, in order of arrival.
  for (std::size_t j = 0; j < s.late_joiners.size(); ++j) {
    const LateJoinerSpec& l = s.late_joiners[j];
    const std::string entry = "late_joiners[" + std::to_string(j) + "].from";
    if (!s.places.has(l.from_place)) {
      throw std::runtime_error(s.file + ": " + entry + ": no place named '" + l.from_place + "' in " +
                               s.places_path.string());
    }
    if (ellipse_hits_map(s.map, Ellipse{position(s.places.pose(l.from_place)), 0.0, 0.3, 0.3})) {
      throw std::runtime_error(s.file + ": " + entry + ": place '" + l.from_place + "' is inside a wall at " +
                               at_xy(position(s.places.pose(l.from_place))));
    }
    for (int c = 0; c < l.count; ++c) {
      // Behind a robot-triggered first one, the others wait for its trigger (spawn_late_joiners).
      const bool waits = l.robot_within_m >= 0.0 && c > 0;
      pending_.push_back({waits ? std::numeric_limits<std::int64_t>::max() : to_ns(l.time_s + c * l.interval_s),
                          l.from_place, c == 0 ? l.robot_within_m : -1.0, l.interval_s, static_cast<int>(j)});
    }
  }
  std::stable_sort(pending_.begin(), pending_.end(),
                   [](const Pending& a, const Pending& b) { return a.time_ns < b.time_ns; });
  for (const std::string& name : s.service.leave_route) {
    if (!s.places.has(name)) {
      throw std::runtime_error(s.file + ": service.leave_route: no place named '" + name + "' in " +
                               s.places_path.string());
    }
  }
}

std::size_t World::index_of(std::uint32_t id) const {
  for (std::size_t i = 0; i < people_.size(); ++i) {
    if (people_[i].id == id) return i;
  }
  throw std::logic_error("no person with id " + std::to_string(id));
}

const Person* World::person(std::uint32_t id) const {
  for (const Person& p : people_) {
    if (p.id == id) return &p;
  }
  return nullptr;
}

Pose2 World::member_pose(const LineMember& m) const {
  return m.is_robot ? robot_.pose() : people_[index_of(m.id)].pose;
}

Spacing World::spacing_bounds(std::size_t k) const {
  if (k == 0 || k >= line_.size()) throw std::out_of_range("spacing_bounds: no member ahead of " + std::to_string(k));
  return line_spacing(scenario_.personal_space, member_pose(line_[k - 1]), member_pose(line_[k]));
}

void World::refresh_line_indices() {
  for (Person& p : people_) p.line_index = -1;
  robot_line_index_ = -1;
  for (std::size_t k = 0; k < line_.size(); ++k) {
    if (line_[k].is_robot) {
      robot_line_index_ = static_cast<int>(k);
    } else {
      people_[index_of(line_[k].id)].line_index = static_cast<int>(k);
    }
  }
}

void World::log(std::string text) { events_.push_back({time_ns_, std::move(text)}); }

void World::step() { substep(step_ns_); }

void World::step(std::chrono::nanoseconds dt) {
  const std::int64_t total = dt.count();
  if (total <= 0) return;
  const std::int64_t n = (total + step_ns_ - 1) / step_ns_;
  const std::int64_t base = total / n;
  const std::int64_t extra = total % n;
  for (std::int64_t i = 0; i < n; ++i) substep(base + (i < extra ? 1 : 0));
}

void World::substep(std::int64_t dt_ns) {
  time_ns_ += dt_ns;
  const double dt_s = static_cast<double>(dt_ns) * 1e-9;
  spawn_late_joiners();
  serve();
  layout_line();
  move_people(dt_s);
  move_robot(dt_s);
  update_robot_membership();
}

void World::command_velocity(double v_mps, double omega_rad_s) { robot_.command(v_mps, omega_rad_s); }

RobotState World::robot_state() const {
  return {robot_.pose(), robot_.v_mps(), robot_.omega_rad_s(), bump_bits_, robot_line_index_, cup_in_holder_};
}

RangeScan World::sense_sonar() {
  const Obstacles o = obstacles_at_height(people_, scenario_.robot.sonar.height_m);
  RangeScan scan = lineup::sim::sense_sonar(scenario_.robot.sonar, robot_.pose(), scenario_.map, o, sonar_rng_);
  scan.stamp_ns = time_ns_;
  return scan;
}

RangeScan World::sense_laser() {
  const Obstacles o = obstacles_at_height(people_, scenario_.robot.laser.height_m);
  RangeScan scan = lineup::sim::sense_laser(scenario_.robot.laser, robot_.pose(), scenario_.map, o, laser_rng_);
  scan.stamp_ns = time_ns_;
  return scan;
}

// --- the attendant and the robot's place in line ---

namespace {
bool mentions_coffee(std::string_view text) {
  std::string lower(text);
  for (char& c : lower) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return lower.find("coffee") != std::string::npos;
}
}  // namespace

void World::hear(std::string_view text) {
  log("robot says \"" + std::string(text) + "\"");
  if (!mentions_coffee(text)) return;
  const Pose2 pos = scenario_.places.pose("point_of_service");
  const bool at_counter = robot_line_index_ == 0 &&
                          norm(position(robot_.pose()) - position(pos)) <= scenario_.service.radius_m;
  if (!at_counter) {
    log("the attendant does not take the order: the robot is not at the head of the line");
    return;
  }
  if (service_ == Service::kIdle || service_ == Service::kWaitingForOrder) {
    service_ = Service::kPreparingCup;
    service_end_ns_ = time_ns_ + to_ns(robot_service_s_);
    log("the attendant takes the robot's order");
  }
}

void World::serve() {
  const Pose2 pos = scenario_.places.pose("point_of_service");
  switch (service_) {
    case Service::kIdle: {
      if (line_.empty()) break;
      const LineMember head = line_.front();
      if (head.is_robot) {
        if (norm(position(robot_.pose()) - position(pos)) <= scenario_.service.radius_m) {
          service_ = Service::kWaitingForOrder;
          log("the attendant waits for the robot's order");
        }
      } else {
        const std::size_t i = index_of(head.id);
        if (agents_[i].activity == Activity::kStanding && norm(position(people_[i].pose) - position(pos)) < 0.1) {
          service_ = Service::kServingPerson;
          serving_id_ = head.id;
          service_end_ns_ = time_ns_ + to_ns(agents_[i].service_s);
          log("the attendant serves person " + std::to_string(head.id));
        }
      }
      break;
    }
    case Service::kServingPerson: {
      if (time_ns_ < service_end_ns_) break;
      const std::size_t i = index_of(serving_id_);
      line_.erase(std::find(line_.begin(), line_.end(), LineMember{false, serving_id_}));
      agents_[i].activity = Activity::kLeaving;
      agents_[i].route_index = 0;
      agents_[i].speed_mps = 0.0;
      people_[i].role = Role::kWalking;
      refresh_line_indices();
      service_ = Service::kIdle;
      log("person " + std::to_string(serving_id_) + " is served and leaves");
      break;
    }
    case Service::kWaitingForOrder:
      if (robot_line_index_ != 0 || norm(position(robot_.pose()) - position(pos)) > scenario_.service.radius_m) {
        service_ = Service::kIdle;
      }
      break;
    case Service::kPreparingCup:
      if (time_ns_ >= service_end_ns_) {
        cup_in_holder_ = true;
        robot_served_ = true;
        service_ = Service::kDone;
        log("the attendant puts a cup in the robot's holder");
      }
      break;
    case Service::kDone:
      break;
  }
}

void World::update_robot_membership() {
  const Pose2 pos = scenario_.places.pose("point_of_service");
  const Vec2 r = position(robot_.pose());
  double lateral = 0.0;
  const double s_robot = path_.project(r, &lateral);
  if (robot_line_index_ >= 0) {
    const bool strayed = lateral > 2.0 * scenario_.line.lateral_tolerance_m;
    const bool done = robot_served_ && norm(r - position(pos)) > 1.0;
    if (strayed || done) {
      line_.erase(std::find(line_.begin(), line_.end(), LineMember{true, kRobotId}));
      refresh_line_indices();
      if (service_ != Service::kServingPerson) service_ = Service::kIdle;
      log(done ? "the robot leaves the counter with its cup" : "the robot leaves the line");
    }
    return;
  }
  if (robot_served_) return;
  bool join = false;
  if (line_.empty()) {
    join = norm(r - position(pos)) <= scenario_.service.radius_m;
  } else {
    const LineMember& last = line_.back();
    const std::size_t i = index_of(last.id);
    const double s_last = agents_[i].target_s_m;
    const Pose2 last_pose = people_[i].pose;
    const Spacing sp = line_spacing(scenario_.personal_space, last_pose, robot_.pose());
    join = s_robot > s_last && lateral <= scenario_.line.lateral_tolerance_m &&
           norm(r - position(last_pose)) <= sp.farthest_m + scenario_.line.join_tolerance_m;
  }
  if (join) {
    line_.push_back({true, kRobotId});
    refresh_line_indices();
    log("the robot joins the line at place " + std::to_string(robot_line_index_));
  }
}

// --- people ---

void World::spawn_late_joiners() {
  // Robot-triggered arrivals: the robot near the place where the next person would stand (the
  // end slot: behind the last in line, or the point of service when nobody is in line).
  auto robot_near_end = [&](double within_m) {
    const Slot end = end_slot(Agent{});
    return norm(position(robot_.pose()) - position(end.pose)) <= within_m;
  };
  for (std::size_t k = 0; k < pending_.size();) {
    Pending& q = pending_[k];
    if (q.time_ns > time_ns_) {
      ++k;
      continue;
    }
    if (q.robot_within_m >= 0.0) {
      if (!robot_near_end(q.robot_within_m)) {
        ++k;
        continue;
      }
      // Triggered: the rest of its group follows at its interval from now.
      std::int64_t t = time_ns_;
      for (Pending& r : pending_) {
        if (&r != &q && r.group == q.group) r.time_ns = (t += to_ns(r.interval_s));
      }
      log("the robot is within " + std::to_string(q.robot_within_m) + " m of the end of the line (where the next would stand)");
    }
    const Pending p = q;
    pending_.erase(pending_.begin() + static_cast<std::ptrdiff_t>(k));
    Agent a = draw_line_agent(-1);  // no per-person facing
    a.activity = Activity::kArriving;
    const BodyShape body = draw_body(scenario_.bodies, {}, people_rng_);
    const std::uint32_t id = add_person(scenario_.places.pose(p.from_place), body, Role::kWalking, a);
    log("person " + std::to_string(id) + " arrives at " + p.from_place + " to join the line");
  }
}

Slot World::end_slot(const Agent& a) const {
  if (line_.empty()) {
    const Pose2 pos = scenario_.places.pose("point_of_service");
    Slot s;
    s.pose = {pos.x_m, pos.y_m, wrap_angle(pos.theta_rad + a.facing_offset_rad)};
    return s;
  }
  const LineMember& last = line_.back();
  Pose2 ahead;
  double ahead_s = 0.0;
  if (last.is_robot) {
    ahead = robot_.pose();
    ahead_s = path_.project(position(ahead));
  } else {
    const Agent& la = agents_[index_of(last.id)];
    ahead = la.target;
    ahead_s = la.target_s_m;
  }
  return place_behind(path_, scenario_.personal_space, ahead, ahead_s, a.spacing_fraction, a.facing_offset_rad);
}

void World::layout_line() {
  const Pose2 pos = scenario_.places.pose("point_of_service");
  const double threshold = scenario_.walking.move_threshold_m;
  for (std::size_t k = 0; k < line_.size(); ++k) {
    if (line_[k].is_robot) continue;
    const std::size_t i = index_of(line_[k].id);
    Agent& a = agents_[i];
    std::int64_t ahead_move_at = time_ns_;
    if (k == 0) {
      a.target = {pos.x_m, pos.y_m, wrap_angle(pos.theta_rad + a.facing_offset_rad)};
      a.target_s_m = 0.0;
    } else {
      const LineMember& m = line_[k - 1];
      Pose2 ahead;
      double ahead_s = 0.0;
      if (m.is_robot) {
        ahead = robot_.pose();
        ahead_s = path_.project(position(ahead));
      } else {
        const Agent& aa = agents_[index_of(m.id)];
        ahead = aa.target;
        ahead_s = aa.target_s_m;
        if (aa.activity == Activity::kWaiting || aa.activity == Activity::kMovingUp) {
          ahead_move_at = std::max(ahead_move_at, aa.move_at_ns);
        }
      }
      const Slot slot = place_behind(path_, scenario_.personal_space, ahead, ahead_s, a.spacing_fraction,
                                     a.facing_offset_rad);
      a.target = slot.pose;
      a.target_s_m = slot.s_m;
    }
    const double gap = norm(position(a.target) - position(people_[i].pose));
    switch (a.activity) {
      case Activity::kStanding:
        if (gap > threshold) {
          a.activity = Activity::kWaiting;
          a.move_at_ns = ahead_move_at + to_ns(a.reaction_s);
        }
        break;
      case Activity::kWaiting:
        if (gap <= 0.5 * threshold) {
          a.activity = Activity::kStanding;
        } else if (time_ns_ >= a.move_at_ns) {
          a.activity = Activity::kMovingUp;
          a.speed_mps = 0.0;
          people_[i].role = Role::kWalking;
        }
        break;
      default:
        break;
    }
  }
}

void World::turn_toward(std::size_t i, double heading_rad, double dt_s) {
  Pose2& p = people_[i].pose;
  const double max_turn = scenario_.walking.turn_rate_rad_s * dt_s;
  const double diff = wrap_angle(heading_rad - p.theta_rad);
  p.theta_rad = std::abs(diff) <= max_turn ? wrap_angle(heading_rad) : wrap_angle(p.theta_rad + std::copysign(max_turn, diff));
}

bool World::walk_toward(std::size_t i, Vec2 goal, double dt_s, bool face_motion) {
  Person& person = people_[i];
  Agent& a = agents_[i];
  const WalkSpec& w = scenario_.walking;
  const Vec2 here = position(person.pose);
  const Vec2 d = goal - here;
  const double dist = norm(d);
  if (dist <= kArrive_m) {
    person.pose.x_m = goal.x_m;
    person.pose.y_m = goal.y_m;
    a.speed_mps = 0.0;
    return true;
  }
  const double v_stop = std::sqrt(2.0 * w.acceleration_mps2 * dist);
  a.speed_mps = std::min({w.speed_mps, v_stop, a.speed_mps + w.acceleration_mps2 * dt_s});
  const double step = std::min(a.speed_mps * dt_s, dist);
  const Vec2 next = here + (step / dist) * d;
  // Do not walk into the robot: step round it (along the keep-off circle, on the side nearer the
  // goal), or wait when that is blocked too. Walking away from it is always allowed.
  Person moved = person;
  moved.pose.x_m = next.x_m;
  moved.pose.y_m = next.y_m;
  const Vec2 r = position(robot_.pose());
  const Circle keep_off{r, robot_.params().radius_m + w.robot_clearance_m};
  if (overlaps(keep_off, body_footprint(moved)) && norm(next - r) < norm(here - r)) {
    const Vec2 out = here - r;
    const double out_m = norm(out);
    bool stepped = false;
    if (out_m > 1e-6) {
      const Vec2 u = (1.0 / out_m) * out;
      // The two tangents; the one that turns less from the way to the goal, then the other.
      const Vec2 t1{-u.y_m, u.x_m}, t2{u.y_m, -u.x_m};
      const bool first = dot(t1, d) >= dot(t2, d);
      for (const Vec2& t : {first ? t1 : t2, first ? t2 : t1}) {
        if (dot(t, d) < 0.0) continue;  // never away from the goal
        const Vec2 side = here + step * t;
        Person sidestep = person;
        sidestep.pose.x_m = side.x_m;
        sidestep.pose.y_m = side.y_m;
        if (overlaps(keep_off, body_footprint(sidestep)) && norm(side - r) < out_m) continue;
        if (face_motion) turn_toward(i, heading_to(here, side), dt_s);
        person.pose.x_m = side.x_m;
        person.pose.y_m = side.y_m;
        stepped = true;
        break;
      }
    }
    if (!stepped) a.speed_mps = 0.0;
    return false;
  }
  if (face_motion) turn_toward(i, heading_to(here, goal), dt_s);
  if (dist - step <= kArrive_m) {
    person.pose.x_m = goal.x_m;
    person.pose.y_m = goal.y_m;
    a.speed_mps = 0.0;
    return true;
  }
  person.pose.x_m = next.x_m;
  person.pose.y_m = next.y_m;
  return false;
}

void World::move_people(double dt_s) {
  std::vector<std::uint32_t> gone;
  for (std::size_t i = 0; i < people_.size(); ++i) {
    Agent& a = agents_[i];
    switch (a.activity) {
      case Activity::kStatic:
        break;
      case Activity::kStanding:
      case Activity::kWaiting:
        turn_toward(i, a.target.theta_rad, dt_s);
        break;
      case Activity::kMovingUp:
        turn_toward(i, a.target.theta_rad, dt_s);
        if (walk_toward(i, position(a.target), dt_s, false)) {
          a.activity = Activity::kStanding;
          people_[i].role = Role::kInLine;
        }
        break;
      case Activity::kArriving: {
        const Slot slot = end_slot(a);
        a.target = slot.pose;
        a.target_s_m = slot.s_m;
        const double dist = norm(position(slot.pose) - position(people_[i].pose));
        if (dist < 0.5) turn_toward(i, slot.pose.theta_rad, dt_s);
        const bool there = walk_toward(i, position(slot.pose), dt_s, dist >= 0.5);
        if (there || dist <= scenario_.walking.join_radius_m) {
          // Near enough: the end of the line is theirs; the last steps are a move up.
          a.activity = there ? Activity::kStanding : Activity::kMovingUp;
          people_[i].role = there ? Role::kInLine : Role::kWalking;
          line_.push_back({false, people_[i].id});
          refresh_line_indices();
          log("person " + std::to_string(people_[i].id) + " joins the end of the line at place " +
              std::to_string(people_[i].line_index));
        }
        break;
      }
      case Activity::kLeaving: {
        const auto& route = scenario_.service.leave_route;
        if (a.route_index >= route.size()) {
          gone.push_back(people_[i].id);
          break;
        }
        if (walk_toward(i, position(scenario_.places.pose(route[a.route_index])), dt_s, true)) ++a.route_index;
        if (a.route_index >= route.size()) gone.push_back(people_[i].id);
        break;
      }
    }
  }
  for (std::uint32_t id : gone) {
    const std::size_t i = index_of(id);
    people_.erase(people_.begin() + static_cast<std::ptrdiff_t>(i));
    agents_.erase(agents_.begin() + static_cast<std::ptrdiff_t>(i));
    log("person " + std::to_string(id) + " has left");
  }
  if (!gone.empty()) refresh_line_indices();
}

// --- the robot ---

void World::move_robot(double dt_s) {
  const SynchroDrive::Motion m = robot_.propose(dt_s);
  const Circle c{position(m.pose), robot_.params().radius_m};
  std::vector<Vec2> contacts;
  circle_hits_map(scenario_.map, c, &contacts);
  for (const Person& p : people_) {
    Vec2 contact;
    if (overlaps(c, body_footprint(p), &contact)) contacts.push_back(contact);
  }
  const std::uint32_t before = bump_bits_;
  if (contacts.empty()) {
    robot_.commit(m, dt_s);
    bump_bits_ = 0;
  } else {
    robot_.halt(dt_s);
    bump_bits_ = lineup::sim::bump_bits(m.pose, contacts, robot_.params().bump_panels);
  }
  if (bump_bits_ != 0 && before == 0) {
    char buf[32];
    std::snprintf(buf, sizeof buf, "0x%02x", bump_bits_);
    log(std::string("the robot bumps into something (panels ") + buf + ") and stops");
  }
}

}  // namespace lineup::sim
