// clang-format off
// perception::CupDetector — is there a cup in the holder? A thin adapter around
// lineup::cup_detection::ChangeDetector (components/cup_detector/lib). docs/components/cup_detector.md.
//
// | topic       | dir | type            | QoS   | rate                         | notes                                   |
// |-------------|-----|-----------------|-------|------------------------------|-----------------------------------------|
// | cup/image   | in  | msg::MonoImage  | sensor| the cup camera's (sim: 5 Hz) | mono8; other encodings are dropped       |
// | cup/command | in  | msg::CupCommand | event | on demand                    | TAKE_REFERENCE: the holder is empty now  |
// | cup/state   | out | msg::CupState   | state | per image, and at 1 Hz without images | every field filled; holder_visible = 0 when images stop |
//
// Parameters: roi_x, roi_y, roi_width, roi_height (fractions of the image), blur_sigma_px,
// noise_floor (grey levels), residual_k, full_score_fraction, threshold, release_threshold,
// debounce_frames, reference_frames, rereference_frames, image_timeout_s.
// clang-format on
#include <chrono>
#include <memory>

#include <spdlog/spdlog.h>
#include <lineup/core/component.hpp>
#include <lineup/core/header.hpp>
#include <lineup/cup_detection/change_detector.hpp>
#include <lineup/topics.hpp>

namespace perception {

namespace msg = lineup::msg;
namespace topics = lineup::topics;
namespace cd = lineup::cup_detection;
using lineup::Nanos;

class CupDetector final : public lineup::Component {
 public:
  void on_configure(lineup::Context& ctx) override {
    ctx_ = &ctx;
    auto& p = ctx.params();
    cd::DetectorConfig c;
    c.roi_x =
        p.get<double>("roi_x", c.roi_x, "region of interest: left edge, fraction of the width");
    c.roi_y =
        p.get<double>("roi_y", c.roi_y, "region of interest: top edge, fraction of the height");
    c.roi_width = p.get<double>("roi_width", c.roi_width, "region of interest: width, fraction");
    c.roi_height =
        p.get<double>("roi_height", c.roi_height, "region of interest: height, fraction");
    c.blur_sigma_px =
        p.get<double>("blur_sigma_px", c.blur_sigma_px, "Gaussian blur before comparing, px");
    c.noise_floor =
        p.get<double>("noise_floor", c.noise_floor, "lowest residual sigma, grey levels");
    c.residual_k = p.get<double>("residual_k", c.residual_k, "changed pixel: residual > k sigma");
    c.full_score_fraction = p.get<double>("full_score_fraction", c.full_score_fraction,
                                          "changed ROI fraction that scores 1");
    c.threshold =
        p.get<double>("threshold", c.threshold, "change score above which a cup is present");
    c.release_threshold = p.get<double>("release_threshold", c.release_threshold,
                                        "change score below which it is gone");
    c.debounce_frames =
        p.get<int>("debounce_frames", c.debounce_frames, "consecutive frames to change state");
    c.reference_frames =
        p.get<int>("reference_frames", c.reference_frames, "frames averaged into a reference");
    c.rereference_frames = p.get<int>("rereference_frames", c.rereference_frames,
                                      "empty and stable frames before a new reference (0: never)");
    const double timeout_s = p.get_in_range<double>(
        "image_timeout_s", 1.0, 0.05, 60.0, "holder_visible = 0 after this long without images, s");
    image_timeout_ = std::chrono::duration_cast<Nanos>(std::chrono::duration<double>(timeout_s));
    try {
      detector_ = std::make_unique<cd::ChangeDetector>(c);
    } catch (const std::invalid_argument& e) {
      p.fail("cup detector parameters", e.what());
    }
    pub_ = ctx.publisher(topics::kCupState);
    image_sub_ = ctx.subscribe(topics::kCupImage, [this](const msg::MonoImage& m) { on_image(m); });
    cmd_sub_ = ctx.subscribe(topics::kCupCommand, [this](const msg::CupCommand& cmd) {
      if (cmd.action() == msg::CUP_ACTION_TAKE_REFERENCE) {
        detector_->take_reference();
        ctx_->log().info("taking a new reference of the empty holder (requested)");
      } else {
        drop("cup/command", "unknown action " + std::to_string(cmd.action()));
      }
    });
    // Without images the state is still published (holder_visible = 0), keeping cup_present.
    watchdog_ = ctx.timer(std::chrono::seconds(1), [this] {
      if (ctx_->now() - last_image_ > image_timeout_) publish(false);
    });
  }
  void on_cleanup() override {
    watchdog_.reset();
    image_sub_.reset();
    cmd_sub_.reset();
  }

 private:
  void on_image(const msg::MonoImage& m) {
    const std::uint64_t needed = static_cast<std::uint64_t>(m.step()) * m.height();
    if (m.encoding() != msg::IMAGE_ENCODING_MONO8)
      return drop("cup/image", "encoding is not MONO8");
    if (m.width() == 0 || m.height() == 0 || m.step() < m.width())
      return drop("cup/image", "bad width/height/step");
    if (needed > m.data().size() || needed > m.data_size())
      return drop("cup/image", "data_size smaller than step x height");
    const cd::Result r =
        detector_->process({static_cast<int>(m.width()), static_cast<int>(m.height()),
                            static_cast<int>(m.step()), m.data().data()});
    last_ = r;
    last_image_ = ctx_->now();
    if (r.changed) {
      ctx_->log().info("cup {} (change score {:.2f})", r.cup_present ? "placed" : "removed",
                       r.change_score);
    }
    if (r.reference_taken) ctx_->log().debug("new reference of the empty holder");
    publish(true);
  }
  void publish(bool visible) {
    msg::CupState s;
    lineup::stamp(s.header(), ctx_->now(), seq_++, "cup_holder");
    s.confidence(static_cast<float>(last_.confidence));
    s.change_score(static_cast<float>(last_.change_score));
    s.threshold(static_cast<float>(detector_->config().threshold));
    s.frames_evaluated(last_.frames_evaluated);
    s.cup_present(last_.cup_present ? 1 : 0);
    s.holder_visible(visible ? 1 : 0);
    s.reference_valid(detector_->reference_valid() ? 1 : 0);
    pub_.publish(s);
  }
  void drop(const char* topic, const std::string& why) {
    ++dropped_;
    if (dropped_ <= 10 || dropped_ % 100 == 0) {
      ctx_->log().warn("dropped a sample on {}: {} ({} dropped so far)", topic, why, dropped_);
    }
  }

  lineup::Context* ctx_ = nullptr;
  std::unique_ptr<cd::ChangeDetector> detector_;
  cd::Result last_;
  Nanos last_image_{0};
  Nanos image_timeout_{std::chrono::seconds(1)};
  lineup::Publisher<msg::CupState> pub_;
  lineup::Subscription image_sub_, cmd_sub_;
  lineup::Timer watchdog_;
  std::uint64_t seq_ = 0;
  std::uint64_t dropped_ = 0;
};

}  // namespace perception

LINEUP_REGISTER_COMPONENT(perception::CupDetector)
