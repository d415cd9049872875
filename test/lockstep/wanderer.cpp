// Test component for the lockstep test: drives on sensor data alone. Each sonar sweep gives a
// velocity command from the front sonar ranges, the odometry heading and the brightness of the
// last stereo image, so that any change in when a sample arrives changes the robot's path.
//
// | topic         | dir | type                 | QoS     | rate           |
// |---------------|-----|----------------------|---------|----------------|
// | base/sonar    | in  | msg::SonarRing       | sensor  | 10 Hz          |
// | base/odom     | in  | msg::Odometry        | sensor  | 50 Hz          |
// | camera/stereo | in  | msg::StereoFrame     | sensor  | 5 Hz           |
// | base/cmd_vel  | out | msg::VelocityCommand | command | per sonar sweep |
#include <algorithm>
#include <cmath>
#include <limits>

#include <lineup/core/component.hpp>
#include <lineup/topics.hpp>
#include <spdlog/spdlog.h>

namespace fixture {

namespace msg = lineup::msg;
namespace topics = lineup::topics;

class Wanderer final : public lineup::Component {
 public:
  void on_configure(lineup::Context& ctx) override {
    cmd_ = ctx.publisher(topics::kBaseCmdVel);
    ctx_ = &ctx;
    odom_sub_ = ctx.subscribe(topics::kBaseOdom, [this](const msg::Odometry& o) {
      theta_rad_ = o.pose().theta_rad();
      ++odom_;
    });
    image_sub_ = ctx.subscribe(topics::kCameraStereo, [this](const msg::StereoFrame& f) {
      double sum = 0;
      const std::size_t n = static_cast<std::size_t>(f.left_step()) * f.left_height();
      for (std::size_t i = 0; i < n; i += 7) sum += f.left()[i];
      brightness_ = sum / static_cast<double>((n + 6) / 7);
      ++images_;
    });
    sonar_sub_ = ctx.subscribe(topics::kBaseSonar, [this](const msg::SonarRing& s) {
      double front = std::numeric_limits<double>::infinity();
      for (int i : {0, 1, 23}) front = std::min<double>(front, s.range_m()[i]);
      msg::VelocityCommand c;
      const bool blocked = front < 1.2;
      c.v_mps(blocked ? 0.03 : 0.2);
      c.omega_radps((blocked ? 0.7 : 0.25 * std::sin(3.0 * theta_rad_)) + 0.3 * (brightness_ - 100.0) / 100.0);
      cmd_.publish(c);
      ++sonar_;
    });
  }
  // What it received: equal in two lockstep runs of the same scenario.
  void on_deactivate() override {
    ctx_->log().info("received {} odometry, {} sonar, {} images (dropped {}, {}, {})", odom_, sonar_, images_,
                     odom_sub_.dropped(), sonar_sub_.dropped(), image_sub_.dropped());
  }

 private:
  lineup::Context* ctx_ = nullptr;
  std::uint64_t odom_ = 0, sonar_ = 0, images_ = 0;
  double theta_rad_ = 0.0;
  double brightness_ = 100.0;
  lineup::Publisher<msg::VelocityCommand> cmd_;
  lineup::Subscription odom_sub_, image_sub_, sonar_sub_;
};

}  // namespace fixture

LINEUP_REGISTER_COMPONENT(fixture::Wanderer)
