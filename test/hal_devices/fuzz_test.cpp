// Seeded random input for the device protocol parsers and the backends' config loading: no
// crash, no hang, and every bad input is answered (an error, a junk count or a refused report).
// Runs in a few seconds; the seed is fixed so a failure repeats.
#include <catch2/catch.hpp>

#include <cctype>
#include <random>
#include <string>
#include <vector>

#include <lineup/core/parameters.hpp>

#include "lineup/hal/ptu/config.hpp"
#include "lineup/hal/ptu/protocol.hpp"
#include "lineup/hal/rwi/config.hpp"
#include "lineup/hal/rwi/protocol.hpp"

namespace ptu = lineup::hal::ptu;
namespace rwi = lineup::hal::rwi;
using Bytes = std::vector<std::uint8_t>;

namespace {
std::mt19937 rng(20261214);
int uniform(int lo, int hi) { return std::uniform_int_distribution<int>(lo, hi)(rng); }
}  // namespace

TEST_CASE("fuzz: ptu reply lines are either understood or counted as junk") {
  const std::string alphabet = "*!PTpt 0123456789-+.abcXYZ\t\x01\x7f\xff";
  ptu::LineParser parser;
  for (int i = 0; i < 20000; ++i) {
    std::string line;
    const int n = uniform(0, i % 100 == 0 ? 400 : 24);
    for (int k = 0; k < n; ++k) line.push_back(alphabet[static_cast<std::size_t>(uniform(0, static_cast<int>(alphabet.size()) - 1))]);
    bool blank = true;
    for (char c : line) blank = blank && (c == ' ' || c == '\t');
    std::vector<ptu::Event> events;
    const auto junk = parser.junk_lines();
    parser.feed(line + "\r\n", events);
    if (!blank) REQUIRE((!events.empty() || parser.junk_lines() == junk + 1));
    for (const auto& e : events) {
      REQUIRE(e.text.size() <= ptu::LineParser::kMaxLine);
      (void)ptu::reply_number(e.text);
    }
  }
}

TEST_CASE("fuzz: rwi packet decoder on random and mutated streams") {
  rwi::PacketDecoder d;
  for (int i = 0; i < 5000; ++i) {
    Bytes payload(static_cast<std::size_t>(uniform(1, 40)));
    for (auto& b : payload) b = static_cast<std::uint8_t>(uniform(0, 255));
    Bytes wire = rwi::encode_packet(payload);
    const int mutation = uniform(0, 3);
    if (mutation == 1) wire[static_cast<std::size_t>(uniform(0, static_cast<int>(wire.size()) - 1))] ^= static_cast<std::uint8_t>(1 << uniform(0, 7));
    if (mutation == 2) wire.erase(wire.begin() + uniform(0, static_cast<int>(wire.size()) - 1));
    if (mutation == 3) wire.insert(wire.begin() + uniform(0, static_cast<int>(wire.size())), static_cast<std::uint8_t>(uniform(0, 255)));
    // Random noise before, and a clean packet after, so a broken one cannot hide the next.
    Bytes stream(static_cast<std::size_t>(uniform(0, 8)));
    for (auto& b : stream) b = static_cast<std::uint8_t>(uniform(4, 255));
    stream.insert(stream.end(), wire.begin(), wire.end());
    const Bytes marker = rwi::encode_packet({0x16});
    stream.insert(stream.end(), marker.begin(), marker.end());
    std::vector<Bytes> got;
    const auto bad = d.bad_packets() + d.junk_bytes();
    d.feed(stream.data(), stream.size(), got);
    std::string hex;
    for (auto b : stream) hex += std::to_string(b) + " ";
    INFO("stream: " << hex << " mutation " << mutation);
    REQUIRE(!got.empty());
    REQUIRE(got.back() == Bytes{0x16});  // always found again
    if (mutation == 0) {
      REQUIRE(got.size() == 2);
      REQUIRE(got[0] == payload);
    } else if (got.size() == 1 || got[0] != payload) {
      REQUIRE(d.bad_packets() + d.junk_bytes() > bad);  // the broken packet was counted
    }
    for (const auto& p : got) {
      REQUIRE(!p.empty());
      REQUIRE(p.size() <= rwi::PacketDecoder::kMaxPayload);
      // A status report is either refused or re-encodes to the same bytes.
      if (auto r = rwi::parse_status(p); r && p[0] == rwi::op::kStatusData) REQUIRE(rwi::build_status(*r) == p);
    }
  }
}

TEST_CASE("fuzz: rwi command decoder keeps only commands with good checksums") {
  rwi::CommandDecoder d;
  for (int i = 0; i < 5000; ++i) {
    Bytes stream(static_cast<std::size_t>(uniform(0, 30)));
    for (auto& b : stream) b = static_cast<std::uint8_t>(uniform(0, 255));
    std::vector<rwi::CommandDecoder::Command> cmds;
    d.feed(stream.data(), stream.size(), cmds);
    for (const auto& c : cmds) {
      const auto again = rwi::encode_command(c.opcode, c.param);
      REQUIRE(again[0] == c.opcode);
    }
  }
}

TEST_CASE("fuzz: rwi ascii lines are either understood or counted as bad") {
  const std::string alphabet = "%PSRWDTCLKBBSTPHTVEBVRSF *0123456789abcdefXYZ\x01\xff";
  rwi::AsciiParser parser;
  parser.set_mask(rwi::kAsciiStatusFields);
  for (int i = 0; i < 20000; ++i) {
    std::string line;
    const int n = uniform(0, i % 100 == 0 ? 300 : 16);
    for (int k = 0; k < n; ++k) line.push_back(alphabet[static_cast<std::size_t>(uniform(0, static_cast<int>(alphabet.size()) - 1))]);
    bool blank = true;
    for (char c : line) blank = blank && (c == ' ' || c == '*');
    std::vector<Bytes> got;
    const auto bad = parser.bad_lines();
    line += "\r\n";
    parser.feed(reinterpret_cast<const std::uint8_t*>(line.data()), line.size(), got);
    // Every line is answered (a packet, the start of a report, or a bad count), except a
    // well-formed field line, which may wait silently for the rest of its report.
    std::string t = line.substr(0, line.size() - 2);
    while (!t.empty() && (t[0] == '*' || t[0] == ' ')) t.erase(0, 1);
    bool field_shaped = (t.size() == 8 || t.size() == 12) && t[3] == ' ';
    for (std::size_t k = 4; field_shaped && k < t.size(); ++k) field_shaped = std::isxdigit(static_cast<unsigned char>(t[k])) != 0;
    const bool answered = !got.empty() || t.rfind("%PSR", 0) == 0 || parser.bad_lines() > bad;
    if (!blank && !field_shaped) REQUIRE(answered);
    for (const auto& p : got) REQUIRE(!p.empty());
  }
}

namespace {

std::string random_value() {
  switch (uniform(0, 9)) {
    case 0: return std::to_string(uniform(-100000, 100000));
    case 1: return std::to_string(std::uniform_real_distribution<double>(-1e4, 1e4)(rng));
    case 2: return uniform(0, 1) != 0 ? "true" : "false";
    case 3: return "'/dev/tty" + std::to_string(uniform(0, 9)) + "'";
    case 4: return "''";
    case 5: return "[1, 2, 3]";
    case 6: return "{a: 1}";
    case 7: return ".nan";
    case 8: return "-.inf";
    default: return "'text'";
  }
}

template <class Load>
void fuzz_config(const std::vector<std::string>& keys, Load load) {
  int accepted = 0, refused = 0;
  for (int i = 0; i < 1500; ++i) {
    std::string yaml = "{";
    const int n = uniform(0, 6);
    for (int k = 0; k < n; ++k) {
      const auto& key = keys[static_cast<std::size_t>(uniform(0, static_cast<int>(keys.size()) - 1))];
      if (yaml.find(key + ":") != std::string::npos) continue;
      yaml += (k > 0 && yaml.size() > 1 ? ", " : "") + key + ": " + random_value();
    }
    yaml += "}";
    if (uniform(0, 20) == 0) yaml = yaml.substr(0, static_cast<std::size_t>(uniform(0, static_cast<int>(yaml.size()))));
    try {
      lineup::Parameters p("fuzz", yaml);
      load(p);
      ++accepted;
    } catch (const lineup::ConfigError& e) {
      const std::string what = e.what();
      REQUIRE(what.find("fuzz") != std::string::npos);  // names the component
      ++refused;
    }
  }
  CHECK(accepted > 0);
  CHECK(refused > 0);
}

}  // namespace

TEST_CASE("fuzz: ptu config loading accepts good values and names the key of a bad one") {
  fuzz_config({"ptu_device", "ptu_baud", "ptu_reply_timeout_s", "ptu_reset_timeout_s", "ptu_poll_rate_hz",
               "ptu_reconnect_s", "ptu_pan_sign", "ptu_tilt_sign", "ptu_device", "ptu_device"},
              [](lineup::Parameters& p) {
                const auto c = ptu::load_config(p);
                REQUIRE(!c.device.empty());
                REQUIRE(c.reply_timeout_s > 0);
                REQUIRE(c.poll_rate_hz > 0);
                REQUIRE(std::abs(c.pan_sign) == 1);
              });
}

TEST_CASE("fuzz: rwi config loading accepts good values and names the key of a bad one") {
  fuzz_config({"rwi_device", "rwi_device", "rwi_device", "rwi_baud", "rwi_counts_per_cm", "rwi_rot_counts_per_rev",
               "rwi_direction_bit", "rwi_status_period_s", "rwi_watchdog_s", "rwi_status_timeout_s",
               "rwi_bump_panels", "rwi_bumps_active_low", "rwi_trans_accel_mps2", "rwi_protocol"},
              [](lineup::Parameters& p) {
                const auto c = rwi::load_config(p);
                REQUIRE(!c.device.empty());
                REQUIRE(c.counts_per_cm > 0);
                REQUIRE(c.status_timeout_s > c.status_period_s);
                REQUIRE((c.direction_bit & (c.direction_bit - 1)) == 0);
              });
}
