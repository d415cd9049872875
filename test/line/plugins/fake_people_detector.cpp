// test::FakePeopleDetector — TEST-ONLY STAND-IN for components/people_detector, which is not in
// this tree yet. It reads the simulator's ground truth (allowed for test fixtures only) and the
// head's pan, and publishes what the stereo detector would see, WITH NOISE (support/
// fake_detector.hpp: field of view, depth range, occlusion, misses, position and orientation
// noise). Built only for the tests; the real detector replaces it at integration.
//
// | topic             | dir | type             | QoS    | rate                  |
// |-------------------|-----|------------------|--------|-----------------------|
// | sim/ground_truth  | in  | msg::GroundTruth | sensor | simulator (10 Hz)     |
// | head/state        | in  | msg::PanTiltState| state  | head driver           |
// | people/detections | out | msg::People      | sensor | rate_hz (5 Hz, sim)   |
//
// Parameters: rate_hz (5), seed (1).
#include <chrono>
#include <cmath>
#include <optional>

#include <lineup/core/component.hpp>
#include <lineup/core/header.hpp>
#include <lineup/topics.hpp>

#include "support/fake_detector.hpp"

namespace test_plugins {

namespace msg = lineup::msg;
namespace topics = lineup::topics;
namespace line = lineup::line;

class FakePeopleDetector final : public lineup::Component {
 public:
  void on_configure(lineup::Context& ctx) override {
    ctx_ = &ctx;
    const double rate = ctx.params().get_in_range<double>("rate_hz", 5.0, 0.1, 50.0, "detections per second");
    const int seed = ctx.params().get_in_range<int>("seed", 1, 0, 1 << 30, "noise seed");
    detector_.emplace(line::testing::FakeDetectorConfig{}, static_cast<std::uint64_t>(seed));
    pub_ = ctx.publisher(topics::kPeople);
    truth_sub_ = ctx.subscribe(topics::kSimGroundTruth, [this](const msg::GroundTruth& g) {
      people_.clear();
      for (const auto& p : g.people()) {
        people_.push_back({{p.pose().x_m(), p.pose().y_m(), p.pose().theta_rad()}, p.id()});
      }
      robot_ = {g.robot_pose().x_m(), g.robot_pose().y_m(), g.robot_pose().theta_rad()};
      stamp_ns_ = g.header().stamp_ns();
    });
    head_sub_ = ctx.subscribe(topics::kHeadState, [this](const msg::PanTiltState& h) { pan_ = h.pan_rad(); });
    timer_ = ctx.timer(std::chrono::duration_cast<lineup::Nanos>(std::chrono::duration<double>(1.0 / rate)),
                       [this] { publish(); });
  }
  void on_cleanup() override {
    timer_.reset();
    truth_sub_.reset();
    head_sub_.reset();
  }

 private:
  void publish() {
    if (!stamp_ns_) return;
    const auto seen = detector_->detect(people_, robot_, pan_);
    msg::People m;
    lineup::stamp(m.header(), lineup::Nanos(*stamp_ns_), seq_, "base");
    m.source_seq(seq_++);
    for (const auto& s : seen) {
      if (m.people().size() >= 32) break;
      msg::PersonDetection d;
      d.position().x_m(s.p_R.x_m);
      d.position().y_m(s.p_R.y_m);
      d.position().z_m(1.2);
      d.theta_rad(static_cast<float>(s.theta_R_rad));
      d.orientation_confidence(static_cast<float>(s.orientation_confidence));
      d.confidence(0.9f);
      d.facing(msg::PERSON_FACING_SIDE);
      m.people().push_back(d);
    }
    pub_.publish(m);
  }

  lineup::Context* ctx_ = nullptr;
  std::optional<line::testing::FakeDetector> detector_;
  std::vector<line::testing::TruePerson> people_;
  line::Pose2 robot_;
  double pan_ = 0.0;
  std::optional<std::uint64_t> stamp_ns_;
  std::uint64_t seq_ = 0;
  lineup::Publisher<msg::People> pub_;
  lineup::Subscription truth_sub_, head_sub_;
  lineup::Timer timer_;
};

}  // namespace test_plugins

LINEUP_REGISTER_COMPONENT(test_plugins::FakePeopleDetector)
