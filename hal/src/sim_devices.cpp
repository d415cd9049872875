// `sim` backends of the pan-tilt head, speech and the cup holder.
//
// | topic            | dir | type               | QoS   | notes                                      |
// |------------------|-----|--------------------|-------|--------------------------------------------|
// | sim/head/state   | out | msg::PanTiltState  | state | the simulated head, on every state() call   |
// | sim/speech/heard | out | msg::SpeechRequest | event | text, once said to the end                  |
// | sim/cup/state    | in  | msg::CupState      | state | the simulator's cup_in_holder               |
//
// The World has no head: the pan-tilt unit is simulated here, each axis moving toward its
// target at its speed (no acceleration). Speech lasts sim_speech_base_s + sim_speech_s_per_char
// x characters of simulated time; the attendant hears the text when it has been said in full.
#include <algorithm>
#include <cmath>
#include <deque>

#include <lineup/core/header.hpp>
#include <lineup/topics.hpp>

#include "sim_backends.hpp"

namespace lineup::hal::sim {

namespace {

double seconds(Nanos d) { return std::chrono::duration<double>(d).count(); }

class SimPanTilt final : public PanTilt {
 public:
  explicit SimPanTilt(Context& ctx) : ctx_(ctx) {
    limits_.pan_speed_max_radps = ctx.params().get_in_range<double>(
        "sim_pan_speed_max_radps", 1.5, 0.01, 10.0, "simulated head: top pan speed");
    limits_.tilt_speed_max_radps = ctx.params().get_in_range<double>(
        "sim_tilt_speed_max_radps", 1.5, 0.01, 10.0, "simulated head: top tilt speed");
    pub_ = ctx.publisher(topics::kSimHeadState);
    last_ = ctx.now();
  }
  PanTiltLimits limits() const override { return limits_; }
  void set_target(double pan_rad, double tilt_rad, double pan_speed, double tilt_speed) override {
    advance();
    target_pan_ = std::clamp(pan_rad, limits_.pan_min_rad, limits_.pan_max_rad);
    target_tilt_ = std::clamp(tilt_rad, limits_.tilt_min_rad, limits_.tilt_max_rad);
    pan_speed_ = pan_speed > 0 ? std::min(pan_speed, limits_.pan_speed_max_radps) : limits_.pan_speed_max_radps;
    tilt_speed_ = tilt_speed > 0 ? std::min(tilt_speed, limits_.tilt_speed_max_radps) : limits_.tilt_speed_max_radps;
    status_.halted = false;
  }
  void halt() override {
    advance();
    target_pan_ = status_.pan_rad;
    target_tilt_ = status_.tilt_rad;
    status_.halted = true;
  }
  PanTiltStatus state() const override {
    const_cast<SimPanTilt*>(this)->advance();
    return status_;
  }

 private:
  static double step(double from, double to, double max_step) { return from + std::clamp(to - from, -max_step, max_step); }
  void advance() {
    const Nanos now = ctx_.now();
    const double dt = std::max(0.0, seconds(now - last_));
    last_ = now;
    const double pan = step(status_.pan_rad, target_pan_, pan_speed_ * dt);
    const double tilt = step(status_.tilt_rad, target_tilt_, tilt_speed_ * dt);
    status_.pan_speed_radps = dt > 0 ? (pan - status_.pan_rad) / dt : 0.0;
    status_.tilt_speed_radps = dt > 0 ? (tilt - status_.tilt_rad) / dt : 0.0;
    status_.pan_rad = pan;
    status_.tilt_rad = tilt;
    status_.moving = pan != target_pan_ || tilt != target_tilt_;
    status_.calibrated = true;
    status_.stamp = now;
    msg::PanTiltState m;
    stamp(m.header(), now, seq_++, "head");
    m.pan_rad(static_cast<float>(pan));
    m.tilt_rad(static_cast<float>(tilt));
    m.pan_speed_radps(static_cast<float>(status_.pan_speed_radps));
    m.tilt_speed_radps(static_cast<float>(status_.tilt_speed_radps));
    m.pan_min_rad(static_cast<float>(limits_.pan_min_rad));
    m.pan_max_rad(static_cast<float>(limits_.pan_max_rad));
    m.tilt_min_rad(static_cast<float>(limits_.tilt_min_rad));
    m.tilt_max_rad(static_cast<float>(limits_.tilt_max_rad));
    m.pan_speed_max_radps(static_cast<float>(limits_.pan_speed_max_radps));
    m.tilt_speed_max_radps(static_cast<float>(limits_.tilt_speed_max_radps));
    m.moving(status_.moving ? 1 : 0);
    m.halted(status_.halted ? 1 : 0);
    m.calibrated(1);
    pub_.publish(m);
  }
  Context& ctx_;
  PanTiltLimits limits_;
  PanTiltStatus status_;
  double target_pan_ = 0.0, target_tilt_ = 0.0;
  double pan_speed_ = 1.5, tilt_speed_ = 1.5;
  Nanos last_{0};
  std::uint64_t seq_ = 0;
  Publisher<msg::PanTiltState> pub_;
};

class SimSpeech final : public Speech {
 public:
  explicit SimSpeech(Context& ctx) : ctx_(ctx) {
    base_s_ = ctx.params().get_in_range<double>("sim_speech_base_s", 0.3, 0.0, 10.0,
                                                "simulated speech: fixed time per utterance, s");
    per_char_s_ = ctx.params().get_in_range<double>("sim_speech_s_per_char", 0.07, 0.0, 1.0,
                                                    "simulated speech: time per character, s");
    heard_ = ctx.publisher(topics::kSimSpeechHeard);
  }
  void say(const std::string& text, std::uint32_t id) override {
    queue_.push_back({id, text});
    emit(id, SpeechEvent::Kind::kQueued);
    tick();
  }
  void cancel(std::uint32_t id) override {
    if (speaking_ && (id == 0 || current_.id == id)) {
      speaking_ = false;
      emit(current_.id, SpeechEvent::Kind::kCancelled);
    }
    for (auto it = queue_.begin(); it != queue_.end();) {
      if (id == 0 || it->id == id) {
        emit(it->id, SpeechEvent::Kind::kCancelled);
        it = queue_.erase(it);
      } else {
        ++it;
      }
    }
    tick();
  }
  bool speaking() const override { return speaking_; }
  void on_event(std::function<void(const SpeechEvent&)> listener) override { listener_ = std::move(listener); }

 private:
  struct Item {
    std::uint32_t id = 0;
    std::string text;
  };
  void tick() {
    const Nanos now = ctx_.now();
    if (speaking_ && now >= ends_at_) {
      speaking_ = false;
      msg::SpeechRequest m;
      stamp(m.header(), now, seq_++, "speech");
      m.request_id(current_.id);
      m.action(msg::SPEECH_ACTION_SAY);
      m.text(current_.text.substr(0, 255));
      heard_.publish(m);
      emit(current_.id, SpeechEvent::Kind::kFinished);
    }
    if (!speaking_ && !queue_.empty()) {
      current_ = queue_.front();
      queue_.pop_front();
      speaking_ = true;
      const double d = base_s_ + per_char_s_ * static_cast<double>(current_.text.size());
      ends_at_ = now + std::chrono::duration_cast<Nanos>(std::chrono::duration<double>(d));
      emit(current_.id, SpeechEvent::Kind::kStarted);
    }
    // The timer runs only while something is said: an idle clock timer would wake this executor
    // (and hold up the simulator's lockstep) every period for nothing.
    if (speaking_ && !timer_) {
      timer_ = ctx_.timer(kTick, [this] { tick(); });
    } else if (!speaking_ && timer_) {
      timer_.reset();  // safe from its own callback: the executor holds the entry while it runs
    }
  }
  static constexpr Nanos kTick = std::chrono::milliseconds(20);
  void emit(std::uint32_t id, SpeechEvent::Kind kind) {
    if (listener_) listener_(SpeechEvent{ctx_.now(), id, kind, {}});
  }
  Context& ctx_;
  double base_s_ = 0.3, per_char_s_ = 0.07;
  std::deque<Item> queue_;
  Item current_;
  bool speaking_ = false;
  Nanos ends_at_{0};
  std::uint64_t seq_ = 0;
  Publisher<msg::SpeechRequest> heard_;
  Timer timer_;
  std::function<void(const SpeechEvent&)> listener_;
};

class SimCupDetector final : public CupDetector {
 public:
  explicit SimCupDetector(Context& ctx) {
    sub_ = ctx.subscribe(topics::kSimCupState, [this](const msg::CupState& m) {
      CupReading r;
      r.stamp = Nanos(m.header().stamp_ns());
      r.cup_present = m.cup_present() != 0;
      r.confidence = m.confidence();
      r.change_score = m.change_score();
      latest_ = r;
      if (listener_) listener_(r);
    });
  }
  std::optional<CupReading> latest() const override { return latest_; }
  void on_reading(std::function<void(const CupReading&)> listener) override { listener_ = std::move(listener); }

 private:
  std::optional<CupReading> latest_;
  Subscription sub_;
  std::function<void(const CupReading&)> listener_;
};

}  // namespace

void register_backends(Registry<PanTilt>& r) {
  r.add("sim", [](Context& ctx) { return std::make_unique<SimPanTilt>(ctx); });
}
void register_backends(Registry<Speech>& r) {
  r.add("sim", [](Context& ctx) { return std::make_unique<SimSpeech>(ctx); });
}
void register_backends(Registry<CupDetector>& r) {
  r.add("sim", [](Context& ctx) { return std::make_unique<SimCupDetector>(ctx); });
}

}  // namespace lineup::hal::sim
