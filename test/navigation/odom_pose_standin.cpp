// TEST-SIDE STAND-IN for the localiser, until components/localizer is in this tree: turns
// base/odom into nav/pose by dead reckoning from a known start pose (X_map_base = X_map_start *
// X_odom_base). NOT ground truth: odometry noise and drift stay in it. Never deploy this.
//
// | topic     | dir | type              | QoS    | rate            |
// |-----------|-----|-------------------|--------|-----------------|
// | base/odom | in  | msg::Odometry     | sensor | 50 Hz           |
// | nav/pose  | out | msg::PoseEstimate | state  | rate_hz (10 Hz) |
//
// Parameters: start_x_m, start_y_m, start_theta_deg (the scenario's start), rate_hz.
#include <chrono>
#include <numbers>

#include <lineup/core/component.hpp>
#include <lineup/core/header.hpp>
#include <lineup/geom/geometry.hpp>
#include <lineup/topics.hpp>

namespace test_support {

class OdomPoseStandin final : public lineup::Component {
 public:
  void on_configure(lineup::Context& ctx) override {
    ctx_ = &ctx;
    start_.x_m = ctx.param<double>("start_x_m", 0.0, "start pose in the map, m");
    start_.y_m = ctx.param<double>("start_y_m", 0.0, "start pose in the map, m");
    start_.theta_rad = ctx.param<double>("start_theta_deg", 0.0, "start heading, degrees") * std::numbers::pi / 180.0;
    const double rate_hz = ctx.params().get_in_range<double>("rate_hz", 10.0, 0.5, 100.0, "nav/pose rate, Hz");
    pub_ = ctx.publisher(lineup::topics::kNavPose);
    sub_ = ctx.subscribe(lineup::topics::kBaseOdom, [this](const lineup::msg::Odometry& o) {
      odom_ = {o.pose().x_m(), o.pose().y_m(), o.pose().theta_rad()};
      have_ = true;
    });
    timer_ = ctx.timer(std::chrono::duration_cast<lineup::Nanos>(std::chrono::duration<double>(1.0 / rate_hz)), [this] {
      if (!have_) return;
      const auto X = lineup::geom::compose(start_, odom_);
      lineup::msg::PoseEstimate m;
      lineup::stamp(m.header(), ctx_->now(), seq_++, "map");
      m.pose().x_m(X.x_m);
      m.pose().y_m(X.y_m);
      m.pose().theta_rad(X.theta_rad);
      m.confidence(1.0f);
      m.localized(1);
      pub_.publish(m);
    });
  }
  void on_cleanup() override {
    timer_.reset();
    sub_.reset();
  }

 private:
  lineup::Context* ctx_ = nullptr;
  lineup::geom::Pose2 start_, odom_;
  bool have_ = false;
  std::uint64_t seq_ = 0;
  lineup::Publisher<lineup::msg::PoseEstimate> pub_;
  lineup::Subscription sub_;
  lineup::Timer timer_;
};

}  // namespace test_support

LINEUP_REGISTER_COMPONENT(test_support::OdomPoseStandin)
