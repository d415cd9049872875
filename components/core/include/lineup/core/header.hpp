#pragma once
// Helpers for msg::Header: stamps in nanoseconds and the fixed-size frame id.
#include <algorithm>
#include <cstdint>
#include <cstring>
#include <lineup/msg/common.hpp>
#include <string_view>

#include "lineup/core/clock.hpp"

namespace lineup {

// Copies at most 31 characters; the rest of the field is zeroed.
inline void set_frame_id(msg::Header& header, std::string_view frame) {
  auto& field = header.frame_id();
  field.fill('\0');
  std::copy_n(frame.data(), std::min(frame.size(), field.size() - 1), field.begin());
}

inline std::string_view frame_id(const msg::Header& header) {
  const auto& field = header.frame_id();
  return {field.data(), ::strnlen(field.data(), field.size())};
}

inline void stamp(msg::Header& header, Nanos t, std::uint64_t seq, std::string_view frame) {
  header.stamp_ns(static_cast<std::uint64_t>(t.count()));
  header.seq(seq);
  set_frame_id(header, frame);
}

}  // namespace lineup
