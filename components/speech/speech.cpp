// drivers::Speech — text to speech behind one component (backend by name).
//
// | topic          | dir | type               | QoS   | rate      | notes                                 |
// |----------------|-----|--------------------|-------|-----------|---------------------------------------|
// | speech/request | in  | msg::SpeechRequest | event | on demand | SAY queues text; CANCEL id (0 = all)  |
// | speech/status  | out | msg::SpeechStatus  | event | per event | QUEUED, STARTED, FINISHED, CANCELLED  |
//
// Parameters: backend (default "sim"). The sim backend adds sim_speech_base_s (0.3) and
// sim_speech_s_per_char (0.07): an utterance lasts base + per_char x length in simulated time,
// and its text goes to the simulator (the attendant hears it) when said in full.
#include <atomic>
#include <memory>

#include <lineup/core/component.hpp>
#include <lineup/core/header.hpp>
#include <lineup/hal/registry.hpp>
#include <lineup/topics.hpp>
#include <spdlog/spdlog.h>

namespace drivers {

namespace hal = lineup::hal;
namespace msg = lineup::msg;

class Speech final : public lineup::Component {
 public:
  void on_configure(lineup::Context& ctx) override {
    ctx_ = &ctx;
    speech_ = hal::open<hal::Speech>(ctx);
    pub_ = ctx.publisher(lineup::topics::kSpeechStatus);
    speech_->on_event([this](const hal::SpeechEvent& e) { publish(e); });
    sub_ = ctx.subscribe(lineup::topics::kSpeechRequest, [this](const msg::SpeechRequest& r) {
      if (r.action() == msg::SPEECH_ACTION_CANCEL) {
        speech_->cancel(r.request_id());
      } else if (r.action() == msg::SPEECH_ACTION_SAY && r.request_id() != 0) {
        speech_->say(r.text().to_string(), r.request_id());
      } else {
        publish({ctx_->now(), r.request_id(), hal::SpeechEvent::Kind::kFailed, "bad action or request_id 0"});
      }
    });
  }
  void on_deactivate() override {
    if (speech_) speech_->cancel(0);
  }
  void on_cleanup() override {
    sub_.reset();
    speech_.reset();
  }

 private:
  void publish(const hal::SpeechEvent& e) {
    msg::SpeechStatus m;
    lineup::stamp(m.header(), e.stamp, seq_++, "speech");
    m.request_id(e.id);
    switch (e.kind) {
      case hal::SpeechEvent::Kind::kQueued: m.state(msg::SPEECH_STATE_QUEUED); break;
      case hal::SpeechEvent::Kind::kStarted: m.state(msg::SPEECH_STATE_STARTED); break;
      case hal::SpeechEvent::Kind::kFinished: m.state(msg::SPEECH_STATE_FINISHED); break;
      case hal::SpeechEvent::Kind::kCancelled: m.state(msg::SPEECH_STATE_CANCELLED); break;
      case hal::SpeechEvent::Kind::kFailed: m.state(msg::SPEECH_STATE_FAILED); break;
    }
    m.detail(e.detail.substr(0, 127));
    pub_.publish(m);
  }
  lineup::Context* ctx_ = nullptr;
  std::unique_ptr<hal::Speech> speech_;
  lineup::Publisher<msg::SpeechStatus> pub_;
  lineup::Subscription sub_;
  std::atomic<std::uint64_t> seq_{0};  // publish() runs on the request listener (QUEUED) and the worker
};

}  // namespace drivers

LINEUP_REGISTER_COMPONENT(drivers::Speech)
