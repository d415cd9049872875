#pragma once
// The stand-in-line behaviour (paper, Section 3.2, Figures 9 and 10) as a plain state machine:
// fed with people seen by the camera, the robot's pose, its range sensors and the head's pan, it
// returns velocity and head commands. No middleware: components/stand_in_line is the adapter.
//
//   IDLE --start--> APPROACHING: drive to the observation point observe_offset_m (150 cm) beside
//        the point of service, facing across the line.
//   SEARCHING: look (stop, point the head, gather look_frames people messages), order what was
//        seen into a line (lineup::line::order_line). Nobody at the point of service: take the
//        head. Otherwise, if the place where the next person would stand (the last person's
//        position, orientation and the mean personal space) was in view and empty: the end is
//        found. Else move beside that place and look again.
//   JOINING: drive into the line behind the last person, at the mean of the closest and farthest
//        spacing, facing them. Beyond the paper: look at the spot once more before committing
//        and keep watching it while entering; someone there (a late joiner) -> re-plan.
//   IN_LINE: keep the spacing to the person in front from the laser stripe (sonar as fallback),
//        move up when the gap opens, back off when they back into the robot's space, steer
//        toward them (curved lines). A smooth laser profile ahead is the counter -> AT_HEAD.
//        Beyond the paper: when the one in front stays still while the line ahead moves on, ask
//        "Excuse me, are you in line?" and, if they still do not move, join behind the next one.
//   AT_HEAD: at the point of service; the errand orders. LEAVE -> step aside -> LEFT.
//   CANCEL -> CANCELLED (stopped). FAILED with a reason (no pose, no end found, time out).
//
// paper_mode switches off everything marked "beyond the paper" (the trial suite compares both).
// All poses are in the map frame; detections arrive in the robot frame with the robot's map pose
// at their stamp. Times are seconds on the component's clock.
#include <cstdint>
#include <optional>
#include <span>
#include <string>
#include <utility>
#include <vector>

#include <lineup/line_model/line_model.hpp>

namespace lineup::line {

enum class State : std::uint8_t {
  kIdle = 0,
  kApproaching = 1,
  kSearching = 2,
  kJoining = 3,
  kInLine = 4,
  kAtHead = 5,
  kLeft = 6,
  kFailed = 7,
  kCancelled = 8,
  kLeaving = 9,  // stepping out after LEAVE (reported as AT_HEAD's successor, LEFT when done)
};
const char* to_string(State s);

struct BehaviorConfig {
  bool paper_mode = false;          // off: every improvement beyond the paper
  double max_speed_mps = 0.20;      // the paper's safety limit
  double max_omega_radps = 0.6;
  double accel_mps2 = 0.3;          // for braking distances
  double observe_offset_m = 1.5;    // observation distance from the line (paper: 150 cm)
  int observe_side = 0;             // +1 left of the line's direction, -1 right, 0 the robot's side
  double position_tolerance_m = 0.06;
  double heading_tolerance_rad = 0.06;
  double robot_radius_m = 0.31;
  double stop_clearance_m = 0.18;   // stop driving forward when an obstacle is this close to the rim
  // Looking.
  double camera_fov_rad = 1.0;      // usable horizontal field of the detector (65 deg camera, margins)
  // People are detected from here ... (the detector with 64 disparities, the default until
  // 2026-12-25, found, tilted up 8 degrees, 0 % at 0.9 m, 34 % at 1.0, 80 % at 1.1, 95 % at 1.2
  // and 99 % from 1.25 m; not measured again with 80: nearer, a track is not missed, and a
  // tracked body hides what stands behind it)
  double camera_min_range_m = 1.2;
  double camera_max_range_m = 3.8;  // ... to here
  double head_settle_s = 0.4;       // after the head stops, before detections count
  int look_frames = 3;              // people messages per look
  double look_timeout_s = 5.0;
  double max_search_m = 15.0;       // give up when the end is not found this far from the counter
  double join_fraction = 0.5;       // where in the closest..farthest band to stand (paper: the mean)
  // In line.
  double move_up_deadband_m = 0.12; // move up when the gap exceeds the target by this
  double back_off_margin_m = 0.05;  // back off when closer than the closest spacing minus this
  double track_corridor_m = 0.40;   // half-width of the corridor ahead in which the one in front is
  double front_lost_m = 2.6;        // nothing within this ahead: the one in front has gone
  // The counter: a straight, smooth laser profile.
  int counter_min_points = 20;
  double counter_max_residual_m = 0.012;
  double counter_min_span_m = 0.35;
  double at_head_radius_m = 0.15;   // the robot stops this close to the point of service
  // Beyond the paper.
  double stall_s = 12.0;            // the one in front still this long while the line ahead moved
  double answer_wait_s = 8.0;       // after asking "are you in line?"
  // The one ahead counts as having moved on only this long after the one in front last moved: a
  // person in line follows the one ahead within a reaction time, and a track's position settles
  // a few frames after the person stops (longer at a low camera rate).
  double front_reaction_s = 3.0;
  // When the one in front stays still for stall_s and hides the point of service and the line
  // ahead, step this far aside and look past them (again at most every peek_interval_s).
  // Looking past them only after peek_stall_s: a service may take long, and every step aside
  // takes the robot out of its place (seed 9411: 20 s before the break-off and the reversing).
  double peek_stall_s = 25.0;
  double peek_aside_m = 0.5;
  double peek_interval_s = 60.0;
  // Throws std::invalid_argument naming the field.
  void validate() const;
};

// A person in the robot frame (from people/detections).
struct SeenPerson {
  Vec2 p_R;                      // position in the robot frame
  double theta_R_rad = 0.0;      // body orientation in the robot frame
  double orientation_confidence = 1.0;
};

// Range sensors as points in the robot frame (the component converts the scans).
struct RangePoints {
  std::vector<Vec2> laser_R;     // laser stripe returns (leg height), robot frame
  std::vector<Vec2> sonar_R;     // sonar echoes (on the rim, at 0.6 m), robot frame
  bool laser_valid = false;
  bool sonar_valid = false;
};

struct Command {
  double v_mps = 0.0;
  double omega_radps = 0.0;
  bool drive = false;                   // publish the velocity (false: idle, nothing to send)
  std::optional<double> head_pan_rad;   // where the head should point (robot frame)
  std::optional<std::string> say;       // speak this once
};

// A tracked person in the map frame (what the robot remembers of the line).
struct Track {
  std::uint32_t id = 0;  // this behaviour's own numbering, from 1
  Person person;
  double first_seen_s = 0.0;
  double last_seen_s = 0.0;
  double last_moved_s = 0.0;
  Vec2 moved_from;
  int hits = 0;
  int misses = 0;
  bool bystander = false;  // judged not in line (asked, did not move up)
  bool off_line = false;   // seen when the line was last ordered, and not in it
  std::optional<double> off_line_since_s;  // ... in every ordering since then
};

struct LineView {
  bool valid = false;
  std::vector<Person> members;   // ordered from the point of service
  std::vector<double> gaps_m;
  std::optional<Pose2> join_pose;
  double direction_rad = 0.0;
};

class Behavior {
 public:
  explicit Behavior(BehaviorConfig config = {}, PersonalSpace ps = {});

  // Tasks. point_of_service.theta_rad: the direction in which the line forms.
  void start(const Pose2& point_of_service, double now_s);
  void cancel(double now_s);
  void leave(double now_s);

  // A people message: who the camera saw, with the robot's map pose at the image's stamp and the
  // head's pan then.
  void on_people(double stamp_s, const Pose2& X_MR, double head_pan_rad, std::span<const SeenPerson> people);
  void on_ranges(const RangePoints& ranges);
  void on_bumped(bool pressed) { bumped_ = pressed; }

  // One control step with the robot's current map pose and the head's pan.
  Command step(double now_s, const Pose2& X_MR, double head_pan_rad, bool head_moving);

  State state() const { return state_; }
  // Turning the head to look somewhere, or looking: the camera's frames are counted now.
  bool looking() const { return phase_ == Phase::kLook; }
  const std::string& detail() const { return detail_; }
  int people_ahead() const { return people_ahead_; }
  const LineView& line() const { return view_; }
  const std::vector<Track>& tracks() const { return tracks_; }
  const Pose2& point_of_service() const { return pos_; }
  const BehaviorConfig& config() const { return cfg_; }
  const PersonalSpace& personal_space() const { return ps_; }
  int replans() const { return replans_; }
  // Ways round given up, blocked on them by nothing that could be gone round (SEARCHING,
  // APPROACHING).
  int waypoints_given_up() const { return static_cast<int>(given_up_M_.size()); }
  // Detections dropped as seen straight behind legs nearer than the camera sees people.
  int phantoms_dropped() const { return phantoms_dropped_; }
  // Where it is driving and why it may not (the goal, waypoints, phase, blocked, committed), for
  // debug logs.
  std::string plan_summary() const;

 private:
  enum class Phase : std::uint8_t { kDrive, kLook };
  void set_state(State s, std::string detail, double now_s);
  void begin_look(const Vec2& target, double now_s);
  void evaluate(double now_s, const Pose2& X_MR);
  void head_approach(const Pose2& X_MR);  // a waypoint behind an empty head, when off its axis
  bool left_is_off_line(const Pose2& X_MR) const;  // stepping left leads further off the line's axis
  // The robot stands behind the last of the line it joins, inside their closest..farthest band.
  bool in_band_behind_last(const Pose2& X_MR) const;
  // What blocks the way ahead (legs or sonar), where it stands clear of the line being joined
  // (the last person to the spot); nullopt when nothing is seen or it stands in the line.
  std::optional<Vec2> blocker_off_the_line(const Pose2& X_MR) const;
  Pose2 side_step(const Pose2& X_MR) const;        // a waypoint 0.8 m aside, away from the line
  // Whether one of the people the robot is joining (the line's members) stands within 0.4 m.
  bool is_member(const Vec2& p_M) const;
  bool in_view(const Vec2& p_M, const Pose2& X_MR, double pan_rad) const;
  bool spot_taken(const Pose2& spot) const;
  // Beyond the paper: the join pose moved, within the band behind `last`, off the body of anyone
  // tracked who is not in the line (the spot itself when it is clear, or nothing is).
  Pose2 clear_join(const JoinPlan& plan, const Person& last, double dir) const;
  // A tracked person whose body the robot keeps off (the way ahead, the join pose): seen twice
  // and lately, and not one of the line's members.
  bool body_off_line(const Track& t) const;
  Command drive_to(const Pose2& X_MR, const Pose2& goal, bool final_heading, Command c) const;
  // sonar_as_legs: a sonar echo stands for a body as wide round it as a laser echo does (else
  // half as wide: the sonar's echoes sit on its beams' axes).
  double clearance_ahead_m(const Pose2& X_MR, double within_m, bool sonar_as_legs = false) const;
  // Beyond the paper: the free way ahead (within within_m) before the robot's rim reaches a
  // tracked person who is not one of the line's members, taken as a disc of
  // kTrackedBodyRadiusM around their detected centre (range sensors see legs; shoulders and
  // arms reach ~0.33 m from the centre).
  double tracked_clearance_ahead_m(const Pose2& X_MR, double within_m) const;
  // Waypoints from `from` round a person at `person` to `to`, outside their body with the
  // robot's radius, passing them on the robot's left or right.
  std::vector<Pose2> round_person(const Vec2& from, const Vec2& to, const Vec2& person, bool pass_left) const;
  double round_radius_m() const;  // the circle of those waypoints round the person's centre
  void drop_waypoints_round(const Vec2& person_M);  // those on or inside that circle
  double clearance_behind_m() const;
  // The nearest person tracked in the way ahead is not among the people being joined.
  bool blocker_off_line(const Pose2& X_MR, Vec2* where_M = nullptr) const;
  // The nearest person tracked in the corridor ahead (within 1.3 m), or nullptr.
  const Track* blocker_track(const Pose2& X_MR) const;
  std::optional<Vec2> front_person_R(const Pose2& X_MR) const;
  bool counter_ahead(const Pose2& X_MR, double* distance_m);
  bool on_counter(const Pose2& X_MR, const Vec2& p_R, double margin_m) const;
  Command in_line_step(double now_s, const Pose2& X_MR, Command c);
  // Whether the line ahead moved on while the one in front (at f_M) stayed, seen from X_MR; the
  // nearest person seen lately ahead of them in *ahead_out.
  bool line_left(const Vec2& f_M, const Pose2& front_pose, const Pose2& X_MR, double now_s,
                 const Track** ahead_out) const;
  // Whoever stands this far from the point of service is not at the head of the line.
  bool beyond_head(double to_pos_m) const;
  // Whether p_M stands on the line's side of the point of service (not behind the counter, where
  // the attendant stands).
  bool on_line_side(const Vec2& p_M) const;
  // Whether t stands ahead of the one in front (at f_M): in the line (usable, not off it), nearer
  // the point of service, on its side, and near the way there.
  bool ahead_of(const Track& t, const Vec2& f_M) const;
  // The nearest such track, seen at or after seen_since_s; nullptr when none.
  const Track* nearest_ahead(const Vec2& f_M, double seen_since_s) const;
  Command peek_step(double now_s, const Pose2& X_MR, double head_pan_rad, bool head_moving, Command c);
  // A look in progress: points the head at look_target_; true (and the drive phase again) once
  // look_frames people messages came after the head settled, or look_timeout_s passed.
  bool look_step(double now_s, const Pose2& X_MR, double head_pan_rad, bool head_moving, Command& c);

  BehaviorConfig cfg_;
  PersonalSpace ps_;
  ChainRules rules_;
  State state_ = State::kIdle;
  std::string detail_ = "idle";
  double state_since_s_ = 0.0;
  Pose2 pos_;
  int side_ = 1;
  Phase phase_ = Phase::kDrive;
  Pose2 goal_;
  bool goal_final_heading_ = true;
  std::vector<Pose2> waypoints_;  // before goal_ (detours)
  Vec2 look_target_;
  double look_started_s_ = 0.0;
  double look_ready_s_ = -1.0;
  int look_frames_ = 0;
  bool look_for_commit_ = false;
  bool look_at_end_ = false;      // the current look is at where the next person would stand
  bool was_look_at_end_ = false;  // the look just evaluated was
  bool committed_ = false;  // the final look before entering was done
  double planned_s_ = -1e9;  // when the current join pose was chosen
  std::vector<Track> tracks_;
  LineView view_;
  RangePoints ranges_;
  bool bumped_ = false;
  int people_ahead_ = 0;
  int replans_ = 0;
  std::vector<Vec2> given_up_M_;  // ways round given up: no later way round passes there
  int phantoms_dropped_ = 0;
  double last_pan_ = 0.0;
  double last_people_s_ = -1e9;  // stamp of the latest people message
  bool have_pose_ = false;
  // In line: the one in front and the question.
  std::optional<double> asked_s_;
  std::optional<double> front_still_since_s_;
  std::optional<Vec2> front_last_M_;
  std::optional<std::string> pending_say_;
  std::optional<double> blocked_since_s_;    // blocked (no progress) since; see kBlockedProgressM
  Vec2 blocked_from_M_{0.0, 0.0};            // where the robot stood when the block began
  std::optional<double> unblocked_since_s_;  // driving on unblocked since, while blocked_since_s_ runs
  std::optional<Vec2> blocked_goal_;  // the spot the robot was last blocked from while entering
  std::optional<Vec2> blocked_look_goal_;  // the goal it last looked from where it was blocked
  std::optional<Vec2> backoff_from_;       // backing off from an unseen blocker: where it started
  std::optional<Vec2> backoff_goal_;       // the goal it last backed off for
  std::string backoff_detail_;             // the detail before backing off, shown again after
  bool looked_down_line_ = false;          // nobody at the point of service: looked down the line
  bool to_empty_head_ = false;             // the goal is the head of a line with nobody seen in it
  int rounds_off_line_ = 0;                // ways round something off the line, for the current spot
  std::optional<std::pair<Vec2, Vec2>> counter_M_;  // a point of the counter's face and its normal
  mutable bool blocked_ = false;  // the last drive_to stopped for an obstacle
  // In line: stepping aside to look past the one in front.
  enum class Peek : std::uint8_t { kNone, kOut, kLook, kBack };
  Peek peek_ = Peek::kNone;
  Pose2 peek_from_;
  Pose2 peek_to_;
  Pose2 peek_front_;  // the one in front when the robot stepped aside
  std::uint32_t peek_front_id_ = 0;  // ... and their track (0: none matched)
  Vec2 peek_front_track_M_;          // ... where that track stood
  bool peek_broken_off_ = false;     // the one in front moved meanwhile
  std::uint32_t next_track_id_ = 1;
  // Stepping aside: the one in front has moved (or gone) since, by the sonar or their track;
  // back into line at once.
  bool front_moved_since_peek(const Pose2& X_MR) const;
  std::optional<double> last_peek_s_;
  bool peek_saw_left_ = false;  // the last look past the one in front saw the line ahead gone
  bool moving_up_ = false;
  bool backing_ = false;
};

// Poses of the robot over time, to place detections at their image's stamp.
class PoseHistory {
 public:
  explicit PoseHistory(double keep_s = 3.0) : keep_s_(keep_s) {}
  void add(double t_s, const Pose2& X_MR);
  // Interpolated (nearest at the ends); nullopt when empty.
  std::optional<Pose2> at(double t_s) const;

 private:
  double keep_s_;
  std::vector<std::pair<double, Pose2>> poses_;
};

}  // namespace lineup::line
