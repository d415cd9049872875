#include "lineup/stand_in_line/behavior.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <stdexcept>

namespace lineup::line {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr double kLegRadiusM = 0.07;    // the laser sees legs: their centre is this much further
constexpr double kTrackGateM = 0.45;    // a detection this close to a track is that person
constexpr double kMovedM = 0.2;         // a track that shifts this far has moved
// Backing off from an unseen blocker: this far (blocked, their centre is ~0.7 m away; the
// detector finds 95 % of people from 1.2 m, a third at 1.0 m: seed 9723 backed off 0.4 m and saw
// nothing).
constexpr double kBackoffM = 0.6;
constexpr double kLookDownLineM = 1.2;   // nobody at the point of service: look this far down the line
constexpr double kGiveUpWaypointS = 4.0;  // blocked this long on a way round, looking for the line
constexpr double kGivenUpNearM = 0.35;    // a way round passing this near a given-up waypoint: no room
constexpr double kTrackedBodyRadiusM = 0.36;  // a tracked person, for the way ahead: the widest
                                              // body (shoulders and arms, 0.33 m) and 3 cm of error
constexpr double kTrackedStopM = 0.06;        // stop when the rim comes this near such a body
constexpr double kTrackForgetS = 10.0;        // tracks not seen this long do not block the way
constexpr double kHeadApproachM = 0.9;         // an empty head is entered from this far behind it
constexpr double kHeadApproachOffAxisRad = 0.5;  // ... when the robot stands further off the axis
constexpr double kHeadBlockedM = 0.8;          // blocked further from an empty head: not queued there
constexpr double kOnLineM = 0.5;            // blocked: what stands this near the line is in it ...
constexpr double kOnLineBeyondSpotM = 0.5;  // ... the line from the last person to the spot and this beyond
constexpr double kBeyondPosM = 0.3;  // further beyond the point of service (the counter's side): nobody in line
constexpr double kAheadLateralM = 1.2;  // someone ahead in line stands this near the way to the point of service
constexpr int kMaxRoundsOffLine = 3;        // ways round something off the line, for one spot
constexpr double kPhantomHalfWidthM = 0.15;  // a near body hides a person this far to each side of its centre
constexpr double kPhantomBeyondM = 0.3;      // ... who stands at least this much further
constexpr double kLegSpreadM = 0.1;          // a leg stands this far to the side of the body's centre
constexpr double kInBandMarginM = 0.1;  // blocked short of the spot: in line when this far inside the band
// Blocked is a want of progress: the blocked timer restarts only once the robot has moved this far
// from where the block began, or has driven this long without being blocked (seed 13331: with the
// pose jittering 0.13 m from the spot, the block came and went, and the timer never ran 1 s).
constexpr double kBlockedProgressM = 0.08;
constexpr double kUnblockedS = 1.0;
// In line this near the point of service: at the head. Someone in front would stand 0.64 m or
// more from the robot's centre (bodies touching), 0.39 m or more beyond the point of service: in
// the counter, whose face lies 0.5 m beyond it.
constexpr double kAtPointOfServiceM = 0.25;

// A goal remembered for something done once per goal (blocked, looked, backed off): the same
// goal when within 0.3 m.
bool same_spot(const std::optional<Vec2>& remembered, const Vec2& goal) {
  return remembered && norm(*remembered - goal) < 0.3;
}

// A track the line is ordered from: seen twice, not judged a bystander.
bool usable(const Track& t) { return t.hits >= 2 && !t.bystander; }
constexpr double kOccluderHalfWidthM = 0.35;  // a person hides what is behind them this far to each side
constexpr double kOccluderGapM = 0.25;        // ... when nearer the camera by at least this

// Whether someone standing at `q` hides the point `p` from a camera at `cam`: `p` lies at least
// gap_m further, within half_width_m of q's bearing (as seen at q's distance).
bool hides(const Vec2& cam, const Vec2& q, const Vec2& p, double half_width_m = kOccluderHalfWidthM,
           double gap_m = kOccluderGapM) {
  const double d = norm(p - cam);
  const double dq = norm(q - cam);
  if (dq >= d - gap_m || dq < 0.1) return false;
  return std::abs(wrap_angle(heading(cam, q) - heading(cam, p))) < std::atan2(half_width_m, dq);
}
constexpr const char* kAskText = "Excuse me, are you in line?";
constexpr double kPeekOutMaxS = 15.0;  // stepping aside to look past someone: give up after this

double clamp_abs(double v, double m) { return std::clamp(v, -m, m); }

std::string fixed2(double v) {
  char b[32];
  std::snprintf(b, sizeof b, "%.2f", v);
  return b;
}

}  // namespace

const char* to_string(State s) {
  switch (s) {
    case State::kIdle: return "IDLE";
    case State::kApproaching: return "APPROACHING";
    case State::kSearching: return "SEARCHING";
    case State::kJoining: return "JOINING";
    case State::kInLine: return "IN_LINE";
    case State::kAtHead: return "AT_HEAD";
    case State::kLeft: return "LEFT";
    case State::kFailed: return "FAILED";
    case State::kCancelled: return "CANCELLED";
    case State::kLeaving: return "LEAVING";
  }
  return "?";
}

void BehaviorConfig::validate() const {
  auto need = [](bool ok, const char* field, const char* rule) {
    if (!ok) throw std::invalid_argument(std::string("stand_in_line: ") + field + ": " + rule);
  };
  need(max_speed_mps > 0.0 && max_speed_mps <= 1.0, "max_speed_mps", "must be in (0, 1]");
  need(max_omega_radps > 0.0 && max_omega_radps <= 3.0, "max_omega_radps", "must be in (0, 3]");
  need(observe_offset_m >= 0.5 && observe_offset_m <= 4.0, "observe_offset_m", "must be in [0.5, 4]");
  need(observe_side >= -1 && observe_side <= 1, "observe_side", "must be -1, 0 or 1");
  need(camera_min_range_m > 0.0 && camera_max_range_m > camera_min_range_m, "camera_max_range_m",
       "must exceed camera_min_range_m > 0");
  need(camera_fov_rad > 0.1 && camera_fov_rad < 3.0, "camera_fov_rad", "must be in (0.1, 3)");
  need(look_frames >= 1 && look_frames <= 50, "look_frames", "must be in [1, 50]");
  need(join_fraction >= 0.0 && join_fraction <= 1.0, "join_fraction", "must be in [0, 1]");
  need(max_search_m > 1.0, "max_search_m", "must exceed 1");
  need(robot_radius_m > 0.05 && robot_radius_m < 1.0, "robot_radius_m", "must be in (0.05, 1)");
  need(peek_stall_s >= stall_s, "peek_stall_s", "must be at least stall_s");
}

Behavior::Behavior(BehaviorConfig config, PersonalSpace ps)
    : cfg_(config), ps_(std::move(ps)), rules_(config.paper_mode ? paper_rules() : ChainRules{}) {
  cfg_.validate();
}

void Behavior::set_state(State s, std::string detail, double now_s) {
  if (s != state_) {
    state_since_s_ = now_s;
    backoff_from_.reset();  // a back-off belongs to the drive of the state that began it
  }
  state_ = s;
  detail_ = std::move(detail);
}

void Behavior::start(const Pose2& point_of_service, double now_s) {
  pos_ = point_of_service;
  tracks_.clear();
  view_ = {};
  waypoints_.clear();
  replans_ = 0;
  phantoms_dropped_ = 0;
  given_up_M_.clear();
  people_ahead_ = 0;
  committed_ = false;
  counter_M_.reset();
  blocked_goal_.reset();
  blocked_look_goal_.reset();
  looked_down_line_ = false;
  to_empty_head_ = false;
  rounds_off_line_ = 0;
  backoff_from_.reset();
  backoff_goal_.reset();
  asked_s_.reset();
  front_still_since_s_.reset();
  front_last_M_.reset();
  peek_ = Peek::kNone;
  peek_saw_left_ = false;
  last_peek_s_.reset();
  side_ = cfg_.observe_side;
  phase_ = Phase::kDrive;
  goal_final_heading_ = true;
  // The observation point and its side are fixed at the first step (needs the robot's pose).
  set_state(State::kApproaching, "going to the observation point beside the point of service", now_s);
  have_pose_ = false;
}

void Behavior::cancel(double now_s) {
  waypoints_.clear();
  set_state(State::kCancelled, "cancelled", now_s);
}

void Behavior::leave(double now_s) {
  if (state_ == State::kIdle || state_ == State::kCancelled || state_ == State::kFailed ||
      state_ == State::kLeft) {
    return;
  }
  const int side = side_ == 0 ? 1 : side_;
  const Vec2 aside = position(pos_) + 1.2 * unit(pos_.theta_rad + side * 0.5 * kPi);
  waypoints_.clear();
  goal_ = {aside.x_m, aside.y_m, pos_.theta_rad};
  goal_final_heading_ = true;
  phase_ = Phase::kDrive;
  set_state(State::kLeaving, "stepping out of the line", now_s);
}

bool Behavior::is_member(const Vec2& p_M) const {
  return std::any_of(view_.members.begin(), view_.members.end(),
                     [&](const Person& m) { return norm(position(m.pose) - p_M) < 0.4; });
}

bool Behavior::in_view(const Vec2& p_M, const Pose2& X_MR, double pan_rad) const {
  const double d = norm(p_M - position(X_MR));
  if (d < cfg_.camera_min_range_m || d > cfg_.camera_max_range_m) return false;
  const double bearing = wrap_angle(heading(position(X_MR), p_M) - X_MR.theta_rad - pan_rad);
  return std::abs(bearing) <= 0.5 * cfg_.camera_fov_rad;
}

void Behavior::on_people(double stamp_s, const Pose2& X_MR, double head_pan_rad,
                         std::span<const SeenPerson> people) {
  if (state_ == State::kIdle || state_ == State::kCancelled || state_ == State::kFailed) return;
  last_people_s_ = std::max(last_people_s_, stamp_s);
  std::vector<bool> matched(tracks_.size(), false);
  // Beyond the paper: legs the laser sees nearer than the camera sees people stand for a body
  // that fills the camera's view there; a person "seen" straight behind it is that body itself,
  // out of the stereo's depth range and matched at a wrong disparity (seed 10311: a bystander
  // 0.87 m in front reported 0.65 m beyond them, a phantom "ahead" in line that never moved; the
  // robot waited behind them for good). So does someone tracked there (the laser's fan is 30
  // degrees wide; stepping aside, the robot turns it off them).
  const Vec2 cam = position(X_MR);
  std::vector<Vec2> near_tracks_M;  // tracked nearer than the camera sees people
  for (const Track& t : tracks_) {
    const Vec2 q = position(t.person.pose);
    if (t.hits >= 2 && norm(q - cam) < cfg_.camera_min_range_m) near_tracks_M.push_back(q);
  }
  std::vector<Vec2> near_legs_M;
  if (!cfg_.paper_mode && ranges_.laser_valid) {
    for (const Vec2& q : ranges_.laser_R) {
      if (norm(q) < cfg_.camera_min_range_m) near_legs_M.push_back(to_world(X_MR, q));
    }
  }
  auto behind_near_body = [&](const Vec2& p) {
    if (cfg_.paper_mode) return false;
    auto behind = [&](const std::vector<Vec2>& bodies, double half_width_m) {
      return std::any_of(bodies.begin(), bodies.end(),
                         [&](const Vec2& q) { return hides(cam, q, p, half_width_m, kPhantomBeyondM); });
    };
    return behind(near_legs_M, kPhantomHalfWidthM - kLegSpreadM) || behind(near_tracks_M, kPhantomHalfWidthM);
  };
  for (const SeenPerson& s : people) {
    if (!std::isfinite(s.p_R.x_m) || !std::isfinite(s.p_R.y_m) || !std::isfinite(s.theta_R_rad)) continue;
    const Vec2 p = to_world(X_MR, s.p_R);
    if (behind_near_body(p)) {
      ++phantoms_dropped_;
      continue;
    }
    const double theta = wrap_angle(s.theta_R_rad + X_MR.theta_rad);
    std::optional<std::size_t> best;
    double best_d = kTrackGateM;
    for (std::size_t i = 0; i < tracks_.size(); ++i) {
      if (matched[i]) continue;
      const double d = norm(position(tracks_[i].person.pose) - p);
      if (d < best_d) {
        best_d = d;
        best = i;
      }
    }
    if (!best) {
      Track t;
      t.id = next_track_id_++;
      t.person = {{p.x_m, p.y_m, theta}, s.orientation_confidence, 0};
      t.first_seen_s = t.last_seen_s = t.last_moved_s = stamp_s;
      t.moved_from = p;
      t.hits = 1;
      tracks_.push_back(t);
      matched.push_back(true);
      continue;
    }
    Track& t = tracks_[*best];
    matched[*best] = true;
    // A running mean while the person stands, quicker when they move.
    const double kAlpha = std::max(0.25, 1.0 / (t.hits + 1));
    const Vec2 old = position(t.person.pose);
    const Vec2 np = old + kAlpha * (p - old);
    double th = t.person.pose.theta_rad;
    if (s.orientation_confidence >= rules_.min_orientation_confidence) {
      const Vec2 u = (1.0 - kAlpha) * unit(th) + kAlpha * unit(theta);
      th = norm(u) > 1e-6 ? std::atan2(u.y_m, u.x_m) : theta;
      t.person.orientation_confidence = std::max(s.orientation_confidence, 0.8 * t.person.orientation_confidence);
    }
    t.person.pose = {np.x_m, np.y_m, th};
    if (norm(np - t.moved_from) > kMovedM) {
      t.moved_from = np;
      t.last_moved_s = stamp_s;
    }
    t.last_seen_s = stamp_s;
    ++t.hits;
    t.misses = 0;
  }
  // Tracks in view but not seen: gone (served, walked off) after three misses, unless someone
  // nearer the camera hides them (looking down a line, the people ahead stand behind each other).
  std::vector<Vec2> seen_M;
  for (const SeenPerson& s : people) {
    if (std::isfinite(s.p_R.x_m) && std::isfinite(s.p_R.y_m)) seen_M.push_back(to_world(X_MR, s.p_R));
  }
  // Someone tracked nearer than the camera sees people (beside the robot) hides what stands
  // behind them too, unseen themselves (seed 10032: a bystander 0.7 m in front hid the point of
  // service; its customer, taken for gone, left "nobody at the point of service").
  seen_M.insert(seen_M.end(), near_tracks_M.begin(), near_tracks_M.end());
  auto hidden = [&](const Vec2& p) {
    return std::any_of(seen_M.begin(), seen_M.end(), [&](const Vec2& q) { return hides(cam, q, p); });
  };
  for (std::size_t i = 0; i < tracks_.size(); ++i) {
    if (matched[i]) continue;
    const Vec2 p = position(tracks_[i].person.pose);
    if (in_view(p, X_MR, head_pan_rad) && !hidden(p)) ++tracks_[i].misses;
  }
  std::erase_if(tracks_, [](const Track& t) { return t.misses >= 3; });
  if (phase_ == Phase::kLook && look_ready_s_ >= 0.0 && stamp_s >= look_ready_s_) ++look_frames_;
}

void Behavior::on_ranges(const RangePoints& ranges) { ranges_ = ranges; }

void Behavior::begin_look(const Vec2& target, double now_s) {
  phase_ = Phase::kLook;
  look_target_ = target;
  look_started_s_ = now_s;
  look_ready_s_ = -1.0;
  look_frames_ = 0;
}

bool Behavior::spot_taken(const Pose2& spot) const {
  // Someone (other than the planned last person) within the closest spacing of the spot.
  const Vec2 s = position(spot);
  const std::optional<Vec2> last =
      view_.members.empty() ? std::nullopt : std::optional<Vec2>(position(view_.members.back().pose));
  for (const Track& t : tracks_) {
    if (!usable(t)) continue;
    // Seen off the line when the spot was chosen, and still since: they stood there then (the
    // spot was planned round them); only someone who came is a late joiner (seed 9532: a
    // bystander beside the spot made the robot look again, and plan the same, for good).
    if (t.off_line && t.last_moved_s <= planned_s_) continue;
    const Vec2 p = position(t.person.pose);
    if (last && norm(p - *last) < 0.3) continue;
    if (norm(p - s) < std::max(0.45, ps_.radius_m(0.0) - 0.1)) return true;
  }
  return false;
}

bool Behavior::body_off_line(const Track& t) const {
  // Seen twice and lately (a bystander who was asked included); the line's people are followed
  // by their own spacing rules.
  return t.hits >= 2 && t.last_seen_s >= last_people_s_ - kTrackForgetS && !is_member(position(t.person.pose));
}

Pose2 Behavior::clear_join(const JoinPlan& plan, const Person& last, double dir) const {
  // The robot's body at the spot must keep off everyone tracked who is not in the line (their
  // body and arms, kTrackedBodyRadiusM, and 0.1 m), or it stops short of the spot and stands
  // there. Else: the point nearest the spot, within the band behind the last person (its middle
  // 60 %) and at most 45 degrees off the line's direction, that keeps clear; none: the spot.
  const double keep_m = cfg_.robot_radius_m + kTrackedBodyRadiusM + 0.1;
  std::vector<Vec2> others;
  for (const Track& t : tracks_) {
    if (body_off_line(t)) others.push_back(position(t.person.pose));
  }
  auto clear = [&](const Vec2& q) {
    return std::all_of(others.begin(), others.end(), [&](const Vec2& o) { return norm(q - o) >= keep_m; });
  };
  if (clear(position(plan.pose))) return plan.pose;
  const Vec2 l = position(last.pose);
  Pose2 best = plan.pose;
  double best_m = kInf;
  for (int i = 0; i <= 6; ++i) {
    const double d = plan.spacing.at(0.2 + 0.6 * i / 6.0);
    for (int k = -9; k <= 9; ++k) {
      const double a = dir + k * (kPi / 36.0);  // 5-degree steps
      const Vec2 q = l + d * unit(a);
      const double off_m = norm(q - position(plan.pose));
      if (off_m < best_m && clear(q)) {
        best_m = off_m;
        best = Pose2{q.x_m, q.y_m, heading(q, l)};
      }
    }
  }
  return best;
}

bool Behavior::in_band_behind_last(const Pose2& X_MR) const {
  if (view_.members.empty() || to_empty_head_) return false;
  const Pose2& last = view_.members.back().pose;
  const Vec2 r = position(X_MR), l = position(last);
  // Behind them along the line: within 45 degrees of the way from them to the spot.
  if (std::abs(wrap_angle(heading(l, r) - heading(l, position(goal_)))) > kPi / 4.0) return false;
  const Spacing band = chain_spacing(ps_, last, Pose2{r.x_m, r.y_m, heading(r, l)});
  const double d = norm(r - l);
  return d >= band.closest_m + kInBandMarginM && d <= band.farthest_m - kInBandMarginM;
}

std::optional<Vec2> Behavior::blocker_off_the_line(const Pose2& X_MR) const {
  if (view_.members.empty()) return std::nullopt;
  // Legs (or a sonar echo) seen: the body's centre lies a little beyond them. Else someone
  // tracked in the way, else (blocked by what the corridor check saw) just ahead.
  const std::optional<Vec2> b_R = front_person_R(X_MR);
  Vec2 b;
  if (b_R && norm(*b_R) > 1e-6) {
    b = to_world(X_MR, ((norm(*b_R) + kLegRadiusM) / norm(*b_R)) * *b_R);
  } else if (const Track* t = blocker_track(X_MR)) {
    b = position(t->person.pose);
  } else {
    b = to_world(X_MR, {cfg_.robot_radius_m + kTrackedBodyRadiusM, 0.0});
  }
  // The line as the robot joins it: from the last person to the spot, and a little beyond.
  const Vec2 l = position(view_.members.back().pose), g = position(goal_);
  const Vec2 u = unit(heading(l, g));
  const double t = std::clamp(dot(b - l, u), 0.0, norm(g - l) + kOnLineBeyondSpotM);
  if (norm(b - (l + t * u)) < kOnLineM) return std::nullopt;
  return b;
}

bool Behavior::left_is_off_line(const Pose2& X_MR) const {
  const Vec2 axis = unit(pos_.theta_rad);
  const Vec2 wl = to_world(X_MR, {0.3, 0.8}), wr = to_world(X_MR, {0.3, -0.8});
  return std::abs(cross(axis, wl - position(pos_))) >= std::abs(cross(axis, wr - position(pos_)));
}

Pose2 Behavior::side_step(const Pose2& X_MR) const {
  // 0.8 m aside: away from the line's axis (never toward the people in it), unless the sonar
  // sees that side blocked within 1 m and the other side clearer.
  double left = kInf, right = kInf;
  for (const Vec2& p : ranges_.sonar_R) {
    if (p.y_m > 0.0 && p.x_m > -0.3) left = std::min(left, norm(p));
    if (p.y_m < 0.0 && p.x_m > -0.3) right = std::min(right, norm(p));
  }
  bool go_left = left_is_off_line(X_MR);
  if (go_left && left < 1.0 && right > left) go_left = false;
  if (!go_left && right < 1.0 && left > right) go_left = true;
  const Vec2 w = to_world(X_MR, {0.3, go_left ? 0.8 : -0.8});
  return {w.x_m, w.y_m, 0.0};
}

void Behavior::head_approach(const Pose2& X_MR) {
  // Beyond the paper: into an empty head of the line from behind, along the line's direction, as
  // the next customer steps up, when the robot stands off that axis (beside the point of service
  // or further): not diagonally past the counter's corner (seed 10059: blocked at the corner 1 m
  // short of the point of service, it ordered from there and was never served).
  const Vec2 rel = position(X_MR) - position(pos_);
  if (norm(rel) <= kHeadApproachM + 0.2 ||
      std::abs(wrap_angle(std::atan2(rel.y_m, rel.x_m) - pos_.theta_rad)) <= kHeadApproachOffAxisRad) {
    return;
  }
  const Vec2 behind = position(pos_) + kHeadApproachM * unit(pos_.theta_rad);
  waypoints_.push_back({behind.x_m, behind.y_m, 0.0});
}

void Behavior::evaluate(double now_s, const Pose2& X_MR) {
  std::vector<Track*> usable_tracks;
  for (Track& t : tracks_) {
    if (usable(t)) usable_tracks.push_back(&t);
  }
  std::vector<Track*> candidates = usable_tracks;  // those the line is ordered from, as `people`
  std::vector<Person> people;
  for (const Track* t : candidates) people.push_back(t->person);
  OrderedLine ordered = order_line(ps_, rules_, people, pos_);
  // Beyond the paper: someone left out of the line whenever it was ordered, and still since, is
  // not made its head by standing nearest the point of service once the line has gone, unless
  // they stand at the counter itself (behaviour test "behind a still bystander ...": a bystander
  // beside the line's middle, 1 m from the point of service, was taken for the head when the
  // customers had been served).
  // Each pass drops one candidate, so this ends.
  while (!cfg_.paper_mode && !ordered.empty()) {
    const std::size_t h = ordered.members.front();
    const Track& head = *candidates[h];
    if (!head.off_line_since_s || head.last_moved_s > *head.off_line_since_s ||
        norm(position(head.person.pose) - position(pos_)) <= rules_.head_radius_m) {
      break;
    }
    candidates.erase(candidates.begin() + static_cast<std::ptrdiff_t>(h));
    people.erase(people.begin() + static_cast<std::ptrdiff_t>(h));
    ordered = order_line(ps_, rules_, people, pos_);
  }
  const bool was_commit_look = look_for_commit_;
  look_for_commit_ = false;
  was_look_at_end_ = look_at_end_;
  look_at_end_ = false;
  const std::optional<Pose2> planned = view_.join_pose;
  const bool was_joining = state_ == State::kJoining && planned.has_value();
  view_ = {};
  view_.valid = true;
  for (std::size_t k = 0; k < ordered.members.size(); ++k) {
    view_.members.push_back(people[ordered.members[k]]);
    view_.gaps_m.push_back(ordered.gaps_m[k]);
  }
  // The people seen now who are not in the line: never taken for someone ahead in it later
  // (seed 9323: a bystander beside the line, nearer the point of service than the one in front,
  // stood still; taken for the next one ahead, it kept the robot waiting for good).
  for (Track* t : usable_tracks) t->off_line = true;
  for (const std::size_t k : ordered.members) candidates[k]->off_line = false;
  for (Track* t : usable_tracks) {
    if (!t->off_line) {
      t->off_line_since_s.reset();
    } else if (!t->off_line_since_s) {
      t->off_line_since_s = now_s;
    }
  }
  Pose2 join;
  std::string why;
  if (ordered.empty() && !cfg_.paper_mode && !looked_down_line_) {
    // Beyond the paper: nobody at the point of service may be a moment between two customers,
    // the next one not yet moved up and out of the camera's view from beside the point of
    // service (seed 9111: the robot took the head of a line of five). Look down the line first.
    looked_down_line_ = true;
    begin_look(position(pos_) + kLookDownLineM * unit(pos_.theta_rad), now_s);
    set_state(State::kSearching, "nobody at the point of service: looking down the line first", now_s);
    return;
  }
  if (ordered.empty()) {
    join = {pos_.x_m, pos_.y_m, wrap_angle(pos_.theta_rad + kPi)};
    view_.direction_rad = pos_.theta_rad;
    why = "nobody at the point of service: taking the head of the line";
  } else {
    const Person& last = people[ordered.members.back()];
    const double dir = end_direction(people, ordered, pos_);
    view_.direction_rad = dir;
    const Vec2 e = expected_next(ps_, last, dir);
    const double e_m = norm(e - position(X_MR));
    const bool looked_there = was_look_at_end_ && norm(look_target_ - e) < 0.25;
    if (!in_view(e, X_MR, last_pan_) && !cfg_.paper_mode && !looked_there &&
        e_m >= cfg_.camera_min_range_m + 0.2 && e_m <= cfg_.camera_max_range_m - 0.8) {
      // Beyond the paper: the place is near enough to see from here; turn the head there first
      // (the spot beside it may be taken, e.g. by a bystander).
      begin_look(e, now_s);
      look_at_end_ = true;
      set_state(State::kSearching,
                "looking where the next person would stand: " + std::to_string(ordered.members.size()) +
                    " in line so far",
                now_s);
      return;
    }
    if (!in_view(e, X_MR, last_pan_)) {
      if (was_joining) ++replans_;  // the line grew while the robot was entering it
      // Move beside the place where the next person would stand, and look there.
      const Vec2 o = e + cfg_.observe_offset_m * unit(dir + side_ * 0.5 * kPi);
      if (norm(e - position(pos_)) > cfg_.max_search_m) {
        set_state(State::kFailed, "no end of the line within " + std::to_string(cfg_.max_search_m) + " m", now_s);
        return;
      }
      // The ways round of the last plan were for its goal (seed 11232: two left from joining, on
      // the far side of a bystander, held the robot blocked for good).
      waypoints_.clear();
      goal_ = {o.x_m, o.y_m, dir};
      goal_final_heading_ = true;
      look_target_ = e;
      phase_ = Phase::kDrive;
      committed_ = false;
      set_state(State::kSearching,
                "moving down the line: " + std::to_string(ordered.members.size()) + " in line so far", now_s);
      return;
    }
    const JoinPlan j = join_behind(ps_, last, dir, cfg_.join_fraction);
    join = j.pose;
    why = "joining behind the last of " + std::to_string(ordered.members.size());
    if (!cfg_.paper_mode) {
      const Pose2 clear = clear_join(j, last, dir);
      if (norm(position(clear) - position(join)) > 0.01) {
        join = clear;
        why += ", beside someone standing by the spot";
      }
    }
  }
  view_.join_pose = join;
  planned_s_ = now_s;
  people_ahead_ = static_cast<int>(ordered.members.size());
  to_empty_head_ = ordered.empty();
  const bool same_plan = planned && norm(position(*planned) - position(join)) < 0.3;
  if (planned && !same_plan && state_ == State::kJoining) ++replans_;
  goal_ = join;
  goal_final_heading_ = true;
  waypoints_.clear();
  if (!ordered.empty()) {
    // Enter from beside the spot, across the line's direction, never diagonally through the line
    // (after looking from further along, the robot may not stand beside the spot yet).
    const Vec2 beside = position(join) + cfg_.observe_offset_m * unit(view_.direction_rad + side_ * 0.5 * kPi);
    if (norm(beside - position(X_MR)) > 0.4) waypoints_.push_back({beside.x_m, beside.y_m, 0.0});
  } else if (!cfg_.paper_mode) {
    head_approach(X_MR);
  }
  phase_ = Phase::kDrive;
  if (cfg_.paper_mode || (was_commit_look && same_plan)) {
    committed_ = true;
  } else {
    // Beyond the paper: one more look at the spot itself before committing (late joiners).
    committed_ = false;
    look_for_commit_ = true;
    begin_look(position(join), now_s);
  }
  set_state(State::kJoining, why, now_s);
}

double Behavior::clearance_ahead_m(const Pose2& X_MR, double within_m, bool sonar_as_legs) const {
  // Range sensors see legs (laser, sonar); shoulders and arms reach further out: every echo
  // except the counter's face stands for a body kBodyMarginM wide around it.
  constexpr double kBodyMarginM = 0.18;
  const double r = cfg_.robot_radius_m;
  double c = kInf;
  auto consider = [&](const Vec2& q, double margin) {
    const double R = r + margin;
    if (q.x_m <= 0.0 || q.x_m > within_m + R || std::abs(q.y_m) > R) return;  // beyond the goal: no matter
    c = std::min(c, q.x_m - std::sqrt(std::max(0.0, R * R - q.y_m * q.y_m)));
  };
  if (ranges_.laser_valid) {
    for (const Vec2& p : ranges_.laser_R) consider(p, on_counter(X_MR, p, 0.06) ? 0.0 : kBodyMarginM);
  }
  if (ranges_.sonar_valid) {
    // An echo may come from anywhere in the beam (25 deg): its axis and two rays beside it.
    for (const Vec2& p : ranges_.sonar_R) {
      const double range = norm(p), bearing = std::atan2(p.y_m, p.x_m);
      const double margin = on_counter(X_MR, p, 0.15) ? 0.0 : (sonar_as_legs ? 1.0 : 0.5) * kBodyMarginM;
      for (double spread : {-0.1, 0.0, 0.1}) consider(range * unit(bearing + spread), margin);
    }
  }
  return c;
}

double Behavior::tracked_clearance_ahead_m(const Pose2& X_MR, double within_m) const {
  const double R = cfg_.robot_radius_m + kTrackedBodyRadiusM;
  double c = kInf;
  for (const Track& t : tracks_) {
    if (!body_off_line(t)) continue;
    const Vec2 q = to_body(X_MR, position(t.person.pose));
    if (q.x_m <= 0.0 || q.x_m > within_m + R || std::abs(q.y_m) >= R) continue;  // behind: no matter
    c = std::min(c, q.x_m - std::sqrt(R * R - q.y_m * q.y_m));
  }
  return c;
}

double Behavior::round_radius_m() const {
  return (cfg_.robot_radius_m + kTrackedBodyRadiusM + 0.06) / std::cos(kPi / 8.0);
}

void Behavior::drop_waypoints_round(const Vec2& person_M) {
  const double stale_m = round_radius_m() + 0.05;
  std::erase_if(waypoints_, [&](const Pose2& q) { return norm(position(q) - person_M) < stale_m; });
}

std::vector<Pose2> Behavior::round_person(const Vec2& from, const Vec2& to, const Vec2& person,
                                          bool pass_left) const {
  // Waypoints on a circle round them, at most 45 degrees apart: the straight legs between them
  // stay outside the disc of kTrackedBodyRadiusM (a chord of 45 degrees dips to cos 22.5 = 0.92
  // of the circle's radius), from the robot's bearing to the target's. Passing them on the
  // robot's left is clockwise round them.
  const double radius = round_radius_m();
  const double a0 = heading(person, from), a1 = heading(person, to);
  double sweep = wrap_angle(a1 - a0);
  if (pass_left && sweep > 0.0) sweep -= 2.0 * kPi;
  if (!pass_left && sweep < 0.0) sweep += 2.0 * kPi;
  const int n = std::max(1, static_cast<int>(std::ceil(std::abs(sweep) / (kPi / 4.0) - 1e-9)));
  std::vector<Pose2> out;
  for (int k = 1; k < n; ++k) {
    const Vec2 w = person + radius * unit(a0 + sweep * k / n);
    out.push_back({w.x_m, w.y_m, 0.0});
  }
  if (out.empty()) {
    // The target lies within 45 degrees round them: one waypoint beside them, half-way.
    const Vec2 w = person + radius * unit(a0 + 0.5 * sweep);
    out.push_back({w.x_m, w.y_m, 0.0});
  }
  return out;
}

const Track* Behavior::blocker_track(const Pose2& X_MR) const {
  const Track* nearest = nullptr;
  double best = 1.3;
  for (const Track& t : tracks_) {
    if (t.hits < 2) continue;
    const Vec2 p = to_body(X_MR, position(t.person.pose));
    if (p.x_m <= 0.0 || std::abs(p.y_m) > cfg_.robot_radius_m + 0.35 || p.x_m >= best) continue;
    best = p.x_m;
    nearest = &t;
  }
  return nearest;
}

bool Behavior::blocker_off_line(const Pose2& X_MR, Vec2* where_M) const {
  // The nearest person tracked in the corridor ahead; off the line when none of the people the
  // robot is joining stands there.
  const Track* nearest = blocker_track(X_MR);
  if (!nearest) return false;  // nobody known: maybe someone in line the camera missed
  if (where_M) *where_M = position(nearest->person.pose);
  return !is_member(position(nearest->person.pose));
}

double Behavior::clearance_behind_m() const {
  if (!ranges_.sonar_valid) return 0.0;  // unknown: do not back up blind
  double c = kInf;
  for (const Vec2& p : ranges_.sonar_R) {
    if (p.x_m >= 0.0 || std::abs(std::atan2(p.y_m, -p.x_m)) > 0.6) continue;
    c = std::min(c, norm(p) - cfg_.robot_radius_m);
  }
  return c;
}

bool Behavior::on_counter(const Pose2& X_MR, const Vec2& p_R, double margin_m) const {
  if (!counter_M_) return false;
  // On the face or beyond it, seen from the robot's side.
  const Vec2 p = to_world(X_MR, p_R);
  const Vec2 n = counter_M_->second;
  const double robot_side = dot(position(X_MR) - counter_M_->first, n) >= 0.0 ? 1.0 : -1.0;
  return robot_side * dot(p - counter_M_->first, n) < margin_m;
}

std::optional<Vec2> Behavior::front_person_R(const Pose2& X_MR) const {
  std::optional<Vec2> nearest;
  if (ranges_.laser_valid) {
    for (const Vec2& p : ranges_.laser_R) {
      if (p.x_m <= 0.0 || p.x_m > cfg_.front_lost_m || std::abs(p.y_m) > cfg_.track_corridor_m) continue;
      if (on_counter(X_MR, p, 0.06)) continue;
      if (!nearest || p.x_m < nearest->x_m) nearest = p;
    }
    if (nearest) {
      // The leg cluster around the nearest return: its centre gives the bearing.
      Vec2 sum;
      int n = 0;
      for (const Vec2& p : ranges_.laser_R) {
        if (norm(p - *nearest) < 0.3 && !on_counter(X_MR, p, 0.06)) {
          sum = sum + p;
          ++n;
        }
      }
      return (1.0 / n) * sum;
    }
  }
  if (ranges_.sonar_valid) {
    for (const Vec2& p : ranges_.sonar_R) {
      if (p.x_m <= 0.0 || std::abs(std::atan2(p.y_m, p.x_m)) > 0.45 || norm(p) > cfg_.front_lost_m) continue;
      if (on_counter(X_MR, p, 0.15)) continue;  // sonar points sit on the beam's axis: coarse
      if (!nearest || norm(p) < norm(*nearest)) nearest = p;
    }
  }
  return nearest;
}

bool Behavior::counter_ahead(const Pose2& X_MR, double* distance_m) {
  if (!ranges_.laser_valid) return false;
  std::vector<Vec2> pts;
  for (const Vec2& p : ranges_.laser_R) {
    if (p.x_m > 0.0 && norm(p) < 2.0) pts.push_back(p);
  }
  if (static_cast<int>(pts.size()) < cfg_.counter_min_points) return false;
  // Total least squares line through the points; a counter face is straight and unbroken.
  Vec2 m;
  for (const Vec2& p : pts) m = m + p;
  m = (1.0 / static_cast<double>(pts.size())) * m;
  double sxx = 0, syy = 0, sxy = 0;
  for (const Vec2& p : pts) {
    const Vec2 d = p - m;
    sxx += d.x_m * d.x_m;
    syy += d.y_m * d.y_m;
    sxy += d.x_m * d.y_m;
  }
  const double angle = 0.5 * std::atan2(2.0 * sxy, sxx - syy);  // direction of the line
  const Vec2 u = unit(angle), n{-u.y_m, u.x_m};
  double lo = kInf, hi = -kInf, ss = 0.0;
  for (const Vec2& p : pts) {
    const double along = dot(p - m, u), across = dot(p - m, n);
    lo = std::min(lo, along);
    hi = std::max(hi, along);
    ss += across * across;
  }
  const double rms = std::sqrt(ss / static_cast<double>(pts.size()));
  // Up close the stripe's fan covers less of the face (30 degrees: 0.33 m at 0.6 m from the
  // laser; seed 9323 stood 0.9 m from the counter taking it for someone in front): the span
  // needed shrinks with the distance, never below 0.25 m (wider than a leg; two legs leave a gap).
  const double min_span_m = std::min(cfg_.counter_min_span_m, std::max(0.25, 0.35 * norm(m)));
  if (rms > cfg_.counter_max_residual_m || hi - lo < min_span_m) return false;
  // No breaks along it (legs leave gaps).
  std::vector<double> along;
  for (const Vec2& p : pts) along.push_back(dot(p - m, u));
  std::sort(along.begin(), along.end());
  for (std::size_t i = 1; i < along.size(); ++i) {
    if (along[i] - along[i - 1] > 0.06) return false;
  }
  if (distance_m) *distance_m = std::abs(dot(m, n));
  // Remember the face in the map: closer in, the stripe is too short to recognise it again.
  const Vec2 n_M = unit(X_MR.theta_rad + std::atan2(n.y_m, n.x_m));
  counter_M_ = std::make_pair(to_world(X_MR, m), n_M);
  return true;
}

Command Behavior::drive_to(const Pose2& X_MR, const Pose2& goal, bool final_heading, Command c) const {
  const Vec2 d = position(goal) - position(X_MR);
  const double dist = norm(d);
  c.drive = true;
  const double e = wrap_angle(heading(position(X_MR), position(goal)) - X_MR.theta_rad);
  blocked_ = false;
  if (dist > cfg_.position_tolerance_m && !(dist < 0.12 && std::abs(e) > 1.2)) {
    if (std::abs(e) > 0.3) {
      c.v_mps = 0.0;
    } else {
      c.v_mps = std::min({cfg_.max_speed_mps, 0.6 * dist + 0.02, std::sqrt(2.0 * cfg_.accel_mps2 * dist)});
      // Beyond the paper: while moving into place, and in line when it drives on with nobody in
      // the laser's corridor ahead (or steps aside to look past the one in front), sonar echoes
      // stand for bodies as wide as laser echoes do (someone off the laser's fan, seen by the
      // sonar only, was touched in passing: seeds 9405, 9614).
      const bool sonar_as_legs = !cfg_.paper_mode && (state_ == State::kSearching || state_ == State::kJoining ||
                                                      state_ == State::kInLine);
      if (clearance_ahead_m(X_MR, dist, sonar_as_legs) < cfg_.stop_clearance_m ||
          (!cfg_.paper_mode && tracked_clearance_ahead_m(X_MR, dist) < kTrackedStopM)) {
        c.v_mps = 0.0;
        blocked_ = true;
      }
    }
    c.omega_radps = clamp_abs(2.0 * e, cfg_.max_omega_radps);
    return c;
  }
  if (final_heading) {
    const double eh = wrap_angle(goal.theta_rad - X_MR.theta_rad);
    if (std::abs(eh) > cfg_.heading_tolerance_rad) {
      double w = clamp_abs(1.5 * eh, cfg_.max_omega_radps);
      if (std::abs(w) < 0.1) w = eh > 0 ? 0.1 : -0.1;
      c.omega_radps = w;
      return c;
    }
  }
  c.drive = false;  // arrived: the caller decides what follows (and sends the zero)
  return c;
}

bool Behavior::line_left(const Vec2& f_M, const Pose2& front_pose, const Pose2& X_MR, double now_s,
                         const Track** ahead_out) const {
  // Has the line ahead moved on while the one in front (at f_M) stayed? Seen from X_MR.
  const Track* ahead = nearest_ahead(f_M, now_s - 3.0);
  const double f_to_pos = norm(f_M - position(pos_));
  if (ahead_out) *ahead_out = ahead;
  if (ahead) {
    if (ahead->last_moved_s <= *front_still_since_s_ + cfg_.front_reaction_s) return false;
    const Spacing g = chain_spacing(ps_, ahead->person.pose, front_pose);
    return norm(position(ahead->person.pose) - f_M) > g.farthest_m + rules_.spacing_tolerance_m;
  }
  // Nobody seen ahead of them and the point of service is free, yet they stay. Only when the
  // point of service can be seen past them: straight behind someone, whoever stands ahead of
  // them is hidden, and not seen is not gone (seed 6020: a line of four, straight).
  return !hides(position(X_MR), f_M, position(pos_)) && beyond_head(f_to_pos);
}

bool Behavior::ahead_of(const Track& t, const Vec2& f_M) const {
  if (!usable(t) || t.off_line) return false;
  const Vec2 p = position(t.person.pose);
  const double f_to_pos = norm(f_M - position(pos_));
  if (norm(p - f_M) < 0.4 || norm(p - position(pos_)) >= f_to_pos || !on_line_side(p)) return false;
  // Along the way from them to the point of service, not far beside it (seed 10805: the side
  // bystander, 2.3 m off that way and 2 cm nearer the point of service than them, first seen after
  // the line was ordered, was "the one ahead"; still, they kept the robot waiting for good).
  const Vec2 u = f_to_pos > 1e-6 ? (1.0 / f_to_pos) * (position(pos_) - f_M) : unit(pos_.theta_rad + kPi);
  return std::abs(cross(u, p - f_M)) <= kAheadLateralM;
}

const Track* Behavior::nearest_ahead(const Vec2& f_M, double seen_since_s) const {
  const Track* ahead = nullptr;
  for (const Track& t : tracks_) {
    if (t.last_seen_s < seen_since_s || !ahead_of(t, f_M)) continue;
    const Vec2 p = position(t.person.pose);
    if (!ahead || norm(p - f_M) < norm(position(ahead->person.pose) - f_M)) ahead = &t;
  }
  return ahead;
}

bool Behavior::on_line_side(const Vec2& p_M) const {
  return dot(p_M - position(pos_), unit(pos_.theta_rad)) > -kBeyondPosM;
}

bool Behavior::beyond_head(double to_pos_m) const {
  return to_pos_m > rules_.head_search_m + rules_.spacing_tolerance_m;
}

bool Behavior::look_step(double now_s, const Pose2& X_MR, double head_pan_rad, bool head_moving, Command& c) {
  const double pan = wrap_angle(heading(position(X_MR), look_target_) - X_MR.theta_rad);
  c.head_pan_rad = pan;
  if (look_ready_s_ < 0.0 && !head_moving && std::abs(wrap_angle(head_pan_rad - pan)) < 0.06) {
    look_ready_s_ = now_s + cfg_.head_settle_s;  // frames count from here (on_people)
  }
  if (look_frames_ < cfg_.look_frames && now_s - look_started_s_ <= cfg_.look_timeout_s) return false;
  phase_ = Phase::kDrive;
  return true;
}

bool Behavior::front_moved_since_peek(const Pose2& X_MR) const {
  // The sonar ring: no echo left where their legs were (0.35 m: the beams are 15 degrees apart).
  // The camera hardly helps here: the one in front stands nearer than it finds people.
  if (ranges_.sonar_valid) {
    const bool echo = std::any_of(ranges_.sonar_R.begin(), ranges_.sonar_R.end(), [&](const Vec2& p) {
      return norm(to_world(X_MR, p) - position(peek_front_)) < 0.35;
    });
    if (!echo) return true;
  }
  if (peek_front_id_ == 0) return false;  // not tracked by the camera
  for (const Track& t : tracks_) {
    if (t.id == peek_front_id_) return norm(position(t.person.pose) - peek_front_track_M_) > 0.3;
  }
  return true;  // gone from where the camera saw them
}

Command Behavior::peek_step(double now_s, const Pose2& X_MR, double head_pan_rad, bool head_moving, Command c) {
  c.drive = true;
  if ((peek_ == Peek::kOut || peek_ == Peek::kLook) && front_moved_since_peek(X_MR)) {
    // They moved up while the robot looked past them (seed 9411: 20 s out of its place while the
    // line moved on, the spacing out of the band): back at once, the in-line step follows them.
    peek_ = Peek::kBack;
    phase_ = Phase::kDrive;
    peek_saw_left_ = false;
    peek_broken_off_ = true;
  }
  switch (peek_) {
    case Peek::kOut: {
      c.head_pan_rad = wrap_angle(heading(position(X_MR), position(pos_)) - X_MR.theta_rad);
      const Command d = drive_to(X_MR, peek_to_, false, c);
      if (d.drive && now_s - *last_peek_s_ < kPeekOutMaxS) return d;
      peek_ = Peek::kLook;  // there (or as far as it got)
      begin_look(position(pos_), now_s);
      c.v_mps = c.omega_radps = 0.0;
      return c;
    }
    case Peek::kLook:
      if (look_step(now_s, X_MR, head_pan_rad, head_moving, c)) {
        peek_saw_left_ = line_left(position(peek_front_), peek_front_, X_MR, now_s, nullptr);
        peek_ = Peek::kBack;
      }
      return c;
    case Peek::kBack: {
      c.head_pan_rad = 0.0;
      // Back the way it came: the place lies behind (it stepped out forward), so reverse into it
      // rather than turn round twice (a unicycle turning 180 degrees and back costs ~10 s out of
      // its place), unless the rear sonar sees something in the way.
      const Vec2 b = to_body(X_MR, position(peek_from_));
      const double rear_bearing = wrap_angle(std::atan2(b.y_m, b.x_m) - kPi);
      if (norm(b) > cfg_.position_tolerance_m && norm(b) < 1.0 && b.x_m < 0.0 && std::abs(rear_bearing) < 0.35 &&
          clearance_behind_m() > 0.15) {
        c.v_mps = -std::min({0.1, cfg_.max_speed_mps, 0.6 * norm(b) + 0.02});
        c.omega_radps = clamp_abs(1.5 * rear_bearing, cfg_.max_omega_radps);
        return c;
      }
      const Command d = drive_to(X_MR, peek_from_, true, c);
      if (d.drive) return d;
      peek_ = Peek::kNone;
      detail_ = peek_broken_off_ ? "the one in front moved while the robot looked past them: back in line"
                : peek_saw_left_ ? "looked past the one in front: the line ahead has moved on"
                                 : "looked past the one in front: the line ahead is still there";
      c.v_mps = c.omega_radps = 0.0;
      return c;
    }
    case Peek::kNone:
      break;
  }
  return c;
}

Command Behavior::in_line_step(double now_s, const Pose2& X_MR, Command c) {
  c.drive = true;
  c.head_pan_rad = 0.0;
  double counter_m = kInf;
  bool counter = counter_ahead(X_MR, &counter_m);
  if (!counter && counter_M_) {
    counter = true;
    counter_m = std::abs(dot(position(X_MR) - counter_M_->first, counter_M_->second));
  }
  const std::optional<Vec2> front = front_person_R(X_MR);
  const double to_pos = norm(position(pos_) - position(X_MR));
  // Beyond the paper: this near the point of service nobody fits between the robot and the
  // counter; what the laser sees in front is the counter's face, recognised or not (seed 12976:
  // never recognised on the way to an empty head, the face blocked the robot 0.13 m short of the
  // point of service, and it stood in line behind it for good).
  if (!cfg_.paper_mode && front && to_pos <= kAtPointOfServiceM) {
    people_ahead_ = 0;
    set_state(State::kAtHead, "at the head of the line (at the point of service)", now_s);
    c.v_mps = c.omega_radps = 0.0;
    return c;
  }
  if (!front) {
    // Nobody ahead: move up toward the point of service (the counter's smooth face ends it).
    if (to_pos <= cfg_.at_head_radius_m || (counter && counter_m <= 0.52)) {
      people_ahead_ = 0;
      set_state(State::kAtHead, "at the head of the line", now_s);
      c.v_mps = c.omega_radps = 0.0;
      return c;
    }
    // Toward the nearest person remembered ahead (curved lines), else the point of service.
    Pose2 target{pos_.x_m, pos_.y_m, wrap_angle(pos_.theta_rad + kPi)};
    double best_d = kInf;
    for (const Track& t : tracks_) {
      if (!usable(t) || now_s - t.last_seen_s > 5.0) continue;
      const Vec2 p = position(t.person.pose);
      const double d = norm(p - position(X_MR));
      if (norm(p - position(pos_)) < to_pos - 0.3 && on_line_side(p) && d < best_d) {
        best_d = d;
        const Vec2 stop = p + ps_.radius_m(0.0) * unit(heading(p, position(X_MR)));
        target = {stop.x_m, stop.y_m, 0.0};
      }
    }
    Command d = drive_to(X_MR, target, false, c);
    if (!d.drive && best_d == kInf) {
      people_ahead_ = 0;
      set_state(State::kAtHead, "at the head of the line", now_s);
    }
    d.drive = true;
    return d;
  }
  // The one in front: keep the chain connected.
  const Vec2 f_M = to_world(X_MR, *front);
  const double c_m = norm(*front) + kLegRadiusM;  // centre to centre
  Pose2 front_pose{f_M.x_m, f_M.y_m, heading(f_M, position(pos_))};  // default: faces the counter
  double best = 0.6;
  for (const Track& t : tracks_) {
    const double d = norm(position(t.person.pose) - f_M);
    if (d < best && t.person.orientation_confidence >= rules_.min_orientation_confidence) {
      best = d;
      front_pose.theta_rad = t.person.pose.theta_rad;
    }
  }
  const Spacing sp = chain_spacing(ps_, front_pose, X_MR);
  const double target = sp.at(cfg_.join_fraction);
  const double bearing = std::atan2(front->y_m, front->x_m);
  c.omega_radps = std::abs(bearing) > 0.08 ? clamp_abs(1.5 * bearing, cfg_.max_omega_radps) : 0.0;
  if (c_m > target + cfg_.move_up_deadband_m || (moving_up_ && c_m > target + 0.02)) {
    moving_up_ = true;
    backing_ = false;
    c.v_mps = std::min(cfg_.max_speed_mps, 0.8 * (c_m - target) + 0.02);
    if (std::abs(bearing) > 0.4 || clearance_ahead_m(X_MR, c_m) < cfg_.stop_clearance_m) c.v_mps = 0.0;
  } else if (c_m < sp.closest_m - cfg_.back_off_margin_m || (backing_ && c_m < target - 0.05)) {
    backing_ = true;
    moving_up_ = false;
    c.v_mps = clearance_behind_m() > 0.25 ? -std::min(0.1, cfg_.max_speed_mps) : 0.0;
  } else {
    moving_up_ = backing_ = false;
    c.v_mps = 0.0;
  }
  // Beyond the paper: is the one in front really in line? Still while the line ahead moves on.
  if (!cfg_.paper_mode) {
    if (!front_last_M_ || norm(f_M - *front_last_M_) > 0.15) {
      front_last_M_ = f_M;
      front_still_since_s_ = now_s;
      asked_s_.reset();
      peek_saw_left_ = false;
    }
    const double f_to_pos = norm(f_M - position(pos_));
    const Track* ahead = nullptr;
    bool line_left_them = peek_saw_left_ || line_left(f_M, front_pose, X_MR, now_s, &ahead);
    // Beyond the paper: the point of service and whoever stands ahead are hidden behind the one in
    // front, who stays still: step aside and look past them, as a person would lean out (seed
    // 7201: behind a bystander, the line ahead was served and gone out of sight).
    if (!line_left_them && !ahead && hides(position(X_MR), f_M, position(pos_)) && beyond_head(f_to_pos) && !asked_s_ &&
        now_s - *front_still_since_s_ > cfg_.peek_stall_s && (!last_peek_s_ || now_s - *last_peek_s_ > cfg_.peek_interval_s)) {
      const double b_front = heading(position(X_MR), f_M), b_pos = heading(position(X_MR), position(pos_));
      const double side = wrap_angle(b_pos - b_front) >= 0.0 ? 1.0 : -1.0;
      const Vec2 to = position(X_MR) + cfg_.peek_aside_m * unit(b_front + side * 0.5 * kPi);
      peek_ = Peek::kOut;
      peek_from_ = X_MR;
      peek_to_ = {to.x_m, to.y_m, 0.0};
      peek_front_ = front_pose;
      peek_front_id_ = 0;
      peek_broken_off_ = false;
      double nearest_m = 0.6;
      for (const Track& t : tracks_) {
        const double d = norm(position(t.person.pose) - f_M);
        if (usable(t) && d < nearest_m) {
          nearest_m = d;
          peek_front_id_ = t.id;
          peek_front_track_M_ = position(t.person.pose);
        }
      }
      last_peek_s_ = now_s;
      detail_ = "the one in front stays and hides the line ahead: stepping aside to look past them";
      c.v_mps = c.omega_radps = 0.0;
      return c;
    }
    // Asked, the answer is awaited even if the line ahead is no longer seen to have moved (the
    // camera on the one in front loses those ahead; seed 10468 waited for good).
    if (asked_s_ || (line_left_them && now_s - *front_still_since_s_ > cfg_.stall_s)) {
      if (!asked_s_) {
        asked_s_ = now_s;
        c.say = kAskText;
        detail_ = "the person in front does not move up: asking whether they are in line";
      } else if (now_s - *asked_s_ > cfg_.answer_wait_s) {
        // Not in line: join behind the one ahead of them, going round them on the observing side.
        for (Track& t : tracks_) {
          if (norm(position(t.person.pose) - f_M) < 0.6) t.bystander = true;
        }
        // Behind the one ahead of them, or at the head when nobody is. Asked, the one ahead may
        // no longer be seen (out of the camera's view): the nearest known ahead, then, of those
        // seen since the one in front stood still (the line that moved on), else of any. A
        // track from before is where someone stood then: one who moved up leaves it behind,
        // hidden by the one in front, and joining behind it is joining behind the bystander.
        if (!ahead) ahead = nearest_ahead(f_M, *front_still_since_s_);
        if (!ahead) ahead = nearest_ahead(f_M, -kInf);
        JoinPlan j;
        if (ahead) {
          j = join_behind(ps_, ahead->person, heading(position(ahead->person.pose), f_M), cfg_.join_fraction);
        } else {
          j.pose = {pos_.x_m, pos_.y_m, wrap_angle(pos_.theta_rad + kPi)};
        }
        const double dir = heading(position(j.pose), f_M);
        const int side = side_ == 0 ? 1 : side_;
        const Vec2 off = 0.9 * unit(dir + side * 0.5 * kPi);
        waypoints_ = {{X_MR.x_m + off.x_m, X_MR.y_m + off.y_m, 0.0},
                      {j.pose.x_m + off.x_m, j.pose.y_m + off.y_m, 0.0}};
        goal_ = j.pose;
        goal_final_heading_ = true;
        committed_ = true;
        to_empty_head_ = ahead == nullptr;
        phase_ = Phase::kDrive;
        view_.join_pose = j.pose;
        ++replans_;
        set_state(State::kJoining, "the person in front is not in line: joining behind the next", now_s);
        c.v_mps = c.omega_radps = 0.0;
        return c;
      }
    }
  }
  // People ahead: the one in front, plus those seen further ahead lately.
  int ahead_count = 1;
  for (const Track& t : tracks_) {
    if (now_s - t.last_seen_s <= 2.0 && ahead_of(t, f_M)) ++ahead_count;
  }
  people_ahead_ = ahead_count;
  return c;
}

Command Behavior::step(double now_s, const Pose2& X_MR, double head_pan_rad, bool head_moving) {
  Command c;
  last_pan_ = head_pan_rad;
  if (pending_say_) {
    c.say = pending_say_;
    pending_say_.reset();
  }
  switch (state_) {
    case State::kIdle:
    case State::kLeft:
      return c;
    case State::kCancelled:
    case State::kFailed:
    case State::kAtHead:
      c.drive = state_ == State::kAtHead || now_s - state_since_s_ < 1.0;  // a few zeros, then quiet
      return c;
    default:
      break;
  }
  if (!have_pose_) {
    have_pose_ = true;
    if (side_ == 0) {
      const double s = cross(unit(pos_.theta_rad), position(X_MR) - position(pos_));
      side_ = s >= 0.0 ? 1 : -1;
    }
    if (state_ == State::kApproaching) {
      const Vec2 o = position(pos_) + cfg_.observe_offset_m * unit(pos_.theta_rad + side_ * 0.5 * kPi);
      goal_ = {o.x_m, o.y_m, heading(o, position(pos_))};  // facing across the line, toward it
      goal_final_heading_ = true;
      look_target_ = position(pos_) + 0.45 * unit(pos_.theta_rad);
      phase_ = Phase::kDrive;
    }
  }
  if (bumped_ && state_ != State::kInLine) {
    c.drive = true;  // stand still while a panel is pressed
    return c;
  }

  if (state_ == State::kInLine) {
    c = peek_ != Peek::kNone ? peek_step(now_s, X_MR, head_pan_rad, head_moving, c) : in_line_step(now_s, X_MR, c);
    if (!c.say && pending_say_) c.say = pending_say_;
    return c;
  }

  if (phase_ == Phase::kLook) {
    c.drive = true;
    if (look_step(now_s, X_MR, head_pan_rad, head_moving, c)) evaluate(now_s, X_MR);
    return c;
  }

  // Beyond the paper: backing off from something that blocks the way and that the camera has not
  // seen (nearer than it sees whole people, ~1 m), looking at it, so that it can be told apart:
  // someone in line, or someone to go round.
  if (backoff_from_) {
    if (norm(position(X_MR) - *backoff_from_) >= kBackoffM || clearance_behind_m() < 0.25) {
      backoff_from_.reset();
      blocked_since_s_.reset();
      detail_ = backoff_detail_;
    } else {
      c.drive = true;
      c.v_mps = -0.1;
      c.omega_radps = 0.0;
      c.head_pan_rad = 0.0;
      return c;
    }
  }

  // Driving: toward the current waypoint or goal, the head on what matters next.
  const bool detour = !waypoints_.empty();
  const Pose2 target = detour ? waypoints_.front() : goal_;
  if (state_ == State::kJoining) {
    // Beyond the paper: walking up to an empty head from behind, the laser sees the counter's face
    // from 2 m; remembered, it ends the line once the robot stands there (at the point of service
    // the laser is 0.2-0.3 m from the face and its 30-degree fan covers 0.12-0.17 m of it, too
    // little to tell from legs: the empty counter's robot, come from behind, stood for good).
    if (to_empty_head_ && !cfg_.paper_mode && !counter_M_) counter_ahead(X_MR, nullptr);
    c.head_pan_rad = wrap_angle(heading(position(X_MR), position(goal_)) - X_MR.theta_rad);
    if (norm(position(goal_) - position(X_MR)) < 0.5) c.head_pan_rad = 0.0;
    // Beyond the paper: keep watching the spot while entering; someone there -> look again.
    if (!cfg_.paper_mode && committed_ && !detour && spot_taken(goal_)) {
      ++replans_;
      committed_ = false;
      look_for_commit_ = false;
      view_.join_pose.reset();
      begin_look(position(goal_), now_s);
      detail_ = "someone took the spot: looking again";
      c.drive = true;
      return c;
    }
  } else if (state_ == State::kSearching || state_ == State::kApproaching) {
    c.head_pan_rad = wrap_angle(heading(position(X_MR), look_target_) - X_MR.theta_rad);
  }
  Command d = drive_to(X_MR, target, detour ? false : goal_final_heading_, c);
  // Beyond the paper: blocked, the camera looks at what blocks the way (the head was on the spot
  // or the look target, often far to the side): a person seen there who is not in line is gone
  // round, not queued behind (seed 9105 of the trials).
  if (d.drive && blocked_ && !cfg_.paper_mode) d.head_pan_rad = 0.0;
  if (d.drive) {
    if (blocked_) {
      if (!blocked_since_s_) {
        blocked_since_s_ = now_s;
        blocked_from_M_ = position(X_MR);
      }
      unblocked_since_s_.reset();
    } else if (blocked_since_s_ && d.v_mps > 0.0) {
      // Driving on (turning in place toward the target is neither blocked nor progress).
      if (!unblocked_since_s_) unblocked_since_s_ = now_s;
      if (norm(position(X_MR) - blocked_from_M_) >= kBlockedProgressM || now_s - *unblocked_since_s_ >= kUnblockedS) {
        blocked_since_s_.reset();
      }
    }
    // How long the robot has been blocked, counted only while it is stopped by an obstacle now:
    // once it drives on freely, nothing below fires before the timer restarts.
    const double blocked_s = blocked_ && blocked_since_s_ ? now_s - *blocked_since_s_ : 0.0;
    // Beyond the paper: blocked short of the spot, yet already standing where the one in front
    // leaves room (inside their band, behind them): in line from here, as a person would. Else a
    // spot that lies on a bystander's body is driven at for good, round them and back (seeds
    // 10432, 10468: stuck 240 s a few tens of centimetres from it).
    // It turns to face them first: in line, the one in front is whoever is ahead of the robot
    // (facing the bystander who blocked it, it took them for the one in front, asked them, and
    // went round the line's last person).
    if (!cfg_.paper_mode && blocked_s > 1.0 && state_ == State::kJoining &&
        committed_ && !detour && in_band_behind_last(X_MR)) {
      blocked_since_s_.reset();
      const Vec2 l = position(view_.members.back().pose);
      goal_ = Pose2{X_MR.x_m, X_MR.y_m, heading(position(X_MR), l)};
      goal_final_heading_ = true;
      view_.join_pose = goal_;
      detail_ = "blocked short of the spot, inside the band behind the last: in line from here";
      return d;
    }
    if (!cfg_.paper_mode && blocked_s > 1.0 && !blocker_track(X_MR) &&
        (state_ == State::kApproaching || state_ == State::kSearching || state_ == State::kJoining) &&
        !same_spot(backoff_goal_, position(target))) {
      backoff_goal_ = position(target);
      backoff_from_ = position(X_MR);
      backoff_detail_ = detail_;
      detail_ = "the way is blocked by something not seen: backing off to look at it";
      return d;
    }
    // Beyond the paper: someone who is not in line (a bystander) blocks the way in: go round them.
    Vec2 blocker_M;
    const bool person_blocks = !cfg_.paper_mode && blocker_off_line(X_MR, &blocker_M);
    const bool bystander_blocks = person_blocks && state_ == State::kJoining;
    // Beyond the paper: blocked on a way round while looking for the line, by nothing seen that
    // could be gone round (no person tracked there; the backing off to look was spent on this
    // waypoint): the waypoint is given up and the robot drives on to what follows it (seeds 11032,
    // 11232: blocked on the first waypoint round a bystander, it stood there for good).
    if (!cfg_.paper_mode && detour && !person_blocks && blocked_s > kGiveUpWaypointS &&
        (state_ == State::kSearching || state_ == State::kApproaching)) {
      blocked_since_s_.reset();
      given_up_M_.push_back(position(waypoints_.front()));
      waypoints_.erase(waypoints_.begin());
      detail_ = "blocked on the way round: giving up that waypoint";
      return d;
    }
    // The paper's robot does not look out for people while it moves into place: whatever blocks
    // the way in is an obstacle, and its navigation steps round it once and drives on to the
    // spot (someone who took the spot meanwhile: the "new situation" that confused it).
    const bool paper_step_round = cfg_.paper_mode && state_ == State::kJoining &&
                                  !same_spot(blocked_goal_, position(goal_));
    // A bystander is gone round on the way to a waypoint too (the one beside the spot: seed 9105).
    if (blocked_s > 2.0 &&
        (!detour || (person_blocks && waypoints_.size() < 6)) &&
        (state_ == State::kApproaching || state_ == State::kSearching || bystander_blocks ||
         paper_step_round)) {
      if (paper_step_round) blocked_goal_ = position(goal_);
      // Someone stands in the way: step round them, on the side with more room.
      blocked_since_s_.reset();
      if (detour && bystander_blocks && norm(blocker_M - position(waypoints_.front())) < 0.7) {
        // They stand on the waypoint itself (beside the spot, from where the robot would enter
        // across the line): drive on to what follows it instead.
        waypoints_.erase(waypoints_.begin());
        return d;
      }
      const double look_m = norm(look_target_ - position(X_MR));
      const bool looked_from_here = same_spot(blocked_look_goal_, position(goal_));
      if (!cfg_.paper_mode && state_ == State::kSearching && !looked_from_here &&
          look_m >= cfg_.camera_min_range_m + 0.2 && look_m <= cfg_.camera_max_range_m - 0.8) {
        // Beyond the paper: near enough to look from here (once for a goal: if the look sends the
        // robot the same way again, it steps round what blocks it).
        blocked_look_goal_ = position(goal_);
        begin_look(look_target_, now_s);
        look_at_end_ = true;
        detail_ = "the way is blocked: looking from here";
        return d;
      }
      if (person_blocks) {
        // Beyond the paper: round the person who blocks the way (a bystander, someone not in
        // the line), outside their body and arms, on the side of the spot when joining (else the
        // way on from there crosses them: seed 9105, four bumps), else away from the line; no
        // waypoint left near them (seeds 9314, 9323: a bystander beside the observation point,
        // bumped four times on the way down the line).
        const bool prefer_left = state_ == State::kJoining
                                     ? cross(unit(X_MR.theta_rad), position(goal_) - position(X_MR)) > 0.0
                                     : left_is_off_line(X_MR);
        const double keep_off_m = cfg_.robot_radius_m + kTrackedBodyRadiusM + 0.1;
        if (state_ != State::kJoining && norm(position(goal_) - blocker_M) < keep_off_m) {
          // A place to look from, not a spot in the line: moved out of their way.
          const Vec2 g = blocker_M + keep_off_m * unit(heading(blocker_M, position(goal_)));
          goal_.x_m = g.x_m;
          goal_.y_m = g.y_m;
        }
        const Vec2 to = detour ? position(waypoints_.front()) : position(goal_);
        // The side whose way round keeps clear of everyone else (the line may stand on one side
        // of them), else the preferred one.
        auto room_m = [&](const std::vector<Pose2>& ws) {
          double m = kInf;
          for (const Pose2& w : ws) {
            // Nor through a place given up, blocked there by something unseen.
            for (const Vec2& g : given_up_M_) {
              if (norm(position(w) - g) < kGivenUpNearM) m = 0.0;
            }
            for (const Track& t : tracks_) {
              const Vec2 p = position(t.person.pose);
              if (t.hits >= 2 && norm(p - blocker_M) > 0.3) m = std::min(m, norm(position(w) - p));
            }
          }
          return m;
        };
        const std::vector<Pose2> left_way = round_person(position(X_MR), to, blocker_M, true);
        const std::vector<Pose2> right_way = round_person(position(X_MR), to, blocker_M, false);
        const double room_left = room_m(left_way), room_right = room_m(right_way);
        constexpr double kRoomM = 0.9;  // a way round this clear of everyone else is good enough
        bool pass_left = prefer_left;
        if ((prefer_left ? room_left : room_right) < kRoomM) pass_left = room_left > room_right;
        const std::vector<Pose2>& round = pass_left ? left_way : right_way;
        // ... nor one of an earlier way round them (on their circle: blocked again and again from
        // the same place, seed 10432 stacked six and stood for good).
        drop_waypoints_round(blocker_M);
        waypoints_.insert(waypoints_.begin(), round.begin(), round.end());
        detail_ = "someone not in line blocks the way: going round them";
        return d;
      }
      waypoints_.insert(waypoints_.begin(), side_step(X_MR));
      detail_ = "the way is blocked: stepping round what blocks it";
      return d;
    }
    if (blocked_s > 3.0 && state_ == State::kJoining) {
      blocked_since_s_.reset();
      const bool again = same_spot(blocked_goal_, position(goal_));
      blocked_goal_ = position(goal_);
      if (!again) rounds_off_line_ = 0;
      std::optional<Vec2> off_line_M;  // what blocks, when it stands clear of the line
      if (again && !to_empty_head_ && rounds_off_line_ < kMaxRoundsOffLine) off_line_M = blocker_off_the_line(X_MR);
      if (cfg_.paper_mode) {
        set_state(State::kInLine, "in line (blocked while entering)", now_s);
      } else if (again && to_empty_head_ && norm(position(goal_) - position(X_MR)) > kHeadBlockedM) {
        // Beyond the paper: blocked again on the way to a head with nobody seen in line, short of
        // it: whatever blocks is no one to queue behind (seeds 10032, 9941: a bystander by the
        // line's end, too near for the camera; taken for someone in line, the robot stood behind
        // them for good). Step round it and drive on.
        waypoints_.insert(waypoints_.begin(), side_step(X_MR));
        detail_ = "blocked on the way to the head: stepping round what blocks it";
      } else if (off_line_M) {
        // Beyond the paper: blocked again on the way to the spot, by something (someone too near
        // for the camera) that stands clear of the line and of the spot: nobody to queue behind
        // (seed 10405: a bystander 1.5 m beside the line, on the robot's way down it; the robot
        // queued behind them, 1.5 m off the line). Round them, on the side away from the line, a
        // few times for one spot.
        ++rounds_off_line_;
        // No waypoint left near them (one beyond them sent the robot right round them).
        drop_waypoints_round(*off_line_M);
        const Vec2 to = waypoints_.empty() ? position(goal_) : position(waypoints_.front());
        const std::vector<Pose2> round = round_person(position(X_MR), to, *off_line_M, left_is_off_line(X_MR));
        waypoints_.insert(waypoints_.begin(), round.begin(), round.end());
        detail_ = "blocked on the way by something off the line: going round it";
      } else if (again) {
        // Blocked on the way to the same spot after looking again: whoever blocks it stands in
        // line ahead (the look did not see them, e.g. hidden); follow them as the one in front.
        moving_up_ = backing_ = false;
        front_last_M_.reset();
        set_state(State::kInLine, "in line behind what blocks the way (blocked twice while entering)", now_s);
      } else {
        view_.join_pose.reset();
        begin_look(position(goal_), now_s);
        detail_ = "blocked while entering: looking again";
      }
    }
    return d;
  }
  // Arrived at the waypoint or the goal.
  d.drive = true;
  blocked_since_s_.reset();
  if (detour) {
    waypoints_.erase(waypoints_.begin());
    return d;
  }
  switch (state_) {
    case State::kApproaching:
    case State::kSearching:
      begin_look(look_target_, now_s);
      if (state_ == State::kApproaching) set_state(State::kSearching, "looking for the line", now_s);
      break;
    case State::kJoining:
      if (!committed_) {
        begin_look(position(goal_), now_s);
        break;
      }
      if (view_.members.empty() && norm(position(goal_) - position(pos_)) < 0.05) {
        people_ahead_ = 0;
        set_state(State::kAtHead, "at the head of the line (nobody was in line)", now_s);
      } else {
        moving_up_ = backing_ = false;
        front_last_M_.reset();
        set_state(State::kInLine, "in line behind " + std::to_string(view_.members.size()), now_s);
      }
      break;
    case State::kLeaving:
      set_state(State::kLeft, "left the line", now_s);
      break;
    default:
      break;
  }
  return d;
}

std::string Behavior::plan_summary() const {
  std::string s = "goal (" + fixed2(goal_.x_m) + ", " + fixed2(goal_.y_m) + ")";
  for (const Pose2& w : waypoints_) s += " via (" + fixed2(w.x_m) + ", " + fixed2(w.y_m) + ")";
  s += phase_ == Phase::kLook ? "; looking" : "; driving";
  if (blocked_) s += "; blocked";
  if (blocked_since_s_) s += " since " + fixed2(*blocked_since_s_) + " s";
  if (backoff_from_) s += "; backing off";
  if (committed_) s += "; committed";
  if (to_empty_head_) s += "; to an empty head";
  if (phantoms_dropped_ > 0) s += "; " + std::to_string(phantoms_dropped_) + " detections behind near legs dropped";
  return s;
}

// --- PoseHistory ---

void PoseHistory::add(double t_s, const Pose2& X_MR) {
  if (!poses_.empty() && t_s < poses_.back().first) poses_.clear();  // time went back: restart
  poses_.emplace_back(t_s, X_MR);
  while (poses_.size() > 2 && poses_.front().first < t_s - keep_s_) poses_.erase(poses_.begin());
}

std::optional<Pose2> PoseHistory::at(double t_s) const {
  if (poses_.empty()) return std::nullopt;
  if (t_s <= poses_.front().first) return poses_.front().second;
  if (t_s >= poses_.back().first) return poses_.back().second;
  for (std::size_t i = 1; i < poses_.size(); ++i) {
    if (poses_[i].first >= t_s) {
      const auto& [t0, a] = poses_[i - 1];
      const auto& [t1, b] = poses_[i];
      const double w = t1 > t0 ? (t_s - t0) / (t1 - t0) : 1.0;
      return Pose2{a.x_m + w * (b.x_m - a.x_m), a.y_m + w * (b.y_m - a.y_m),
                   wrap_angle(a.theta_rad + w * wrap_angle(b.theta_rad - a.theta_rad))};
    }
  }
  return poses_.back().second;
}

}  // namespace lineup::line
