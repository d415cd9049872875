#include "lineup/hal/rwi/protocol.hpp"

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

}  // namespace lineup::hal::rwi
