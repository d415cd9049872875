#include <catch2/catch.hpp>
#include <lineup/core/host.hpp>

using lineup::ConfigError;
using lineup::parse_host_config;

TEST_CASE("a deployment file parses") {
  const auto c = parse_host_config(R"(
host: {name: base, domain: 12, clock: sim, heartbeat_period_s: 0.5}
components:
  - name: t
    library: talker
    parameters: {rate_hz: 5}
    remap: {demo/chatter: other}
  - {name: l, library: /opt/x/liblineup_listener.so}
)",
                                   "d.yaml");
  CHECK(c.name == "base");
  CHECK(c.domain_id == 12);
  CHECK(c.simulated_clock);
  CHECK(c.heartbeat_period_s == 0.5);
  REQUIRE(c.components.size() == 2);
  CHECK(c.components[0].remaps.at(0) == std::pair<std::string, std::string>{"demo/chatter", "other"});
  CHECK_THAT(c.components[0].parameters_yaml, Catch::Contains("rate_hz"));
  CHECK(c.components[1].library == "/opt/x/liblineup_listener.so");
}

TEST_CASE("deployment errors name the file and the key") {
  CHECK_THROWS_WITH(parse_host_config("host: {name: a\n", "f.yaml"), Catch::Contains("f.yaml: malformed YAML"));
  CHECK_THROWS_WITH(parse_host_config("hots: {}\ncomponents: []\n", "f.yaml"),
                    Catch::Contains("f.yaml: hots: unknown key"));
  CHECK_THROWS_WITH(parse_host_config("host: {domian: 1}\ncomponents: []\n", "f.yaml"),
                    Catch::Contains("host.domian: unknown key"));
  CHECK_THROWS_WITH(parse_host_config("host: {domain: two}\ncomponents: []\n", "f.yaml"),
                    Catch::Contains("host.domain: must be an integer"));
  CHECK_THROWS_WITH(parse_host_config("host: {domain: 300}\ncomponents: []\n", "f.yaml"),
                    Catch::Contains("host.domain"));
  CHECK_THROWS_WITH(parse_host_config("host: {clock: fast}\ncomponents: []\n", "f.yaml"),
                    Catch::Contains("host.clock"));
  CHECK_THROWS_WITH(parse_host_config("host: {}\n", "f.yaml"), Catch::Contains("components: missing"));
  CHECK_THROWS_WITH(parse_host_config("components:\n  - {name: a}\n", "f.yaml"),
                    Catch::Contains("components[0].library: missing"));
  CHECK_THROWS_WITH(parse_host_config("components:\n  - {name: a, library: x, params: {}}\n", "f.yaml"),
                    Catch::Contains("components[0].params: unknown key"));
  CHECK_THROWS_WITH(
      parse_host_config("components:\n  - {name: a, library: x}\n  - {name: a, library: y}\n", "f.yaml"),
      Catch::Contains("components[1].name: instance name 'a' is used twice"));
  CHECK_THROWS_WITH(parse_host_config("components:\n  - {name: a, library: x, parameters: [1]}\n", "f.yaml"),
                    Catch::Contains("components[0].parameters: must be a map"));
  CHECK_THROWS_AS(parse_host_config("", "f.yaml"), ConfigError);
}
