#pragma once
// Backends by name. Each device interface has one registry per process; a backend registers a
// factory under a name ("sim", later "rwi_mcp", "dp_ptu", ...), and a driver component opens
// its device by the name given in its parameters:
//
//   base_ = hal::open<hal::MobileBase>(ctx);   // reads parameter `backend` (default "sim")
//
// An unknown name throws ConfigError naming the component, the key and the known names. The
// `sim` family is built in (it talks to the simulator component over DDS, see sim_topics in
// lineup/topics.hpp), so it is always known.

#include <functional>
#include <map>
#include <memory>
#include <mutex>
#include <string>
#include <string_view>
#include <vector>

#include <lineup/core/context.hpp>

#include "lineup/hal/bumpers.hpp"
#include "lineup/hal/camera.hpp"
#include "lineup/hal/cup_detector.hpp"
#include "lineup/hal/export.hpp"
#include "lineup/hal/laser_stripe.hpp"
#include "lineup/hal/mobile_base.hpp"
#include "lineup/hal/pan_tilt.hpp"
#include "lineup/hal/range_ring.hpp"
#include "lineup/hal/speech.hpp"

namespace lineup::hal {

// The interface's name in messages ("MobileBase", ...).
template <class I>
const char* interface_name();

template <class I>
class LINEUP_HAL_EXPORT Registry {
 public:
  // Makes the device for a component; the factory may read further parameters from the
  // context and make publishers, subscriptions and timers on it. Throws to refuse.
  using Factory = std::function<std::unique_ptr<I>(Context&)>;

  // The process's registry for I, with the built-in backends already registered.
  static Registry& instance();

  // Throws std::logic_error when `name` is taken.
  void add(const std::string& name, Factory factory);
  bool contains(std::string_view name) const;
  std::vector<std::string> names() const;  // sorted

  // Throws ConfigError "component '<c>': parameter '<key>' names unknown <I> backend '<name>'
  // (known: a, b)" when no backend has that name.
  std::unique_ptr<I> create(Context& ctx, std::string_view key, const std::string& name) const;

 private:
  mutable std::mutex mutex_;
  std::map<std::string, Factory, std::less<>> factories_;
};

// Reads the string parameter `key` (default `default_backend`) and creates that backend.
template <class I>
std::unique_ptr<I> open(Context& ctx, std::string_view key = "backend",
                        const std::string& default_backend = "sim") {
  const auto name = ctx.param<std::string>(key, default_backend, "device backend, by name");
  return Registry<I>::instance().create(ctx, key, name);
}

extern template class Registry<MobileBase>;
extern template class Registry<RangeRing>;
extern template class Registry<LaserStripe>;
extern template class Registry<Bumpers>;
extern template class Registry<PanTilt>;
extern template class Registry<Speech>;
extern template class Registry<Camera>;
extern template class Registry<StereoCamera>;
extern template class Registry<CupDetector>;

}  // namespace lineup::hal
