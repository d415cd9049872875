#include "lineup/hal/rwi/protocol.hpp"

#include <cstdio>
#include <cstdlib>

namespace lineup::hal::rwi {

namespace {

bool stuffed(std::uint8_t b) { return b == 0x02 || b == 0x03; }
void put(std::vector<std::uint8_t>& out, std::uint8_t b) {
  out.push_back(b);
  if (stuffed(b)) out.push_back(0x00);
}

struct Field {
  std::uint32_t bit;
  int bytes;
  std::uint16_t StatusReport::*word;
};
const Field kFields[] = {
    {status_bit::kGeneral, 2, &StatusReport::general},
    {status_bit::kBumps, 2, &StatusReport::bumps},
    {status_bit::kX, 2, &StatusReport::x},
    {status_bit::kY, 2, &StatusReport::y},
    {status_bit::kHeading, 2, &StatusReport::heading},
    {status_bit::kBaseRelHeading, 2, &StatusReport::base_rel_heading},
    {status_bit::kTransError, 2, &StatusReport::trans_error},
    {status_bit::kTransVelocity, 2, &StatusReport::trans_velocity},
    {status_bit::kTransStatus, 2, &StatusReport::trans_status},
    {status_bit::kRotError, 2, &StatusReport::rot_error},
    {status_bit::kRotVelocity, 2, &StatusReport::rot_velocity},
    {status_bit::kRotStatus, 2, &StatusReport::rot_status},
};

}  // namespace

std::array<std::uint8_t, 6> encode_command(std::uint8_t opcode, std::uint32_t param) {
  std::array<std::uint8_t, 6> c{opcode, static_cast<std::uint8_t>(param >> 24), static_cast<std::uint8_t>(param >> 16),
                                static_cast<std::uint8_t>(param >> 8), static_cast<std::uint8_t>(param), 0};
  c[5] = static_cast<std::uint8_t>(c[0] ^ c[1] ^ c[2] ^ c[3] ^ c[4]);
  return c;
}

std::vector<std::uint8_t> encode_packet(const std::vector<std::uint8_t>& payload) {
  std::vector<std::uint8_t> out{0x02, 0x02};
  put(out, static_cast<std::uint8_t>(payload.size()));
  std::uint8_t chk = 0;
  for (auto b : payload) {
    put(out, b);
    chk ^= b;
  }
  put(out, chk);
  out.push_back(0x03);
  out.push_back(0x03);
  return out;
}

void PacketDecoder::abort(std::uint8_t c) {
  ++bad_;
  state_ = c == 0x02 ? State::kStart2 : State::kIdle;
  unstuff_ = false;
}

void PacketDecoder::feed(const std::uint8_t* data, std::size_t n, std::vector<std::vector<std::uint8_t>>& packets) {
  for (std::size_t i = 0; i < n; ++i) {
    const std::uint8_t c = data[i];
    if (unstuff_) {
      unstuff_ = false;
      if (c == 0x00) continue;
      // A lone 02/03 inside a packet: corruption. "02 02" is a new packet's start; and after
      // "02 02 02" without a stuffed 00 the last two were the start, so `c` is the length.
      if (state_ == State::kPayload && payload_.empty() && len_ == 0x02) {
        ++bad_;
        state_ = State::kLen;
        --i;  // read `c` again, as the length
        continue;
      }
      const bool restart = prev_ == 0x02 && c == 0x02;
      abort(c);
      if (restart) state_ = State::kLen;
      prev_ = c;
      continue;
    }
    prev_ = c;
    switch (state_) {
      case State::kIdle:
        if (c == 0x02) state_ = State::kStart2; else ++junk_;
        break;
      case State::kStart2:
        if (c == 0x02) {
          state_ = State::kLen;
        } else {
          ++junk_;
          state_ = State::kIdle;
        }
        break;
      case State::kLen:
        if (c == 0 || c > kMaxPayload) {
          abort(c);
          break;
        }
        len_ = c;
        payload_.clear();
        chk_ = 0;
        unstuff_ = stuffed(c);
        state_ = State::kPayload;
        break;
      case State::kPayload:
        payload_.push_back(c);
        chk_ ^= c;
        unstuff_ = stuffed(c);
        if (payload_.size() == len_) state_ = State::kChk;
        break;
      case State::kChk:
        if (c != chk_) {
          abort(c);
          break;
        }
        unstuff_ = stuffed(c);
        state_ = State::kEnd1;
        break;
      case State::kEnd1:
        if (c == 0x03) state_ = State::kEnd2; else abort(c);
        break;
      case State::kEnd2:
        if (c == 0x03) {
          packets.push_back(payload_);
          state_ = State::kIdle;
        } else {
          abort(c);
        }
        break;
    }
  }
}

void CommandDecoder::feed(const std::uint8_t* data, std::size_t n, std::vector<Command>& out) {
  for (std::size_t i = 0; i < n; ++i) {
    if (buf_.empty() && data[i] == 0x00) continue;  // resynchronisation zeros
    buf_.push_back(data[i]);
    while (buf_.size() >= 6) {
      const std::uint8_t x = static_cast<std::uint8_t>(buf_[0] ^ buf_[1] ^ buf_[2] ^ buf_[3] ^ buf_[4]);
      if (x == buf_[5]) {
        out.push_back({buf_[0], (std::uint32_t{buf_[1]} << 24) | (std::uint32_t{buf_[2]} << 16) |
                                    (std::uint32_t{buf_[3]} << 8) | buf_[4]});
        buf_.clear();
        break;
      }
      ++bad_;
      buf_.erase(buf_.begin());
      while (!buf_.empty() && buf_.front() == 0x00) buf_.erase(buf_.begin());
    }
  }
}

std::optional<StatusReport> parse_status(const std::vector<std::uint8_t>& p) {
  if (p.size() < 5 || (p[0] != op::kStatusData && p[0] != op::kGetOneReport)) return std::nullopt;
  StatusReport r;
  r.mask = (std::uint32_t{p[1]} << 24) | (std::uint32_t{p[2]} << 16) | (std::uint32_t{p[3]} << 8) | p[4];
  if ((r.mask & ~status_bit::kKnown) != 0) return std::nullopt;
  std::size_t at = 5;
  if ((r.mask & status_bit::kClock) != 0) {
    if (p.size() < at + 4) return std::nullopt;
    r.clock = (std::uint32_t{p[at]} << 24) | (std::uint32_t{p[at + 1]} << 16) | (std::uint32_t{p[at + 2]} << 8) | p[at + 3];
    at += 4;
  }
  for (const auto& f : kFields) {
    if ((r.mask & f.bit) == 0) continue;
    if (p.size() < at + 2) return std::nullopt;
    r.*f.word = static_cast<std::uint16_t>((p[at] << 8) | p[at + 1]);
    at += 2;
  }
  if (at != p.size()) return std::nullopt;
  return r;
}

std::vector<std::uint8_t> build_status(const StatusReport& r) {
  const std::uint32_t m = r.mask | status_bit::kAlways;
  std::vector<std::uint8_t> p{op::kStatusData, static_cast<std::uint8_t>(m >> 24), static_cast<std::uint8_t>(m >> 16),
                              static_cast<std::uint8_t>(m >> 8), static_cast<std::uint8_t>(m)};
  if ((m & status_bit::kClock) != 0) {
    for (int s = 24; s >= 0; s -= 8) p.push_back(static_cast<std::uint8_t>(r.clock >> s));
  }
  for (const auto& f : kFields) {
    if ((m & f.bit) == 0) continue;
    p.push_back(static_cast<std::uint8_t>(r.*f.word >> 8));
    p.push_back(static_cast<std::uint8_t>(r.*f.word));
  }
  return p;
}

namespace {

struct Mnemonic {
  std::uint8_t opcode;
  const char* text;
  bool argument;
};
const Mnemonic kMnemonics[] = {
    {op::kTransVel, "TV", true},       {op::kTransAccel, "TA", true},     {op::kTransHalt, "TH", false},
    {op::kTransLimp, "TL", false},     {op::kTransVelPos, "T+", false},   {op::kTransVelNeg, "T-", false},
    {op::kRotVel, "RV", true},         {op::kRotAccel, "RA", true},       {op::kRotHalt, "RH", false},
    {op::kRotLimp, "RL", false},       {op::kRotVelPos, "R+", false},     {op::kRotVelNeg, "R-", false},
    {op::kStatusData, "SD", true},     {op::kStatusPeriod, "SP", true},   {op::kWatchdog, "WD", true},
    {op::kJoystickDisable, "JD", true}, {op::kBatteryVoltage, "BV", false}, {op::kKill, "KI", false},
};

struct Tag {
  const char* text;
  std::uint32_t bit;
  std::uint16_t StatusReport::*word;  // nullptr: the 32-bit clock
};
const Tag kTags[] = {
    {"CLK", status_bit::kClock, nullptr},
    {"BBS", status_bit::kBumps, &StatusReport::bumps},
    {"BPX", status_bit::kX, &StatusReport::x},
    {"BPY", status_bit::kY, &StatusReport::y},
    {"TPH", status_bit::kHeading, &StatusReport::heading},
    {"TVE", status_bit::kTransVelocity, &StatusReport::trans_velocity},
    {"TSF", status_bit::kTransStatus, &StatusReport::trans_status},
    {"RVE", status_bit::kRotVelocity, &StatusReport::rot_velocity},
    {"RSF", status_bit::kRotStatus, &StatusReport::rot_status},
};

std::optional<std::uint32_t> hex(const std::string& s, std::size_t digits) {
  if (s.size() != digits) return std::nullopt;
  std::uint32_t v = 0;
  for (char c : s) {
    int d = -1;
    if (c >= '0' && c <= '9') d = c - '0';
    if (c >= 'a' && c <= 'f') d = c - 'a' + 10;
    if (c >= 'A' && c <= 'F') d = c - 'A' + 10;
    if (d < 0) return std::nullopt;
    v = (v << 4) | static_cast<std::uint32_t>(d);
  }
  return v;
}

}  // namespace

const char* ascii_mnemonic(std::uint8_t opcode) {
  for (const auto& m : kMnemonics) {
    if (m.opcode == opcode) return m.text;
  }
  return nullptr;
}

std::optional<std::uint8_t> ascii_opcode(const std::string& mnemonic) {
  for (const auto& m : kMnemonics) {
    if (mnemonic == m.text) return m.opcode;
  }
  return std::nullopt;
}

bool ascii_takes_argument(std::uint8_t opcode) {
  for (const auto& m : kMnemonics) {
    if (m.opcode == opcode) return m.argument;
  }
  return false;
}

std::string encode_ascii_command(std::uint8_t opcode, std::uint32_t param) {
  const char* m = ascii_mnemonic(opcode);
  if (m == nullptr) return {};
  if (!ascii_takes_argument(opcode)) return std::string(m) + "\r";
  char buf[32];
  std::snprintf(buf, sizeof buf, "%s %lx\r", m, static_cast<unsigned long>(param));
  return buf;
}

void AsciiParser::feed(const std::uint8_t* data, std::size_t n, std::vector<std::vector<std::uint8_t>>& packets) {
  for (std::size_t i = 0; i < n; ++i) {
    const char c = static_cast<char>(data[i]);
    if (c == '\r' || c == '\n') {
      if (overlong_) {
        ++bad_;
        overlong_ = false;
        line_.clear();
      } else if (!line_.empty()) {
        line(packets);
      }
      continue;
    }
    if (line_.size() >= kMaxLine) {
      overlong_ = true;
      continue;
    }
    line_.push_back(c);
  }
}

void AsciiParser::line(std::vector<std::vector<std::uint8_t>>& packets) {
  std::string s;
  s.swap(line_);
  std::size_t at = 0;
  while (at < s.size() && (s[at] == '*' || s[at] == ' ')) ++at;
  s = s.substr(at);
  if (s.empty()) return;
  if (s.rfind("%PSR", 0) == 0) {
    if (have_ != 0) ++bad_;  // the previous report was cut short
    have_ = 0;
    return;
  }
  if (s.rfind("%WDT", 0) == 0) {
    packets.push_back({op::kWatchdog});
    return;
  }
  if (s.rfind("BV ", 0) == 0) {
    const std::string value = s.substr(3);
    if (auto v = value.empty() || value.size() > 8 ? std::nullopt : hex(value, value.size())) {
      packets.push_back({op::kBatteryVoltage, static_cast<std::uint8_t>(*v >> 24), static_cast<std::uint8_t>(*v >> 16),
                         static_cast<std::uint8_t>(*v >> 8), static_cast<std::uint8_t>(*v)});
    } else {
      ++bad_;
    }
    return;
  }
  if (s.size() > 3 && s[3] == ' ') {
    const std::string tag = s.substr(0, 3), value = s.substr(4);
    for (const auto& t : kTags) {
      if (tag != t.text) continue;
      const auto v = hex(value, t.word == nullptr ? 8 : 4);
      // A field must be asked for, well formed, and come after the fields before it.
      if (!v || (mask_ & t.bit) == 0 || (have_ & ~(t.bit - 1)) != 0) {
        ++bad_;
        have_ = 0;
        return;
      }
      if ((mask_ & (t.bit - 1) & ~have_ & ~status_bit::kAlways) != 0) {
        // An earlier field is missing (a lost line): drop this report.
        ++bad_;
        have_ = 0;
        return;
      }
      if (have_ == 0) report_ = StatusReport{};
      if (t.word == nullptr) report_.clock = *v; else report_.*t.word = static_cast<std::uint16_t>(*v);
      have_ |= t.bit;
      if (have_ == mask_) {
        report_.mask = mask_ | status_bit::kAlways;
        packets.push_back(build_status(report_));
        have_ = 0;
      }
      return;
    }
  }
  ++bad_;  // not a line this parser knows
}

std::string format_ascii_status(const StatusReport& r) {
  std::string out = "%PSR\r\n";
  char buf[32];
  for (const auto& t : kTags) {
    if ((r.mask & t.bit) == 0) continue;
    if (t.word == nullptr) {
      std::snprintf(buf, sizeof buf, "%s %08lx\r\n", t.text, static_cast<unsigned long>(r.clock));
    } else {
      std::snprintf(buf, sizeof buf, "%s %04x\r\n", t.text, static_cast<unsigned>(r.*t.word));
    }
    out += buf;
  }
  return out;
}

}  // namespace lineup::hal::rwi
