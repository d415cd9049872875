// nav::Localizer — Monte Carlo localisation of the base on the occupancy map (issue 5), a thin
// adapter around lineup::localizer::Mcl (components/localizer/lib). docs/components/localizer.md.
//
// | topic            | dir | type                 | QoS    | rate                         | notes |
// |------------------|-----|----------------------|--------|------------------------------|-------|
// | base/odom        | in  | msg::Odometry        | sensor | 50 Hz (sim)                  | X_OB, frame "odom" |
// | base/sonar       | in  | msg::SonarRing       | sensor | 10 Hz (sim)                  | m; +inf = no echo; NaN / unfired ignored |
// | base/laser       | in  | msg::LaserStripeScan | sensor | 10 Hz (sim)                  | m; +inf = no return |
// | nav/initial_pose | in  | msg::PoseEstimate    | event  | on demand                    | frame "map"; re-initialises around it (covariance: spread) |
// | nav/pose         | out | msg::PoseEstimate    | state  | pose_rate_hz (20), from odom | X_MB = X_MO * X_OB(newest odom), frame "map" (X_MO held while lost); covariance, confidence, localized |
// | nav/map_odom     | out | msg::PoseEstimate    | state  | at every filter update       | X_MO, the map -> odom correction, frame "map" (held while lost) |
//
// The filter updates when the odometry moved update_min_distance_m / update_min_angle_deg since
// the last update, with the newest sonar sweep and laser scan (paired when their stamps are
// within scan_pairing_s), at the odometry interpolated to the scans' time. Parameters: see
// docs/components/localizer.md (degrees in config, radians inside).
#include <chrono>
#include <cmath>
#include <deque>
#include <filesystem>
#include <memory>
#include <numbers>
#include <optional>
#include <string>

#include <lineup/core/component.hpp>
#include <lineup/core/header.hpp>
#include <lineup/topics.hpp>
#include <spdlog/spdlog.h>

#include "lineup/geom/geometry.hpp"
#include "lineup/localizer/mcl.hpp"
#include "lineup/map/occupancy_map.hpp"

namespace nav {

namespace geom = lineup::geom;
namespace loc = lineup::localizer;
namespace msg = lineup::msg;
namespace topics = lineup::topics;
using geom::Pose2;

constexpr double kDeg = std::numbers::pi / 180.0;

std::filesystem::path resolve_config_path(const std::string& path) {
  std::filesystem::path p(path);
  if (p.is_absolute()) return p;
  return std::filesystem::path(LINEUP_SOURCE_CONFIG_DIR) / p;
}

struct Stamped {
  std::int64_t stamp_ns = 0;
  loc::RangeScan scan;
};

class Localizer final : public lineup::Component {
 public:
  void on_configure(lineup::Context& ctx) override {
    ctx_ = &ctx;
    auto& p = ctx.params();
    const auto map_param = p.get<std::string>("map", "maps/xavier_floor.yaml",
                                              "occupancy map YAML (ROS map_server); relative: against config/");
    const auto places_param =
        p.get<std::string>("places", "", "places YAML for initial_place (default: <map stem>.places.yaml)");
    const auto initial_place = p.get<std::string>("initial_place", "", "start at this named place of the map");
    const auto initial_pose = p.get<std::vector<double>>("initial_pose", {}, "start pose [x_m, y_m, theta_deg]");
    spread_m_ = p.get_in_range<double>("initial_spread_m", 0.6, 0.0, 10.0, "particles within this of the start, m");
    spread_rad_ = kDeg * p.get_in_range<double>("initial_spread_deg", 25.0, 0.0, 180.0,
                                                "particles within +- this of the start heading, deg");

    loc::MclParams mp;
    mp.particles = p.get_in_range<int>("particles", mp.particles, 10, 20000, "particles while not localized");
    mp.particles_localized = p.get_in_range<int>("particles_localized", mp.particles_localized, 10, 20000,
                                                 "particles while localized (at most `particles`)");
    mp.rot_per_rad = p.get_in_range<double>("rot_noise_per_rad", mp.rot_per_rad, 0.0, 2.0,
                                            "rotation noise per rotation, rad/rad");
    mp.rot_per_m = kDeg * p.get_in_range<double>("rot_noise_deg_per_m", mp.rot_per_m / kDeg, 0.0, 90.0,
                                                 "rotation noise per translation, deg/m");
    mp.trans_per_m = p.get_in_range<double>("trans_noise_per_m", mp.trans_per_m, 0.0, 2.0,
                                            "translation noise per translation, m/m");
    mp.trans_per_rad = p.get_in_range<double>("trans_noise_m_per_deg", mp.trans_per_rad * kDeg, 0.0, 0.1,
                                              "translation noise per rotation, m/deg") / kDeg;
    mp.update_min_distance_m = p.get_in_range<double>("update_min_distance_m", mp.update_min_distance_m, 0.0, 5.0,
                                                      "update after this much travel, m");
    mp.update_min_angle_rad = kDeg * p.get_in_range<double>("update_min_angle_deg", mp.update_min_angle_rad / kDeg,
                                                            0.0, 180.0, "update after this much rotation, deg");
    mp.clearance_m = p.get_in_range<double>("clearance_m", mp.clearance_m, 0.0, 1.0,
                                            "particles nearer a wall than this are impossible, m");
    mp.resample_ess_fraction = p.get_in_range<double>("resample_ess_fraction", mp.resample_ess_fraction, 0.01, 1.0,
                                                      "resample when N_eff < this x particles");
    mp.alpha_slow = p.get_in_range<double>("alpha_slow", mp.alpha_slow, 1e-4, 1.0, "long-term fit average rate");
    mp.alpha_fast = p.get_in_range<double>("alpha_fast", mp.alpha_fast, 1e-4, 1.0, "short-term fit average rate");
    mp.max_injection_fraction = p.get_in_range<double>("max_injection_fraction", mp.max_injection_fraction, 0.0, 1.0,
                                                       "at most this fraction of random particles per resampling");
    mp.localized_max_std_m = p.get_in_range<double>("localized_max_std_m", mp.localized_max_std_m, 0.01, 10.0,
                                                    "localized only with a position sigma below this, m");
    mp.localized_max_std_rad = kDeg * p.get_in_range<double>("localized_max_std_deg", mp.localized_max_std_rad / kDeg,
                                                             0.1, 180.0, "... and a heading sigma below this, deg");
    mp.localized_min_fit = p.get_in_range<double>("localized_min_fit", mp.localized_min_fit, 0.0, 1.0,
                                                  "... and a mean beam likelihood above this");
    use_sonar_ = p.get<bool>("use_sonar", true, "weigh particles with the sonar ring");
    use_laser_ = p.get<bool>("use_laser", true, "weigh particles with the laser stripe");
    hold_when_lost_ = p.get<bool>("hold_when_lost", true,
                                  "while not localized, keep the last localized map -> odom correction "
                                  "(the pose follows the odometry) instead of the particles' mean");
    mp.sonar.sigma_m = p.get_in_range<double>("sonar_sigma_m", mp.sonar.sigma_m, 0.01, 2.0, "sonar field sigma, m");
    mp.sonar.cap_range_m = p.get_in_range<double>("sonar_cap_m", mp.sonar.cap_range_m, 0.5, 20.0,
                                                  "sonar readings beyond this count as no echo, m");
    mp.sonar.weight = p.get_in_range<double>("sonar_weight", mp.sonar.weight, 0.0, 10.0, "sonar log-likelihood factor");
    mp.laser.sigma_m = p.get_in_range<double>("laser_sigma_m", mp.laser.sigma_m, 0.005, 2.0, "laser field sigma, m");
    mp.laser.cap_range_m = p.get_in_range<double>("laser_cap_m", mp.laser.cap_range_m, 0.5, 20.0,
                                                  "laser readings beyond this count as no return, m");
    mp.laser.weight = p.get_in_range<double>("laser_weight", mp.laser.weight, 0.0, 10.0, "laser log-likelihood factor");
    mp.laser.stride = p.get_in_range<int>("laser_stride", mp.laser.stride, 1, 64, "use every n-th laser ray");
    const double rate_hz = p.get_in_range<double>("pose_rate_hz", 20.0, 0.0, 1000.0,
                                                  "nav/pose rate from odometry, Hz (0: every odometry sample)");
    pose_period_ns_ = rate_hz > 0.0 ? static_cast<std::int64_t>(1e9 / rate_hz) : 0;
    pairing_ns_ = static_cast<std::int64_t>(
        1e9 * p.get_in_range<double>("scan_pairing_s", 0.05, 0.0, 1.0, "sonar and laser within this are one update, s"));
    const int seed = p.get_in_range<int>("seed", 1, 0, 1 << 30, "random seed");
    if (!use_sonar_ && !use_laser_) p.fail("use_sonar", "at least one of use_sonar and use_laser must be true");

    const auto map_path = resolve_config_path(map_param);
    lineup::map::OccupancyMap map;
    try {
      map = lineup::map::load_map(map_path);
    } catch (const std::exception& e) {
      p.fail("map", std::string("cannot be loaded: ") + e.what());
    }
    try {
      mcl_ = std::make_unique<loc::Mcl>(map, mp, static_cast<std::uint64_t>(seed));
    } catch (const std::invalid_argument& e) {
      p.fail("particles", e.what());
    }

    if (!initial_place.empty() && !initial_pose.empty()) p.fail("initial_place", "give initial_place or initial_pose, not both");
    if (!initial_place.empty()) {
      const auto places_path = places_param.empty() ? lineup::map::places_path_for(map_path)
                                                    : resolve_config_path(places_param);
      lineup::map::Places places;
      try {
        places = lineup::map::load_places(places_path);
      } catch (const std::runtime_error& e) {
        p.fail("places", std::string("cannot be loaded: ") + e.what());
      }
      if (!places.has(initial_place)) {
        p.fail("initial_place", "'" + initial_place + "' is not a place of " + places_path.string());
      }
      start_ = places.pose(initial_place);
    } else if (!initial_pose.empty()) {
      if (initial_pose.size() != 3) p.fail("initial_pose", "must be [x_m, y_m, theta_deg]");
      start_ = Pose2{initial_pose[0], initial_pose[1], initial_pose[2] * kDeg};
    }
    start_spread_ = {spread_m_, spread_rad_};

    pose_pub_ = ctx.publisher(topics::kNavPose);
    correction_pub_ = ctx.publisher(topics::kNavMapOdom);
    odom_sub_ = ctx.subscribe(topics::kBaseOdom, [this](const msg::Odometry& o) { on_odometry(o); });
    if (use_sonar_) sonar_sub_ = ctx.subscribe(topics::kBaseSonar, [this](const msg::SonarRing& s) { on_sonar(s); });
    if (use_laser_) {
      laser_sub_ = ctx.subscribe(topics::kBaseLaser, [this](const msg::LaserStripeScan& s) { on_laser(s); });
    }
    init_sub_ = ctx.subscribe(topics::kNavInitialPose, [this](const msg::PoseEstimate& e) { on_initial_pose(e); });
    ctx.log().info("map {} ({}x{} cells of {} m), {} particles, start {}", map_path.string(), map.width, map.height,
                   map.resolution_m, mp.particles,
                   start_ ? fmt::format("({:.2f}, {:.2f}, {:.1f} deg)", start_->x_m, start_->y_m, start_->theta_rad / kDeg)
                          : std::string("from nav/initial_pose"));
  }

  void on_deactivate() override {
    if (updates_ > 0) {
      ctx_->log().info("{} updates, {:.2f} ms per update on average, {} malformed samples dropped", updates_,
                       update_ms_total_ / static_cast<double>(updates_), dropped_);
    }
  }
  void on_cleanup() override {
    odom_sub_.reset();
    sonar_sub_.reset();
    laser_sub_.reset();
    init_sub_.reset();
    mcl_.reset();
  }

 private:
  struct OdomSample {
    std::int64_t stamp_ns;
    Pose2 X_OB;
  };

  void drop(const char* what) {
    ++dropped_;
    if (dropped_ <= 5) ctx_->log().warn("malformed {} dropped ({} so far)", what, dropped_);
  }

  void on_odometry(const msg::Odometry& o) {
    const Pose2 X_OB{o.pose().x_m(), o.pose().y_m(), o.pose().theta_rad()};
    if (!std::isfinite(X_OB.x_m) || !std::isfinite(X_OB.y_m) || !std::isfinite(X_OB.theta_rad)) return drop("odometry");
    const auto stamp = static_cast<std::int64_t>(o.header().stamp_ns());
    if (!odom_.empty() && stamp < odom_.back().stamp_ns) odom_.clear();  // time went back: a new run
    odom_.push_back({stamp, X_OB});
    while (odom_.size() > 2 && odom_.front().stamp_ns < stamp - 2'000'000'000) odom_.pop_front();
    if (start_) {  // the configured start or an initial pose waiting for odometry
      mcl_->initialize(*start_, start_spread_.first, start_spread_.second, X_OB);
      ctx_->log().info("initialised at ({:.2f}, {:.2f}, {:.1f} deg), spread {:.2f} m / {:.1f} deg", start_->x_m,
                       start_->y_m, start_->theta_rad / kDeg, start_spread_.first, start_spread_.second / kDeg);
      start_.reset();
      sonar_.reset();
      laser_.reset();
      publish_correction(stamp);
    }
    process(stamp);
    if (!mcl_->initialized()) return;
    if (pose_period_ns_ > 0 && last_pose_ns_ && stamp - *last_pose_ns_ < pose_period_ns_) return;
    last_pose_ns_ = stamp;
    publish(pose_pub_, pose_seq_, geom::compose(correction(), X_OB), stamp);
  }

  void on_sonar(const msg::SonarRing& m) {
    loc::RangeScan s;
    s.beam_width_rad = m.beam_width_rad();
    s.range_min_m = m.range_min_m();
    s.range_max_m = m.range_max_m();
    if (!(s.range_max_m > 0.0) || !std::isfinite(s.range_max_m) || !(s.beam_width_rad >= 0.0) ||
        !std::isfinite(m.mount_radius_m())) {
      return drop("sonar sweep");
    }
    for (std::size_t i = 0; i < 24; ++i) {
      if ((m.fired_mask() & (1U << i)) == 0) continue;
      const double a = m.angle_rad()[i];
      const double r = m.range_m()[i];
      if (!std::isfinite(a) || std::isnan(r) || r < 0.0) continue;
      s.beams.push_back({m.mount_radius_m() * geom::unit(a), a, r});
    }
    on_scan(sonar_, {static_cast<std::int64_t>(m.header().stamp_ns()), std::move(s)});
  }

  void on_laser(const msg::LaserStripeScan& m) {
    loc::RangeScan s;
    s.range_min_m = m.range_min_m();
    s.range_max_m = m.range_max_m();
    if (m.count() > m.ranges_m().size() || !(s.range_max_m > 0.0) || !std::isfinite(s.range_max_m) ||
        !std::isfinite(m.angle_min_rad()) || !std::isfinite(m.angle_increment_rad()) || !std::isfinite(m.mount_x_m())) {
      return drop("laser scan");
    }
    for (std::uint32_t i = 0; i < m.count(); ++i) {
      const double r = m.ranges_m()[i];
      if (std::isnan(r) || r < 0.0) continue;
      s.beams.push_back({{m.mount_x_m(), 0.0}, m.angle_min_rad() + i * m.angle_increment_rad(), r});
    }
    on_scan(laser_, {static_cast<std::int64_t>(m.header().stamp_ns()), std::move(s)});
  }

  void on_initial_pose(const msg::PoseEstimate& e) {
    const auto frame = lineup::frame_id(e.header());
    const Pose2 p{e.pose().x_m(), e.pose().y_m(), e.pose().theta_rad()};
    if ((!frame.empty() && frame != "map") || !std::isfinite(p.x_m) || !std::isfinite(p.y_m) ||
        !std::isfinite(p.theta_rad)) {
      return drop("nav/initial_pose (needs finite values in frame \"map\")");
    }
    const auto& c = e.covariance();
    const double var_xy = std::max(c[0], c[4]);
    if (std::isfinite(var_xy) && var_xy > 0.0 && std::isfinite(c[8]) && c[8] > 0.0) {
      start_spread_ = {std::clamp(2.0 * std::sqrt(var_xy), 0.05, 10.0),
                       std::clamp(2.0 * std::sqrt(c[8]), 1.0 * kDeg, std::numbers::pi)};
    } else {
      start_spread_ = {spread_m_, spread_rad_};
    }
    start_ = p;  // applied with the next odometry sample
  }

  // A scan goes into its slot; a scan still waiting there (its partner never came) is used alone first.
  void on_scan(std::optional<Stamped>& slot, Stamped s) {
    if (slot) {
      const bool sonar_slot = &slot == &sonar_;
      run(sonar_slot ? &*slot : nullptr, sonar_slot ? nullptr : &*slot, slot->stamp_ns);
      slot.reset();
    }
    slot = std::move(s);
    process(slot->stamp_ns);
  }

  // Pairs a sonar sweep with a laser scan of (about) the same time; a scan whose partner is
  // overdue, or whose partner sensor is off, is used alone.
  void process(std::int64_t now_ns) {
    if (!mcl_->initialized()) return;
    if (sonar_ && laser_ && std::llabs(sonar_->stamp_ns - laser_->stamp_ns) <= pairing_ns_) {
      run(&*sonar_, &*laser_, std::max(sonar_->stamp_ns, laser_->stamp_ns));
      sonar_.reset();
      laser_.reset();
      return;
    }
    const bool alone_ok = !(use_sonar_ && use_laser_);
    if (sonar_ && (alone_ok || now_ns - sonar_->stamp_ns > 2 * pairing_ns_)) {
      run(&*sonar_, nullptr, sonar_->stamp_ns);
      sonar_.reset();
    }
    if (laser_ && (alone_ok || now_ns - laser_->stamp_ns > 2 * pairing_ns_)) {
      run(nullptr, &*laser_, laser_->stamp_ns);
      laser_.reset();
    }
  }

  std::optional<Pose2> odometry_at(std::int64_t t_ns) const {
    if (odom_.empty()) return std::nullopt;
    if (t_ns >= odom_.back().stamp_ns) return odom_.back().X_OB;
    if (t_ns <= odom_.front().stamp_ns) return odom_.front().X_OB;
    for (std::size_t i = odom_.size() - 1; i > 0; --i) {
      const auto& a = odom_[i - 1];
      const auto& b = odom_[i];
      if (a.stamp_ns <= t_ns && t_ns <= b.stamp_ns) {
        const double f = b.stamp_ns > a.stamp_ns ? static_cast<double>(t_ns - a.stamp_ns) / (b.stamp_ns - a.stamp_ns) : 0.0;
        return Pose2{a.X_OB.x_m + f * (b.X_OB.x_m - a.X_OB.x_m), a.X_OB.y_m + f * (b.X_OB.y_m - a.X_OB.y_m),
                     geom::wrap_angle(a.X_OB.theta_rad + f * geom::wrap_angle(b.X_OB.theta_rad - a.X_OB.theta_rad))};
      }
    }
    return odom_.back().X_OB;
  }

  void run(const Stamped* sonar, const Stamped* laser, std::int64_t t_ns) {
    const auto X_OB = odometry_at(t_ns);
    if (!X_OB || !mcl_->update_due(*X_OB)) return;
    const auto t0 = std::chrono::steady_clock::now();
    mcl_->update(*X_OB, sonar ? &sonar->scan : nullptr, laser ? &laser->scan : nullptr);
    update_ms_total_ += std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
    ++updates_;
    const auto& e = mcl_->estimate();
    if (e.localized != was_localized_ || (updates_ == 1 && !e.localized)) {
      if (e.localized) {
        ctx_->log().info("localized at ({:.2f}, {:.2f}, {:.1f} deg)", e.X_MB.x_m, e.X_MB.y_m, e.X_MB.theta_rad / kDeg);
      } else {
        ctx_->log().info("not localized: {}", e.reason);
      }
      was_localized_ = e.localized;
    }
    publish_correction(t_ns);
  }

  Pose2 correction() const { return hold_when_lost_ ? mcl_->X_MO_held() : mcl_->X_MO(); }
  void publish_correction(std::int64_t stamp_ns) { publish(correction_pub_, correction_seq_, correction(), stamp_ns); }

  void publish(lineup::Publisher<msg::PoseEstimate>& pub, std::uint64_t& seq, const Pose2& pose, std::int64_t stamp_ns) {
    const auto& e = mcl_->estimate();
    msg::PoseEstimate m;
    lineup::stamp(m.header(), lineup::Nanos(stamp_ns), seq++, "map");
    m.pose().x_m(pose.x_m);
    m.pose().y_m(pose.y_m);
    m.pose().theta_rad(pose.theta_rad);
    for (std::size_t i = 0; i < 9; ++i) m.covariance()[i] = e.covariance[i];
    m.confidence(static_cast<float>(e.confidence));
    m.localized(e.localized ? 1 : 0);
    pub.publish(m);
  }

  lineup::Context* ctx_ = nullptr;
  std::unique_ptr<loc::Mcl> mcl_;
  std::optional<Pose2> start_;
  std::pair<double, double> start_spread_{0.6, 0.44};
  double spread_m_ = 0.6;
  double spread_rad_ = 0.44;
  bool use_sonar_ = true;
  bool use_laser_ = true;
  std::int64_t pose_period_ns_ = 0;
  std::int64_t pairing_ns_ = 50'000'000;
  std::optional<std::int64_t> last_pose_ns_;
  std::deque<OdomSample> odom_;
  std::optional<Stamped> sonar_, laser_;
  std::uint64_t pose_seq_ = 0, correction_seq_ = 0;
  std::uint64_t updates_ = 0;
  std::uint64_t dropped_ = 0;
  double update_ms_total_ = 0.0;
  bool was_localized_ = false;
  bool hold_when_lost_ = true;
  lineup::Publisher<msg::PoseEstimate> pose_pub_, correction_pub_;
  lineup::Subscription odom_sub_, sonar_sub_, laser_sub_, init_sub_;
};

}  // namespace nav

LINEUP_REGISTER_COMPONENT(nav::Localizer)
