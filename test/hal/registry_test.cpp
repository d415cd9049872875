// The backend registry: known names, registration, and the refusal of an unknown backend.
#include <catch2/catch.hpp>
#include <lineup/hal/registry.hpp>

#include "support/device_context.hpp"

namespace {

constexpr int kDomain = 100;

struct Fixture : lineup::test::DeviceContext {
  explicit Fixture(const std::string& yaml) : lineup::test::DeviceContext(kDomain, "base", yaml) {}
};

class FakePanTilt final : public lineup::hal::PanTilt {
 public:
  lineup::hal::PanTiltLimits limits() const override { return {}; }
  void set_target(double, double, double, double) override {}
  void halt() override {}
  lineup::hal::PanTiltStatus state() const override { return {}; }
};

}  // namespace

TEST_CASE("the sim family is built in for every device") {
  CHECK(lineup::hal::Registry<lineup::hal::MobileBase>::instance().names() == std::vector<std::string>{"sim"});
  CHECK(lineup::hal::Registry<lineup::hal::RangeRing>::instance().contains("sim"));
  CHECK(lineup::hal::Registry<lineup::hal::LaserStripe>::instance().contains("sim"));
  CHECK(lineup::hal::Registry<lineup::hal::Bumpers>::instance().contains("sim"));
  CHECK(lineup::hal::Registry<lineup::hal::PanTilt>::instance().contains("sim"));
  CHECK(lineup::hal::Registry<lineup::hal::Speech>::instance().contains("sim"));
  CHECK(lineup::hal::Registry<lineup::hal::CupDetector>::instance().contains("sim"));
  // The stereo pair: only the simulator's frames so far (no real-camera backend is named).
  CHECK(lineup::hal::Registry<lineup::hal::StereoCamera>::instance().names() == std::vector<std::string>{"sim"});
  CHECK(lineup::hal::Registry<lineup::hal::Camera>::instance().names() == std::vector<std::string>{"sim"});
}

TEST_CASE("an unknown backend is refused naming the component, the key and the known names") {
  Fixture f("{backend: rwi_b24}");
  CHECK_THROWS_AS(lineup::hal::open<lineup::hal::MobileBase>(f.context), lineup::ConfigError);
  CHECK_THROWS_WITH(lineup::hal::open<lineup::hal::MobileBase>(f.context),
                    Catch::Contains("component 'base'") && Catch::Contains("parameter 'backend'") &&
                        Catch::Contains("unknown MobileBase backend 'rwi_b24'") && Catch::Contains("(known: sim)"));
  Fixture g("{camera: v4l2}");
  CHECK_THROWS_WITH(lineup::hal::open<lineup::hal::Camera>(g.context, "camera"),
                    Catch::Contains("parameter 'camera'") && Catch::Contains("unknown Camera backend 'v4l2'") &&
                        Catch::Contains("(known: sim)"));
}

TEST_CASE("a registered backend is created by name, and a name is taken only once") {
  auto& r = lineup::hal::Registry<lineup::hal::PanTilt>::instance();
  r.add("fake_ptu", [](lineup::Context&) { return std::make_unique<FakePanTilt>(); });
  CHECK_THROWS_AS(r.add("fake_ptu", [](lineup::Context&) { return std::make_unique<FakePanTilt>(); }),
                  std::logic_error);
  CHECK(r.names() == std::vector<std::string>{"fake_ptu", "sim"});
  Fixture f("{backend: fake_ptu}");
  auto ptu = lineup::hal::open<lineup::hal::PanTilt>(f.context);
  REQUIRE(ptu != nullptr);
  CHECK(dynamic_cast<FakePanTilt*>(ptu.get()) != nullptr);
  Fixture g("{backend: nope}");
  CHECK_THROWS_WITH(lineup::hal::open<lineup::hal::PanTilt>(g.context), Catch::Contains("(known: fake_ptu, sim)"));
}
