#pragma once
// The Directed Perception PTU ASCII protocol, host side, without I/O (docs/hal/ptu.md).
//
// Replies are lines ended by CR, LF or CR LF (the manual says CR; the line end actually sent
// is unverified, so all three are accepted). A line is
//   "*" [text]    success (a query's value follows in terse mode: "* 185.1428")
//   "!" text      failure ("! Maximum allowable Pan position is 3090")
// and may start with asynchronous limit reports "!P" / "!T" (pan / tilt limit hit), which can
// arrive at any time; the reset's homing report "!T!T!P!P*" is four limit reports and a
// success. With echo on, the echoed command precedes the reply on the same line ("PP * 22").

#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace lineup::hal::ptu {

struct Event {
  enum class Kind { kOk, kError, kPanLimit, kTiltLimit };
  Kind kind = Kind::kOk;
  std::string text;  // after "*" / "!", trimmed
};

class LineParser {
 public:
  static constexpr std::size_t kMaxLine = 256;
  // Appends the events completed by `data` to `out`.
  void feed(const std::uint8_t* data, std::size_t n, std::vector<Event>& out);
  void feed(std::string_view text, std::vector<Event>& out) {
    feed(reinterpret_cast<const std::uint8_t*>(text.data()), text.size(), out);
  }
  void reset() { line_.clear(); }
  // Lines that were neither a reply nor a limit report (noise, corruption, overlong lines).
  std::uint64_t junk_lines() const { return junk_; }

 private:
  void end_line(std::vector<Event>& out);
  std::string line_;
  bool overlong_ = false;
  std::uint64_t junk_ = 0;
};

// The first number in a reply's text ("185.1428", "-3090", "Minimum Pan position is -3090").
std::optional<double> reply_number(std::string_view text);

// "PP1000 ", "PR ": a command or query with its delimiter.
std::string command(std::string_view name);
std::string command(std::string_view name, long value);

}  // namespace lineup::hal::ptu
