#include <catch2/catch.hpp>
#include <lineup/core/parameters.hpp>

using lineup::ConfigError;
using lineup::Parameters;

TEST_CASE("parameters take values from YAML and defaults otherwise") {
  Parameters p("cam", "rate_hz: 15\nname: left\ngains: [1.5, 2]\nenabled: true\n");
  CHECK(p.get<double>("rate_hz", 30.0) == 15.0);
  CHECK(p.get<std::string>("name", "x") == "left");
  CHECK(p.get<std::vector<double>>("gains", {}) == std::vector<double>{1.5, 2.0});
  CHECK(p.get<bool>("enabled", false));
  CHECK(p.get<int>("missing", 7) == 7);
  CHECK_NOTHROW(p.check_all_declared());
  REQUIRE(p.declared().size() == 5);
  CHECK(p.declared()[0].from_config);
  CHECK_FALSE(p.declared()[4].from_config);
}

TEST_CASE("an unknown key is an error naming the component and the key") {
  Parameters p("talker", "rate_hz: 1\nrate: 2\n");
  p.get<double>("rate_hz", 1.0);
  REQUIRE(p.undeclared_keys() == std::vector<std::string>{"rate"});
  CHECK_THROWS_WITH(p.check_all_declared(), Catch::Contains("talker") && Catch::Contains("'rate'") &&
                                                Catch::Contains("known: rate_hz"));
}

TEST_CASE("a value of the wrong type names the key and the expected type") {
  Parameters p("talker", "rate_hz: fast\ncount: 1.5\nlist: 3\nflag: maybe\nneg: -1\n");
  CHECK_THROWS_AS(p.get<double>("rate_hz", 1.0), ConfigError);
  CHECK_THROWS_WITH(p.get<double>("rate_hz", 1.0), Catch::Contains("'rate_hz'") && Catch::Contains("number"));
  CHECK_THROWS_WITH(p.get<int>("count", 1), Catch::Contains("'count'"));
  CHECK_THROWS_WITH(p.get<std::vector<double>>("list", {}), Catch::Contains("list of numbers"));
  CHECK_THROWS_WITH(p.get<bool>("flag", false), Catch::Contains("bool"));
  CHECK_THROWS_WITH(p.get<std::uint32_t>("neg", 1U), Catch::Contains("unsigned"));
}

TEST_CASE("ranges are enforced") {
  Parameters p("c", "rate_hz: 5000\nnan: .nan\n");
  CHECK_THROWS_WITH(p.get_in_range<double>("rate_hz", 1.0, 0.1, 1000.0), Catch::Contains("[0.1, 1000]"));
  CHECK_THROWS_WITH(p.get<double>("nan", 1.0), Catch::Contains("finite"));
  CHECK(p.get_in_range<int>("other", 3, 1, 5) == 3);
}

TEST_CASE("parameters must be a map") {
  CHECK_THROWS_AS(Parameters("c", "[1, 2]"), ConfigError);
  CHECK_THROWS_AS(Parameters("c", "a: [1, 2"), ConfigError);
  CHECK_NOTHROW(Parameters("c", ""));
}
