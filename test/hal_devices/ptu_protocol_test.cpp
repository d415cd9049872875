// The PTU reply parser: terse and verbose replies, errors, echo, asynchronous limit reports,
// the reset's homing report, line ends, and corrupted lines.
#include <catch2/catch.hpp>

#include "lineup/hal/ptu/protocol.hpp"

using lineup::hal::ptu::Event;
using lineup::hal::ptu::LineParser;
using lineup::hal::ptu::reply_number;

namespace {
std::vector<Event> parse(const std::string& text, LineParser& p) {
  std::vector<Event> out;
  p.feed(text, out);
  return out;
}
}  // namespace

TEST_CASE("ptu parser: replies, errors, line ends") {
  LineParser p;
  auto e = parse("*\r\n* 185.1428\r! Maximum allowable Pan position is 3090\n", p);
  REQUIRE(e.size() == 3);
  CHECK(e[0].kind == Event::Kind::kOk);
  CHECK(e[0].text.empty());
  CHECK(e[1].kind == Event::Kind::kOk);
  CHECK(reply_number(e[1].text).value() == Approx(185.1428));
  CHECK(e[2].kind == Event::Kind::kError);
  CHECK(e[2].text == "Maximum allowable Pan position is 3090");
  CHECK(p.junk_lines() == 0);
}

TEST_CASE("ptu parser: a reply split across reads is completed by its line end") {
  LineParser p;
  CHECK(parse("* -30", p).empty());
  auto e = parse("90\r\n", p);
  REQUIRE(e.size() == 1);
  CHECK(reply_number(e[0].text).value() == -3090);
}

TEST_CASE("ptu parser: echo before the reply, verbose values") {
  LineParser p;
  auto e = parse("PP * 22\r\nPN * Minimum Pan position is -3090\r\n", p);
  REQUIRE(e.size() == 2);
  CHECK(reply_number(e[0].text).value() == 22);
  CHECK(reply_number(e[1].text).value() == -3090);
  CHECK_FALSE(reply_number("Pan-Tilt Controller v2.12").has_value());
}

TEST_CASE("ptu parser: asynchronous limit reports and the homing report") {
  LineParser p;
  auto e = parse("!P\r\n!T!T!P!P*\r\n!Tilt axis fault\r\n", p);
  REQUIRE(e.size() == 7);
  CHECK(e[0].kind == Event::Kind::kPanLimit);
  CHECK(e[1].kind == Event::Kind::kTiltLimit);
  CHECK(e[2].kind == Event::Kind::kTiltLimit);
  CHECK(e[3].kind == Event::Kind::kPanLimit);
  CHECK(e[4].kind == Event::Kind::kPanLimit);
  CHECK(e[5].kind == Event::Kind::kOk);
  CHECK(e[6].kind == Event::Kind::kError);  // "!Tilt..." is an error text, not a limit report
}

TEST_CASE("ptu parser: noise, control characters and overlong lines are junk") {
  LineParser p;
  auto e = parse("hello\r\n*\x01 22\r\n" + std::string(1000, 'x') + "\r\n* 5\r\n", p);
  REQUIRE(e.size() == 1);
  CHECK(reply_number(e[0].text).value() == 5);
  CHECK(p.junk_lines() == 3);
}
