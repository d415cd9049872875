// demo::Listener — logs what it hears on the chatter topic.
//
// | topic        | dir | type               | QoS   |
// |--------------|-----|--------------------|-------|
// | demo/chatter | in  | msg::SpeechRequest | event |
//
// Parameters: log_every (log one message in N, default 1).
#include <spdlog/spdlog.h>
#include <lineup/core/component.hpp>
#include <lineup/core/header.hpp>
#include <lineup/msg/speech.hpp>

#include "demo_topics.hpp"

namespace demo {

class Listener final : public lineup::Component {
 public:
  void on_configure(lineup::Context& ctx) override {
    ctx_ = &ctx;
    log_every_ = ctx.params().get_in_range<int>("log_every", 1, 1, 1000000, "log one message in N");
    sub_ = ctx.subscribe(kChatter, [this](const lineup::msg::SpeechRequest& m) {
      if (heard_++ % static_cast<std::uint64_t>(log_every_) == 0) {
        ctx_->log().info("heard '{}' (seq {})", m.text().c_str(), m.header().seq());
      }
    });
  }
  void on_cleanup() override {
    ctx_->log().info("heard {} messages", heard_);
    sub_.reset();
  }

 private:
  lineup::Context* ctx_ = nullptr;
  lineup::Subscription sub_;
  int log_every_ = 1;
  std::uint64_t heard_ = 0;
};

}  // namespace demo

LINEUP_REGISTER_COMPONENT(demo::Listener)
