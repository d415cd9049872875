// test::DeadReckoning — TEST-ONLY nav/pose while the localiser is not in this tree: the known
// start pose composed with the wheel odometry (drift included). Not a localiser.
//
// | topic     | dir | type               | QoS    | rate          |
// |-----------|-----|--------------------|--------|---------------|
// | base/odom | in  | msg::Odometry      | sensor | 50 Hz         |
// | nav/pose  | out | msg::PoseEstimate  | state  | as base/odom  |
//
// Parameters: start_x_m, start_y_m, start_theta_deg (the robot's start in the map).
#include <cmath>

#include <lineup/core/component.hpp>
#include <lineup/core/header.hpp>
#include <lineup/line_model/geometry.hpp>
#include <lineup/topics.hpp>

namespace test_plugins {

namespace msg = lineup::msg;
namespace line = lineup::line;

class DeadReckoning final : public lineup::Component {
 public:
  void on_configure(lineup::Context& ctx) override {
    auto& p = ctx.params();
    start_.x_m = p.get<double>("start_x_m", 0.0, "start in the map, m");
    start_.y_m = p.get<double>("start_y_m", 0.0, "start in the map, m");
    start_.theta_rad = p.get<double>("start_theta_deg", 0.0, "start heading in the map, deg") * line::kPi / 180.0;
    pub_ = ctx.publisher(lineup::topics::kNavPose);
    sub_ = ctx.subscribe(lineup::topics::kBaseOdom, [this](const msg::Odometry& o) {
      const line::Pose2 X = line::compose(start_, {o.pose().x_m(), o.pose().y_m(), o.pose().theta_rad()});
      msg::PoseEstimate m;
      lineup::stamp(m.header(), lineup::Nanos(o.header().stamp_ns()), seq_++, "map");
      m.pose().x_m(X.x_m);
      m.pose().y_m(X.y_m);
      m.pose().theta_rad(X.theta_rad);
      m.confidence(0.5f);
      m.localized(1);
      pub_.publish(m);
    });
  }
  void on_cleanup() override { sub_.reset(); }

 private:
  line::Pose2 start_;
  std::uint64_t seq_ = 0;
  lineup::Publisher<msg::PoseEstimate> pub_;
  lineup::Subscription sub_;
};

}  // namespace test_plugins

LINEUP_REGISTER_COMPONENT(test_plugins::DeadReckoning)
