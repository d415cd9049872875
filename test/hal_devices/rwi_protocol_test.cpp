// The RWI direct-mode codec: the worked command examples, packet framing with byte stuffing and
// checksums, resynchronisation after corruption, and status reports per mask.
#include <catch2/catch.hpp>

#include "lineup/hal/rwi/protocol.hpp"

namespace rwi = lineup::hal::rwi;
using Bytes = std::vector<std::uint8_t>;

namespace {
std::vector<Bytes> decode(const Bytes& in, rwi::PacketDecoder& d) {
  std::vector<Bytes> out;
  d.feed(in.data(), in.size(), out);
  return out;
}
}  // namespace

TEST_CASE("rwi: commands are opcode, big-endian parameter, XOR") {
  const auto tv = rwi::encode_command(rwi::op::kTransVel, 2844);
  CHECK(Bytes(tv.begin(), tv.end()) == Bytes{0x20, 0x00, 0x00, 0x0B, 0x1C, 0x37});
  const auto tp = rwi::encode_command(rwi::op::kTransVelPos);
  CHECK(Bytes(tp.begin(), tp.end()) == Bytes{0x26, 0x00, 0x00, 0x00, 0x00, 0x26});
  rwi::CommandDecoder d;
  std::vector<rwi::CommandDecoder::Command> cmds;
  Bytes stream{0, 0, 0, 0, 0, 0, 0};  // resynchronisation zeros are skipped
  stream.insert(stream.end(), tv.begin(), tv.end());
  stream.push_back(0x55);  // one corrupt byte
  stream.insert(stream.end(), tp.begin(), tp.end());
  d.feed(stream.data(), stream.size(), cmds);
  REQUIRE(cmds.size() == 2);
  CHECK(cmds[0].opcode == 0x20);
  CHECK(cmds[0].param == 2844);
  CHECK(cmds[1].opcode == 0x26);
  CHECK(d.bad_checksums() > 0);
}

TEST_CASE("rwi: packets stuff 02 and 03 and round-trip") {
  const Bytes payload{0x60, 0x00, 0x02, 0x03, 0xF5};
  const Bytes wire = rwi::encode_packet(payload);
  // 02 02 | 05 | 60 00 02 00 03 00 F5 | chk | 03 03
  std::uint8_t chk = 0;
  for (auto b : payload) chk ^= b;
  Bytes expected{0x02, 0x02, 0x05, 0x60, 0x00, 0x02, 0x00, 0x03, 0x00, 0xF5, chk};
  if (chk == 0x02 || chk == 0x03) expected.push_back(0x00);
  expected.insert(expected.end(), {0x03, 0x03});
  CHECK(wire == expected);
  rwi::PacketDecoder d;
  auto got = decode(wire, d);
  REQUIRE(got.size() == 1);
  CHECK(got[0] == payload);
  CHECK(d.bad_packets() == 0);
}

TEST_CASE("rwi: a bad checksum or broken stuffing drops the packet and the next one is found") {
  const Bytes a = rwi::encode_packet({0x16});
  Bytes bad = rwi::encode_packet({0x60, 0, 0, 0, 245});
  bad[4] ^= 0x10;  // corrupt a payload byte: checksum mismatch
  Bytes broken{0x02, 0x02, 0x03, 0x11};  // LEN 03 without its stuffed 00
  Bytes stream = bad;
  stream.insert(stream.end(), broken.begin(), broken.end());
  stream.insert(stream.end(), {0xAA, 0xBB});
  stream.insert(stream.end(), a.begin(), a.end());
  rwi::PacketDecoder d;
  auto got = decode(stream, d);
  REQUIRE(got.size() == 1);
  CHECK(got[0] == Bytes{0x16});
  CHECK(d.bad_packets() >= 2);
}

TEST_CASE("rwi: status reports carry the fields of the mask in bit order") {
  rwi::StatusReport r;
  r.mask = rwi::status_bit::kClock | rwi::status_bit::kBumps | rwi::status_bit::kHeading |
           rwi::status_bit::kTransVelocity | rwi::status_bit::kTransStatus | rwi::status_bit::kRotVelocity |
           rwi::status_bit::kRotStatus;
  r.clock = 0x01020304;
  r.bumps = 0xFFFE;
  r.heading = 1023;
  r.trans_velocity = 2730;
  r.trans_status = 0x4800;
  r.rot_velocity = 3;
  r.rot_status = 0x4000;
  const Bytes p = rwi::build_status(r);
  CHECK(p.size() == 1 + 4 + 4 + 6 * 2);
  auto back = rwi::parse_status(p);
  REQUIRE(back.has_value());
  CHECK(back->mask == (r.mask | rwi::status_bit::kAlways));
  CHECK(back->clock == r.clock);
  CHECK(back->bumps == r.bumps);
  CHECK(back->heading == 1023);
  CHECK(back->trans_velocity == 2730);
  CHECK(back->trans_status == 0x4800);
  CHECK(rwi::status_phase(back->trans_status) == 2);
  Bytes shorter(p.begin(), p.end() - 1);
  CHECK_FALSE(rwi::parse_status(shorter).has_value());
  Bytes unknown = p;
  unknown[3] |= 0x04;  // bit 10: not a field this parser knows
  CHECK_FALSE(rwi::parse_status(unknown).has_value());
}

TEST_CASE("rwi ascii: commands, status reports, lost lines, messages") {
  CHECK(rwi::encode_ascii_command(rwi::op::kTransVel, 2844) == "TV b1c\r");
  CHECK(rwi::encode_ascii_command(rwi::op::kRotVelNeg) == "R-\r");
  CHECK(rwi::encode_ascii_command(rwi::op::kErrorAck).empty());
  CHECK(rwi::ascii_opcode("SP").value() == rwi::op::kStatusPeriod);

  rwi::StatusReport r;
  r.mask = rwi::status_bit::kClock | rwi::status_bit::kBumps | rwi::status_bit::kHeading |
           rwi::status_bit::kTransVelocity | rwi::status_bit::kTransStatus;
  r.clock = 0xABCDEF01;
  r.bumps = 0xFFFF;
  r.heading = 0x1FF;
  r.trans_velocity = 0x0AAA;
  r.trans_status = 0x4000;
  const std::string text = rwi::format_ascii_status(r);
  CHECK(text == "%PSR\r\nCLK abcdef01\r\nBBS ffff\r\nTPH 01ff\r\nTVE 0aaa\r\nTSF 4000\r\n");

  rwi::AsciiParser p;
  p.set_mask(r.mask);
  std::vector<Bytes> got;
  auto feed = [&](const std::string& s) { p.feed(reinterpret_cast<const std::uint8_t*>(s.data()), s.size(), got); };
  feed(text);
  REQUIRE(got.size() == 1);
  auto back = rwi::parse_status(got[0]);
  REQUIRE(back.has_value());
  CHECK(back->clock == 0xABCDEF01);
  CHECK(back->heading == 0x1FF);
  CHECK(back->trans_velocity == 0x0AAA);
  // A report with a lost line is dropped, the next one is read; '*' prefixes are stripped.
  feed("%PSR\r\nCLK abcdef02\r\nTPH 0200\r\nTVE 0aaa\r\nTSF 4000\r\n*CLK abcdef03\r\nBBS fffe\r\nTPH 0201\r\nTVE 0001\r\nTSF 4800\r\n");
  REQUIRE(got.size() == 2);
  CHECK(rwi::parse_status(got[1])->clock == 0xABCDEF03);
  CHECK(p.bad_lines() >= 1);
  feed("%WDT motors stopped\r\nBV 00f5\r\nnonsense\r\n");
  REQUIRE(got.size() == 4);
  CHECK(got[2] == Bytes{rwi::op::kWatchdog});
  CHECK(got[3] == Bytes{rwi::op::kBatteryVoltage, 0, 0, 0, 0xF5});
}
