#pragma once
// lineup::errand — the coffee errand of the paper's Table 2 as a state machine, without
// middleware. Inputs: the order, the navigator's, stand_in_line's and speech's status, the cup
// detector's state, the robot's pose and the clock. Outputs (through `Outputs`): navigation goals,
// line tasks, the drive selection, speech requests, a cup-reference request and the status.
//
// Steps (Step), and the phase of Table 2 each reports (Phase = msg ERRAND_PHASE_*):
//   idle                  IDLE
//   going_to_counter      GOING_TO_COUNTER     drive NAVIGATOR, goal: approach pose      (step 2)
//   finding_end_of_line   FINDING_END_OF_LINE  drive STAND_IN_LINE, line START           (3-4)
//   in_line               IN_LINE              line says IN_LINE                          (5)
//   ordering              ORDERING             line AT_HEAD: cup reference, say phrase    (6)
//   waiting_for_cup       WAITING_FOR_CUP      until cup_present                          (7)
//   thanking              WAITING_FOR_CUP      say thanks (and "put it on my tab")
//   leaving_line          RETURNING            line LEAVE, until LEFT                     (8)
//   returning             RETURNING            drive NAVIGATOR, goal: return pose
//   announcing            RETURNING            drive NONE, say arrival
//   done / failed         DONE / FAILED        drive NONE; failed: everything cancelled
// Every step has a timeout (Config::timeouts); the navigator and stand_in_line must answer a
// goal or task within `response`. Once the cup is aboard, speech and line problems no longer
// stop the errand (they are reported in the detail): bringing the cup back comes first.
// Bumps: the base latches its bump stop when a panel is pressed. During an errand the errand
// says so in the detail, and once every panel has been released for Config::bump_release it
// clears the stop (Outputs::clear_bump) so that the navigator or stand_in_line drive on; more
// than Config::max_bumps bumps in one errand fail it. Outside an errand the stop stays latched.
// No call blocks; time comes in as `now` and timeouts are checked in tick().

#include <chrono>
#include <cstdint>
#include <optional>
#include <string>

namespace lineup::errand {

using Nanos = std::chrono::nanoseconds;

struct Pose2 {
  double x_m = 0.0;
  double y_m = 0.0;
  double theta_rad = 0.0;  // counter-clockwise from +x
};

// Values equal msg::ERRAND_PHASE_*.
enum class Phase : std::uint8_t {
  kIdle = 0,
  kGoingToCounter = 1,
  kFindingEndOfLine = 2,
  kInLine = 3,
  kOrdering = 4,
  kWaitingForCup = 5,
  kReturning = 6,
  kDone = 7,
  kFailed = 8,
};

enum class Step : std::uint8_t {
  kIdle,
  kGoingToCounter,
  kFindingEndOfLine,
  kInLine,
  kOrdering,
  kWaitingForCup,
  kThanking,
  kLeavingLine,
  kReturning,
  kAnnouncing,
  kDone,
  kFailed,
};

// Values equal msg::NAV_STATE_*, LINE_STATE_*, SPEECH_STATE_*, VELOCITY_SOURCE_*.
enum class NavState : std::uint8_t {
  kNone = 0,
  kAccepted = 1,
  kActive = 2,
  kSucceeded = 3,
  kAborted = 4,
  kRejected = 5,
  kCancelled = 6,
};
enum class LineState : std::uint8_t {
  kIdle = 0,
  kApproaching = 1,
  kSearching = 2,
  kJoining = 3,
  kInLine = 4,
  kAtHead = 5,
  kLeft = 6,
  kFailed = 7,
  kCancelled = 8,
};
enum class SpeechState : std::uint8_t {
  kQueued = 1,
  kStarted = 2,
  kFinished = 3,
  kCancelled = 4,
  kFailed = 5
};
enum class DriveOwner : std::uint8_t { kNone = 0, kNavigator = 2, kStandInLine = 3 };

const char* to_string(Phase phase);
const char* to_string(Step step);
const char* to_string(LineState state);
Phase phase_of(Step step);

struct Order {
  std::uint32_t order_id = 0;  // non-zero
  std::string item = "coffee";
  std::string phrase;  // what to say at the counter; empty: Config::default_phrase
  // The head of the line; theta = direction in which the line forms (away from the counter).
  // Empty: Config::point_of_service.
  std::optional<Pose2> point_of_service;
  // Where to bring the cup. Empty: where the robot was when the order came (the last pose
  // given to on_pose), else Config::default_return_pose.
  std::optional<Pose2> return_pose;
};

struct NavUpdate {
  std::uint32_t goal_id = 0;
  NavState state = NavState::kNone;
  double distance_remaining_m = -1.0;  // < 0: unknown
  std::string reason;
};
struct LineUpdate {
  std::uint32_t task_id = 0;
  LineState state = LineState::kIdle;
  std::uint32_t people_ahead = 0;
  std::string detail;
};
struct SpeechUpdate {
  std::uint32_t request_id = 0;
  SpeechState state = SpeechState::kQueued;
  std::string detail;
};
struct CupUpdate {
  bool cup_present = false;
  bool reference_valid = false;
};

struct NavRequest {
  enum class Action : std::uint8_t { kGo, kCancel };
  Action action = Action::kGo;
  std::uint32_t goal_id = 0;
  Pose2 target;
  double xy_tolerance_m = 0.0;
  double yaw_tolerance_rad = 0.0;
  double max_v_mps = 0.0;  // 0: the navigator's default
};
struct LineRequest {
  enum class Action : std::uint8_t { kStart, kCancel, kLeave };
  Action action = Action::kStart;
  std::uint32_t task_id = 0;
  Pose2 point_of_service;
};
struct SpeechRequest {
  enum class Action : std::uint8_t { kSay, kCancel };
  Action action = Action::kSay;
  std::uint32_t request_id = 0;
  std::string text;
};

struct Status {
  std::uint32_t order_id = 0;
  Phase phase = Phase::kIdle;
  Step step = Step::kIdle;
  double progress = 0.0;  // 0..1 over the whole errand
  std::uint32_t people_ahead = 0;
  std::string detail;
};

// Where the errand's requests go: the component publishes them, tests record them. Calls come
// in the order the errand makes them (the drive selection before the goal it is for).
class Outputs {
 public:
  virtual ~Outputs() = default;
  virtual void navigate(const NavRequest& request) = 0;
  virtual void line(const LineRequest& request) = 0;
  virtual void speak(const SpeechRequest& request) = 0;
  virtual void select_drive(DriveOwner owner) = 0;
  virtual void take_cup_reference() = 0;
  // Clears the base's latched bump stop (base/clear_bump), sent once the panels are released.
  virtual void clear_bump() = 0;
  // On every change of step, detail or people ahead, and when progress moves by >= 1 %.
  virtual void status(const Status& status) = 0;
};

struct Timeouts {
  Nanos going_to_counter = std::chrono::minutes(15);
  Nanos finding_end_of_line = std::chrono::minutes(5);
  Nanos in_line = std::chrono::minutes(30);
  Nanos speech = std::chrono::seconds(60);  // each utterance, until it is finished
  Nanos waiting_for_cup = std::chrono::minutes(5);
  Nanos leaving_line = std::chrono::seconds(60);
  Nanos returning = std::chrono::minutes(15);
  Nanos response = std::chrono::seconds(5);  // navigator / stand_in_line answer a goal / task
  // A bump: every panel released this long before the base's stop is cleared.
  Nanos bump_release = std::chrono::seconds(2);
};

struct Config {
  Pose2 approach_pose;     // map frame: where the navigator takes the robot near the counter
  Pose2 point_of_service;  // the head of the line; theta = direction the line forms
  std::optional<Pose2> default_return_pose;
  double xy_tolerance_m = 0.3;
  double yaw_tolerance_rad = 0.35;
  double max_v_mps = 0.0;  // 0: the navigator's default
  int nav_retries = 1;     // an aborted goal is sent again this many times
  int max_bumps = 3;       // bumps in one errand that are recovered from; one more fails it
  Timeouts timeouts;
  std::string default_phrase = "Hello. One {item}, please.";  // {item}: the order's item
  std::string thanks_text = "Thank you! Please put it on my tab.";
  std::string arrival_text = "I am back with your {item}.";
  std::uint32_t id_base = 0x45520000u;  // first goal / task / speech id (ids grow from here)

  // Throws std::invalid_argument naming the field.
  void validate() const;
};

class Errand {
 public:
  Errand(Config config, Outputs& outputs);

  // Publishes the idle state (drive NONE, status IDLE).
  void start(Nanos now);
  // Takes an order. Refused (false) when busy, when order_id is 0, when the holder already holds
  // a cup, or when there is no return pose: the refusal goes out as a FAILED status for that
  // order_id, followed by the current status again. The current order sent again (same
  // order_id) only repeats its status.
  bool order(const Order& order, Nanos now);
  // Cancels the current order (order_id 0: whichever it is). False when there is none.
  bool cancel(std::uint32_t order_id, Nanos now, const std::string& why = "cancelled by the user");
  void on_nav(const NavUpdate& update, Nanos now);
  void on_line(const LineUpdate& update, Nanos now);
  void on_speech(const SpeechUpdate& update, Nanos now);
  void on_cup(const CupUpdate& update, Nanos now);
  void on_pose(const Pose2& X_MR, Nanos now);
  // base/state: the base stands still for a bump (a panel pressed or the bump stop latched).
  void on_base(bool bump_stop, Nanos now);
  // base/bumpers: whether any panel is pressed now.
  void on_bumpers(bool any_pressed, Nanos now);
  // Checks the timeouts. Call it regularly (the component: a few times per second).
  void tick(Nanos now);
  // The component stops: everything running is cancelled and the order fails.
  void shutdown(Nanos now);

  const Status& status() const { return status_; }
  Step step() const { return step_; }
  bool busy() const;
  // Whether the errand needs to know about the cup holder now: between errands (an order is
  // refused while the holder is not empty) and from ordering until the cup has been thanked for.
  // The component asks the cup camera for images then (camera/cup/demand), none otherwise.
  bool needs_cup_camera() const;

 private:
  enum class Pending : std::uint8_t { kNone, kNav, kLine };
  void enter(Step step, Nanos now, std::string detail);
  void fail(Nanos now, const std::string& reason);
  void stop_everything();
  void send_goal(const Pose2& target, Nanos now);
  void say(const std::string& text, Nanos now);
  void after_thanks(Nanos now, const std::string& note);
  void after_leaving(Nanos now, const std::string& note);
  void after_announcement(Nanos now, const std::string& note);
  void publish_status(bool force);
  void set_progress(double p);
  Nanos timeout_of(Step step) const;
  std::string fill(const std::string& text) const;
  std::uint32_t next_id();

  Config config_;
  Outputs& out_;
  Status status_;
  Status published_;
  bool have_published_ = false;
  Step step_ = Step::kIdle;
  Nanos step_started_{0};
  Order order_;
  Pose2 return_pose_;
  std::optional<Pose2> last_pose_;
  std::optional<CupUpdate> last_cup_;
  std::uint32_t ids_ = 0;
  // The request the current step waits for.
  std::uint32_t goal_id_ = 0;  // nav goal in flight (0: none)
  bool goal_answered_ = false;
  int goal_retries_left_ = 0;
  Pose2 goal_target_;
  double goal_first_distance_m_ = -1.0;
  std::uint32_t task_id_ = 0;  // line task in place (0: none)
  bool task_answered_ = false;
  std::uint32_t max_people_ahead_ = 0;
  std::uint32_t speech_id_ = 0;  // utterance in flight (0: none)
  Nanos request_sent_{0};
  std::string note_;  // remarks carried to the final detail (e.g. a failed announcement)
  // Bumps of the current errand.
  int bumps_ = 0;
  bool bump_active_ = false;              // the base stands for a bump; not cleared yet
  bool bumpers_heard_ = false;
  std::optional<Nanos> released_since_;   // every panel released since then
  std::optional<Nanos> clear_sent_;       // the last base/clear_bump sent
  std::string detail_before_bump_;
};

}  // namespace lineup::errand
