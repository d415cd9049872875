// drivers::CupCamera — is there a cup in the holder? (backend by name).
//
// | topic     | dir | type          | QoS   | rate                     | notes                     |
// |-----------|-----|---------------|-------|--------------------------|---------------------------|
// | cup/state | out | msg::CupState | state | per reading (sim: 5 Hz)  | cup_present, confidence   |
//
// Parameters: backend (default "sim"), threshold (0.5, change score above which a cup is
// present; reported). The sim backend reads the simulator's cup_in_holder. The camera-based
// detector (the paper's image change against an empty-holder reference, over hal::Camera) is a
// later issue; it will be another CupDetector backend with the same topics.
#include <memory>

#include <lineup/core/component.hpp>
#include <lineup/core/header.hpp>
#include <lineup/hal/registry.hpp>
#include <lineup/topics.hpp>

namespace drivers {

namespace hal = lineup::hal;
namespace msg = lineup::msg;

class CupCamera final : public lineup::Component {
 public:
  void on_configure(lineup::Context& ctx) override {
    threshold_ = ctx.params().get_in_range<double>("threshold", 0.5, 0.0, 1.0, "change score for cup_present");
    detector_ = hal::open<hal::CupDetector>(ctx);
    pub_ = ctx.publisher(lineup::topics::kCupState);
    detector_->on_reading([this](const hal::CupReading& r) {
      msg::CupState m;
      lineup::stamp(m.header(), r.stamp, seq_++, "cup_holder");
      m.cup_present(r.cup_present ? 1 : 0);
      m.confidence(static_cast<float>(r.confidence));
      m.change_score(static_cast<float>(r.change_score));
      m.threshold(static_cast<float>(threshold_));
      m.frames_evaluated(static_cast<std::uint32_t>(seq_));
      m.holder_visible(1);
      m.reference_valid(1);
      pub_.publish(m);
    });
  }
  void on_cleanup() override { detector_.reset(); }

 private:
  double threshold_ = 0.5;
  std::unique_ptr<hal::CupDetector> detector_;
  lineup::Publisher<msg::CupState> pub_;
  std::uint64_t seq_ = 0;
};

}  // namespace drivers

LINEUP_REGISTER_COMPONENT(drivers::CupCamera)
