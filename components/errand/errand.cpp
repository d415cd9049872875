// clang-format off
// behaviour::ErrandComponent — the coffee errand (paper, Table 2): a thin adapter around the
// lineup::errand state machine (components/errand/lib). docs/components/errand.md.
//
// | topic          | dir | type               | QoS     | rate                | notes                                   |
// |----------------|-----|--------------------|---------|---------------------|-----------------------------------------|
// | errand/order   | in  | msg::ErrandOrder   | event   | on demand           | START (order_id != 0) or CANCEL (0: the current) |
// | nav/status     | in  | msg::NavStatus     | state   | the navigator's     | matched by goal_id                      |
// | line/status    | in  | msg::LineStatus    | state   | stand_in_line's     | matched by task_id                      |
// | speech/status  | in  | msg::SpeechStatus  | event   | per utterance event | matched by request_id                   |
// | cup/state      | in  | msg::CupState      | state   | the detector's      | cup_present                             |
// | nav/pose       | in  | msg::PoseEstimate  | state   | the localiser's     | map frame: "where the order was given"  |
// | base/state     | in  | msg::BaseState     | state   | the base driver's   | bumped: the base stands for a bump      |
// | base/bumpers   | in  | msg::BumpPanels    | sensor  | the base driver's   | whether a panel is pressed              |
// | errand/status  | out | msg::ErrandStatus  | state   | on change, and 1 Hz | phase (ERRAND_PHASE_*), progress 0..1, detail |
// | drive/select   | out | msg::DriveSelect   | state   | on change           | NAVIGATOR, STAND_IN_LINE or NONE         |
// | nav/goal       | out | msg::NavGoal       | event   | per goal            | map frame, GO / CANCEL                  |
// | line/task      | out | msg::LineTask      | event   | per task            | START / LEAVE / CANCEL, map frame       |
// | speech/request | out | msg::SpeechRequest | event   | per utterance       | SAY / CANCEL                            |
// | cup/command    | out | msg::CupCommand    | event   | before ordering     | TAKE_REFERENCE (the holder is empty)    |
// | base/clear_bump | out | msg::VelocityCommand | event | after a bump, 1 Hz until cleared | v = omega = 0; panels released bump_release_s |
// | camera/cup/demand | out | msg::CameraDemand | event | 1 Hz while needed, and on change | cup_camera_rate_hz between errands and from ordering to thanks; 0 otherwise |
//
// Parameters (docs/components/errand.md): places_file, approach_place, point_of_service_place,
// default_return_place, xy_tolerance_m, yaw_tolerance_deg, max_v_mps, nav_retries, max_bumps,
// bump_release_s, the timeouts (*_timeout_s), phrase, thanks_text, arrival_text, tick_rate_hz,
// cup_camera_rate_hz.
// clang-format on
#include <chrono>
#include <cmath>
#include <filesystem>
#include <limits>
#include <memory>
#include <numbers>

#include <spdlog/spdlog.h>
#include <lineup/core/component.hpp>
#include <lineup/core/header.hpp>
#include <lineup/errand/errand.hpp>
#include <lineup/errand/places.hpp>
#include <lineup/topics.hpp>

namespace behaviour {

namespace msg = lineup::msg;
namespace topics = lineup::topics;
namespace le = lineup::errand;
using lineup::Nanos;

namespace {

constexpr double kDegToRad = std::numbers::pi / 180.0;

Nanos from_seconds(double s) {
  return std::chrono::duration_cast<Nanos>(std::chrono::duration<double>(s));
}

le::Pose2 to_pose(const msg::Pose2D& p) { return {p.x_m(), p.y_m(), p.theta_rad()}; }
msg::Pose2D to_msg(const le::Pose2& p) {
  msg::Pose2D m;
  m.x_m(p.x_m);
  m.y_m(p.y_m);
  m.theta_rad(p.theta_rad);
  return m;
}
bool finite(const msg::Pose2D& p) {
  return std::isfinite(p.x_m()) && std::isfinite(p.y_m()) && std::isfinite(p.theta_rad());
}
// An order's pose is "not given" when it is NaN (what `lineup order` sends) or all zero (a
// default-constructed sample).
bool given(const msg::Pose2D& p) {
  return finite(p) && !(p.x_m() == 0.0 && p.y_m() == 0.0 && p.theta_rad() == 0.0);
}

std::filesystem::path config_path(const std::string& file) {
  std::filesystem::path p(file);
  if (p.is_relative()) p = std::filesystem::path(LINEUP_SOURCE_CONFIG_DIR) / p;
  return p;
}

}  // namespace

class ErrandComponent final : public lineup::Component, public le::Outputs {
 public:
  void on_configure(lineup::Context& ctx) override {
    ctx_ = &ctx;
    auto& p = ctx.params();
    const auto places_file =
        p.get<std::string>("places_file", "maps/xavier_floor.places.yaml",
                           "named places of the map (relative: to the source config/)");
    const auto approach =
        p.get<std::string>("approach_place", "line_approach",
                           "place the navigator takes the robot to, near the counter");
    const auto pos =
        p.get<std::string>("point_of_service_place", "point_of_service",
                           "place where the head of the line stands, facing the counter");
    const auto back = p.get<std::string>(
        "default_return_place", "",
        "return place when the order gives none and no nav/pose was heard ('' = none)");
    le::Config c;
    c.xy_tolerance_m =
        p.get_in_range<double>("xy_tolerance_m", 0.3, 0.01, 5.0, "goal position tolerance, m");
    c.yaw_tolerance_rad = p.get_in_range<double>("yaw_tolerance_deg", 20.0, -1.0, 180.0,
                                                 "goal heading tolerance, degrees (< 0: any)") *
                          kDegToRad;
    c.max_v_mps = p.get_in_range<double>("max_v_mps", 0.0, 0.0, 2.0,
                                         "speed limit for the goals (0: navigator's)");
    c.nav_retries = p.get_in_range<int>("nav_retries", 1, 0, 10,
                                        "an aborted goal is sent again this many times");
    c.max_bumps = p.get_in_range<int>("max_bumps", 3, 0, 100,
                                      "bumps in one errand that are recovered from; one more fails it");
    auto timeout = [&](const char* key, double def, const char* what) {
      return from_seconds(p.get_in_range<double>(key, def, 0.1, 86400.0, what));
    };
    c.timeouts.going_to_counter =
        timeout("going_to_counter_timeout_s", 900, "to reach the counter, s");
    c.timeouts.finding_end_of_line =
        timeout("finding_end_of_line_timeout_s", 300, "to join the line, s");
    c.timeouts.in_line =
        timeout("in_line_timeout_s", 1800, "from joining to the head of the line, s");
    c.timeouts.speech = timeout("speech_timeout_s", 60, "for each utterance to be said, s");
    c.timeouts.waiting_for_cup =
        timeout("waiting_for_cup_timeout_s", 300, "for the cup after ordering, s");
    c.timeouts.leaving_line =
        timeout("leaving_line_timeout_s", 60, "for stand_in_line to confirm LEAVE, s");
    c.timeouts.returning = timeout("returning_timeout_s", 900, "to get back, s");
    c.timeouts.response =
        timeout("response_timeout_s", 5, "for the navigator / stand_in_line to answer, s");
    c.timeouts.bump_release = timeout(
        "bump_release_s", 2, "after a bump, every panel released this long before the base's stop is cleared, s");
    c.default_phrase =
        p.get<std::string>("phrase", c.default_phrase, "said at the counter ({item}: the item)");
    c.thanks_text =
        p.get<std::string>("thanks_text", c.thanks_text, "said when the cup is in the holder");
    c.arrival_text =
        p.get<std::string>("arrival_text", c.arrival_text, "said on arrival ({item}: the item)");
    const double tick_hz =
        p.get_in_range<double>("tick_rate_hz", 5.0, 0.5, 100.0, "timeout checks, Hz");

    le::Places places;
    try {
      places = le::Places::load(config_path(places_file).string());
      c.approach_pose = places.pose(approach);
      // The file's point of service faces the counter; the line forms the other way.
      c.point_of_service = places.pose(pos);
      c.point_of_service.theta_rad =
          std::remainder(c.point_of_service.theta_rad + std::numbers::pi, 2.0 * std::numbers::pi);
      if (!back.empty()) c.default_return_pose = places.pose(back);
      errand_ = std::make_unique<le::Errand>(c, *this);
    } catch (const std::exception& e) {
      p.fail("places_file", e.what());
    }

    status_pub_ = ctx.publisher(topics::kErrandStatus);
    drive_pub_ = ctx.publisher(topics::kDriveSelect);
    goal_pub_ = ctx.publisher(topics::kNavGoal);
    task_pub_ = ctx.publisher(topics::kLineTask);
    speech_pub_ = ctx.publisher(topics::kSpeechRequest);
    cup_cmd_pub_ = ctx.publisher(topics::kCupCommand);
    clear_bump_pub_ = ctx.publisher(topics::kBaseClearBump);

    subs_.push_back(
        ctx.subscribe(topics::kErrandOrder, [this](const msg::ErrandOrder& o) { on_order(o); }));
    subs_.push_back(ctx.subscribe(topics::kNavStatus, [this](const msg::NavStatus& s) {
      if (s.state() > msg::NAV_STATE_CANCELLED)
        return drop("nav/status", "unknown state " + std::to_string(s.state()));
      errand_->on_nav({s.goal_id(), static_cast<le::NavState>(s.state()), s.distance_remaining_m(),
                       s.reason().to_string()},
                      ctx_->now());
    }));
    subs_.push_back(ctx.subscribe(topics::kLineStatus, [this](const msg::LineStatus& s) {
      if (s.state() > msg::LINE_STATE_CANCELLED)
        return drop("line/status", "unknown state " + std::to_string(s.state()));
      errand_->on_line({s.task_id(), static_cast<le::LineState>(s.state()), s.people_ahead(),
                        s.detail().to_string()},
                       ctx_->now());
    }));
    subs_.push_back(ctx.subscribe(topics::kSpeechStatus, [this](const msg::SpeechStatus& s) {
      if (s.state() < msg::SPEECH_STATE_QUEUED || s.state() > msg::SPEECH_STATE_FAILED)
        return drop("speech/status", "unknown state " + std::to_string(s.state()));
      errand_->on_speech(
          {s.request_id(), static_cast<le::SpeechState>(s.state()), s.detail().to_string()},
          ctx_->now());
    }));
    subs_.push_back(ctx.subscribe(topics::kCupState, [this](const msg::CupState& s) {
      errand_->on_cup({s.cup_present() != 0, s.reference_valid() != 0}, ctx_->now());
    }));
    subs_.push_back(ctx.subscribe(topics::kNavPose, [this](const msg::PoseEstimate& s) {
      if (s.localized() == 0) return;  // not trusted: not a place to come back to
      if (!finite(s.pose())) return drop("nav/pose", "pose not finite");
      errand_->on_pose(to_pose(s.pose()), ctx_->now());
    }));
    subs_.push_back(ctx.subscribe(topics::kBaseState, [this](const msg::BaseState& s) {
      errand_->on_base(s.bumped() != 0, ctx_->now());
    }));
    subs_.push_back(ctx.subscribe(topics::kBaseBumpers, [this](const msg::BumpPanels& b) {
      if (b.count() > b.pressed().size())
        return drop("base/bumpers", "count " + std::to_string(b.count()) + " > 12");
      bool any = false;
      for (std::size_t i = 0; i < b.count(); ++i) any = any || b.pressed()[i] != 0;
      errand_->on_bumpers(any, ctx_->now());
    }));
    cup_camera_rate_hz_ = p.get_in_range<double>(
        "cup_camera_rate_hz", 5.0, 0.0, 100.0,
        "cup camera images asked for (camera/cup/demand) while the errand needs them, Hz");
    cup_demand_pub_ = ctx.publisher(topics::kCameraCupDemand);
    tick_ = ctx.timer(from_seconds(1.0 / tick_hz), [this] {
      errand_->tick(ctx_->now());
      demand_cup_camera();
      // Once a second the status again, with a fresh stamp: readers can tell it is alive.
      if (++ticks_ % std::max(1, static_cast<int>(tick_hz_)) == 0)
        publish_status(errand_->status());
    });
    tick_hz_ = tick_hz;
    ctx.log().info("errand: approach '{}' ({:.2f}, {:.2f}), point of service '{}' from {}",
                   approach, c.approach_pose.x_m, c.approach_pose.y_m, pos, places.file());
  }

  void on_activate() override { errand_->start(ctx_->now()); }
  void on_deactivate() override { errand_->shutdown(ctx_->now()); }
  void on_cleanup() override {
    tick_.reset();
    subs_.clear();
  }

 private:
  void on_order(const msg::ErrandOrder& o) {
    const Nanos now = ctx_->now();
    if (o.action() == msg::ERRAND_ACTION_CANCEL) {
      if (!errand_->cancel(o.order_id(), now)) {
        ctx_->log().info("cancel of order {}: nothing to cancel", o.order_id());
        publish_status(errand_->status());  // the requester sees that nothing runs
      }
    } else if (o.action() == msg::ERRAND_ACTION_START) {
      le::Order order;
      order.order_id = o.order_id();
      order.item = o.item().to_string();
      order.phrase = o.phrase().to_string();
      if (given(o.point_of_service())) order.point_of_service = to_pose(o.point_of_service());
      if (given(o.return_pose())) order.return_pose = to_pose(o.return_pose());
      if (errand_->order(order, now)) {
        ctx_->log().info("order {}: {}", order.order_id, order.item);
      }
    } else {
      drop("errand/order", "unknown action " + std::to_string(o.action()));
      le::Status s;
      s.order_id = o.order_id();
      s.phase = le::Phase::kFailed;
      s.detail = "order refused: unknown action " + std::to_string(o.action());
      publish_status(s);
      publish_status(errand_->status());
    }
  }

  void drop(const char* topic, const std::string& why) {
    ++dropped_;
    if (dropped_ <= 10 || dropped_ % 100 == 0)
      ctx_->log().warn("dropped a sample on {}: {} ({} dropped so far)", topic, why, dropped_);
  }

  // Outputs, called by the state machine. Publishing happens at once (no callback blocks).
  void navigate(const le::NavRequest& r) override {
    msg::NavGoal g;
    lineup::stamp(g.header(), ctx_->now(), goal_seq_++, "map");
    g.target(to_msg(r.target));
    g.xy_tolerance_m(static_cast<float>(r.xy_tolerance_m));
    g.yaw_tolerance_rad(static_cast<float>(r.yaw_tolerance_rad));
    g.max_v_mps(static_cast<float>(r.max_v_mps));
    g.goal_id(r.goal_id);
    g.action(r.action == le::NavRequest::Action::kGo ? msg::NAV_ACTION_GO : msg::NAV_ACTION_CANCEL);
    goal_pub_.publish(g);
  }
  void line(const le::LineRequest& r) override {
    msg::LineTask t;
    lineup::stamp(t.header(), ctx_->now(), task_seq_++, "map");
    t.point_of_service(to_msg(r.point_of_service));
    t.task_id(r.task_id);
    t.action(r.action == le::LineRequest::Action::kStart   ? msg::LINE_ACTION_START
             : r.action == le::LineRequest::Action::kLeave ? msg::LINE_ACTION_LEAVE
                                                           : msg::LINE_ACTION_CANCEL);
    task_pub_.publish(t);
  }
  void speak(const le::SpeechRequest& r) override {
    msg::SpeechRequest m;
    lineup::stamp(m.header(), ctx_->now(), speech_seq_++, "errand");
    m.request_id(r.request_id);
    m.action(r.action == le::SpeechRequest::Action::kSay ? msg::SPEECH_ACTION_SAY
                                                         : msg::SPEECH_ACTION_CANCEL);
    m.priority(1);
    m.text(r.text.substr(0, 255));
    speech_pub_.publish(m);
  }
  void select_drive(le::DriveOwner owner) override {
    msg::DriveSelect d;
    lineup::stamp(d.header(), ctx_->now(), drive_seq_++, "base");
    d.owner(static_cast<std::uint8_t>(owner));
    drive_pub_.publish(d);
  }
  void take_cup_reference() override {
    msg::CupCommand c;
    lineup::stamp(c.header(), ctx_->now(), cup_seq_++, "cup_holder");
    c.action(msg::CUP_ACTION_TAKE_REFERENCE);
    cup_cmd_pub_.publish(c);
  }
  void clear_bump() override {
    msg::VelocityCommand c;  // all zero: v = omega = 0
    lineup::stamp(c.header(), ctx_->now(), clear_seq_++, "base");
    c.source(msg::VELOCITY_SOURCE_ERRAND);
    clear_bump_pub_.publish(c);
    ctx_->log().info("base/clear_bump sent: the panels have been released");
  }
  // camera/cup/demand: while the errand needs the cup camera, once a second (each demand holds
  // 2.5 s), and at once when the need begins or ends (rate 0 then, so that it stops at once).
  void demand_cup_camera() {
    const bool need = errand_->needs_cup_camera();
    const auto now = ctx_->now();
    if (need == cup_demanded_ && (!need || now - last_cup_demand_ < std::chrono::seconds(1))) return;
    msg::CameraDemand d;
    lineup::stamp(d.header(), now, cup_demand_seq_++, "cup_camera");
    d.requester("errand");
    d.rate_hz(static_cast<float>(need ? cup_camera_rate_hz_ : 0.0));
    d.hold_s(need ? 2.5f : 0.0f);
    cup_demand_pub_.publish(d);
    cup_demanded_ = need;
    last_cup_demand_ = now;
  }
  void status(const le::Status& s) override {
    if (s.phase != last_logged_phase_ || s.detail != last_logged_detail_) {
      ctx_->log().info("order {}: {} {:.0f}% {}", s.order_id, le::to_string(s.phase),
                       100.0 * s.progress, s.detail);
      last_logged_phase_ = s.phase;
      last_logged_detail_ = s.detail;
    }
    publish_status(s);
  }
  void publish_status(const le::Status& s) {
    msg::ErrandStatus m;
    lineup::stamp(m.header(), ctx_->now(), status_seq_++, "map");
    m.order_id(s.order_id);
    m.progress(static_cast<float>(s.progress));
    m.people_ahead(s.people_ahead);
    m.phase(static_cast<std::uint8_t>(s.phase));
    m.detail(s.detail.substr(0, 255));
    status_pub_.publish(m);
  }

  lineup::Context* ctx_ = nullptr;
  std::unique_ptr<le::Errand> errand_;
  lineup::Publisher<msg::ErrandStatus> status_pub_;
  lineup::Publisher<msg::DriveSelect> drive_pub_;
  lineup::Publisher<msg::NavGoal> goal_pub_;
  lineup::Publisher<msg::LineTask> task_pub_;
  lineup::Publisher<msg::SpeechRequest> speech_pub_;
  lineup::Publisher<msg::CupCommand> cup_cmd_pub_;
  lineup::Publisher<msg::VelocityCommand> clear_bump_pub_;
  lineup::Publisher<msg::CameraDemand> cup_demand_pub_;
  double cup_camera_rate_hz_ = 5.0;
  bool cup_demanded_ = false;
  lineup::Nanos last_cup_demand_{0};
  std::uint64_t cup_demand_seq_ = 0;
  std::vector<lineup::Subscription> subs_;
  lineup::Timer tick_;
  double tick_hz_ = 5.0;
  std::uint64_t ticks_ = 0;
  std::uint64_t dropped_ = 0;
  std::uint64_t goal_seq_ = 0, task_seq_ = 0, speech_seq_ = 0, drive_seq_ = 0, cup_seq_ = 0,
                status_seq_ = 0, clear_seq_ = 0;
  le::Phase last_logged_phase_ = le::Phase::kIdle;
  std::string last_logged_detail_;
};

}  // namespace behaviour

LINEUP_REGISTER_COMPONENT(behaviour::ErrandComponent)
