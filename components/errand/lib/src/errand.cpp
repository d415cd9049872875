#include "lineup/errand/errand.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <stdexcept>

namespace lineup::errand {

namespace {

// Share of the whole errand at the start and end of each step.
struct Span {
  double from, to;
};
Span span_of(Step s) {
  switch (s) {
    case Step::kIdle:
      return {0.0, 0.0};
    case Step::kGoingToCounter:
      return {0.0, 0.25};
    case Step::kFindingEndOfLine:
      return {0.25, 0.35};
    case Step::kInLine:
      return {0.35, 0.55};
    case Step::kOrdering:
      return {0.55, 0.62};
    case Step::kWaitingForCup:
      return {0.62, 0.70};
    case Step::kThanking:
      return {0.70, 0.73};
    case Step::kLeavingLine:
      return {0.73, 0.75};
    case Step::kReturning:
      return {0.75, 0.97};
    case Step::kAnnouncing:
      return {0.97, 1.0};
    case Step::kDone:
      return {1.0, 1.0};
    case Step::kFailed:
      return {0.0, 0.0};
  }
  return {0.0, 0.0};
}

double seconds(Nanos d) { return std::chrono::duration<double>(d).count(); }

std::string secs_text(Nanos d) {
  const double s = seconds(d);
  char buf[32];
  std::snprintf(buf, sizeof buf, s == std::floor(s) ? "%.0f s" : "%.1f s", s);
  return buf;
}

bool finite(const Pose2& p) {
  return std::isfinite(p.x_m) && std::isfinite(p.y_m) && std::isfinite(p.theta_rad);
}

}  // namespace

const char* to_string(Phase p) {
  switch (p) {
    case Phase::kIdle:
      return "IDLE";
    case Phase::kGoingToCounter:
      return "GOING_TO_COUNTER";
    case Phase::kFindingEndOfLine:
      return "FINDING_END_OF_LINE";
    case Phase::kInLine:
      return "IN_LINE";
    case Phase::kOrdering:
      return "ORDERING";
    case Phase::kWaitingForCup:
      return "WAITING_FOR_CUP";
    case Phase::kReturning:
      return "RETURNING";
    case Phase::kDone:
      return "DONE";
    case Phase::kFailed:
      return "FAILED";
  }
  return "?";
}

const char* to_string(Step s) {
  switch (s) {
    case Step::kIdle:
      return "idle";
    case Step::kGoingToCounter:
      return "going_to_counter";
    case Step::kFindingEndOfLine:
      return "finding_end_of_line";
    case Step::kInLine:
      return "in_line";
    case Step::kOrdering:
      return "ordering";
    case Step::kWaitingForCup:
      return "waiting_for_cup";
    case Step::kThanking:
      return "thanking";
    case Step::kLeavingLine:
      return "leaving_line";
    case Step::kReturning:
      return "returning";
    case Step::kAnnouncing:
      return "announcing";
    case Step::kDone:
      return "done";
    case Step::kFailed:
      return "failed";
  }
  return "?";
}

const char* to_string(LineState s) {
  switch (s) {
    case LineState::kIdle:
      return "IDLE";
    case LineState::kApproaching:
      return "APPROACHING";
    case LineState::kSearching:
      return "SEARCHING";
    case LineState::kJoining:
      return "JOINING";
    case LineState::kInLine:
      return "IN_LINE";
    case LineState::kAtHead:
      return "AT_HEAD";
    case LineState::kLeft:
      return "LEFT";
    case LineState::kFailed:
      return "FAILED";
    case LineState::kCancelled:
      return "CANCELLED";
  }
  return "?";
}

Phase phase_of(Step s) {
  switch (s) {
    case Step::kIdle:
      return Phase::kIdle;
    case Step::kGoingToCounter:
      return Phase::kGoingToCounter;
    case Step::kFindingEndOfLine:
      return Phase::kFindingEndOfLine;
    case Step::kInLine:
      return Phase::kInLine;
    case Step::kOrdering:
      return Phase::kOrdering;
    case Step::kWaitingForCup:
    case Step::kThanking:
      return Phase::kWaitingForCup;
    case Step::kLeavingLine:
    case Step::kReturning:
    case Step::kAnnouncing:
      return Phase::kReturning;
    case Step::kDone:
      return Phase::kDone;
    case Step::kFailed:
      return Phase::kFailed;
  }
  return Phase::kFailed;
}

void Config::validate() const {
  auto bad = [](const std::string& field, const std::string& why) {
    throw std::invalid_argument("errand config: " + field + " " + why);
  };
  if (!finite(approach_pose)) bad("approach_pose", "must be finite");
  if (!finite(point_of_service)) bad("point_of_service", "must be finite");
  if (default_return_pose && !finite(*default_return_pose))
    bad("default_return_pose", "must be finite");
  if (!(xy_tolerance_m > 0.0)) bad("xy_tolerance_m", "must be > 0");
  if (!(max_v_mps >= 0.0)) bad("max_v_mps", "must be >= 0");
  if (nav_retries < 0) bad("nav_retries", "must be >= 0");
  if (max_bumps < 0) bad("max_bumps", "must be >= 0");
  const std::pair<const char*, Nanos> ts[] = {{"going_to_counter", timeouts.going_to_counter},
                                              {"finding_end_of_line", timeouts.finding_end_of_line},
                                              {"in_line", timeouts.in_line},
                                              {"speech", timeouts.speech},
                                              {"waiting_for_cup", timeouts.waiting_for_cup},
                                              {"leaving_line", timeouts.leaving_line},
                                              {"returning", timeouts.returning},
                                              {"response", timeouts.response},
                                              {"bump_release", timeouts.bump_release}};
  for (const auto& [name, d] : ts) {
    if (d <= Nanos(0)) bad(std::string("timeouts.") + name, "must be > 0");
  }
  if (default_phrase.empty()) bad("default_phrase", "must not be empty");
  if (id_base == 0) bad("id_base", "must be non-zero");
}

Errand::Errand(Config config, Outputs& outputs) : config_(std::move(config)), out_(outputs) {
  config_.validate();
  ids_ = config_.id_base;
}

bool Errand::busy() const {
  return step_ != Step::kIdle && step_ != Step::kDone && step_ != Step::kFailed;
}

bool Errand::needs_cup_camera() const {
  return !busy() || step_ == Step::kOrdering || step_ == Step::kWaitingForCup || step_ == Step::kThanking;
}

std::uint32_t Errand::next_id() {
  if (++ids_ == 0) ids_ = 1;
  return ids_;
}

std::string Errand::fill(const std::string& text) const {
  std::string out = text;
  const std::string key = "{item}";
  for (auto pos = out.find(key); pos != std::string::npos;
       pos = out.find(key, pos + order_.item.size())) {
    out.replace(pos, key.size(), order_.item);
  }
  return out;
}

Nanos Errand::timeout_of(Step s) const {
  const auto& t = config_.timeouts;
  switch (s) {
    case Step::kGoingToCounter:
      return t.going_to_counter;
    case Step::kFindingEndOfLine:
      return t.finding_end_of_line;
    case Step::kInLine:
      return t.in_line;
    case Step::kOrdering:
    case Step::kThanking:
    case Step::kAnnouncing:
      return t.speech;
    case Step::kWaitingForCup:
      return t.waiting_for_cup;
    case Step::kLeavingLine:
      return t.leaving_line;
    case Step::kReturning:
      return t.returning;
    default:
      return Nanos::max();
  }
}

void Errand::start(Nanos now) {
  (void)now;
  out_.select_drive(DriveOwner::kNone);
  status_ = Status{};
  status_.detail = "waiting for an order";
  publish_status(true);
}

void Errand::set_progress(double p) { status_.progress = std::clamp(p, 0.0, 1.0); }

void Errand::publish_status(bool force) {
  const bool changed = !have_published_ || status_.order_id != published_.order_id ||
                       status_.step != published_.step || status_.detail != published_.detail ||
                       status_.people_ahead != published_.people_ahead ||
                       std::abs(status_.progress - published_.progress) >= 0.01 ||
                       (status_.progress == 1.0 && published_.progress != 1.0);
  if (!force && !changed) return;
  out_.status(status_);
  published_ = status_;
  have_published_ = true;
}

void Errand::enter(Step s, Nanos now, std::string detail) {
  step_ = s;
  step_started_ = now;
  status_.step = s;
  status_.phase = phase_of(s);
  status_.detail = std::move(detail);
  if (s != Step::kFailed) set_progress(std::max(status_.progress, span_of(s).from));
  publish_status(false);
}

void Errand::send_goal(const Pose2& target, Nanos now) {
  goal_id_ = next_id();
  goal_answered_ = false;
  goal_target_ = target;
  goal_first_distance_m_ = -1.0;
  request_sent_ = now;
  NavRequest r;
  r.action = NavRequest::Action::kGo;
  r.goal_id = goal_id_;
  r.target = target;
  r.xy_tolerance_m = config_.xy_tolerance_m;
  r.yaw_tolerance_rad = config_.yaw_tolerance_rad;
  r.max_v_mps = config_.max_v_mps;
  out_.navigate(r);
}

void Errand::say(const std::string& text, Nanos now) {
  speech_id_ = next_id();
  request_sent_ = now;
  out_.speak({SpeechRequest::Action::kSay, speech_id_, text});
}

bool Errand::order(const Order& o, Nanos now) {
  auto refuse = [&](const std::string& why) {
    Status s;
    s.order_id = o.order_id;
    s.phase = Phase::kFailed;
    s.step = Step::kFailed;
    s.detail = "order refused: " + why;
    out_.status(s);
    if (have_published_) out_.status(status_);  // the current state again (latched topics)
    return false;
  };
  if (o.order_id == 0) return refuse("order_id must be non-zero");
  if (busy() && o.order_id == status_.order_id) {  // the same order again (a client's resend)
    out_.status(status_);
    return true;
  }
  if (busy()) return refuse("busy with order " + std::to_string(status_.order_id));
  if (o.point_of_service && !finite(*o.point_of_service))
    return refuse("point_of_service is not finite");
  if (last_cup_ && last_cup_->cup_present) return refuse("the cup holder is not empty");
  std::optional<Pose2> back = o.return_pose;
  if (back && !finite(*back)) return refuse("return_pose is not finite");
  if (!back) back = last_pose_;
  if (!back) back = config_.default_return_pose;
  if (!back)
    return refuse("no return pose: none in the order, no nav/pose yet, no default_return_place");

  order_ = o;
  if (order_.item.empty()) order_.item = "coffee";
  if (!order_.point_of_service) order_.point_of_service = config_.point_of_service;
  return_pose_ = *back;
  goal_id_ = task_id_ = speech_id_ = 0;
  goal_retries_left_ = config_.nav_retries;
  max_people_ahead_ = 0;
  note_.clear();
  bumps_ = 0;
  bump_active_ = false;
  clear_sent_.reset();
  status_ = Status{};
  status_.order_id = o.order_id;
  have_published_ = false;
  out_.select_drive(DriveOwner::kNavigator);
  send_goal(config_.approach_pose, now);
  enter(Step::kGoingToCounter, now, "navigating to the counter");
  return true;
}

void Errand::stop_everything() {
  out_.select_drive(DriveOwner::kNone);
  if (goal_id_ != 0) {
    NavRequest r;
    r.action = NavRequest::Action::kCancel;
    r.goal_id = goal_id_;
    out_.navigate(r);
    goal_id_ = 0;
  }
  if (task_id_ != 0) {
    out_.line({LineRequest::Action::kCancel, task_id_, *order_.point_of_service});
    task_id_ = 0;
  }
  if (speech_id_ != 0) {
    out_.speak({SpeechRequest::Action::kCancel, speech_id_, {}});
    speech_id_ = 0;
  }
}

void Errand::fail(Nanos now, const std::string& reason) {
  stop_everything();
  enter(Step::kFailed, now, "failed in " + std::string(to_string(phase_of(step_))) + ": " + reason);
}

bool Errand::cancel(std::uint32_t order_id, Nanos now, const std::string& why) {
  if (!busy() || (order_id != 0 && order_id != status_.order_id)) return false;
  stop_everything();
  enter(Step::kFailed, now, "cancelled in " + std::string(to_string(status_.phase)) + ": " + why);
  return true;
}

void Errand::shutdown(Nanos now) {
  if (busy()) cancel(0, now, "the errand component stopped");
  out_.select_drive(DriveOwner::kNone);
}

void Errand::on_pose(const Pose2& X_MR, Nanos) {
  if (finite(X_MR)) last_pose_ = X_MR;
}

void Errand::on_bumpers(bool any_pressed, Nanos now) {
  bumpers_heard_ = true;
  if (any_pressed) {
    released_since_.reset();
  } else if (!released_since_) {
    released_since_ = now;
  }
}

void Errand::on_base(bool bump_stop, Nanos now) {
  if (!bump_stop) {
    if (bump_active_) {
      bump_active_ = false;
      clear_sent_.reset();
      if (busy()) {
        status_.detail = detail_before_bump_;
        publish_status(false);
      }
    }
    return;
  }
  if (!busy() || bump_active_) return;
  bump_active_ = true;
  clear_sent_.reset();
  ++bumps_;
  if (bumps_ > config_.max_bumps) {
    bump_active_ = false;
    fail(now, "bumped into something " + std::to_string(bumps_) + " times (max_bumps " +
                  std::to_string(config_.max_bumps) + ")");
    return;
  }
  detail_before_bump_ = status_.detail;
  status_.detail = "bump " + std::to_string(bumps_) + " of at most " + std::to_string(config_.max_bumps) +
                   ": the base stopped; going on once the panels have been released for " +
                   secs_text(config_.timeouts.bump_release) +
                   (bumpers_heard_ ? "" : " (no base/bumpers heard yet)");
  publish_status(false);
}

void Errand::on_cup(const CupUpdate& u, Nanos now) {
  last_cup_ = u;
  if (step_ == Step::kWaitingForCup && u.cup_present) {
    set_progress(span_of(Step::kThanking).from);
    enter(Step::kThanking, now, "cup received; thanking the attendant");
    say(fill(config_.thanks_text), now);
  }
}

void Errand::on_nav(const NavUpdate& u, Nanos now) {
  if (goal_id_ == 0 || u.goal_id != goal_id_) return;  // not the goal in flight
  const bool to_counter = step_ == Step::kGoingToCounter;
  if (!to_counter && step_ != Step::kReturning) return;
  const std::string where = to_counter ? "the counter" : "the return pose";
  switch (u.state) {
    case NavState::kNone:
      return;
    case NavState::kAccepted:
    case NavState::kActive: {
      goal_answered_ = true;
      if (u.distance_remaining_m >= 0.0) {
        if (goal_first_distance_m_ < 0.0)
          goal_first_distance_m_ = std::max(u.distance_remaining_m, 0.1);
        const double done =
            1.0 - std::clamp(u.distance_remaining_m / goal_first_distance_m_, 0.0, 1.0);
        const Span sp = span_of(step_);
        set_progress(std::max(status_.progress, sp.from + done * (sp.to - sp.from)));
        publish_status(false);
      }
      return;
    }
    case NavState::kSucceeded: {
      goal_id_ = 0;
      if (to_counter) {
        task_id_ = next_id();
        task_answered_ = false;
        request_sent_ = now;
        out_.select_drive(DriveOwner::kStandInLine);
        out_.line({LineRequest::Action::kStart, task_id_, *order_.point_of_service});
        enter(Step::kFindingEndOfLine, now, "at the counter; looking for the end of the line");
      } else {
        out_.select_drive(DriveOwner::kNone);
        set_progress(span_of(Step::kAnnouncing).from);
        enter(Step::kAnnouncing, now, "arrived; announcing");
        say(fill(config_.arrival_text), now);
      }
      return;
    }
    case NavState::kAborted:
      if (goal_retries_left_ > 0) {
        --goal_retries_left_;
        send_goal(goal_target_, now);
        status_.detail = "navigation to " + where + " aborted (" + u.reason + "); trying again";
        publish_status(false);
        return;
      }
      goal_id_ = 0;
      fail(now, "navigation to " + where + " aborted: " + u.reason);
      return;
    case NavState::kRejected:
      goal_id_ = 0;
      fail(now, "the navigator rejected the goal to " + where + ": " + u.reason);
      return;
    case NavState::kCancelled:
      goal_id_ = 0;
      fail(now, "the navigator cancelled the goal to " + where +
                    (u.reason.empty() ? "" : ": " + u.reason));
      return;
  }
}

void Errand::on_line(const LineUpdate& u, Nanos now) {
  if (task_id_ == 0 || u.task_id != task_id_) return;
  task_answered_ = true;
  const bool in_line_steps = step_ == Step::kFindingEndOfLine || step_ == Step::kInLine ||
                             step_ == Step::kOrdering || step_ == Step::kWaitingForCup;
  if (step_ == Step::kLeavingLine) {
    if (u.state == LineState::kLeft) {
      task_id_ = 0;
      after_leaving(now, "");
    } else if (u.state == LineState::kFailed || u.state == LineState::kCancelled) {
      task_id_ = 0;
      after_leaving(
          now, std::string("stand_in_line ") + to_string(u.state) + " on LEAVE (" + u.detail + ")");
    }
    return;
  }
  if (!in_line_steps) return;
  status_.people_ahead = u.people_ahead;
  switch (u.state) {
    case LineState::kIdle:
    case LineState::kApproaching:
    case LineState::kSearching:
    case LineState::kJoining:
      if (step_ == Step::kFindingEndOfLine) {
        status_.detail = std::string("finding the end of the line (") + to_string(u.state) + ")";
      }
      publish_status(false);
      return;
    case LineState::kInLine: {
      max_people_ahead_ = std::max(max_people_ahead_, u.people_ahead);
      if (step_ == Step::kFindingEndOfLine) {
        enter(Step::kInLine, now, "in line");
      }
      if (step_ == Step::kInLine) {
        const Span sp = span_of(Step::kInLine);
        const double moved = max_people_ahead_ == 0 ? 0.0
                                                    : 1.0 - static_cast<double>(u.people_ahead) /
                                                                (max_people_ahead_ + 1.0);
        set_progress(std::max(status_.progress, sp.from + moved * (sp.to - sp.from)));
        status_.detail = "in line, " + std::to_string(u.people_ahead) + " ahead";
      }
      publish_status(false);
      return;
    }
    case LineState::kAtHead:
      if (step_ == Step::kFindingEndOfLine || step_ == Step::kInLine) {
        status_.people_ahead = 0;
        set_progress(span_of(Step::kOrdering).from);
        out_.take_cup_reference();
        enter(Step::kOrdering, now, "at the head of the line; ordering");
        say(order_.phrase.empty() ? fill(config_.default_phrase) : order_.phrase, now);
      }
      return;
    case LineState::kLeft:
      task_id_ = 0;
      fail(now, "stand_in_line left the line unasked" + (u.detail.empty() ? "" : ": " + u.detail));
      return;
    case LineState::kFailed:
      task_id_ = 0;
      fail(now, "standing in line failed: " + u.detail);
      return;
    case LineState::kCancelled:
      task_id_ = 0;
      fail(now, "stand_in_line cancelled the task" + (u.detail.empty() ? "" : ": " + u.detail));
      return;
  }
}

void Errand::on_speech(const SpeechUpdate& u, Nanos now) {
  if (speech_id_ == 0 || u.request_id != speech_id_) return;
  const bool finished = u.state == SpeechState::kFinished;
  const bool broken = u.state == SpeechState::kFailed || u.state == SpeechState::kCancelled;
  if (!finished && !broken) return;
  speech_id_ = 0;
  const std::string why =
      std::string(u.state == SpeechState::kFailed ? "failed" : "was cancelled") +
      (u.detail.empty() ? "" : ": " + u.detail);
  switch (step_) {
    case Step::kOrdering:
      if (broken) {
        fail(now, "could not place the order: speech " + why);
        return;
      }
      set_progress(span_of(Step::kWaitingForCup).from);
      enter(Step::kWaitingForCup, now, "order placed; waiting for the cup");
      if (last_cup_ && last_cup_->cup_present) on_cup(*last_cup_, now);
      return;
    case Step::kThanking:
      after_thanks(now, finished ? "" : "thanks not said (speech " + why + ")");
      return;
    case Step::kAnnouncing:
      after_announcement(now, finished ? "" : "arrival not announced (speech " + why + ")");
      return;
    default:
      return;
  }
}

void Errand::after_thanks(Nanos now, const std::string& note) {
  if (!note.empty()) note_ += (note_.empty() ? "" : "; ") + note;
  set_progress(span_of(Step::kLeavingLine).from);
  request_sent_ = now;
  out_.line({LineRequest::Action::kLeave, task_id_, *order_.point_of_service});
  enter(Step::kLeavingLine, now, "leaving the line");
}

void Errand::after_leaving(Nanos now, const std::string& note) {
  if (!note.empty()) note_ += (note_.empty() ? "" : "; ") + note;
  goal_retries_left_ = config_.nav_retries;
  out_.select_drive(DriveOwner::kNavigator);
  send_goal(return_pose_, now);
  set_progress(span_of(Step::kReturning).from);
  enter(Step::kReturning, now, "bringing the " + order_.item + " back");
}

void Errand::after_announcement(Nanos now, const std::string& note) {
  if (!note.empty()) note_ += (note_.empty() ? "" : "; ") + note;
  set_progress(1.0);
  enter(Step::kDone, now, "delivered" + (note_.empty() ? std::string() : " (" + note_ + ")"));
}

void Errand::tick(Nanos now) {
  if (!busy()) return;
  // A bump: clear the base's stop once the panels have been released long enough (again every
  // second until base/state says the stop is off).
  if (bump_active_ && released_since_ && now - *released_since_ >= config_.timeouts.bump_release &&
      (!clear_sent_ || now - *clear_sent_ >= std::chrono::seconds(1))) {
    clear_sent_ = now;
    out_.clear_bump();
  }
  // The navigator and stand_in_line must answer within `response`.
  if (goal_id_ != 0 && !goal_answered_ && now - request_sent_ > config_.timeouts.response) {
    const std::string id = std::to_string(goal_id_);
    fail(now, "the navigator did not answer goal " + id + " within " +
                  secs_text(config_.timeouts.response));
    return;
  }
  if (step_ == Step::kFindingEndOfLine && task_id_ != 0 && !task_answered_ &&
      now - request_sent_ > config_.timeouts.response) {
    const std::string id = std::to_string(task_id_);
    fail(now, "stand_in_line did not answer task " + id + " within " +
                  secs_text(config_.timeouts.response));
    return;
  }
  const Nanos limit = timeout_of(step_);
  if (now - step_started_ <= limit) return;
  const std::string after = " after " + secs_text(limit);
  switch (step_) {
    case Step::kThanking:
      out_.speak({SpeechRequest::Action::kCancel, speech_id_, {}});
      speech_id_ = 0;
      after_thanks(now, "thanks not finished" + after);
      return;
    case Step::kLeavingLine:
      out_.line({LineRequest::Action::kCancel, task_id_, *order_.point_of_service});
      task_id_ = 0;
      after_leaving(now, "stand_in_line did not confirm LEAVE" + after);
      return;
    case Step::kAnnouncing:
      out_.speak({SpeechRequest::Action::kCancel, speech_id_, {}});
      speech_id_ = 0;
      after_announcement(now, "announcement not finished" + after);
      return;
    case Step::kOrdering:
      fail(now, "the order was not said to the end" + after);
      return;
    case Step::kWaitingForCup:
      fail(now,
           std::string(last_cup_ ? "no cup in the holder" : "no cup/state from the cup detector") +
               after);
      return;
    case Step::kGoingToCounter:
      fail(now, "not at the counter" + after);
      return;
    case Step::kFindingEndOfLine:
      fail(now, "end of the line not found" + after);
      return;
    case Step::kInLine:
      fail(now, "not at the head of the line" + after);
      return;
    case Step::kReturning:
      fail(now, "not back" + after);
      return;
    default:
      return;
  }
}

}  // namespace lineup::errand
