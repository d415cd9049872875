#pragma once
#include <lineup/core/topic.hpp>
#include <lineup/msg/speech.hpp>

namespace demo {
inline constexpr lineup::Topic<lineup::msg::SpeechRequest> kChatter{"demo/chatter",
                                                                    lineup::QosPreset::kEvent};
}  // namespace demo
