// vision::PeopleDetector — everyone in view of the stereo pair, in the robot frame: the paper's
// Table 1 pipeline (lineup::people_detection) behind a thin adapter. See
// docs/components/people_detector.md.
//
// | topic             | dir | type              | QoS    | rate                     | notes |
// |-------------------|-----|-------------------|--------|--------------------------|-------|
// | camera/stereo     | in  | msg::StereoFrame  | sensor | as the camera (5 Hz sim) | rectified mono8 pair + calibration; only the newest pending frame is kept |
// | head/state        | in  | msg::PanTiltState | state  | as the head (20 Hz)      | pan/tilt, rad; interpolated at the frame's stamp |
// | base/odom         | in  | msg::Odometry     | sensor | as the base (50 Hz)      | optional: the base's motion between frames is taken out of the tracks |
// | people/detections | out | msg::People       | sensor | one per processed frame  | frame "base" (x forward, y left, z up), m, rad; nearest first |
//
// Parameters: every DetectorConfig field (detector_params.hpp), the head mount (pan_axis_x_m,
// pan_axis_y_m, tilt_axis_z_m, camera_forward_m, camera_lateral_m, camera_up_m), tracking
// (track_gate_m, track_max_missed; base/odom, when published, takes the base's own motion out),
// side_view_deg, default_pan_deg, default_tilt_deg,
// head_state_max_age_s, frame_id, log_every_s.
//
// Processing runs on the executor after the sample callback returns (Context::post): a frame
// that arrives while another is pending replaces it (counted as dropped). Malformed frames and
// head states are dropped, counted and logged at most once per log_every_s. Nothing non-finite
// is ever published.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <deque>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <spdlog/spdlog.h>
#include <lineup/core/component.hpp>
#include <lineup/core/header.hpp>
#include <lineup/people_detection/detector.hpp>
#include <lineup/people_detection/detector_params.hpp>
#include <lineup/people_detection/head_mount.hpp>
#include <lineup/people_detection/tracker.hpp>
#include <lineup/topics.hpp>

#include "frame_input.hpp"

namespace vision {

namespace msg = lineup::msg;
namespace pd = lineup::people_detection;
namespace topics = lineup::topics;

constexpr double kDegToRad = 3.14159265358979323846 / 180.0;
constexpr std::size_t kMaxPeople = 32;  // msg::People's bound

// A warning at the first event and then at most once per period, with the running count.
class Throttled {
 public:
  bool due(std::chrono::steady_clock::duration period) {
    ++count_;
    const auto now = std::chrono::steady_clock::now();
    if (count_ == 1 || now - last_ >= period) {
      last_ = now;
      return true;
    }
    return false;
  }
  std::uint64_t count() const { return count_; }

 private:
  std::uint64_t count_ = 0;
  std::chrono::steady_clock::time_point last_{};
};

struct HeadSample {
  std::uint64_t stamp_ns = 0;
  pd::HeadAngles angles;
};

struct OdomSample {
  std::uint64_t stamp_ns = 0;
  double x_m = 0.0, y_m = 0.0, theta_rad = 0.0;  // base pose in the odometry frame
};

class PeopleDetector final : public lineup::Component {
 public:
  void on_configure(lineup::Context& ctx) override {
    ctx_ = &ctx;
    auto& p = ctx.params();
    detector_.emplace(pd::detector_config_from(p));
    mount_ = pd::head_mount_from(p);
    tracker_.emplace(pd::tracker_config_from(p));
    side_view_rad_ = kDegToRad * p.get_in_range<double>(
                                     "side_view_deg", 30.0, 0.0, 90.0,
                                     "facing SIDE when within this of square to the line of sight, deg");
    default_head_.pan_rad = kDegToRad * p.get_in_range<double>(
                                            "default_pan_deg", 0.0, -180.0, 180.0,
                                            "pan assumed until head/state arrives, deg");
    default_head_.tilt_rad = kDegToRad * p.get_in_range<double>(
                                             "default_tilt_deg", 0.0, -90.0, 90.0,
                                             "tilt assumed until head/state arrives, deg");
    head_max_age_ns_ = static_cast<std::uint64_t>(
        1e9 * p.get_in_range<double>("head_state_max_age_s", 1.0, 0.0, 60.0,
                                     "frames farther than this from any head/state use the "
                                     "nearest one but are logged, s"));
    frame_id_ = p.get<std::string>("frame_id", "base", "frame of the published detections");
    log_every_ = std::chrono::duration_cast<std::chrono::steady_clock::duration>(
        std::chrono::duration<double>(p.get_in_range<double>(
            "log_every_s", 10.0, 0.1, 3600.0, "repeated warnings at most this often, s (wall)")));

    pub_ = ctx.publisher(topics::kPeople);
    frame_sub_ = ctx.subscribe(topics::kCameraStereo,
                               [this](const msg::StereoFrame& f) { on_frame(f); });
    head_sub_ = ctx.subscribe(topics::kHeadState,
                              [this](const msg::PanTiltState& h) { on_head(h); });
    odom_sub_ = ctx.subscribe(topics::kBaseOdom, [this](const msg::Odometry& o) { on_odom(o); });
  }
  void on_activate() override { active_ = true; }
  void on_deactivate() override {
    active_ = false;
    has_pending_ = false;
    tracker_->reset();
    last_odom_.reset();
  }
  void on_cleanup() override {
    ctx_->log().info(
        "frames: {} received, {} processed, {} dropped behind, {} malformed, {} lost in "
        "transport; {} bad head states; {} detections dropped as non-finite",
        received_, processed_, behind_.count(), malformed_.count(), frame_sub_.dropped(),
        bad_head_.count(), nonfinite_.count());
    frame_sub_.reset();
    head_sub_.reset();
    odom_sub_.reset();
    pub_.reset();
  }

 private:
  void on_frame(const msg::StereoFrame& f) {
    if (!active_) return;
    ++received_;
    // Unpack into the scratch frame first: a malformed frame must not spoil the pending one.
    const std::string reason = pd::unpack_stereo_frame(f, scratch_);
    if (!reason.empty()) {
      if (malformed_.due(log_every_)) {
        ctx_->log().warn("{}: frame seq {} dropped: {} ({} malformed so far)",
                         ctx_->resolve(topics::kCameraStereo.name), f.header().seq(), reason,
                         malformed_.count());
      }
      return;
    }
    if (has_pending_ && behind_.due(log_every_)) {
      ctx_->log().warn("{}: processing falls behind; frame seq {} replaced unprocessed ({} so far)",
                       ctx_->resolve(topics::kCameraStereo.name), pending_.seq, behind_.count());
    }
    std::swap(pending_, scratch_);
    has_pending_ = true;
    if (!posted_) {
      posted_ = true;
      std::weak_ptr<int> alive = alive_;
      ctx_->post([this, alive] {
        if (alive.expired()) return;
        posted_ = false;
        try {
          process();
        } catch (const std::exception& e) {
          ctx_->log().error("processing a frame failed: {}", e.what());
        }
      });
    }
  }

  void on_head(const msg::PanTiltState& h) {
    const double pan = h.pan_rad(), tilt = h.tilt_rad();
    if (!std::isfinite(pan) || !std::isfinite(tilt) || std::abs(tilt) > 1.5 ||
        std::abs(pan) > 10.0) {
      if (bad_head_.due(log_every_)) {
        ctx_->log().warn("{}: state seq {} dropped: pan {} tilt {} rad not finite or out of range "
                         "({} so far)",
                         ctx_->resolve(topics::kHeadState.name), h.header().seq(), pan, tilt,
                         bad_head_.count());
      }
      return;
    }
    HeadSample s{h.header().stamp_ns(), {pan, tilt}};
    if (!heads_.empty() && s.stamp_ns < heads_.back().stamp_ns) heads_.clear();  // time reset
    heads_.push_back(s);
    while (heads_.size() > 64) heads_.pop_front();
  }

  void on_odom(const msg::Odometry& o) {
    const auto& p = o.pose();
    if (!std::isfinite(p.x_m()) || !std::isfinite(p.y_m()) || !std::isfinite(p.theta_rad())) {
      if (bad_odom_.due(log_every_)) {
        ctx_->log().warn("{}: sample seq {} dropped: pose not finite ({} so far)",
                         ctx_->resolve(topics::kBaseOdom.name), o.header().seq(),
                         bad_odom_.count());
      }
      return;
    }
    OdomSample s{o.header().stamp_ns(), p.x_m(), p.y_m(), p.theta_rad()};
    if (!odoms_.empty() && s.stamp_ns < odoms_.back().stamp_ns) odoms_.clear();  // time reset
    odoms_.push_back(s);
    while (odoms_.size() > 128) odoms_.pop_front();
  }

  // The base's odometry pose nearest to time t, if one is within 0.2 s.
  std::optional<OdomSample> odom_at(std::uint64_t t) const {
    const OdomSample* best = nullptr;
    std::uint64_t best_gap = 200'000'000;
    for (const auto& o : odoms_) {
      const std::uint64_t gap = t > o.stamp_ns ? t - o.stamp_ns : o.stamp_ns - t;
      if (gap <= best_gap) {
        best_gap = gap;
        best = &o;
      }
    }
    if (best == nullptr) return std::nullopt;
    return *best;
  }

  // Carries the tracks into this frame's robot frame by the odometry since the last frame.
  void take_out_robot_motion(std::uint64_t t) {
    const std::optional<OdomSample> now = odom_at(t);
    if (now && last_odom_) {
      const double dx = now->x_m - last_odom_->x_m, dy = now->y_m - last_odom_->y_m;
      const double c = std::cos(last_odom_->theta_rad), s = std::sin(last_odom_->theta_rad);
      tracker_->robot_moved(c * dx + s * dy, -s * dx + c * dy,
                            std::remainder(now->theta_rad - last_odom_->theta_rad,
                                           2.0 * 3.14159265358979323846));
    }
    last_odom_ = now;
  }

  // The head at time t: interpolated between the samples around it, else the nearest one.
  pd::HeadAngles head_at(std::uint64_t t) {
    if (heads_.empty()) {
      if (no_head_.due(log_every_ * 6)) {
        ctx_->log().warn("no {} yet: assuming pan {:.3f} tilt {:.3f} rad ({} frames so far)",
                         ctx_->resolve(topics::kHeadState.name), default_head_.pan_rad,
                         default_head_.tilt_rad, no_head_.count());
      }
      return default_head_;
    }
    const HeadSample* nearest = nullptr;
    if (t <= heads_.front().stamp_ns) {
      nearest = &heads_.front();
    } else if (t >= heads_.back().stamp_ns) {
      nearest = &heads_.back();
    } else {
      for (std::size_t i = 1; i < heads_.size(); ++i) {
        const HeadSample& a = heads_[i - 1];
        const HeadSample& b = heads_[i];
        if (t > b.stamp_ns) continue;
        const double span = static_cast<double>(b.stamp_ns - a.stamp_ns);
        const double w = span > 0.0 ? static_cast<double>(t - a.stamp_ns) / span : 1.0;
        return {a.angles.pan_rad + w * (b.angles.pan_rad - a.angles.pan_rad),
                a.angles.tilt_rad + w * (b.angles.tilt_rad - a.angles.tilt_rad)};
      }
      nearest = &heads_.back();
    }
    const std::uint64_t age = t > nearest->stamp_ns ? t - nearest->stamp_ns : nearest->stamp_ns - t;
    if (age > head_max_age_ns_ && stale_head_.due(log_every_)) {
      ctx_->log().warn("{}: nearest state is {:.2f} s from frame time ({} frames so far)",
                       ctx_->resolve(topics::kHeadState.name), static_cast<double>(age) * 1e-9,
                       stale_head_.count());
    }
    return nearest->angles;
  }

  // At debug level, every frame: who was found and which clusters the person checks turned
  // down, and why (level frame: x right, z forward of the camera).
  void log_frame(const pd::DetectionResult& res, const pd::HeadAngles& head) {
    if (!ctx_->log().should_log(spdlog::level::debug)) return;
    std::string people, rejected;
    for (const auto& d : res.people) {
      people += fmt::format(" (x {:.2f}, z {:.2f}, top {:.2f} m, {:.0f} deg)", d.x_m, d.z_m, d.height_m,
                            d.orientation_rad * 180.0 / 3.14159265358979323846);
    }
    for (const auto& r : res.rejected) {
      rejected += fmt::format(" {} (x {:.2f}, z {:.2f}, top {:.2f} m, {} cells)", pd::to_string(r.reason), r.x_m,
                              r.z_m, r.top_m, r.cells);
    }
    ctx_->log().debug("frame seq {} (pan {:.2f}, tilt {:.2f} rad): {} found:{}; {} clusters; rejected:{}", work_.seq,
                      head.pan_rad, head.tilt_rad, res.people.size(), people.empty() ? " none" : people, res.clusters,
                      rejected.empty() ? " none" : rejected);
  }

  void process() {
    if (!active_ || !has_pending_) return;
    std::swap(work_, pending_);
    has_pending_ = false;
    const auto wall0 = std::chrono::steady_clock::now();
    const pd::HeadAngles head = head_at(work_.stamp_ns);
    const double baseline = work_.geometry.baseline_m;
    const pd::CameraLevel level = pd::camera_level(mount_, head, baseline);
    const pd::DetectionResult res =
        detector_->detect(work_.left_view(), work_.right_view(), work_.geometry, level);
    ++processed_;
    if (res.status != pd::Status::kOk) {
      if (failed_.due(log_every_)) {
        ctx_->log().warn("{}: frame seq {} not processed: {} ({} so far)",
                         ctx_->resolve(topics::kCameraStereo.name), work_.seq, res.reason,
                         failed_.count());
      }
      return;
    }
    const pd::LevelToRobot to_robot(mount_, head, baseline);
    struct Out {
      pd::RobotFrameDetection r;
      const pd::Detection* d;
    };
    std::vector<Out> outs;
    outs.reserve(res.people.size());
    for (const auto& d : res.people) outs.push_back({to_robot.transform(d), &d});
    std::sort(outs.begin(), outs.end(),
              [](const Out& a, const Out& b) { return a.r.range_m < b.r.range_m; });

    msg::People m;
    auto& people = m.people();
    people.reserve(std::min(outs.size(), kMaxPeople));
    std::vector<pd::FloorPoint> positions;
    for (const auto& o : outs) {
      if (people.size() == kMaxPeople) break;
      msg::PersonDetection pdm = to_message(*o.d, o.r);
      if (!finite(pdm)) {
        if (nonfinite_.due(log_every_)) {
          ctx_->log().warn("frame seq {}: a detection with non-finite values dropped ({} so far)",
                           work_.seq, nonfinite_.count());
        }
        continue;
      }
      people.push_back(pdm);
      positions.push_back(o.r.position);
    }
    log_frame(res, head);
    take_out_robot_motion(work_.stamp_ns);
    const auto ids = tracker_->update(positions);
    for (std::size_t i = 0; i < people.size(); ++i) people[i].id(ids[i]);

    lineup::stamp(m.header(), lineup::Nanos(static_cast<std::int64_t>(work_.stamp_ns)), seq_++,
                  frame_id_);
    m.source_seq(work_.seq);
    const auto now_ns = static_cast<std::uint64_t>(std::max<std::int64_t>(0, ctx_->now().count()));
    double latency_s = now_ns > work_.stamp_ns ? static_cast<double>(now_ns - work_.stamp_ns) * 1e-9
                                               : 0.0;
    // On a simulated clock that barely moved (or jumped), fall back to the time spent here.
    if (!std::isfinite(latency_s) || latency_s > 3600.0) {
      latency_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count();
    }
    m.processing_time_s(static_cast<float>(latency_s));
    pub_.publish(m);
  }

  msg::PersonDetection to_message(const pd::Detection& d, const pd::RobotFrameDetection& r) const {
    msg::PersonDetection o;
    o.position().x_m(r.position.x_m);
    o.position().y_m(r.position.y_m);
    o.position().z_m(r.chest_height_m);
    o.theta_rad(static_cast<float>(r.theta_rad));
    const double chest = std::clamp(d.chest.score, 0.0, 1.0);
    const bool known = d.facing != pd::Facing::kUnknown;
    o.orientation_confidence(
        static_cast<float>(chest * (known ? 0.5 + 0.5 * std::clamp(d.facing_confidence, 0.0, 1.0)
                                          : 0.5)));
    o.chest_x_m(static_cast<float>(r.position.x_m));
    o.chest_y_m(static_cast<float>(r.position.y_m));
    o.chest_a_m(static_cast<float>(d.chest.semi_major_m));
    o.chest_b_m(static_cast<float>(d.chest.semi_minor_m));
    o.chest_angle_rad(static_cast<float>(r.chest_angle_rad));
    o.chest_score(static_cast<float>(d.chest.score));
    o.head_x_m(static_cast<float>(r.head.x_m));
    o.head_y_m(static_cast<float>(r.head.y_m));
    o.head_radius_m(static_cast<float>(d.head.found ? d.head.radius_m : 0.0));
    o.head_score(static_cast<float>(d.head.found ? d.head.score : 0.0));
    o.head_height_m(static_cast<float>(d.height_m));
    o.chest_height_m(static_cast<float>(d.chest_height_m));
    o.confidence(static_cast<float>(std::clamp(d.confidence, 0.0, 1.0)));
    o.id(0);
    o.point_count(static_cast<std::uint32_t>(std::max(0, d.cluster_cells)));
    o.facing(facing_of(d));
    o.reserved().fill(0);
    return o;
  }

  // FRONT / BACK from the head offset; SIDE when the facing is within side_view_deg of square to
  // the line of sight (level frame: the camera at the origin).
  std::uint8_t facing_of(const pd::Detection& d) const {
    if (d.facing == pd::Facing::kUnknown) return msg::PERSON_FACING_UNKNOWN;
    const double r = std::hypot(d.x_m, d.z_m);
    if (r > 0.0) {
      const double view_cos = (d.facing_x * -d.x_m + d.facing_z * -d.z_m) / r;
      if (std::abs(view_cos) < std::sin(side_view_rad_)) return msg::PERSON_FACING_SIDE;
    }
    return d.facing == pd::Facing::kFront ? msg::PERSON_FACING_FRONT : msg::PERSON_FACING_BACK;
  }

  static bool finite(const msg::PersonDetection& p) {
    for (double v : {p.position().x_m(), p.position().y_m(), p.position().z_m()}) {
      if (!std::isfinite(v)) return false;
    }
    for (float v : {p.theta_rad(), p.orientation_confidence(), p.chest_x_m(), p.chest_y_m(),
                    p.chest_a_m(), p.chest_b_m(), p.chest_angle_rad(), p.chest_score(),
                    p.head_x_m(), p.head_y_m(), p.head_radius_m(), p.head_score(),
                    p.head_height_m(), p.chest_height_m(), p.confidence()}) {
      if (!std::isfinite(v)) return false;
    }
    return true;
  }

  lineup::Context* ctx_ = nullptr;
  std::optional<pd::PeopleDetector> detector_;
  std::optional<pd::Tracker> tracker_;
  pd::HeadMount mount_;
  pd::HeadAngles default_head_;
  double side_view_rad_ = 0.0;
  std::uint64_t head_max_age_ns_ = 0;
  std::string frame_id_;
  std::chrono::steady_clock::duration log_every_{};

  lineup::Publisher<msg::People> pub_;
  lineup::Subscription frame_sub_, head_sub_, odom_sub_;
  std::deque<HeadSample> heads_;
  std::deque<OdomSample> odoms_;
  std::optional<OdomSample> last_odom_;
  pd::FrameInput scratch_, pending_, work_;
  bool has_pending_ = false, posted_ = false, active_ = false;
  std::shared_ptr<int> alive_ = std::make_shared<int>(0);
  std::uint64_t seq_ = 0, received_ = 0, processed_ = 0;
  Throttled malformed_, behind_, bad_head_, bad_odom_, nonfinite_, failed_, no_head_, stale_head_;
};

}  // namespace vision

LINEUP_REGISTER_COMPONENT(vision::PeopleDetector)
