// nav::NavigatorComponent — goals in, velocity commands out: the thin DDS adapter of
// lineup::navigation (costmap, A* planner, dynamic-window controller, goal logic). See
// docs/components/navigator.md.
//
// | topic             | dir | type                 | QoS     | rate                   | notes |
// |-------------------|-----|----------------------|---------|------------------------|-------|
// | nav/goal          | in  | msg::NavGoal         | event   | on demand              | GO (preempts) / CANCEL; frame "map" (or empty) |
// | nav/pose          | in  | msg::PoseEstimate    | state   | the localiser's rate   | X_map_base; between updates odometry carries it on |
// | base/odom         | in  | msg::Odometry        | sensor  | 50 Hz                  | frame "odom" |
// | base/sonar        | in  | msg::SonarRing       | sensor  | 10 Hz                  | echoes become obstacle points (m) |
// | base/laser        | in  | msg::LaserStripeScan | sensor  | 10 Hz                  | returns become obstacle points (m) |
// | base/bumpers      | in  | msg::BumpPanels      | sensor  | 10 Hz, and on change   | a pressed panel aborts the goal |
// | people/detections | in  | msg::People          | sensor  | camera rate            | robot frame; personal-space costs |
// | nav/cmd_vel       | out | msg::VelocityCommand | command | control_rate_hz (10)   | while a goal runs, one zero after; source NAVIGATOR |
// | nav/status        | out | msg::NavStatus       | state   | on change, status_rate_hz (2) while active | distance remaining (m), eta (s), reason |
// | camera/stereo/demand | out | msg::CameraDemand | event   | 2 Hz                   | people_rate_hz (0.5) while a goal runs and someone may be near (attention_*), else 0 |
#include <chrono>
#include <cmath>
#include <filesystem>
#include <memory>
#include <numbers>
#include <optional>

#include <lineup/core/component.hpp>
#include <lineup/core/header.hpp>
#include <lineup/map/occupancy_map.hpp>
#include <lineup/nav/attention.hpp>
#include <lineup/nav/navigator.hpp>
#include <lineup/topics.hpp>
#include <spdlog/spdlog.h>

namespace nav_component {

namespace msg = lineup::msg;
namespace topics = lineup::topics;
namespace geom = lineup::geom;
namespace nav = lineup::nav;
using lineup::Nanos;

constexpr double kDeg = std::numbers::pi / 180.0;

std::filesystem::path config_path(const std::string& p) {
  if (std::filesystem::path(p).is_absolute()) return p;
  return std::filesystem::path(LINEUP_SOURCE_CONFIG_DIR) / p;
}

std::uint8_t to_msg(nav::GoalState s) {
  switch (s) {
    case nav::GoalState::kNone: return msg::NAV_STATE_NONE;
    case nav::GoalState::kAccepted: return msg::NAV_STATE_ACCEPTED;
    case nav::GoalState::kActive: return msg::NAV_STATE_ACTIVE;
    case nav::GoalState::kSucceeded: return msg::NAV_STATE_SUCCEEDED;
    case nav::GoalState::kAborted: return msg::NAV_STATE_ABORTED;
    case nav::GoalState::kRejected: return msg::NAV_STATE_REJECTED;
    case nav::GoalState::kCancelled: return msg::NAV_STATE_CANCELLED;
  }
  return msg::NAV_STATE_NONE;
}

geom::Pose2 pose_of(const msg::Pose2D& p) { return {p.x_m(), p.y_m(), p.theta_rad()}; }

class NavigatorComponent final : public lineup::Component {
 public:
  void on_configure(lineup::Context& ctx) override {
    ctx_ = &ctx;
    auto& p = ctx.params();
    const auto map_file = config_path(p.get<std::string>("map", "maps/xavier_floor.yaml",
                                                         "occupancy map YAML; absolute or relative to config/"));
    nav::NavigatorConfig cfg;
    auto& cc = cfg.controller;
    cc.max_v_mps = p.get_in_range<double>("max_v_mps", 0.20, 0.01, 2.0, "top speed, m/s (Xavier: 0.20)");
    cc.max_omega_radps = p.get_in_range<double>("max_omega_radps", 0.8, 0.05, 6.0, "top rotation rate, rad/s");
    cc.accel_mps2 = p.get_in_range<double>("accel_mps2", 0.3, 0.01, 5.0, "acceleration limit, m/s^2");
    cc.rot_accel_radps2 = p.get_in_range<double>("rot_accel_radps2", 1.5, 0.01, 20.0, "rotational acceleration, rad/s^2");
    const double rate_hz = p.get_in_range<double>("control_rate_hz", 10.0, 1.0, 50.0, "control rate, Hz");
    cc.period_s = 1.0 / rate_hz;
    cc.safety_margin_m = p.get_in_range<double>("safety_margin_m", 0.06, 0.0, 1.0, "clearance kept beyond the radius, m");
    cc.lookahead_m = p.get_in_range<double>("lookahead_m", 0.6, 0.1, 5.0, "carrot distance along the path, m");
    cfg.costmap.robot_radius_m = p.get_in_range<double>("robot_radius_m", 0.31, 0.05, 2.0, "robot radius, m");
    cfg.costmap.inflation_m = p.get_in_range<double>("inflation_m", 0.45, 0.0, 5.0, "cost gradient beyond the radius, m");
    cfg.costmap.obstacle_persist_s =
        p.get_in_range<double>("obstacle_persist_s", 1.0, 0.0, 30.0, "sensed obstacles are kept this long, s");
    pose_wait_s_ = p.get_in_range<double>("pose_wait_s", 10.0, 0.0, 600.0,
                                          "a goal that arrives before the first pose waits this long for one, s");
    cfg.costmap.window_m = p.get_in_range<double>("window_m", 3.0, 0.5, 20.0, "sensed obstacles kept within, m");
    cfg.xy_tolerance_m = p.get_in_range<double>("xy_tolerance_m", 0.15, 0.01, 5.0, "default position tolerance, m");
    cfg.yaw_tolerance_rad =
        p.get_in_range<double>("yaw_tolerance_deg", 8.0, 0.5, 180.0, "default heading tolerance, degrees") * kDeg;
    cfg.replan_period_s = p.get_in_range<double>("replan_period_s", 3.0, 0.1, 60.0, "replanning period, s");
    cfg.blocked_replan_s = p.get_in_range<double>("blocked_replan_s", 2.0, 0.1, 60.0, "replan when blocked this long, s");
    cfg.blocked_timeout_s =
        p.get_in_range<double>("blocked_timeout_s", 30.0, 0.5, 600.0, "give up when blocked this long, s");
    sensor_range_m_ = p.get_in_range<double>("sensor_range_m", 2.5, 0.2, 10.0, "echoes beyond this are ignored, m");
    use_sonar_ = p.get<bool>("use_sonar", true, "sonar echoes become obstacles");
    use_laser_ = p.get<bool>("use_laser", true, "laser returns become obstacles");
    const double status_hz = p.get_in_range<double>("status_rate_hz", 2.0, 0.1, 50.0, "nav/status rate while active, Hz");
    people_rate_hz_ = p.get_in_range<double>("people_rate_hz", 0.5, 0.0, 1000.0,
                                             "stereo pairs asked for while driving (camera/stereo/demand: personal-space costs), Hz");
    people_on_attention_ = p.get<bool>(
        "people_on_attention", true,
        "ask for pairs only while someone may be near: a range return the map does not explain, people seen, "
        "a goal's first seconds (false: all the way)");
    nav::AttentionConfig ac;
    ac.range_m = p.get_in_range<double>("attention_range_m", ac.range_m, 0.1, 20.0,
                                        "range returns beyond this do not turn the camera on, m");
    ac.unexplained_m = p.get_in_range<double>("attention_unexplained_m", ac.unexplained_m, 0.0, 5.0,
                                              "a return this much nearer than the map's range turns it on, m");
    ac.hold_s = p.get_in_range<double>("attention_hold_s", ac.hold_s, 0.0, 600.0, "pairs for this long after, s");
    ac.start_s = p.get_in_range<double>("attention_start_s", ac.start_s, 0.0, 600.0,
                                        "pairs for this long after a goal starts, s");
    try {
      nav_ = std::make_unique<nav::Navigator>(lineup::map::load_map(map_file), cfg);
      attention_ = std::make_unique<nav::PeopleAttention>(ac);
    } catch (const std::invalid_argument& e) {
      throw std::runtime_error(std::string("bad parameters: ") + e.what());
    }
    ctx.log().info("map {} ({} x {} cells of {} m)", map_file.string(), nav_->costmap().map().width,
                   nav_->costmap().map().height, nav_->costmap().map().resolution_m);

    cmd_pub_ = ctx.publisher(topics::kNavCmdVel);
    status_pub_ = ctx.publisher(topics::kNavStatus);
    demand_pub_ = ctx.publisher(topics::kCameraStereoDemand);
    goal_sub_ = ctx.subscribe(topics::kNavGoal, [this](const msg::NavGoal& g) { on_goal(g); });
    pose_sub_ = ctx.subscribe(topics::kNavPose, [this](const msg::PoseEstimate& e) { on_pose(e); });
    odom_sub_ = ctx.subscribe(topics::kBaseOdom, [this](const msg::Odometry& o) { odom_ = pose_of(o.pose()); });
    sonar_sub_ = ctx.subscribe(topics::kBaseSonar, [this](const msg::SonarRing& s) { on_sonar(s); });
    laser_sub_ = ctx.subscribe(topics::kBaseLaser, [this](const msg::LaserStripeScan& s) { on_laser(s); });
    bump_sub_ = ctx.subscribe(topics::kBaseBumpers, [this](const msg::BumpPanels& b) {
      bool any = false;
      for (std::size_t i = 0; i < std::min<std::size_t>(b.count(), 12); ++i) any = any || b.pressed()[i] != 0;
      bumped_ = any;
    });
    people_sub_ = ctx.subscribe(topics::kPeople, [this](const msg::People& people) { on_people(people); });
    control_timer_ = ctx.timer(std::chrono::duration_cast<Nanos>(std::chrono::duration<double>(cc.period_s)),
                               [this] { control(); });
    status_timer_ = ctx.timer(std::chrono::duration_cast<Nanos>(std::chrono::duration<double>(1.0 / status_hz)),
                              [this] {
                                if (nav_->active()) publish_status();
                              });
    demand_timer_ = ctx.timer(std::chrono::milliseconds(500), [this] { publish_demand(); });
  }

  void on_deactivate() override { send(0.0, 0.0); }
  void on_cleanup() override {
    control_timer_.reset();
    status_timer_.reset();
    demand_timer_.reset();
    goal_sub_.reset();
    pose_sub_.reset();
    odom_sub_.reset();
    sonar_sub_.reset();
    laser_sub_.reset();
    bump_sub_.reset();
    people_sub_.reset();
    nav_.reset();
    attention_.reset();
  }

 private:
  // People are seen (for their personal-space costs) while a goal runs and someone may be near;
  // the camera may rest else.
  void publish_demand() {
    const bool wanted = nav_->active() && (!people_on_attention_ || attention_->wanted(now_s()));
    if (wanted != camera_wanted_ && nav_->active()) {
      ctx_->log().debug("camera {} ({} range returns the map does not explain so far)",
                        wanted ? "asked for: someone may be near" : "at rest: nobody near", attention_->unexplained());
    }
    camera_wanted_ = wanted;
    msg::CameraDemand d;
    lineup::stamp(d.header(), ctx_->now(), demand_seq_++, "base");
    d.requester("navigator");
    d.rate_hz(static_cast<float>(wanted ? people_rate_hz_ : 0.0));
    d.hold_s(2.0f);  // refreshed every 0.5 s
    demand_pub_.publish(d);
  }
  double now_s() const { return std::chrono::duration<double>(ctx_->now()).count(); }

  // The robot in the map: the last estimate carried on by odometry since.
  std::optional<geom::Pose2> pose() const {
    if (!X_map_odom_ || !odom_) return std::nullopt;
    return geom::compose(*X_map_odom_, *odom_);
  }

  void on_pose(const msg::PoseEstimate& e) {
    const geom::Pose2 X = pose_of(e.pose());
    if (!std::isfinite(X.x_m) || !std::isfinite(X.y_m) || !std::isfinite(X.theta_rad)) {
      ++malformed_;
      ctx_->log().warn("nav/pose: non-finite pose dropped ({} so far)", malformed_);
      return;
    }
    if (!odom_) return;  // need odometry to carry it on
    X_map_odom_ = geom::compose(X, geom::inverse(*odom_));
  }

  void on_goal(const msg::NavGoal& g) {
    const std::string frame(lineup::frame_id(g.header()));
    if (g.action() == msg::NAV_ACTION_CANCEL) {
      pending_goal_.reset();
      const auto before = nav_->status().state;
      const auto s = nav_->cancel(g.goal_id());
      if (s.state != before) {
        ctx_->log().info("goal {} cancelled", s.goal_id);
        send(0.0, 0.0);
      }
      publish_status();
      return;
    }
    auto reject = [&](const std::string& why) {
      ctx_->log().warn("goal {} rejected: {}", g.goal_id(), why);
      nav::Status s;
      s.goal_id = g.goal_id();
      s.state = nav::GoalState::kRejected;
      s.reason = why;
      publish_status(s);
    };
    if (g.action() != msg::NAV_ACTION_GO) return reject("unknown action " + std::to_string(g.action()));
    if (g.goal_id() == 0) return reject("goal_id must be non-zero");
    if (!frame.empty() && frame != "map") return reject("goal frame '" + frame + "' is not 'map'");
    if (nav_->active() && g.goal_id() == nav_->status().goal_id) {  // a resend of the running goal
      publish_status();
      return;
    }
    const auto X = pose();
    if (!X) {
      // Just started: hold the goal (ACCEPTED) until the first pose, up to pose_wait_s.
      if (pose_wait_s_ <= 0.0) return reject("no pose yet (nav/pose and base/odom)");
      if (!pending_goal_) pending_since_s_ = now_s();
      pending_goal_ = g;
      nav::Status s;
      s.goal_id = g.goal_id();
      s.state = nav::GoalState::kAccepted;
      s.reason = "waiting for the first pose";
      publish_status(s);
      return;
    }
    pending_goal_.reset();
    nav::Goal goal;
    goal.id = g.goal_id();
    goal.target_W = pose_of(g.target());
    goal.xy_tolerance_m = g.xy_tolerance_m();
    goal.yaw_tolerance_rad = g.yaw_tolerance_rad();
    goal.max_v_mps = g.max_v_mps();
    goal.max_omega_radps = g.max_omega_radps();
    const bool was_active = nav_->active();
    const std::uint32_t old_id = nav_->status().goal_id;
    if (was_active) {  // tell the old goal's client first
      nav::Status old = nav_->status();
      old.state = nav::GoalState::kAborted;
      old.reason = "preempted by goal " + std::to_string(goal.id);
      publish_status(old);
    }
    const nav::Status s = nav_->go(goal, *X, now_s());
    attention_->on_goal(now_s());
    if (s.state == nav::GoalState::kRejected) {
      ctx_->log().warn("goal {} rejected: {}", s.goal_id, s.reason);
      if (was_active) send(0.0, 0.0);
    } else {
      ctx_->log().info("goal {} accepted: ({:.2f}, {:.2f}) {:.1f} m of path{}", s.goal_id, goal.target_W.x_m,
                       goal.target_W.y_m, s.distance_remaining_m,
                       was_active ? " (preempts goal " + std::to_string(old_id) + ")" : "");
    }
    publish_status();
  }

  void add_points(const std::optional<geom::Pose2>& X, std::vector<geom::Vec2>& pts_B, double t_s) {
    if (!X) return;
    for (auto& p : pts_B) p = geom::to_world(*X, p);
    nav_->add_obstacles(pts_B, t_s);
  }

  // The pose a scan is taken at, and whether its returns are looked at for someone near.
  struct ScanFrame {
    std::optional<geom::Pose2> X;
    double t_s = 0.0;
    bool attend = false;
  };
  ScanFrame scan_frame() const {
    ScanFrame f{pose(), now_s(), false};
    f.attend = f.X && people_on_attention_ && nav_->active();
    return f;
  }
  // A range return from the sensor at p_BS (robot frame) along bearing a_B: does the map explain it?
  void attend(const ScanFrame& f, geom::Vec2 p_BS, double a_B, double width_rad, double range_m) {
    if (!f.attend) return;
    attention_->on_return(nav_->costmap().map(), geom::to_world(*f.X, p_BS), f.X->theta_rad + a_B, width_rad,
                          range_m, f.t_s);
  }

  void on_sonar(const msg::SonarRing& s) {
    if (!use_sonar_) return;
    const ScanFrame f = scan_frame();
    std::vector<geom::Vec2> pts;
    for (std::size_t i = 0; i < 24; ++i) {
      if (!(s.fired_mask() & (1U << i))) continue;
      const double r = s.range_m()[i];
      if (!std::isfinite(r) || r < s.range_min_m()) continue;
      const double a = s.angle_rad()[i];
      attend(f, s.mount_radius_m() * geom::unit(a), a, s.beam_width_rad(), r);
      if (r > sensor_range_m_) continue;
      pts.push_back((s.mount_radius_m() + r) * geom::unit(a));
    }
    add_points(f.X, pts, f.t_s);
  }

  void on_laser(const msg::LaserStripeScan& s) {
    if (!use_laser_) return;
    const ScanFrame f = scan_frame();
    std::vector<geom::Vec2> pts;
    const std::size_t n = std::min<std::size_t>(s.count(), s.ranges_m().size());
    for (std::size_t i = 0; i < n; ++i) {
      const double r = s.ranges_m()[i];
      if (!std::isfinite(r) || r < s.range_min_m()) continue;
      const double a = s.angle_min_rad() + static_cast<double>(i) * s.angle_increment_rad();
      attend(f, geom::Vec2{s.mount_x_m(), 0.0}, a, 0.0, r);
      if (r > sensor_range_m_) continue;
      pts.push_back(geom::Vec2{s.mount_x_m(), 0.0} + r * geom::unit(a));
    }
    add_points(f.X, pts, f.t_s);
  }

  void on_people(const msg::People& people) {
    if (people.people().size() > 0) attention_->on_people_seen(now_s());
    const auto X = pose();
    if (!X) return;
    std::vector<nav::PersonObs> obs;
    for (const auto& d : people.people()) {
      const geom::Pose2 X_BP{d.position().x_m(), d.position().y_m(), d.theta_rad()};
      if (!std::isfinite(X_BP.x_m) || !std::isfinite(X_BP.y_m) || !std::isfinite(X_BP.theta_rad)) continue;
      obs.push_back({geom::compose(*X, X_BP)});
    }
    nav_->set_people(std::move(obs));
  }

  void control() {
    if (pending_goal_) {
      const msg::NavGoal g = *pending_goal_;
      if (pose()) {
        on_goal(g);
      } else if (now_s() - pending_since_s_ > pose_wait_s_) {
        pending_goal_.reset();
        ctx_->log().warn("goal {} rejected: no pose within {:.1f} s", g.goal_id(), pose_wait_s_);
        nav::Status s;
        s.goal_id = g.goal_id();
        s.state = nav::GoalState::kRejected;
        s.reason = "no pose yet (nav/pose and base/odom)";
        publish_status(s);
      }
    }
    const bool was_active = nav_->active();
    if (!was_active) return;
    const auto before = nav_->status().state;
    const nav::Command c = nav_->tick(pose(), now_s(), bumped_);
    send(c.v_mps, c.omega_radps);
    const auto& s = nav_->status();
    if (s.state != before) {
      if (s.state == nav::GoalState::kSucceeded) ctx_->log().info("goal {} succeeded", s.goal_id);
      if (s.state == nav::GoalState::kAborted) ctx_->log().warn("goal {} aborted: {}", s.goal_id, s.reason);
      publish_status();
    }
    if (!nav_->active()) send(0.0, 0.0);
  }

  void send(double v, double omega) {
    msg::VelocityCommand m;
    lineup::stamp(m.header(), ctx_->now(), cmd_seq_++, "base");
    m.v_mps(v);
    m.omega_radps(omega);
    m.timeout_ms(500);
    m.source(msg::VELOCITY_SOURCE_NAVIGATOR);
    cmd_pub_.publish(m);
  }

  void publish_status() { publish_status(nav_->status()); }
  void publish_status(const nav::Status& s) {
    msg::NavStatus m;
    lineup::stamp(m.header(), ctx_->now(), status_seq_++, "map");
    m.goal_id(s.goal_id);
    m.state(to_msg(s.state));
    m.distance_remaining_m(static_cast<float>(s.distance_remaining_m));
    m.eta_s(static_cast<float>(s.eta_s));
    m.reason(s.reason.substr(0, 128));
    status_pub_.publish(m);
  }

  lineup::Context* ctx_ = nullptr;
  std::unique_ptr<nav::Navigator> nav_;
  std::optional<geom::Pose2> odom_, X_map_odom_;
  bool bumped_ = false;
  std::optional<msg::NavGoal> pending_goal_;  // arrived before the first pose
  double pending_since_s_ = 0.0, pose_wait_s_ = 10.0;
  bool use_sonar_ = true, use_laser_ = true;
  double sensor_range_m_ = 2.5;
  std::uint64_t cmd_seq_ = 0, status_seq_ = 0, malformed_ = 0;
  lineup::Publisher<msg::VelocityCommand> cmd_pub_;
  lineup::Publisher<msg::NavStatus> status_pub_;
  lineup::Subscription goal_sub_, pose_sub_, odom_sub_, sonar_sub_, laser_sub_, bump_sub_, people_sub_;
  lineup::Timer control_timer_, status_timer_, demand_timer_;
  lineup::Publisher<msg::CameraDemand> demand_pub_;
  double people_rate_hz_ = 0.5;
  std::unique_ptr<nav::PeopleAttention> attention_;
  bool people_on_attention_ = true;
  bool camera_wanted_ = false;
  std::uint64_t demand_seq_ = 0;
};

}  // namespace nav_component

LINEUP_REGISTER_COMPONENT(nav_component::NavigatorComponent)
