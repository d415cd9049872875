#include "lineup/hal/ptu/protocol.hpp"

#include <cctype>
#include <cstdlib>

namespace lineup::hal::ptu {

namespace {

std::string_view trim(std::string_view s) {
  while (!s.empty() && (s.front() == ' ' || s.front() == '\t')) s.remove_prefix(1);
  while (!s.empty() && (s.back() == ' ' || s.back() == '\t')) s.remove_suffix(1);
  return s;
}

bool is_limit_report(std::string_view s) {
  if (s.size() < 2 || s[0] != '!' || (s[1] != 'P' && s[1] != 'T' && s[1] != 'p' && s[1] != 't')) return false;
  // "!P" alone, or followed by another report or a reply; "!Pan ..." would be an error text.
  return s.size() == 2 || s[2] == '!' || s[2] == '*' || s[2] == ' ';
}

}  // namespace

void LineParser::feed(const std::uint8_t* data, std::size_t n, std::vector<Event>& out) {
  for (std::size_t i = 0; i < n; ++i) {
    const char c = static_cast<char>(data[i]);
    if (c == '\r' || c == '\n') {
      end_line(out);
      continue;
    }
    if (line_.size() >= kMaxLine) {
      overlong_ = true;
      continue;
    }
    line_.push_back(c);
  }
}

void LineParser::end_line(std::vector<Event>& out) {
  std::string line;
  line.swap(line_);
  if (overlong_) {
    overlong_ = false;
    ++junk_;
    return;
  }
  std::string_view s = trim(line);
  if (s.empty()) return;
  for (char c : s) {
    if (static_cast<unsigned char>(c) < 0x20 || static_cast<unsigned char>(c) > 0x7e) {
      ++junk_;  // a corrupted line: do not guess at its meaning
      return;
    }
  }
  while (is_limit_report(s)) {
    out.push_back({(s[1] == 'P' || s[1] == 'p') ? Event::Kind::kPanLimit : Event::Kind::kTiltLimit, {}});
    s = trim(s.substr(2));
  }
  if (s.empty()) return;
  // With echo on, the command precedes the reply: the reply starts at the first '*' or '!' that
  // begins the line or follows a space.
  std::size_t at = std::string_view::npos;
  for (std::size_t i = 0; i < s.size(); ++i) {
    if ((s[i] == '*' || s[i] == '!') && (i == 0 || s[i - 1] == ' ')) {
      at = i;
      break;
    }
  }
  if (at == std::string_view::npos) {
    ++junk_;
    return;
  }
  const bool ok = s[at] == '*';
  out.push_back({ok ? Event::Kind::kOk : Event::Kind::kError, std::string(trim(s.substr(at + 1)))});
}

std::optional<double> reply_number(std::string_view text) {
  for (std::size_t i = 0; i < text.size(); ++i) {
    const char c = text[i];
    const bool digit = std::isdigit(static_cast<unsigned char>(c)) != 0;
    const bool sign = (c == '-' || c == '+') && i + 1 < text.size() &&
                      std::isdigit(static_cast<unsigned char>(text[i + 1])) != 0;
    if (!digit && !sign) continue;
    // A number starts a word: not the "2" or "12" of "v2.12".
    if (i > 0 && (std::isalnum(static_cast<unsigned char>(text[i - 1])) != 0 || text[i - 1] == '.')) continue;
    const std::string token(text.substr(i, std::min<std::size_t>(32, text.size() - i)));
    char* end = nullptr;
    const double v = std::strtod(token.c_str(), &end);
    if (end != token.c_str()) return v;
  }
  return std::nullopt;
}

std::string command(std::string_view name) { return std::string(name) + " "; }
std::string command(std::string_view name, long value) {
  return std::string(name) + std::to_string(value) + " ";
}

}  // namespace lineup::hal::ptu
