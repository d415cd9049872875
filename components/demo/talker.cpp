// demo::Talker — publishes a numbered line of text at a fixed rate.
//
// | topic        | dir | type               | QoS   | rate       |
// |--------------|-----|--------------------|-------|------------|
// | demo/chatter | out | msg::SpeechRequest | event | `rate_hz`  |
//
// Parameters: rate_hz (Hz, 0.1..1000, default 2), text (string, default "hello"),
//             count (messages to send, 0 = forever, default 0).
#include <spdlog/spdlog.h>
#include <lineup/core/component.hpp>
#include <lineup/core/header.hpp>
#include <lineup/msg/speech.hpp>

#include "demo_topics.hpp"

namespace demo {

class Talker final : public lineup::Component {
 public:
  void on_configure(lineup::Context& ctx) override {
    ctx_ = &ctx;
    const double rate_hz =
        ctx.params().get_in_range<double>("rate_hz", 2.0, 0.1, 1000.0, "publish rate (Hz)");
    text_ = ctx.param<std::string>("text", "hello", "text of every message");
    count_ =
        ctx.params().get_in_range<int>("count", 0, 0, 1000000, "messages to send, 0 = forever");
    if (text_.size() > 200) ctx.params().fail("text", "must be at most 200 characters");
    period_ =
        std::chrono::duration_cast<lineup::Nanos>(std::chrono::duration<double>(1.0 / rate_hz));
    pub_ = ctx.publisher(kChatter);
  }
  void on_activate() override {
    timer_ = ctx_->timer(period_, [this] { tick(); });
  }
  void on_deactivate() override { timer_.reset(); }
  void on_cleanup() override { pub_.reset(); }

 private:
  void tick() {
    if (count_ > 0 && sent_ >= static_cast<std::uint64_t>(count_)) return;
    lineup::msg::SpeechRequest m;
    lineup::stamp(m.header(), ctx_->now(), sent_, "demo");
    m.request_id(static_cast<std::uint32_t>(sent_));
    m.text(text_ + " #" + std::to_string(sent_));
    pub_.publish(m);
    ++sent_;
  }

  lineup::Context* ctx_ = nullptr;
  lineup::Publisher<lineup::msg::SpeechRequest> pub_;
  lineup::Timer timer_;
  lineup::Nanos period_{};
  std::string text_;
  int count_ = 0;
  std::uint64_t sent_ = 0;
};

}  // namespace demo

LINEUP_REGISTER_COMPONENT(demo::Talker)
