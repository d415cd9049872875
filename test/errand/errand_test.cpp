// The errand state machine (lineup::errand) against scripted inputs: the whole of Table 2, every
// failure path, the timeouts and cancel.
#include <catch2/catch.hpp>

#include <cmath>
#include <string>
#include <vector>

#include "lineup/errand/errand.hpp"

namespace le = lineup::errand;
using namespace std::chrono_literals;

namespace {

const char* owner_name(le::DriveOwner o) {
  switch (o) {
    case le::DriveOwner::kNone:
      return "NONE";
    case le::DriveOwner::kNavigator:
      return "NAVIGATOR";
    case le::DriveOwner::kStandInLine:
      return "STAND_IN_LINE";
  }
  return "?";
}

// Records every output, in order, as text ("drive NAVIGATOR", "nav go", "line start", ...), and
// keeps the last request of each kind.
struct Recorder : le::Outputs {
  std::vector<std::string> log;
  std::vector<le::Status> statuses;
  le::NavRequest nav;
  le::LineRequest line_req;
  le::SpeechRequest speech;
  le::DriveOwner owner = le::DriveOwner::kNone;
  int references = 0;

  void navigate(const le::NavRequest& r) override {
    nav = r;
    log.push_back(r.action == le::NavRequest::Action::kGo ? "nav go" : "nav cancel");
  }
  void line(const le::LineRequest& r) override {
    line_req = r;
    log.push_back(r.action == le::LineRequest::Action::kStart   ? "line start"
                  : r.action == le::LineRequest::Action::kLeave ? "line leave"
                                                                : "line cancel");
  }
  void speak(const le::SpeechRequest& r) override {
    speech = r;
    log.push_back(r.action == le::SpeechRequest::Action::kSay ? "say " + r.text : "speech cancel");
  }
  void select_drive(le::DriveOwner o) override {
    owner = o;
    log.push_back(std::string("drive ") + owner_name(o));
  }
  void take_cup_reference() override {
    ++references;
    log.push_back("cup reference");
  }
  void clear_bump() override { log.push_back("clear bump"); }
  void status(const le::Status& s) override { statuses.push_back(s); }

  // Log entries other than status, from index `from`.
  std::vector<std::string> since(std::size_t from) const {
    return {log.begin() + static_cast<std::ptrdiff_t>(std::min(from, log.size())), log.end()};
  }
  const le::Status& last() const { return statuses.back(); }
};

le::Config test_config() {
  le::Config c;
  c.approach_pose = {25.6, 12.5, M_PI / 2};
  c.point_of_service = {25.6, 14.0, M_PI};
  c.default_return_pose = le::Pose2{17.75, 1.6, M_PI / 2};
  c.nav_retries = 1;
  c.timeouts.going_to_counter = 100s;
  c.timeouts.finding_end_of_line = 50s;
  c.timeouts.in_line = 200s;
  c.timeouts.speech = 10s;
  c.timeouts.waiting_for_cup = 60s;
  c.timeouts.leaving_line = 20s;
  c.timeouts.returning = 100s;
  c.timeouts.response = 2s;
  return c;
}

struct Fixture {
  Recorder out;
  le::Errand errand;
  lineup::errand::Nanos now{0};

  explicit Fixture(le::Config c = test_config()) : errand(std::move(c), out) { errand.start(now); }

  void advance(lineup::errand::Nanos d) {
    now += d;
    errand.tick(now);
  }
  void nav(le::NavState s, double dist = -1.0, const std::string& reason = {}) {
    errand.on_nav({out.nav.goal_id, s, dist, reason}, now);
  }
  void line(le::LineState s, std::uint32_t ahead = 0, const std::string& detail = {}) {
    errand.on_line({out.line_req.task_id, s, ahead, detail}, now);
  }
  void speech(le::SpeechState s, const std::string& detail = {}) {
    errand.on_speech({out.speech.request_id, s, detail}, now);
  }
  void cup(bool present) { errand.on_cup({present, true}, now); }

  bool order(std::uint32_t id = 7, std::string phrase = {}) {
    le::Order o;
    o.order_id = id;
    o.phrase = std::move(phrase);
    return errand.order(o, now);
  }
  // Drives the errand up to the given step, the happy way.
  void run_to(le::Step target) {
    REQUIRE(order());
    if (target == le::Step::kGoingToCounter) return;
    advance(1s);
    nav(le::NavState::kActive, 10.0);
    advance(10s);
    nav(le::NavState::kSucceeded, 0.0);
    if (target == le::Step::kFindingEndOfLine) return;
    advance(1s);
    line(le::LineState::kSearching);
    advance(5s);
    line(le::LineState::kInLine, 2);
    if (target == le::Step::kInLine) return;
    advance(20s);
    line(le::LineState::kInLine, 1);
    advance(20s);
    line(le::LineState::kAtHead, 0);
    if (target == le::Step::kOrdering) return;
    advance(1s);
    speech(le::SpeechState::kStarted);
    advance(2s);
    speech(le::SpeechState::kFinished);
    if (target == le::Step::kWaitingForCup) return;
    advance(10s);
    cup(true);
    if (target == le::Step::kThanking) return;
    advance(2s);
    speech(le::SpeechState::kFinished);
    if (target == le::Step::kLeavingLine) return;
    advance(2s);
    line(le::LineState::kLeft);
    if (target == le::Step::kReturning) return;
    advance(30s);
    nav(le::NavState::kSucceeded, 0.0);
    if (target == le::Step::kAnnouncing) return;
    advance(2s);
    speech(le::SpeechState::kFinished);
  }
};

}  // namespace

TEST_CASE("the whole of Table 2: goals, tasks, speech and drive selections in order, then DONE") {
  Fixture f;
  REQUIRE(f.out.log == std::vector<std::string>{"drive NONE"});
  REQUIRE(f.out.last().phase == le::Phase::kIdle);
  // The cup camera is needed between errands and from ordering to the thanks, not otherwise.
  CHECK(f.errand.needs_cup_camera());

  std::vector<le::Phase> phases;
  auto note_phase = [&] {
    if (phases.empty() || phases.back() != f.out.last().phase) phases.push_back(f.out.last().phase);
  };
  note_phase();

  REQUIRE(f.order(7));
  note_phase();
  CHECK(f.out.last().order_id == 7);
  CHECK(f.out.nav.target.x_m == Approx(25.6));
  CHECK(f.out.nav.target.y_m == Approx(12.5));
  CHECK(f.out.nav.xy_tolerance_m == Approx(0.3));
  const auto first_goal = f.out.nav.goal_id;
  CHECK(first_goal != 0);
  CHECK_FALSE(f.errand.needs_cup_camera());

  f.advance(1s);
  f.nav(le::NavState::kAccepted);
  f.nav(le::NavState::kActive, 10.0);
  f.advance(5s);
  f.nav(le::NavState::kActive, 5.0);
  CHECK(f.out.last().progress == Approx(0.125).margin(0.01));  // half way to the counter
  f.advance(5s);
  f.nav(le::NavState::kSucceeded, 0.0);
  note_phase();
  CHECK(f.out.last().phase == le::Phase::kFindingEndOfLine);
  CHECK(f.out.line_req.action == le::LineRequest::Action::kStart);
  CHECK(f.out.line_req.point_of_service.x_m == Approx(25.6));
  CHECK(f.out.line_req.point_of_service.theta_rad == Approx(M_PI));

  f.line(le::LineState::kApproaching);
  f.line(le::LineState::kSearching);
  f.line(le::LineState::kJoining);
  CHECK(f.out.last().detail.find("JOINING") != std::string::npos);
  f.line(le::LineState::kInLine, 3);
  note_phase();
  CHECK(f.out.last().people_ahead == 3);
  CHECK_FALSE(f.errand.needs_cup_camera());
  const double p_in_line = f.out.last().progress;
  f.advance(30s);
  f.line(le::LineState::kInLine, 1);
  CHECK(f.out.last().people_ahead == 1);
  CHECK(f.out.last().progress > p_in_line);
  f.advance(30s);
  f.line(le::LineState::kAtHead, 0);
  note_phase();
  CHECK(f.out.speech.text == "Hello. One coffee, please.");
  f.speech(le::SpeechState::kQueued);
  f.speech(le::SpeechState::kStarted);
  CHECK(f.out.last().phase == le::Phase::kOrdering);  // waits for the end of the utterance
  CHECK(f.errand.needs_cup_camera());
  f.advance(3s);
  f.speech(le::SpeechState::kFinished);
  note_phase();
  f.advance(20s);
  f.cup(false);
  CHECK(f.out.last().phase == le::Phase::kWaitingForCup);
  CHECK(f.errand.needs_cup_camera());
  f.cup(true);
  CHECK(f.out.speech.text == "Thank you! Please put it on my tab.");
  CHECK(f.errand.needs_cup_camera());
  f.speech(le::SpeechState::kFinished);
  CHECK(f.out.line_req.action == le::LineRequest::Action::kLeave);
  note_phase();
  f.line(le::LineState::kLeft);
  CHECK(f.out.nav.target.x_m == Approx(17.75));  // the default return pose (no nav/pose heard)
  CHECK(f.out.nav.goal_id != first_goal);
  f.nav(le::NavState::kActive, 20.0);
  CHECK_FALSE(f.errand.needs_cup_camera());
  f.advance(60s);
  f.nav(le::NavState::kSucceeded, 0.0);
  CHECK(f.out.speech.text == "I am back with your coffee.");
  CHECK(f.out.last().phase == le::Phase::kReturning);
  f.speech(le::SpeechState::kFinished);
  note_phase();
  CHECK(f.out.last().phase == le::Phase::kDone);
  CHECK(f.out.last().progress == Approx(1.0));
  CHECK(f.out.last().detail == "delivered");
  CHECK_FALSE(f.errand.busy());
  CHECK(f.errand.needs_cup_camera());

  const std::vector<std::string> expected = {"drive NONE",
                                             "drive NAVIGATOR",
                                             "nav go",
                                             "drive STAND_IN_LINE",
                                             "line start",
                                             "cup reference",
                                             "say Hello. One coffee, please.",
                                             "say Thank you! Please put it on my tab.",
                                             "line leave",
                                             "drive NAVIGATOR",
                                             "nav go",
                                             "drive NONE",
                                             "say I am back with your coffee."};
  CHECK(f.out.log == expected);
  const std::vector<le::Phase> expected_phases = {le::Phase::kIdle,
                                                  le::Phase::kGoingToCounter,
                                                  le::Phase::kFindingEndOfLine,
                                                  le::Phase::kInLine,
                                                  le::Phase::kOrdering,
                                                  le::Phase::kWaitingForCup,
                                                  le::Phase::kReturning,
                                                  le::Phase::kDone};
  CHECK(phases == expected_phases);
  // Progress never goes backwards.
  for (std::size_t i = 1; i < f.out.statuses.size(); ++i) {
    if (f.out.statuses[i].order_id == 7 && f.out.statuses[i - 1].order_id == 7) {
      CHECK(f.out.statuses[i].progress >= f.out.statuses[i - 1].progress);
    }
  }
  // A new order is taken after DONE, once the cup is out of the holder.
  CHECK_FALSE(f.order(8));
  f.cup(false);
  CHECK(f.order(8));
}

TEST_CASE(
    "the order's own phrase, point of service and return pose are used; else where the order "
    "came") {
  Fixture f;
  f.errand.on_pose({3.0, 4.0, 0.5}, f.now);
  le::Order o;
  o.order_id = 11;
  o.item = "tea";
  o.point_of_service = le::Pose2{1.0, 2.0, 0.0};
  REQUIRE(f.errand.order(o, f.now));
  f.nav(le::NavState::kSucceeded);
  CHECK(f.out.line_req.point_of_service.x_m == Approx(1.0));
  f.line(le::LineState::kAtHead);
  CHECK(f.out.speech.text == "Hello. One tea, please.");
  f.speech(le::SpeechState::kFinished);
  f.cup(true);
  f.speech(le::SpeechState::kFinished);
  f.line(le::LineState::kLeft);
  // No return pose in the order: back to where the robot was when it got the order.
  CHECK(f.out.nav.target.x_m == Approx(3.0));
  CHECK(f.out.nav.target.y_m == Approx(4.0));

  Fixture g;
  le::Order p;
  p.order_id = 12;
  p.phrase = "A large black coffee, please.";
  p.return_pose = le::Pose2{9.0, 8.0, 0.0};
  REQUIRE(g.errand.order(p, g.now));
  g.nav(le::NavState::kSucceeded);
  g.line(le::LineState::kAtHead);
  CHECK(g.out.speech.text == "A large black coffee, please.");
  g.speech(le::SpeechState::kFinished);
  g.cup(true);
  g.speech(le::SpeechState::kFinished);
  g.line(le::LineState::kLeft);
  CHECK(g.out.nav.target.x_m == Approx(9.0));
}

TEST_CASE("orders are refused with a reason: busy, id 0, cup already aboard, no return pose") {
  Fixture f;
  CHECK_FALSE(f.order(0));
  CHECK(f.out.statuses[f.out.statuses.size() - 2].detail.find("non-zero") != std::string::npos);
  REQUIRE(f.order(5));
  const auto before = f.out.log.size();
  CHECK_FALSE(f.order(6));
  const auto& refusal = f.out.statuses[f.out.statuses.size() - 2];
  CHECK(refusal.order_id == 6);
  CHECK(refusal.phase == le::Phase::kFailed);
  CHECK(refusal.detail.find("busy with order 5") != std::string::npos);
  CHECK(f.out.last().order_id == 5);  // then the current errand's status again
  CHECK(f.out.last().phase == le::Phase::kGoingToCounter);
  CHECK(f.out.log.size() == before);  // nothing was sent for the refused order
  CHECK(f.order(5));                  // the current order again: only its status again
  CHECK(f.out.last().order_id == 5);
  CHECK(f.out.log.size() == before);

  Fixture g;
  g.cup(true);
  CHECK_FALSE(g.order(3));
  CHECK(g.out.statuses[g.out.statuses.size() - 2].detail.find("not empty") != std::string::npos);

  le::Config c = test_config();
  c.default_return_pose.reset();
  Fixture h(c);
  CHECK_FALSE(h.order(4));
  CHECK(h.out.statuses[h.out.statuses.size() - 2].detail.find("no return pose") !=
        std::string::npos);
  h.errand.on_pose({1.0, 1.0, 0.0}, h.now);
  CHECK(h.order(4));
}

TEST_CASE(
    "navigation failures: aborted (after one retry), rejected, cancelled by the navigator, no "
    "answer") {
  SECTION("aborted twice: one retry, then FAILED with the reason") {
    Fixture f;
    f.run_to(le::Step::kGoingToCounter);
    const auto g1 = f.out.nav.goal_id;
    f.nav(le::NavState::kAborted, -1, "path blocked");
    CHECK(f.out.nav.goal_id != g1);  // retried with a new goal id
    CHECK(f.out.last().phase == le::Phase::kGoingToCounter);
    CHECK(f.out.last().detail.find("trying again") != std::string::npos);
    f.nav(le::NavState::kAborted, -1, "path blocked");
    CHECK(f.out.last().phase == le::Phase::kFailed);
    CHECK(f.out.last().detail ==
          "failed in GOING_TO_COUNTER: navigation to the counter aborted: path blocked");
    CHECK(f.out.owner == le::DriveOwner::kNone);
  }
  SECTION("rejected") {
    Fixture f;
    f.run_to(le::Step::kGoingToCounter);
    f.nav(le::NavState::kRejected, -1, "goal in an obstacle");
    CHECK(f.out.last().phase == le::Phase::kFailed);
    CHECK(f.out.last().detail.find("rejected the goal to the counter: goal in an obstacle") !=
          std::string::npos);
  }
  SECTION("a status for another goal id is ignored") {
    Fixture f;
    f.run_to(le::Step::kGoingToCounter);
    f.errand.on_nav({f.out.nav.goal_id + 100, le::NavState::kAborted, -1, "not ours"}, f.now);
    CHECK(f.out.last().phase == le::Phase::kGoingToCounter);
  }
  SECTION(
      "the navigator never answers: FAILED after the response timeout, and the goal is cancelled") {
    Fixture f;
    f.run_to(le::Step::kGoingToCounter);
    f.advance(1s);
    CHECK(f.out.last().phase == le::Phase::kGoingToCounter);
    f.advance(1500ms);
    CHECK(f.out.last().phase == le::Phase::kFailed);
    CHECK(f.out.last().detail.find("did not answer goal") != std::string::npos);
    CHECK(f.out.log.back() == "nav cancel");
  }
  SECTION("returning: aborted without retries left fails, with the line already left") {
    le::Config c = test_config();
    c.nav_retries = 0;
    Fixture f(c);
    f.run_to(le::Step::kReturning);
    f.nav(le::NavState::kCancelled, -1, "operator");
    CHECK(f.out.last().phase == le::Phase::kFailed);
    CHECK(f.out.last().detail ==
          "failed in RETURNING: the navigator cancelled the goal to the return pose: operator");
  }
}

TEST_CASE(
    "line failures: FAILED, CANCELLED and LEFT unasked stop the errand; no answer times out") {
  SECTION("failed while finding the end of the line") {
    Fixture f;
    f.run_to(le::Step::kFindingEndOfLine);
    f.line(le::LineState::kFailed, 0, "no line direction");
    CHECK(f.out.last().phase == le::Phase::kFailed);
    CHECK(f.out.last().detail ==
          "failed in FINDING_END_OF_LINE: standing in line failed: no line direction");
    CHECK(f.out.owner == le::DriveOwner::kNone);
  }
  SECTION("cancelled by stand_in_line while in line") {
    Fixture f;
    f.run_to(le::Step::kInLine);
    f.line(le::LineState::kCancelled, 0, "bumped");
    CHECK(f.out.last().detail.find("stand_in_line cancelled the task: bumped") !=
          std::string::npos);
  }
  SECTION("left the line without LEAVE while waiting for the cup") {
    Fixture f;
    f.run_to(le::Step::kWaitingForCup);
    f.line(le::LineState::kLeft);
    CHECK(f.out.last().detail.find("left the line unasked") != std::string::npos);
  }
  SECTION("no answer to START") {
    Fixture f;
    f.run_to(le::Step::kFindingEndOfLine);
    f.advance(3s);
    CHECK(f.out.last().phase == le::Phase::kFailed);
    CHECK(f.out.last().detail.find("stand_in_line did not answer task") != std::string::npos);
    CHECK(f.out.log.back() == "line cancel");
  }
}

TEST_CASE(
    "speech: a failed order fails the errand; once the cup is aboard speech problems do not") {
  SECTION("the order cannot be said") {
    Fixture f;
    f.run_to(le::Step::kOrdering);
    f.speech(le::SpeechState::kFailed, "no audio device");
    CHECK(f.out.last().phase == le::Phase::kFailed);
    CHECK(f.out.last().detail ==
          "failed in ORDERING: could not place the order: speech failed: no audio device");
    CHECK(f.out.log.back() == "line cancel");  // the place in line is given up
  }
  SECTION("thanks and announcement fail: DONE anyway, with the notes") {
    Fixture f;
    f.run_to(le::Step::kThanking);
    f.speech(le::SpeechState::kCancelled);
    CHECK(f.out.line_req.action == le::LineRequest::Action::kLeave);
    f.line(le::LineState::kLeft);
    f.nav(le::NavState::kSucceeded);
    f.speech(le::SpeechState::kFailed, "busy");
    CHECK(f.out.last().phase == le::Phase::kDone);
    CHECK(f.out.last().detail ==
          "delivered (thanks not said (speech was cancelled); arrival not announced (speech "
          "failed: busy))");
  }
  SECTION("a speech status for another request is ignored") {
    Fixture f;
    f.run_to(le::Step::kOrdering);
    f.errand.on_speech({f.out.speech.request_id + 9, le::SpeechState::kFinished, {}}, f.now);
    CHECK(f.out.last().phase == le::Phase::kOrdering);
  }
}

TEST_CASE("every step times out after its own parameter, with the reason") {
  struct Case {
    le::Step step;
    lineup::errand::Nanos wait;
    std::string reason;
  };
  // test_config(): counter 100 s, end of line 50 s, in line 200 s, speech 10 s, cup 60 s.
  const std::vector<Case> cases = {
      {le::Step::kGoingToCounter, 101s,
       "failed in GOING_TO_COUNTER: not at the counter after 100 s"},
      {le::Step::kInLine, 201s, "failed in IN_LINE: not at the head of the line after 200 s"},
      {le::Step::kOrdering, 11s,
       "failed in ORDERING: the order was not said to the end after 10 s"},
      {le::Step::kWaitingForCup, 61s,
       "failed in WAITING_FOR_CUP: no cup/state from the cup detector after 60 s"},
      {le::Step::kReturning, 101s, "failed in RETURNING: not back after 100 s"},
  };
  for (const auto& c : cases) {
    INFO(le::to_string(c.step));
    Fixture f;
    f.run_to(c.step);
    REQUIRE(f.errand.step() == c.step);
    // Keep the navigator's answers coming so that only the step timeout can fire.
    if (c.step == le::Step::kGoingToCounter || c.step == le::Step::kReturning)
      f.nav(le::NavState::kActive, 5.0);
    f.advance(c.wait - 2s);
    CHECK(f.errand.step() == c.step);
    f.advance(2s);
    CHECK(f.out.last().phase == le::Phase::kFailed);
    CHECK(f.out.last().detail == c.reason);
    CHECK(f.out.owner == le::DriveOwner::kNone);
  }
  SECTION("finding the end of the line") {
    Fixture f;
    f.run_to(le::Step::kFindingEndOfLine);
    f.line(le::LineState::kSearching);
    f.advance(49s);
    CHECK(f.errand.step() == le::Step::kFindingEndOfLine);
    f.advance(2s);
    CHECK(f.out.last().detail ==
          "failed in FINDING_END_OF_LINE: end of the line not found after 50 s");
    CHECK(f.out.log.back() == "line cancel");
  }
  SECTION("waiting for the cup, with the detector heard") {
    Fixture f;
    f.run_to(le::Step::kWaitingForCup);
    f.cup(false);
    f.advance(61s);
    CHECK(f.out.last().detail == "failed in WAITING_FOR_CUP: no cup in the holder after 60 s");
  }
  SECTION(
      "thanks and the announcement time out: the utterances are cancelled, the errand goes on") {
    Fixture f;
    f.run_to(le::Step::kThanking);
    auto n = f.out.log.size();
    f.advance(11s);
    CHECK(f.out.since(n) == std::vector<std::string>{"speech cancel", "line leave"});
    f.line(le::LineState::kLeft);
    f.nav(le::NavState::kSucceeded);
    n = f.out.log.size();
    f.advance(11s);
    CHECK(f.out.since(n) == std::vector<std::string>{"speech cancel"});
    CHECK(f.out.last().phase == le::Phase::kDone);
    CHECK(f.out.last().detail ==
          "delivered (thanks not finished after 10 s; announcement not finished after 10 s)");
  }
  SECTION("stand_in_line does not confirm LEAVE: cancelled, and the robot goes back anyway") {
    Fixture f;
    f.run_to(le::Step::kLeavingLine);
    const auto n = f.out.log.size();
    f.advance(21s);
    CHECK(f.out.since(n) == std::vector<std::string>{"line cancel", "drive NAVIGATOR", "nav go"});
    CHECK(f.out.last().phase == le::Phase::kReturning);
    f.nav(le::NavState::kSucceeded);
    f.speech(le::SpeechState::kFinished);
    CHECK(f.out.last().detail == "delivered (stand_in_line did not confirm LEAVE after 20 s)");
  }
}

TEST_CASE("cancel stops everything: nav cancel, line cancel, speech cancel, drive NONE") {
  SECTION("while navigating to the counter") {
    Fixture f;
    f.run_to(le::Step::kGoingToCounter);
    f.nav(le::NavState::kActive, 10.0);
    const auto n = f.out.log.size();
    REQUIRE(f.errand.cancel(0, f.now));
    CHECK(f.out.since(n) == std::vector<std::string>{"drive NONE", "nav cancel"});
    CHECK(f.out.last().phase == le::Phase::kFailed);
    CHECK(f.out.last().detail == "cancelled in GOING_TO_COUNTER: cancelled by the user");
    // Later answers for the cancelled goal change nothing.
    f.nav(le::NavState::kCancelled);
    CHECK(f.out.last().detail == "cancelled in GOING_TO_COUNTER: cancelled by the user");
  }
  SECTION("while ordering: the line task and the utterance are cancelled") {
    Fixture f;
    f.run_to(le::Step::kOrdering);
    const auto n = f.out.log.size();
    REQUIRE(f.errand.cancel(7, f.now));
    CHECK(f.out.since(n) == std::vector<std::string>{"drive NONE", "line cancel", "speech cancel"});
  }
  SECTION("another order's id, or nothing running: no effect") {
    Fixture f;
    CHECK_FALSE(f.errand.cancel(0, f.now));
    f.run_to(le::Step::kInLine);
    CHECK_FALSE(f.errand.cancel(99, f.now));
    CHECK(f.errand.busy());
  }
  SECTION("shutdown cancels") {
    Fixture f;
    f.run_to(le::Step::kReturning);
    f.errand.shutdown(f.now);
    CHECK(f.out.last().detail == "cancelled in RETURNING: the errand component stopped");
    CHECK(f.out.owner == le::DriveOwner::kNone);
  }
}

TEST_CASE("a cup already reported before the wait counts; bad config is refused by field") {
  Fixture f;
  f.run_to(le::Step::kOrdering);
  f.cup(true);  // the attendant was quick
  f.speech(le::SpeechState::kFinished);
  CHECK(f.errand.step() == le::Step::kThanking);

  le::Config c = test_config();
  c.timeouts.speech = 0s;
  CHECK_THROWS_WITH(le::Errand(c, f.out), Catch::Contains("timeouts.speech"));
  c = test_config();
  c.approach_pose.x_m = NAN;
  CHECK_THROWS_WITH(le::Errand(c, f.out), Catch::Contains("approach_pose"));
}

TEST_CASE("a bump: reported, cleared once the panels have been released, the errand goes on", "[errand][bump]") {
  Fixture f;
  f.run_to(le::Step::kInLine);
  const std::string before = f.out.last().detail;
  const std::size_t mark = f.out.log.size();
  f.errand.on_bumpers(true, f.now);
  f.errand.on_base(true, f.now);
  CHECK(f.out.last().detail.find("bump 1 of at most 3") != std::string::npos);
  CHECK(f.errand.step() == le::Step::kInLine);
  f.advance(5s);  // still pressed: nothing cleared
  f.errand.on_bumpers(true, f.now);
  f.advance(1s);
  CHECK(f.out.since(mark).empty());
  f.errand.on_bumpers(false, f.now);  // released
  f.advance(1500ms);
  CHECK(f.out.since(mark).empty());  // not yet bump_release (2 s)
  f.advance(600ms);
  CHECK(f.out.since(mark) == std::vector<std::string>{"clear bump"});
  f.advance(500ms);  // not again within a second
  CHECK(f.out.since(mark).size() == 1);
  f.advance(600ms);  // the stop still on after a second: sent again
  CHECK(f.out.since(mark).size() == 2);
  f.errand.on_base(false, f.now);  // the base drives again
  CHECK(f.out.last().detail == before);
  f.advance(3s);
  CHECK(f.out.since(mark).size() == 2);
  CHECK(f.errand.step() == le::Step::kInLine);
}

TEST_CASE("a bump pressed again before release restarts the wait; too many bumps fail the errand", "[errand][bump]") {
  le::Config c = test_config();
  c.max_bumps = 2;
  Fixture f(c);
  f.run_to(le::Step::kGoingToCounter);
  f.nav(le::NavState::kActive, 10.0);
  for (int i = 1; i <= 2; ++i) {
    f.errand.on_bumpers(true, f.now);
    f.errand.on_base(true, f.now);
    f.errand.on_base(true, f.now);  // base/state repeats: the same bump
    CHECK(f.out.last().detail.find("bump " + std::to_string(i) + " of at most 2") != std::string::npos);
    f.errand.on_bumpers(false, f.now);
    f.advance(1s);
    f.errand.on_bumpers(true, f.now);  // pressed again: the wait starts over
    f.errand.on_bumpers(false, f.now);
    const std::size_t mark = f.out.log.size();
    f.advance(1500ms);
    CHECK(f.out.since(mark).empty());
    f.advance(600ms);
    CHECK(f.out.since(mark) == std::vector<std::string>{"clear bump"});
    f.errand.on_base(false, f.now);
  }
  f.errand.on_bumpers(true, f.now);
  f.errand.on_base(true, f.now);  // the third
  CHECK(f.errand.step() == le::Step::kFailed);
  CHECK(f.out.last().detail.find("bumped into something 3 times") != std::string::npos);
  CHECK(f.out.owner == le::DriveOwner::kNone);
}

TEST_CASE("bumps outside an errand are left to the base; a new order counts afresh", "[errand][bump]") {
  Fixture f;
  const std::size_t mark = f.out.log.size();
  f.errand.on_bumpers(false, f.now);
  f.errand.on_base(true, f.now);  // idle: not the errand's
  f.advance(5s);
  CHECK(f.out.since(mark).empty());
  f.errand.on_base(false, f.now);
  le::Config c = test_config();
  c.max_bumps = 1;
  Fixture g(c);
  g.run_to(le::Step::kGoingToCounter);
  g.errand.on_base(true, g.now);  // the one recovered from
  g.errand.on_base(false, g.now);
  REQUIRE(g.errand.cancel(0, g.now));
  REQUIRE(g.order(8));  // a new errand: its own count
  g.errand.on_base(true, g.now);
  CHECK(g.errand.step() == le::Step::kGoingToCounter);
  g.errand.on_base(false, g.now);
  g.errand.on_base(true, g.now);  // its second
  CHECK(g.errand.step() == le::Step::kFailed);
  CHECK(g.out.last().detail.find("(max_bumps 1)") != std::string::npos);
}

TEST_CASE("errand config refuses a negative max_bumps and a zero bump_release", "[errand][bump]") {
  Recorder out;
  le::Config c = test_config();
  c.max_bumps = -1;
  CHECK_THROWS_WITH(le::Errand(c, out), Catch::Contains("max_bumps"));
  c = test_config();
  c.timeouts.bump_release = 0s;
  CHECK_THROWS_WITH(le::Errand(c, out), Catch::Contains("bump_release"));
}
