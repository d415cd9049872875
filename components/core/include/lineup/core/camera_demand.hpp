#pragma once
// Camera drivers that stream on demand (camera/stereo/demand, camera/cup/demand): each
// requester's latest msg::CameraDemand holds until its stamp plus hold_s; the driver streams at
// the highest live rate_hz (nothing when none is live) and, for a device that cannot change its
// rate, keeps a frame only once 0.9 / rate after the last one kept (10 %: capture jitter).
// docs/components/stereo_camera.md, "On demand".

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <functional>
#include <map>
#include <string>
#include <utility>

#include <spdlog/spdlog.h>
#include <lineup/msg/camera.hpp>

#include "lineup/core/context.hpp"

namespace lineup {

// The bookkeeping alone (no DDS): the live demands and the frames kept.
class CameraDemands {
 public:
  // Records a demand; false (nothing recorded) when it names no requester or its rate or hold
  // is negative or not finite.
  bool add(const msg::CameraDemand& d) {
    const std::string who = d.requester().to_string();
    if (who.empty() || !std::isfinite(d.rate_hz()) || d.rate_hz() < 0.0f || !std::isfinite(d.hold_s()) ||
        d.hold_s() < 0.0f) {
      return false;
    }
    demands_[who] = {d.rate_hz(), static_cast<std::int64_t>(d.header().stamp_ns()) +
                                      static_cast<std::int64_t>(static_cast<double>(d.hold_s()) * 1e9)};
    return true;
  }
  // The highest live rate at `now_ns` (0: nobody asks); expired demands are forgotten.
  double rate_hz(std::int64_t now_ns) {
    double rate = 0.0;
    for (auto it = demands_.begin(); it != demands_.end();) {
      if (it->second.until_ns < now_ns) {
        it = demands_.erase(it);
      } else {
        rate = std::max(rate, it->second.rate_hz);
        ++it;
      }
    }
    return rate;
  }
  // Whether a frame captured at stamp_ns is wanted at `rate_hz` ...
  bool wanted(std::int64_t stamp_ns, double rate_hz) const {
    if (rate_hz <= 0.0) return false;
    const auto period_ns = static_cast<std::int64_t>(0.9e9 / rate_hz);
    return !have_kept_ || stamp_ns - last_kept_ns_ >= period_ns;
  }
  // ... and, once the driver has published it, that it was.
  void kept(std::int64_t stamp_ns) {
    have_kept_ = true;
    last_kept_ns_ = stamp_ns;
  }

 private:
  struct Demand {
    double rate_hz = 0.0;
    std::int64_t until_ns = 0;
  };
  std::map<std::string, Demand> demands_;
  bool have_kept_ = false;
  std::int64_t last_kept_ns_ = 0;
};

// A driver's side of it: the demand topic, the expiry check every 0.2 s while active, and the
// rate handed to the device (`apply`, returning whether the device can change its rate) each
// time it changes (0 at activation: nobody has asked yet). Off (every frame wanted) unless
// configured.
class OnDemandRate {
 public:
  void configure(Context& ctx, const Topic<msg::CameraDemand>& topic, std::function<bool(double)> apply) {
    ctx_ = &ctx;
    apply_ = std::move(apply);
    topic_name_ = topic.name;
    sub_ = ctx.subscribe(topic, [this](const msg::CameraDemand& d) {
      if (!demands_.add(d)) {
        if (bad_++ == 0)
          ctx_->log().warn("{}: sample from '{}' dropped (rate_hz {}, hold_s {}); further ones counted", topic_name_,
                           d.requester().to_string(), d.rate_hz(), d.hold_s());
        return;
      }
      update();
    });
  }
  bool on() const { return ctx_ != nullptr; }
  void activate() {
    if (!on()) return;
    active_ = true;
    set(0.0);
    timer_ = ctx_->timer(std::chrono::milliseconds(200), [this] { update(); });
  }
  void deactivate() {
    active_ = false;
    timer_.reset();
  }
  void cleanup() { sub_.reset(); }
  // Whether a frame captured at `stamp` is wanted; kept() once it has been published.
  bool wanted(Nanos stamp) const { return !on() || demands_.wanted(stamp.count(), rate_hz_); }
  void kept(Nanos stamp) { demands_.kept(stamp.count()); }
  std::uint64_t bad_demands() const { return bad_; }

 private:
  void update() {
    if (!active_) return;
    const double rate = demands_.rate_hz(ctx_->now().count());
    if (rate != rate_hz_) set(rate);
  }
  void set(double rate_hz) {
    rate_hz_ = rate_hz;
    const bool device = apply_(rate_hz);
    ctx_->log().debug("{} on demand: {:.2f} Hz ({})", topic_name_, rate_hz, device ? "device" : "dropping here");
  }

  Context* ctx_ = nullptr;
  std::function<bool(double)> apply_;
  std::string topic_name_;
  Subscription sub_;
  Timer timer_;
  CameraDemands demands_;
  bool active_ = false;
  double rate_hz_ = -1.0;
  std::uint64_t bad_ = 0;
};

}  // namespace lineup
