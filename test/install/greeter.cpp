// A component built outside the Lineup tree, against the installed package.
#include <lineup/core/component.hpp>
#include <lineup/topics.hpp>
#include <spdlog/spdlog.h>

namespace outside {

class Greeter final : public lineup::Component {
 public:
  void on_configure(lineup::Context& ctx) override {
    ctx_ = &ctx;
    name_ = ctx.param<std::string>("name", "world");
    // Listens to the host's own heartbeat: proof that it talks DDS through the SDK.
    sub_ = ctx.subscribe(lineup::topics::kHeartbeat, [this](const lineup::msg::Heartbeat& hb) {
      if (!greeted_) ctx_->log().info("hello {}, from a heartbeat of host '{}'", name_, hb.host_name().c_str());
      greeted_ = true;
    });
  }

 private:
  lineup::Context* ctx_ = nullptr;
  lineup::Subscription sub_;
  std::string name_;
  bool greeted_ = false;
};

}  // namespace outside

LINEUP_REGISTER_COMPONENT(outside::Greeter)
