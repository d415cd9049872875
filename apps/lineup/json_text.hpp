#pragma once
#include <string>

namespace lineup::cli {
// Turns one JSON object (as the generated printers write it) into indented "key: value" lines.
std::string json_to_text(const std::string& json);
}  // namespace lineup::cli
