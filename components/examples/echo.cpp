// examples::Echo — the minimal complete component of docs/writing-a-component.md.
//
// | topic        | dir | type               | QoS   | notes                          |
// |--------------|-----|--------------------|-------|--------------------------------|
// | demo/chatter | in  | msg::SpeechRequest | event | any text                       |
// | demo/echo    | out | msg::SpeechRequest | event | the same text, prefixed        |
//
// Parameters: prefix (string, default "echo: ").
#include <lineup/core/component.hpp>
#include <lineup/core/header.hpp>
#include <lineup/msg/speech.hpp>

namespace examples {

constexpr lineup::Topic<lineup::msg::SpeechRequest> kIn{"demo/chatter", lineup::QosPreset::kEvent};
constexpr lineup::Topic<lineup::msg::SpeechRequest> kOut{"demo/echo", lineup::QosPreset::kEvent};

class Echo final : public lineup::Component {
 public:
  void on_configure(lineup::Context& ctx) override {
    prefix_ = ctx.param<std::string>("prefix", "echo: ", "put before every echoed text");
    out_ = ctx.publisher(kOut);
    in_ = ctx.subscribe(kIn, [this, &ctx](const lineup::msg::SpeechRequest& in) {
      lineup::msg::SpeechRequest out = in;
      lineup::stamp(out.header(), ctx.now(), in.header().seq(), "echo");
      out.text(prefix_ + in.text().to_string());
      out_.publish(out);
    });
  }
  void on_cleanup() override {
    in_.reset();
    out_.reset();
  }

 private:
  std::string prefix_;
  lineup::Publisher<lineup::msg::SpeechRequest> out_;
  lineup::Subscription in_;
};

}  // namespace examples

LINEUP_REGISTER_COMPONENT(examples::Echo)
