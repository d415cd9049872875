#include "lineup/hal/registry.hpp"

#include <stdexcept>

#include "sim_backends.hpp"

namespace lineup::hal {

template <> const char* interface_name<MobileBase>() { return "MobileBase"; }
template <> const char* interface_name<RangeRing>() { return "RangeRing"; }
template <> const char* interface_name<LaserStripe>() { return "LaserStripe"; }
template <> const char* interface_name<Bumpers>() { return "Bumpers"; }
template <> const char* interface_name<PanTilt>() { return "PanTilt"; }
template <> const char* interface_name<Speech>() { return "Speech"; }
template <> const char* interface_name<Camera>() { return "Camera"; }
template <> const char* interface_name<StereoCamera>() { return "StereoCamera"; }
template <> const char* interface_name<CupDetector>() { return "CupDetector"; }

template <class I>
Registry<I>& Registry<I>::instance() {
  static Registry* registry = [] {
    auto* r = new Registry();  // never destroyed: backends may outlive static destruction order
    sim::register_backends(*r);
    return r;
  }();
  return *registry;
}

template <class I>
void Registry<I>::add(const std::string& name, Factory factory) {
  std::lock_guard<std::mutex> lock(mutex_);
  if (!factories_.emplace(name, std::move(factory)).second) {
    throw std::logic_error(std::string(interface_name<I>()) + " backend '" + name +
                           "' is registered twice");
  }
}

template <class I>
bool Registry<I>::contains(std::string_view name) const {
  std::lock_guard<std::mutex> lock(mutex_);
  return factories_.find(name) != factories_.end();
}

template <class I>
std::vector<std::string> Registry<I>::names() const {
  std::lock_guard<std::mutex> lock(mutex_);
  std::vector<std::string> out;
  for (const auto& [name, factory] : factories_) out.push_back(name);
  return out;
}

template <class I>
std::unique_ptr<I> Registry<I>::create(Context& ctx, std::string_view key, const std::string& name) const {
  Factory factory;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    auto it = factories_.find(name);
    if (it != factories_.end()) factory = it->second;
  }
  if (!factory) {
    std::string known;
    for (const auto& n : names()) known += (known.empty() ? "" : ", ") + n;
    ctx.params().fail(key, "names unknown " + std::string(interface_name<I>()) + " backend '" + name +
                               "' (known: " + (known.empty() ? "none" : known) + ")");
  }
  return factory(ctx);
}

template class Registry<MobileBase>;
template class Registry<RangeRing>;
template class Registry<LaserStripe>;
template class Registry<Bumpers>;
template class Registry<PanTilt>;
template class Registry<Speech>;
template class Registry<Camera>;
template class Registry<StereoCamera>;
template class Registry<CupDetector>;

}  // namespace lineup::hal
