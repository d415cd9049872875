#pragma once
// The RWI base controller's binary direct mode ("MCP" protocol, as BeeSoft's baseServer drove
// Xavier), without I/O (docs/hal/rwi_base.md).
//
// Host -> base: 6 bytes, opcode, 32-bit parameter big-endian, XOR of the five.
// Base -> host: 02 02 LEN payload[LEN] CHK 03 03; payload[0] is the opcode; CHK is the XOR of the
// payload; every LEN, payload or CHK byte equal to 02 or 03 is followed by a stuffed 00.

#include <array>
#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

namespace lineup::hal::rwi {

namespace op {
constexpr std::uint8_t kResync = 0x00;        // base -> host: send zeros
constexpr std::uint8_t kError = 0x01;         // base -> host: error flags
constexpr std::uint8_t kKill = 0x02;
constexpr std::uint8_t kErrorAck = 0x0B;
constexpr std::uint8_t kJoystickDisable = 0x0E;
constexpr std::uint8_t kGetOneReport = 0x10;
constexpr std::uint8_t kStatusData = 0x11;    // also the status report's opcode
constexpr std::uint8_t kStatusPeriod = 0x12;
constexpr std::uint8_t kWatchdog = 0x16;      // also "watchdog fired" from the base
constexpr std::uint8_t kTransVel = 0x20;
constexpr std::uint8_t kTransAccel = 0x21;
constexpr std::uint8_t kTransHalt = 0x22;
constexpr std::uint8_t kTransLimp = 0x23;
constexpr std::uint8_t kTransVelPos = 0x26;
constexpr std::uint8_t kTransVelNeg = 0x27;
constexpr std::uint8_t kRotVel = 0x40;
constexpr std::uint8_t kRotAccel = 0x41;
constexpr std::uint8_t kRotHalt = 0x42;
constexpr std::uint8_t kRotLimp = 0x43;
constexpr std::uint8_t kRotVelPos = 0x46;
constexpr std::uint8_t kRotVelNeg = 0x47;
constexpr std::uint8_t kBatteryVoltage = 0x60;
}  // namespace op

// Status report fields: bit -> size in bytes. Bit 0 is always set; bit 3 (bump switches) is the
// ASCII protocol's BBS field, assumed to exist in binary reports too [inferred].
namespace status_bit {
constexpr std::uint32_t kAlways = 1u << 0;
constexpr std::uint32_t kClock = 1u << 1;
constexpr std::uint32_t kGeneral = 1u << 2;
constexpr std::uint32_t kBumps = 1u << 3;
constexpr std::uint32_t kX = 1u << 4;
constexpr std::uint32_t kY = 1u << 5;
constexpr std::uint32_t kHeading = 1u << 6;
constexpr std::uint32_t kBaseRelHeading = 1u << 7;
constexpr std::uint32_t kTransError = 1u << 8;
constexpr std::uint32_t kTransVelocity = 1u << 9;
constexpr std::uint32_t kTransStatus = 1u << 11;
constexpr std::uint32_t kRotError = 1u << 16;
constexpr std::uint32_t kRotVelocity = 1u << 17;
constexpr std::uint32_t kRotStatus = 1u << 19;
constexpr std::uint32_t kKnown = kAlways | kClock | kGeneral | kBumps | kX | kY | kHeading | kBaseRelHeading |
                                 kTransError | kTransVelocity | kTransStatus | kRotError | kRotVelocity | kRotStatus;
}  // namespace status_bit

std::array<std::uint8_t, 6> encode_command(std::uint8_t opcode, std::uint32_t param = 0);
// A base -> host packet around `payload` (for the emulator and tests).
std::vector<std::uint8_t> encode_packet(const std::vector<std::uint8_t>& payload);

// Finds packets in the byte stream from the base. Bytes outside packets, bad stuffing, bad
// lengths and bad checksums are counted and skipped; the decoder resynchronises on the next 02 02.
class PacketDecoder {
 public:
  static constexpr std::size_t kMaxPayload = 64;
  void feed(const std::uint8_t* data, std::size_t n, std::vector<std::vector<std::uint8_t>>& packets);
  void reset() { state_ = State::kIdle; }
  std::uint64_t bad_packets() const { return bad_; }   // framing, stuffing, length or checksum
  std::uint64_t junk_bytes() const { return junk_; }   // outside any packet

 private:
  enum class State { kIdle, kStart2, kLen, kPayload, kChk, kEnd1, kEnd2 };
  void abort(std::uint8_t c);
  State state_ = State::kIdle;
  bool unstuff_ = false;  // the previous byte was 02/03 inside the packet: expect a 00
  std::uint8_t prev_ = 0;
  std::size_t len_ = 0;
  std::uint8_t chk_ = 0;
  std::vector<std::uint8_t> payload_;
  std::uint64_t bad_ = 0, junk_ = 0;
};

// Finds 6-byte commands in the byte stream from the host (the emulator's side). Zero bytes
// between commands are the host's resynchronisation and are skipped; a bad checksum drops one
// byte and retries.
class CommandDecoder {
 public:
  struct Command {
    std::uint8_t opcode;
    std::uint32_t param;
  };
  void feed(const std::uint8_t* data, std::size_t n, std::vector<Command>& out);
  std::uint64_t bad_checksums() const { return bad_; }

 private:
  std::vector<std::uint8_t> buf_;
  std::uint64_t bad_ = 0;
};

struct StatusReport {
  std::uint32_t mask = 0;
  std::uint32_t clock = 0;  // 1/256 s
  std::uint16_t general = 0, bumps = 0, x = 0, y = 0, heading = 0, base_rel_heading = 0, trans_error = 0,
                trans_velocity = 0, trans_status = 0, rot_error = 0, rot_velocity = 0, rot_status = 0;
};

// Parses a status report payload (opcode 0x11 or 0x10, mask, fields in bit order). nullopt for a
// wrong opcode, an unknown bit, or a length that does not match the mask.
std::optional<StatusReport> parse_status(const std::vector<std::uint8_t>& payload);
std::vector<std::uint8_t> build_status(const StatusReport& report);

// The ASCII command language (Xavier's rwibase_interface): "<MNEMONIC>\r" or
// "<MNEMONIC> <hex>\r". The mnemonic of a direct-mode opcode, or nullptr when it has none here.
const char* ascii_mnemonic(std::uint8_t opcode);
std::optional<std::uint8_t> ascii_opcode(const std::string& mnemonic);
bool ascii_takes_argument(std::uint8_t opcode);
std::string encode_ascii_command(std::uint8_t opcode, std::uint32_t param = 0);

// ASCII status report lines: an optional "%PSR" line, then one line per field of the mask in
// bit order, "CLK hhhhhhhh" or "TAG hhhh" (optionally after '*'); only the fields with a known
// tag (clock, bumps, X, Y, heading, translate and rotate velocity and status). "%WDT ..." is the
// watchdog message, "BV hhhh" the battery reply. The parser turns them into the same payloads as
// direct mode (0x11 report, 0x16 watchdog, 0x60 battery), so one handler serves both modes.
constexpr std::uint32_t kAsciiStatusFields = status_bit::kClock | status_bit::kBumps | status_bit::kX |
                                             status_bit::kY | status_bit::kHeading | status_bit::kTransVelocity |
                                             status_bit::kTransStatus | status_bit::kRotVelocity |
                                             status_bit::kRotStatus;
class AsciiParser {
 public:
  static constexpr std::size_t kMaxLine = 128;
  void set_mask(std::uint32_t mask) { mask_ = mask & kAsciiStatusFields; }
  void feed(const std::uint8_t* data, std::size_t n, std::vector<std::vector<std::uint8_t>>& packets);
  std::uint64_t bad_lines() const { return bad_; }

 private:
  void line(std::vector<std::vector<std::uint8_t>>& packets);
  std::uint32_t mask_ = 0;
  std::string line_;
  bool overlong_ = false;
  StatusReport report_;
  std::uint32_t have_ = 0;
  std::uint64_t bad_ = 0;
};
// The lines of a status report (the emulator's side).
std::string format_ascii_status(const StatusReport& report);

// Phase in a status word's bits 13-15.
constexpr int status_phase(std::uint16_t word) { return (word >> 13) & 7; }
constexpr int kPhaseLimp = 5;

}  // namespace lineup::hal::rwi
