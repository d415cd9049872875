// behavior::StandInLine — finds the end of a line of people at a point of service, joins it like a
// person would, and moves up until it is at the head (paper, Section 3.2; docs/components/
// stand_in_line.md). A thin adapter: the decisions are lineup::line::Behavior (lib/), the model of
// the line lineup::line (components/line_model).
//
// | topic             | dir | type                 | QoS     | rate                      | notes |
// |-------------------|-----|----------------------|---------|---------------------------|-------|
// | line/task         | in  | msg::LineTask        | event   | on demand                 | START (point of service in "map", theta = line direction), CANCEL, LEAVE |
// | people/detections | in  | msg::People          | sensor  | detector (~1-5 Hz)        | robot frame "base"; m, rad |
// | nav/pose          | in  | msg::PoseEstimate    | state   | localiser                 | frame "map" |
// | base/odom         | in  | msg::Odometry        | sensor  | 50 Hz                     | carries the pose between nav/pose samples |
// | base/sonar        | in  | msg::SonarRing       | sensor  | 10 Hz                     | m; obstacles, the one in front (fallback) |
// | base/laser        | in  | msg::LaserStripeScan | sensor  | 10 Hz                     | m; the one in front, the counter |
// | base/bumpers      | in  | msg::BumpPanels      | sensor  | as the base               | stand still while pressed |
// | head/state        | in  | msg::PanTiltState    | state   | 20 Hz                     | rad |
// | line/cmd_vel      | out | msg::VelocityCommand | command | control_rate_hz (10 Hz) while active | m/s, rad/s, source STAND_IN_LINE |
// | head/cmd          | out | msg::PanTiltCommand  | command | on change, 1 Hz refresh   | pan rad (robot frame), tilt head_tilt_deg |
// | speech/request    | out | msg::SpeechRequest   | event   | on demand                 | "Excuse me, are you in line?" |
// | line/status       | out | msg::LineStatus      | state   | on change and 2 Hz        | LINE_STATE_*, people_ahead, detail |
// | line/estimate     | out | msg::LineEstimate    | state   | 2 Hz while a task runs    | frame "map": members, end of line, direction |
// | camera/stereo/demand | out | msg::CameraDemand | event   | 2 Hz and on change        | camera_rate_hz while looking, joining_camera_rate_hz while driving into the line, driving_camera_rate_hz while driving to look, in_line_camera_rate_hz in line; else 0 |
//
// Parameters (docs/components/stand_in_line.md): paper_mode (false), personal_space_file
// ("personal_space.yaml", relative to config/), max_speed_mps (0.20), max_omega_radps (0.6),
// observe_offset_m (1.5), observe_side (0 = the robot's side), look_frames (3), join_fraction
// (0.5), stall_s (12), answer_wait_s (8), front_reaction_s (3), peek_stall_s (25), peek_aside_m (0.5), peek_interval_s (60),
// control_rate_hz (10), pose_timeout_s (5),
// camera_rate_hz (100: as fast as the camera goes), joining_camera_rate_hz (2.5),
// driving_camera_rate_hz (1.25), in_line_camera_rate_hz (1.25), head_tilt_deg (-8: up).
#include <algorithm>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <lineup/core/component.hpp>
#include <lineup/core/header.hpp>
#include <lineup/line_model/personal_space.hpp>
#include <lineup/stand_in_line/behavior.hpp>
#include <lineup/topics.hpp>
#include <spdlog/spdlog.h>

namespace behavior {

namespace line = lineup::line;
namespace msg = lineup::msg;
namespace topics = lineup::topics;
using lineup::Nanos;

namespace {

Nanos from_seconds(double s) { return std::chrono::duration_cast<Nanos>(std::chrono::duration<double>(s)); }
double seconds(Nanos t) { return static_cast<double>(t.count()) * 1e-9; }
double seconds_of(std::uint64_t ns) { return static_cast<double>(ns) * 1e-9; }
line::Pose2 pose_of(const msg::Pose2D& p) { return {p.x_m(), p.y_m(), p.theta_rad()}; }
bool finite(const msg::Pose2D& p) {
  return std::isfinite(p.x_m()) && std::isfinite(p.y_m()) && std::isfinite(p.theta_rad());
}

std::uint8_t wire_state(line::State s) {
  switch (s) {
    case line::State::kIdle: return msg::LINE_STATE_IDLE;
    case line::State::kApproaching: return msg::LINE_STATE_APPROACHING;
    case line::State::kSearching: return msg::LINE_STATE_SEARCHING;
    case line::State::kJoining: return msg::LINE_STATE_JOINING;
    case line::State::kInLine: return msg::LINE_STATE_IN_LINE;
    case line::State::kAtHead: return msg::LINE_STATE_AT_HEAD;
    case line::State::kLeaving: return msg::LINE_STATE_AT_HEAD;  // still at the counter, stepping out
    case line::State::kLeft: return msg::LINE_STATE_LEFT;
    case line::State::kFailed: return msg::LINE_STATE_FAILED;
    case line::State::kCancelled: return msg::LINE_STATE_CANCELLED;
  }
  return msg::LINE_STATE_FAILED;
}

std::filesystem::path resolve_config_path(const std::string& path) {
  const std::filesystem::path p(path);
  if (p.is_absolute()) return p;
  return std::filesystem::path(LINEUP_SOURCE_CONFIG_DIR) / p;
}

}  // namespace

class StandInLine final : public lineup::Component {
 public:
  void on_configure(lineup::Context& ctx) override {
    ctx_ = &ctx;
    auto& p = ctx.params();
    line::BehaviorConfig c;
    c.paper_mode = p.get<bool>("paper_mode", false, "switch off every improvement beyond the paper");
    c.max_speed_mps = p.get_in_range<double>("max_speed_mps", 0.20, 0.01, 1.0, "top speed of the robot's own moves, m/s");
    c.max_omega_radps = p.get_in_range<double>("max_omega_radps", 0.6, 0.05, 3.0, "top turn rate, rad/s");
    c.observe_offset_m =
        p.get_in_range<double>("observe_offset_m", 1.5, 0.5, 4.0, "distance from the line when looking at it, m");
    c.observe_side = p.get_in_range<int>("observe_side", 0, -1, 1, "+1 left of the line's direction, -1 right, 0 the robot's side");
    c.look_frames = p.get_in_range<int>("look_frames", 3, 1, 50, "people messages per look");
    c.join_fraction = p.get_in_range<double>("join_fraction", 0.5, 0.0, 1.0,
                                             "where in the closest..farthest band to stand (0.5 = the mean)");
    c.stall_s = p.get_in_range<double>("stall_s", 12.0, 1.0, 600.0,
                                       "the one in front still this long while the line ahead moved: ask, s");
    c.answer_wait_s = p.get_in_range<double>("answer_wait_s", 8.0, 0.0, 600.0, "wait after asking, s");
    c.front_reaction_s = p.get_in_range<double>(
        "front_reaction_s", 3.0, 0.0, 60.0,
        "the one ahead counts as moved on only this long after the one in front last moved, s");
    c.peek_stall_s = p.get_in_range<double>(
        "peek_stall_s", 25.0, 1.0, 600.0,
        "the one in front still this long, hiding the line ahead: step aside and look past them, s (>= stall_s)");
    c.peek_aside_m = p.get_in_range<double>("peek_aside_m", 0.5, 0.1, 1.0,
                                            "step this far aside to look past a still one in front, m");
    c.peek_interval_s = p.get_in_range<double>("peek_interval_s", 60.0, 1.0, 3600.0,
                                               "look past the one in front at most this often, s");
    const double rate_hz = p.get_in_range<double>("control_rate_hz", 10.0, 1.0, 100.0, "control and cmd_vel rate, Hz");
    pose_timeout_s_ = p.get_in_range<double>("pose_timeout_s", 5.0, 0.5, 600.0, "no nav/pose this long: the task fails, s");
    const auto ps_file = p.get<std::string>("personal_space_file", "personal_space.yaml",
                                            "personal-space table; relative paths resolve against config/");
    line::PersonalSpace ps;
    try {
      ps = line::load_personal_space(resolve_config_path(ps_file).string());
    } catch (const std::exception& e) {
      p.fail("personal_space_file", e.what());
    }
    try {
      behavior_ = std::make_unique<line::Behavior>(c, ps);
    } catch (const std::invalid_argument& e) {
      throw lineup::ConfigError(std::string(ctx.name()) + ": " + e.what());
    }
    period_s_ = 1.0 / rate_hz;
    camera_rate_hz_ = p.get_in_range<double>("camera_rate_hz", 100.0, 0.0, 1000.0,
                                             "stereo pairs asked for while the line is looked at (camera/stereo/demand), Hz");
    driving_camera_rate_hz_ = p.get_in_range<double>(
        "driving_camera_rate_hz", 1.25, 0.0, 1000.0,
        "stereo pairs asked for while driving to the observation point or down the line between looks, Hz");
    joining_camera_rate_hz_ = p.get_in_range<double>(
        "joining_camera_rate_hz", 2.5, 0.0, 1000.0,
        "stereo pairs asked for while driving into the line (the spot is watched), Hz");
    head_tilt_rad_ = p.get_in_range<double>(
                         "head_tilt_deg", -8.0, -30.0, 30.0,
                         "head tilt while the component drives the head, degrees (> 0 looks down): "
                         "-8 keeps the head of a 2 m person in view from 1.2 m and the floor from 3.8 m") *
                     line::kPi / 180.0;
    in_line_camera_rate_hz_ = p.get_in_range<double>(
        "in_line_camera_rate_hz", 1.25, 0.0, 1000.0,
        "stereo pairs asked for while waiting in line, Hz (the one in front is followed by laser and sonar)");

    cmd_pub_ = ctx.publisher(topics::kLineCmdVel);
    head_pub_ = ctx.publisher(topics::kHeadCmd);
    speech_pub_ = ctx.publisher(topics::kSpeechRequest);
    status_pub_ = ctx.publisher(topics::kLineStatus);
    estimate_pub_ = ctx.publisher(topics::kLineEstimate);
    demand_pub_ = ctx.publisher(topics::kCameraStereoDemand);

    task_sub_ = ctx.subscribe(topics::kLineTask, [this](const msg::LineTask& t) { on_task(t); });
    pose_sub_ = ctx.subscribe(topics::kNavPose, [this](const msg::PoseEstimate& m) {
      if (!finite(m.pose()) || lineup::frame_id(m.header()) != "map") {
        drop("nav/pose", "not finite or not in frame 'map'");
        return;
      }
      nav_pose_ = pose_of(m.pose());
      odom_at_nav_ = odom_;
      last_pose_s_ = seconds(ctx_->now());
    });
    odom_sub_ = ctx.subscribe(topics::kBaseOdom, [this](const msg::Odometry& m) {
      if (!finite(m.pose())) return drop("base/odom", "pose not finite");
      odom_ = pose_of(m.pose());
    });
    people_sub_ = ctx.subscribe(topics::kPeople, [this](const msg::People& m) { on_people(m); });
    laser_sub_ = ctx.subscribe(topics::kBaseLaser, [this](const msg::LaserStripeScan& s) {
      ranges_.laser_R.clear();
      const std::uint32_t n = std::min<std::uint32_t>(s.count(), static_cast<std::uint32_t>(s.ranges_m().size()));
      for (std::uint32_t i = 0; i < n; ++i) {
        const double r = s.ranges_m()[i];
        if (!std::isfinite(r) || r <= 0.0) continue;
        const double a = s.angle_min_rad() + i * s.angle_increment_rad();
        ranges_.laser_R.push_back({s.mount_x_m() + r * std::cos(a), r * std::sin(a)});
      }
      ranges_.laser_valid = n > 0;
      behavior_->on_ranges(ranges_);
    });
    sonar_sub_ = ctx.subscribe(topics::kBaseSonar, [this](const msg::SonarRing& s) {
      ranges_.sonar_R.clear();
      for (std::size_t i = 0; i < 24; ++i) {
        const double r = s.range_m()[i], a = s.angle_rad()[i];
        if (!std::isfinite(r) || !std::isfinite(a) || r <= 0.0) continue;
        ranges_.sonar_R.push_back({(s.mount_radius_m() + r) * std::cos(a), (s.mount_radius_m() + r) * std::sin(a)});
      }
      ranges_.sonar_valid = true;
      behavior_->on_ranges(ranges_);
    });
    bump_sub_ = ctx.subscribe(topics::kBaseBumpers, [this](const msg::BumpPanels& b) {
      bool any = false;
      for (std::size_t i = 0; i < std::min<std::size_t>(b.count(), 12); ++i) any = any || b.pressed()[i] != 0;
      behavior_->on_bumped(any);
    });
    head_sub_ = ctx.subscribe(topics::kHeadState, [this](const msg::PanTiltState& h) {
      if (!std::isfinite(h.pan_rad())) return;
      head_pan_rad_ = h.pan_rad();
      head_moving_ = h.moving() != 0;
    });
    timer_ = ctx.timer(from_seconds(period_s_), [this] { control(); });
    status_timer_ = ctx.timer(from_seconds(0.5), [this] {
      publish_status();
      if (task_id_ != 0) publish_estimate();
      publish_demand();
    });
  }

  void on_activate() override { publish_status(); }
  void on_deactivate() override { send_velocity(0.0, 0.0); }
  void on_cleanup() override {
    timer_.reset();
    status_timer_.reset();
    task_sub_.reset();
    pose_sub_.reset();
    odom_sub_.reset();
    people_sub_.reset();
    laser_sub_.reset();
    sonar_sub_.reset();
    bump_sub_.reset();
    head_sub_.reset();
  }

 private:
  // The camera is needed while the line is looked at: every pair while a look counts frames,
  // fewer while driving into the line (the spot is watched: 2.5 Hz is every other pair of the
  // simulated 5 Hz camera, a walker moves < 0.45 m, the track gate, between two), while driving to
  // the next look (people in the way) and in line (whether the one in front is in line, who
  // leaves ahead); none otherwise.
  double wanted_camera_rate_hz() const {
    switch (behavior_->state()) {
      case line::State::kApproaching:
      case line::State::kSearching:
        return behavior_->looking() ? camera_rate_hz_ : driving_camera_rate_hz_;
      case line::State::kJoining:
        return behavior_->looking() ? camera_rate_hz_ : joining_camera_rate_hz_;
      case line::State::kInLine:
        return in_line_camera_rate_hz_;
      default:
        return 0.0;
    }
  }
  void publish_demand() {
    const double rate_hz = wanted_camera_rate_hz();
    demanded_hz_ = rate_hz;
    msg::CameraDemand d;
    lineup::stamp(d.header(), ctx_->now(), demand_seq_++, "base");
    d.requester("stand_in_line");
    d.rate_hz(static_cast<float>(rate_hz));
    d.hold_s(2.0f);  // refreshed every 0.5 s
    demand_pub_.publish(d);
  }
  void drop(const char* topic, const char* why) {
    ++dropped_;
    if (dropped_ == 1 || dropped_ % 100 == 0) {
      ctx_->log().warn("{}: sample dropped ({}); {} dropped so far", topic, why, dropped_);
    }
  }

  std::optional<line::Pose2> current_pose() const {
    if (!nav_pose_) return std::nullopt;
    if (!odom_ || !odom_at_nav_) return nav_pose_;
    // The last map pose, carried forward by the odometry since.
    return line::compose(*nav_pose_, line::compose(line::inverse(*odom_at_nav_), *odom_));
  }

  void on_task(const msg::LineTask& t) {
    const double now = seconds(ctx_->now());
    switch (t.action()) {
      case msg::LINE_ACTION_START: {
        const auto frame = lineup::frame_id(t.header());
        if (t.task_id() == 0 || !finite(t.point_of_service()) || (!frame.empty() && frame != "map")) {
          drop("line/task", "START needs a non-zero task_id and a finite point of service in 'map'");
          return;
        }
        task_id_ = t.task_id();
        task_start_s_ = now;
        failed_detail_.clear();
        behavior_->start(pose_of(t.point_of_service()), now);
        publish_demand();  // the camera on at once
        ctx_->log().info("task {}: stand in line at ({:.2f}, {:.2f}), line direction {:.0f} deg{}", task_id_,
                         t.point_of_service().x_m(), t.point_of_service().y_m(),
                         t.point_of_service().theta_rad() * 180.0 / line::kPi, behavior_->config().paper_mode ? " (paper mode)" : "");
        break;
      }
      case msg::LINE_ACTION_CANCEL:
        if (t.task_id() != task_id_ && t.task_id() != 0) return drop("line/task", "CANCEL for another task");
        behavior_->cancel(now);
        send_velocity(0.0, 0.0);
        break;
      case msg::LINE_ACTION_LEAVE:
        if (t.task_id() != task_id_ && t.task_id() != 0) return drop("line/task", "LEAVE for another task");
        behavior_->leave(now);
        break;
      default:
        return drop("line/task", "unknown action");
    }
    publish_status();
  }

  void on_people(const msg::People& m) {
    if (lineup::frame_id(m.header()) != "base") return drop("people/detections", "not in frame 'base'");
    const double stamp = seconds_of(m.header().stamp_ns());
    const auto X = history_.at(stamp);
    if (!X) return;  // no pose yet
    std::vector<line::SeenPerson> seen;
    for (const auto& d : m.people()) {
      if (!std::isfinite(d.position().x_m()) || !std::isfinite(d.position().y_m()) || !std::isfinite(d.theta_rad())) {
        drop("people/detections", "a person with a non-finite position or orientation");
        continue;
      }
      const bool known_facing = d.facing() != msg::PERSON_FACING_UNKNOWN;
      seen.push_back({{d.position().x_m(), d.position().y_m()},
                      d.theta_rad(),
                      known_facing ? std::clamp<double>(d.orientation_confidence(), 0.0, 1.0) : 0.0});
    }
    behavior_->on_people(stamp, *X, head_pan_rad_, seen);
  }

  void control() {
    const double now = seconds(ctx_->now());
    const auto X = current_pose();
    const line::State s = behavior_->state();
    const bool running = s != line::State::kIdle && s != line::State::kLeft && s != line::State::kFailed &&
                         s != line::State::kCancelled && s != line::State::kAtHead;
    if (running && now - std::max(last_pose_s_, task_start_s_) > pose_timeout_s_) {
      behavior_->cancel(now);
      send_velocity(0.0, 0.0);
      failed_detail_ = "no nav/pose for " + std::to_string(pose_timeout_s_) + " s";
      ctx_->log().error("task {}: {}", task_id_, failed_detail_);
      publish_status();
      return;
    }
    if (!X) return;
    history_.add(now, *X);
    const line::Command c = behavior_->step(now, *X, head_pan_rad_, head_moving_);
    if (c.drive) send_velocity(c.v_mps, c.omega_radps);
    if (c.head_pan_rad) point_head(*c.head_pan_rad, now);
    if (c.say) say(*c.say);
    if (wanted_camera_rate_hz() != demanded_hz_) publish_demand();  // at once: a look needs its frames
    if (behavior_->state() != last_state_ || behavior_->detail() != last_detail_) {
      ctx_->log().info("{}: {}", line::to_string(behavior_->state()), behavior_->detail());
      log_view(now, *X);
      last_state_ = behavior_->state();
      last_detail_ = behavior_->detail();
      publish_status();
      publish_estimate();
    }
    if (ctx_->log().should_log(spdlog::level::debug) && now - last_plan_log_s_ >= 5.0) {
      last_plan_log_s_ = now;
      ctx_->log().debug("{}: {}", line::to_string(behavior_->state()), behavior_->plan_summary());
      log_view(now, *X);
    }
  }

  void send_velocity(double v, double w) {
    msg::VelocityCommand m;
    lineup::stamp(m.header(), ctx_->now(), cmd_seq_++, "base");
    m.v_mps(v);
    m.omega_radps(w);
    m.timeout_ms(static_cast<std::uint32_t>(std::lround(4000.0 * period_s_)));
    m.source(msg::VELOCITY_SOURCE_STAND_IN_LINE);
    cmd_pub_.publish(m);
  }

  void point_head(double pan, double now) {
    if (last_pan_cmd_ && std::abs(*last_pan_cmd_ - pan) < 0.02 && now - last_pan_s_ < 1.0) return;
    msg::PanTiltCommand m;
    lineup::stamp(m.header(), ctx_->now(), head_seq_++, "base");
    m.pan_rad(static_cast<float>(pan));
    m.tilt_rad(static_cast<float>(head_tilt_rad_));
    head_pub_.publish(m);
    last_pan_cmd_ = pan;
    last_pan_s_ = now;
  }

  // At debug level, with every state or detail change: what the robot believes (the tracks and
  // the line it ordered), to tell a trial's failure from the trace.
  void log_view(double now_s, const line::Pose2& X_MR) {
    if (!ctx_->log().should_log(spdlog::level::debug)) return;
    std::string tracks;
    for (const line::Track& t : behavior_->tracks()) {
      tracks += fmt::format(" #{} ({:.2f}, {:.2f}, {:.0f} deg) hits {} seen {:.1f} s ago{}{};", t.id,
                            t.person.pose.x_m, t.person.pose.y_m, t.person.pose.theta_rad * 180.0 / line::kPi, t.hits,
                            now_s - t.last_seen_s, t.bystander ? " bystander" : "", t.off_line ? " off the line" : "");
    }
    std::string members;
    for (const line::Person& m : behavior_->line().members) {
      members += fmt::format(" ({:.2f}, {:.2f}, {:.0f} deg)", m.pose.x_m, m.pose.y_m, m.pose.theta_rad * 180.0 / line::kPi);
    }
    ctx_->log().debug("robot ({:.2f}, {:.2f}, {:.0f} deg); tracks:{}; line:{}", X_MR.x_m, X_MR.y_m,
                      X_MR.theta_rad * 180.0 / line::kPi, tracks.empty() ? " none" : tracks,
                      members.empty() ? " none" : members);
  }
  void say(const std::string& text) {
    msg::SpeechRequest m;
    lineup::stamp(m.header(), ctx_->now(), speech_seq_, "base");
    m.request_id(static_cast<std::uint32_t>(0x51000000u + ++speech_seq_));
    m.action(msg::SPEECH_ACTION_SAY);
    m.priority(1);
    m.text(text);
    speech_pub_.publish(m);
    ctx_->log().info("says: {}", text);
  }

  void publish_status() {
    msg::LineStatus m;
    lineup::stamp(m.header(), ctx_->now(), status_seq_++, "map");
    m.task_id(task_id_);
    const bool failed = !failed_detail_.empty() && behavior_->state() == line::State::kCancelled;
    m.state(failed ? msg::LINE_STATE_FAILED : wire_state(behavior_->state()));
    m.people_ahead(static_cast<std::uint32_t>(std::max(0, behavior_->people_ahead())));
    std::string detail = failed ? failed_detail_ : behavior_->detail();
    if (detail.size() > 128) detail.resize(128);
    m.detail(detail);
    status_pub_.publish(m);
  }

  void publish_estimate() {
    const line::LineView& v = behavior_->line();
    msg::LineEstimate m;
    lineup::stamp(m.header(), ctx_->now(), estimate_seq_++, "map");
    const line::Pose2& pos = behavior_->point_of_service();
    m.point_of_service().x_m(pos.x_m);
    m.point_of_service().y_m(pos.y_m);
    if (v.join_pose) {
      m.end_of_line().x_m(v.join_pose->x_m);
      m.end_of_line().y_m(v.join_pose->y_m);
      m.end_of_line().theta_rad(v.join_pose->theta_rad);
    }
    m.direction_rad(v.direction_rad);
    m.valid(v.valid ? 1 : 0);
    const line::State s = behavior_->state();
    const bool in_line = s == line::State::kInLine || s == line::State::kAtHead;
    m.robot_in_line(in_line ? 1 : 0);
    m.robot_index(static_cast<std::uint32_t>(in_line ? std::max(0, behavior_->people_ahead()) : 0));
    m.confidence(v.valid ? 0.8f : 0.0f);
    for (std::size_t k = 0; k < v.members.size() && k < 32; ++k) {
      msg::LineMember lm;
      lm.pose().x_m(v.members[k].pose.x_m);
      lm.pose().y_m(v.members[k].pose.y_m);
      lm.pose().theta_rad(v.members[k].pose.theta_rad);
      lm.orientation_confidence(static_cast<float>(v.members[k].orientation_confidence));
      lm.gap_m(static_cast<float>(k < v.gaps_m.size() ? v.gaps_m[k] : 0.0));
      lm.index(static_cast<std::uint32_t>(k));
      m.members().push_back(lm);
    }
    estimate_pub_.publish(m);
  }

  lineup::Context* ctx_ = nullptr;
  std::unique_ptr<line::Behavior> behavior_;
  double period_s_ = 0.1;
  double pose_timeout_s_ = 5.0;
  std::uint32_t task_id_ = 0;
  std::optional<line::Pose2> nav_pose_, odom_, odom_at_nav_;
  double last_pose_s_ = 0.0;
  double task_start_s_ = 0.0;
  line::PoseHistory history_{5.0};
  line::RangePoints ranges_;
  double head_pan_rad_ = 0.0;
  bool head_moving_ = false;
  std::optional<double> last_pan_cmd_;
  double last_pan_s_ = 0.0;
  line::State last_state_ = line::State::kIdle;
  std::string last_detail_;
  double last_plan_log_s_ = -1e9;  // the last debug line of the plan
  std::string failed_detail_;
  std::uint64_t dropped_ = 0;
  std::uint64_t cmd_seq_ = 0, head_seq_ = 0, speech_seq_ = 0, status_seq_ = 0, estimate_seq_ = 0;
  lineup::Publisher<msg::VelocityCommand> cmd_pub_;
  lineup::Publisher<msg::PanTiltCommand> head_pub_;
  lineup::Publisher<msg::SpeechRequest> speech_pub_;
  lineup::Publisher<msg::LineStatus> status_pub_;
  lineup::Publisher<msg::LineEstimate> estimate_pub_;
  lineup::Subscription task_sub_, pose_sub_, odom_sub_, people_sub_, laser_sub_, sonar_sub_, bump_sub_, head_sub_;
  lineup::Timer timer_, status_timer_;
  lineup::Publisher<msg::CameraDemand> demand_pub_;
  double camera_rate_hz_ = 100.0;
  double in_line_camera_rate_hz_ = 2.0;
  double head_tilt_rad_ = 0.0;
  double joining_camera_rate_hz_ = 2.5;
  double driving_camera_rate_hz_ = 2.0;
  double demanded_hz_ = -1.0;  // the rate last published
  std::uint64_t demand_seq_ = 0;
};

}  // namespace behavior

LINEUP_REGISTER_COMPONENT(behavior::StandInLine)
