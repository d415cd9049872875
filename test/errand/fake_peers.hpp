#pragma once
// Test-side scripted peers of the errand component, on an Observer's executor: a navigator
// answering nav/goal, a stand_in_line answering line/task, an attendant who puts the cup in the
// holder (cup/state) once the order has been said, and a localiser (nav/pose). Everything the
// errand publishes is recorded with its header stamp, so the order of its outputs across
// topics can be checked.
#include <lineup/core/context.hpp>
#include <lineup/core/header.hpp>
#include <lineup/topics.hpp>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cstdio>
#include <functional>
#include <mutex>
#include <string>
#include <vector>

#include "support/observer.hpp"

namespace lineup::test {

class FakePeers {
 public:
  struct Event {
    std::uint64_t stamp_ns;
    std::string what;
  };

  std::atomic<bool> navigator_succeeds{true};   // false: goals stay ACTIVE
  std::atomic<bool> attendant_gives_cup{true};  // false: no cup ever comes

  explicit FakePeers(Observer& obs) : ctx_(obs.context) {
    nav_status_ = ctx_.publisher(topics::kNavStatus);
    line_status_ = ctx_.publisher(topics::kLineStatus);
    cup_state_ = ctx_.publisher(topics::kCupState);
    pose_ = ctx_.publisher(topics::kNavPose);
    subs_.push_back(
        ctx_.subscribe(topics::kNavGoal, [this](const msg::NavGoal& g) { on_goal(g); }));
    subs_.push_back(
        ctx_.subscribe(topics::kLineTask, [this](const msg::LineTask& t) { on_task(t); }));
    subs_.push_back(ctx_.subscribe(topics::kDriveSelect, [this](const msg::DriveSelect& d) {
      static const char* names[] = {"NONE",          "TELEOP", "NAVIGATOR",
                                    "STAND_IN_LINE", "ERRAND", "SAFETY"};
      record(d.header(), std::string("drive ") + (d.owner() < 6 ? names[d.owner()] : "?"));
    }));
    subs_.push_back(ctx_.subscribe(topics::kSpeechRequest, [this](const msg::SpeechRequest& r) {
      record(r.header(), r.action() == msg::SPEECH_ACTION_SAY ? "say " + r.text().to_string()
                                                              : "speech cancel");
    }));
    subs_.push_back(ctx_.subscribe(topics::kCupCommand, [this](const msg::CupCommand& c) {
      record(c.header(), "cup reference");
      cup_reference_requested_ = true;
    }));
    subs_.push_back(ctx_.subscribe(topics::kSpeechStatus, [this](const msg::SpeechStatus& s) {
      // The attendant hears the order (the first utterance after the reference request).
      if (s.state() == msg::SPEECH_STATE_FINISHED && cup_reference_requested_ && !cup_given_ &&
          attendant_gives_cup) {
        cup_given_ = true;
        after(std::chrono::milliseconds(100), [this] { publish_cup(true); });
      }
    }));
    subs_.push_back(ctx_.subscribe(topics::kErrandStatus, [this](const msg::ErrandStatus& s) {
      {
        std::lock_guard<std::mutex> lock(m_);
        statuses_.push_back(s);
      }
      // Delivered: the user takes the cup out of the holder.
      if (s.phase() == msg::ERRAND_PHASE_DONE && cup_given_) {
        cup_given_ = cup_reference_requested_ = false;
        publish_cup(false);
      }
    }));
    timer_ = ctx_.timer(std::chrono::milliseconds(10), [this] { run_due(); });
  }

  // Latched samples the errand reads at any time: an empty holder and the robot's pose.
  void publish_initial(double x_m, double y_m) {
    publish_cup(false);
    msg::PoseEstimate p;
    stamp(p.header(), ctx_.now(), 0, "map");
    p.pose().x_m(x_m);
    p.pose().y_m(y_m);
    p.localized(1);
    p.confidence(1.0f);
    pose_.publish(p);
  }

  std::vector<Event> events() const {
    std::lock_guard<std::mutex> lock(m_);
    std::vector<Event> out = events_;
    std::stable_sort(out.begin(), out.end(),
                     [](const Event& a, const Event& b) { return a.stamp_ns < b.stamp_ns; });
    return out;
  }
  std::vector<std::string> event_names() const {
    std::vector<std::string> out;
    for (const auto& e : events()) out.push_back(e.what);
    return out;
  }
  std::vector<msg::ErrandStatus> statuses() const {
    std::lock_guard<std::mutex> lock(m_);
    return statuses_;
  }
  // DONE, or FAILED for a reason other than a refusal of the order.
  bool finished(std::uint32_t order_id) const {
    for (const auto& s : statuses()) {
      if (s.order_id() != order_id) continue;
      if (s.phase() == msg::ERRAND_PHASE_DONE) return true;
      if (s.phase() == msg::ERRAND_PHASE_FAILED &&
          s.detail().to_string().rfind("order refused", 0) != 0)
        return true;
    }
    return false;
  }
  bool has_phase(std::uint32_t order_id, std::uint8_t phase) const {
    for (const auto& s : statuses()) {
      if (s.order_id() == order_id && s.phase() == phase) return true;
    }
    return false;
  }

 private:
  void record(const msg::Header& h, std::string what) {
    std::lock_guard<std::mutex> lock(m_);
    events_.push_back({h.stamp_ns(), std::move(what)});
  }
  void after(std::chrono::milliseconds d, std::function<void()> fn) {
    script_.push_back({std::chrono::steady_clock::now() + d, std::move(fn)});
  }
  void run_due() {
    const auto now = std::chrono::steady_clock::now();
    std::vector<std::function<void()>> due;
    for (auto it = script_.begin(); it != script_.end();) {
      if (it->first <= now) {
        due.push_back(std::move(it->second));
        it = script_.erase(it);
      } else {
        ++it;
      }
    }
    for (auto& fn : due) fn();
  }
  void nav(std::uint32_t id, std::uint8_t state, float dist) {
    msg::NavStatus s;
    stamp(s.header(), ctx_.now(), nav_seq_++, "map");
    s.goal_id(id);
    s.state(state);
    s.distance_remaining_m(dist);
    s.eta_s(-1.0f);
    nav_status_.publish(s);
  }
  void on_goal(const msg::NavGoal& g) {
    const std::uint32_t id = g.goal_id();
    if (g.action() == msg::NAV_ACTION_CANCEL) {
      record(g.header(), "nav cancel");
      nav(id, msg::NAV_STATE_CANCELLED, 0.0f);
      return;
    }
    char text[64];
    std::snprintf(text, sizeof text, "nav go %.2f %.2f", g.target().x_m(), g.target().y_m());
    record(g.header(), text);
    nav(id, msg::NAV_STATE_ACCEPTED, -1.0f);
    after(std::chrono::milliseconds(40), [this, id] { nav(id, msg::NAV_STATE_ACTIVE, 10.0f); });
    after(std::chrono::milliseconds(120), [this, id] { nav(id, msg::NAV_STATE_ACTIVE, 4.0f); });
    if (navigator_succeeds) {
      after(std::chrono::milliseconds(200),
            [this, id] { nav(id, msg::NAV_STATE_SUCCEEDED, 0.0f); });
    }
  }
  void line(std::uint32_t id, std::uint8_t state, std::uint32_t ahead) {
    msg::LineStatus s;
    stamp(s.header(), ctx_.now(), line_seq_++, "map");
    s.task_id(id);
    s.state(state);
    s.people_ahead(ahead);
    line_status_.publish(s);
  }
  void on_task(const msg::LineTask& t) {
    const std::uint32_t id = t.task_id();
    static const char* names[] = {"?", "start", "cancel", "leave"};
    record(t.header(), std::string("line ") + (t.action() < 4 ? names[t.action()] : "?"));
    if (t.action() == msg::LINE_ACTION_START) {
      int ms = 0;
      for (auto [state, ahead] :
           std::vector<std::pair<std::uint8_t, std::uint32_t>>{{msg::LINE_STATE_APPROACHING, 0},
                                                               {msg::LINE_STATE_SEARCHING, 0},
                                                               {msg::LINE_STATE_JOINING, 0},
                                                               {msg::LINE_STATE_IN_LINE, 2},
                                                               {msg::LINE_STATE_IN_LINE, 1},
                                                               {msg::LINE_STATE_AT_HEAD, 0}}) {
        ms += 60;
        after(std::chrono::milliseconds(ms),
              [this, id, state = state, ahead = ahead] { line(id, state, ahead); });
      }
    } else if (t.action() == msg::LINE_ACTION_LEAVE) {
      after(std::chrono::milliseconds(60), [this, id] { line(id, msg::LINE_STATE_LEFT, 0); });
    } else if (t.action() == msg::LINE_ACTION_CANCEL) {
      line(id, msg::LINE_STATE_CANCELLED, 0);
    }
  }
  void publish_cup(bool present) {
    msg::CupState c;
    stamp(c.header(), ctx_.now(), cup_seq_++, "cup_holder");
    c.cup_present(present ? 1 : 0);
    c.confidence(present ? 1.0f : 0.0f);
    c.change_score(present ? 1.0f : 0.0f);
    c.threshold(0.5f);
    c.holder_visible(1);
    c.reference_valid(1);
    cup_state_.publish(c);
  }

  Context& ctx_;
  Publisher<msg::NavStatus> nav_status_;
  Publisher<msg::LineStatus> line_status_;
  Publisher<msg::CupState> cup_state_;
  Publisher<msg::PoseEstimate> pose_;
  std::vector<Subscription> subs_;
  Timer timer_;
  std::vector<std::pair<std::chrono::steady_clock::time_point, std::function<void()>>> script_;
  bool cup_reference_requested_ = false;
  bool cup_given_ = false;
  std::uint64_t nav_seq_ = 0, line_seq_ = 0, cup_seq_ = 0;
  mutable std::mutex m_;
  std::vector<Event> events_;
  std::vector<msg::ErrandStatus> statuses_;
};

}  // namespace lineup::test
