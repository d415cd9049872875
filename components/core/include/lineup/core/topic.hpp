#pragma once
#include <string_view>

#include "lineup/core/qos.hpp"

namespace lineup {

// A topic spec binds a topic name, its IDL type and its QoS preset once. Publishers and
// subscriptions are made only from specs (see lineup/topics.hpp for the project's topics).
template <class T>
struct Topic {
  using Type = T;
  std::string_view name;
  QosPreset qos;
};

}  // namespace lineup
