#pragma once
// drive_mux's arbitration rules as a plain class (no DDS), so that each rule has its own test.
//
// 1. Only the owner's commands pass (the owner is a VELOCITY_SOURCE_*, set by drive/select;
//    each input topic stands for one source).
// 2. A safety command always wins: from safety/cmd_vel, or any command whose `source` field is
//    VELOCITY_SOURCE_SAFETY. While safety commands keep coming (each holds for safety_hold_s),
//    nothing else passes.
// 3. A change of who drives (a new owner, or safety letting go) sends one stop first.
// 4. No owner, or an owner that went silent for input_timeout_s: stop (a zero command every tick).
// 5. A malformed command (non-finite velocity) is dropped and counted.
#include <cmath>
#include <cstdint>
#include <optional>

namespace lineup::drive_mux {

struct MuxConfig {
  double input_timeout_s = 0.5;  // the owner's commands are stale after this
  double safety_hold_s = 0.5;    // a safety command overrides everything for this long
};

struct MuxCommand {
  double v_mps = 0.0;
  double omega_radps = 0.0;
  std::uint32_t timeout_ms = 0;
  std::uint8_t source = 0;  // VELOCITY_SOURCE_* of who drives (0 = a stop from the mux)
};

struct MuxCounters {
  std::uint64_t passed = 0, dropped_not_owner = 0, dropped_safety = 0, malformed = 0, stops = 0;
};

class Mux {
 public:
  static constexpr std::uint8_t kNone = 0;
  static constexpr std::uint8_t kSafety = 5;  // msg::VELOCITY_SOURCE_SAFETY

  explicit Mux(MuxConfig config = {}) : config_(config) {}

  std::uint8_t owner() const { return owner_; }
  // Who drives right now: kSafety while a safety command holds, else the owner.
  std::uint8_t driver(double t_s) const { return safety_holds(t_s) ? kSafety : owner_; }
  const MuxCounters& counters() const { return counters_; }

  // drive/select: returns the one stop to send when the owner changes.
  std::optional<MuxCommand> select(std::uint8_t owner, double t_s) {
    if (owner == owner_) return std::nullopt;
    owner_ = owner;
    last_owner_cmd_s_.reset();
    if (safety_holds(t_s)) return std::nullopt;  // safety drives; the stop comes when it lets go
    return stop();
  }

  // A command from input `input_source` (the topic's source). Returns what to send, if anything.
  std::optional<MuxCommand> command(std::uint8_t input_source, std::uint8_t field_source, double v_mps,
                                    double omega_radps, std::uint32_t timeout_ms, double t_s) {
    if (!std::isfinite(v_mps) || !std::isfinite(omega_radps)) {
      ++counters_.malformed;
      return std::nullopt;
    }
    if (input_source == kSafety || field_source == kSafety) {
      safety_until_s_ = t_s + config_.safety_hold_s;
      ++counters_.passed;
      return MuxCommand{v_mps, omega_radps, timeout_ms, kSafety};
    }
    if (safety_holds(t_s)) {
      ++counters_.dropped_safety;
      return std::nullopt;
    }
    std::optional<MuxCommand> first_stop = release_safety(t_s);
    if (first_stop) return first_stop;  // this command is dropped; the owner's next one passes
    if (owner_ == kNone || input_source != owner_) {
      ++counters_.dropped_not_owner;
      return std::nullopt;
    }
    last_owner_cmd_s_ = t_s;
    ++counters_.passed;
    return MuxCommand{v_mps, omega_radps, timeout_ms, input_source};
  }

  // Periodic: a stop while nobody (fresh) drives, and the one stop when safety lets go.
  std::optional<MuxCommand> tick(double t_s) {
    if (safety_holds(t_s)) return std::nullopt;
    if (auto s = release_safety(t_s)) return s;
    const bool fresh = last_owner_cmd_s_ && t_s - *last_owner_cmd_s_ <= config_.input_timeout_s;
    if (owner_ == kNone || !fresh) return stop();
    return std::nullopt;
  }

 private:
  bool safety_holds(double t_s) const { return safety_until_s_ && t_s < *safety_until_s_; }
  std::optional<MuxCommand> release_safety(double t_s) {
    if (!safety_until_s_ || t_s < *safety_until_s_) return std::nullopt;
    safety_until_s_.reset();
    last_owner_cmd_s_.reset();
    return stop();
  }
  MuxCommand stop() {
    ++counters_.stops;
    return MuxCommand{0.0, 0.0, 0, kNone};
  }

  MuxConfig config_;
  std::uint8_t owner_ = kNone;
  std::optional<double> safety_until_s_;
  std::optional<double> last_owner_cmd_s_;
  MuxCounters counters_;
};

}  // namespace lineup::drive_mux
