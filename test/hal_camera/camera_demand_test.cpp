// The stereo camera on demand (stereo_camera on_demand: true, docs/components/stereo_camera.md):
// the simulator renders nothing while nobody asks for pairs, renders and the driver publishes at
// the asked rate while a demand lives, and stops again when the demand is withdrawn or expires.
// A malformed demand is dropped. One in-process host: simulator (small images, as fast as the
// machine allows) and the stereo driver; the test is the consumer, stamping its demands with the
// simulated clock it hears.
#include <catch2/catch.hpp>
#include <lineup/core/header.hpp>
#include <lineup/core/host.hpp>
#include <lineup/topics.hpp>

#include <cmath>
#include <mutex>
#include <vector>

#include "support/eventually.hpp"
#include "support/observer.hpp"

using lineup::test::eventually;
using namespace std::chrono_literals;
namespace msg = lineup::msg;
namespace topics = lineup::topics;

namespace {

constexpr int kDomain = 207;

struct Seen {
  std::mutex m;
  std::uint64_t now_ns = 0;                 // the simulated clock
  std::vector<std::uint64_t> rendered_ns;   // sim/camera/stereo stamps
  std::vector<std::uint64_t> published_ns;  // camera/stereo stamps
};

}  // namespace

TEST_CASE("stereo camera on demand: nothing rendered unless asked, the asked rate, then nothing") {
  lineup::test::Observer obs(kDomain);
  Seen seen;
  auto clock_sub = obs.context.subscribe(topics::kClock, [&](const msg::Clock& c) {
    std::lock_guard lock(seen.m);
    seen.now_ns = c.now_ns();
  });
  auto sim_sub = obs.context.subscribe(topics::kSimCameraStereo, [&](const msg::StereoFrame& f) {
    std::lock_guard lock(seen.m);
    seen.rendered_ns.push_back(f.header().stamp_ns());
  });
  auto cam_sub = obs.context.subscribe(topics::kCameraStereo, [&](const msg::StereoFrame& f) {
    std::lock_guard lock(seen.m);
    seen.published_ns.push_back(f.header().stamp_ns());
  });
  auto demand_pub = obs.context.publisher(topics::kCameraStereoDemand);
  std::uint64_t seq = 0;
  auto ask = [&](const char* who, float rate_hz, float hold_s) {
    msg::CameraDemand d;
    std::uint64_t now = 0;
    {
      std::lock_guard lock(seen.m);
      now = seen.now_ns;
    }
    lineup::stamp(d.header(), lineup::Nanos(static_cast<std::int64_t>(now)), seq++, "base");
    d.requester(who);
    d.rate_hz(rate_hz);
    d.hold_s(hold_s);
    REQUIRE(demand_pub.publish(d));
  };
  auto sim_now_s = [&] {
    std::lock_guard lock(seen.m);
    return static_cast<double>(seen.now_ns) * 1e-9;
  };
  auto counts = [&] {
    std::lock_guard lock(seen.m);
    return std::pair{seen.rendered_ns.size(), seen.published_ns.size()};
  };

  // Real time x4 so that the test's demands land at known simulated times.
  lineup::Host host(lineup::parse_host_config(
      "host: {name: camera_demand, domain: " + std::to_string(kDomain) + ", clock: sim}\n"
      "components:\n"
      "  - name: simulator\n"
      "    library: simulator\n"
      "    parameters: {scenario: scenarios/line_of_3.yaml, real_time_factor: 4.0, camera_rate_hz: 5.0,\n"
      "                 camera_width_px: 64, camera_height_px: 48, camera_focal_px: 50.0}\n"
      "  - {name: stereo, library: stereo_camera, parameters: {backend: sim, on_demand: true}}\n",
      "<test>"));
  host.start();
  for (const auto& s : host.status()) REQUIRE(s.state == lineup::ComponentState::kActive);
  REQUIRE(eventually([&] { return demand_pub.matched() > 0 && sim_now_s() > 0.5; }, 10000ms));

  // Nobody asks: 2 simulated seconds without a render (5 Hz would have given 10). (The pair of
  // the first instant may be rendered before the driver's first "none" arrives.)
  const auto [r0, p0] = counts();
  CHECK(r0 <= 1);
  CHECK(p0 == 0);
  const double t0 = sim_now_s();
  REQUIRE(eventually([&] { return sim_now_s() > t0 + 2.0; }, 10000ms));
  CHECK(counts().first == r0);
  CHECK(counts().second == 0);

  // A malformed demand is dropped: still nothing.
  ask("bad", std::nanf(""), 10.0f);
  const double t1 = sim_now_s();
  REQUIRE(eventually([&] { return sim_now_s() > t1 + 1.0; }, 10000ms));
  CHECK(counts().first == r0);

  // 2 Hz asked of a 5 Hz camera (not a divisor of it): a pair 0.5 s apart in simulated time, and
  // every pair rendered is published (none rendered for the driver to drop).
  ask("looker", 2.0f, 1000.0f);
  REQUIRE(eventually([&] { return counts().second >= 6; }, 20000ms));
  {
    std::lock_guard lock(seen.m);
    for (std::size_t i = r0 + 1; i < seen.rendered_ns.size(); ++i) {
      CHECK(static_cast<double>(seen.rendered_ns[i] - seen.rendered_ns[i - 1]) * 1e-9 == Approx(0.5).margin(1e-6));
    }
    for (std::size_t i = 1; i < seen.published_ns.size(); ++i) {
      CHECK(static_cast<double>(seen.published_ns[i] - seen.published_ns[i - 1]) * 1e-9 == Approx(0.5).margin(1e-6));
    }
    // Each render of the demand's time was published (the last may still be on its way).
    CHECK(seen.rendered_ns.size() - r0 <= seen.published_ns.size() + 1);
  }

  // A second requester wants more: the highest live demand counts (5 Hz, 0.2 s apart).
  ask("driver", 5.0f, 1.0f);  // holds 1 simulated second only
  const auto [r_before, p_before] = counts();
  REQUIRE(eventually([&] { return counts().second >= p_before + 4; }, 20000ms));
  {
    std::lock_guard lock(seen.m);
    const auto n = seen.published_ns.size();
    CHECK(static_cast<double>(seen.published_ns[n - 1] - seen.published_ns[n - 2]) * 1e-9 == Approx(0.2).margin(1e-6));
  }
  // ... and when it expires (not refreshed), back to 2 Hz.
  const double t2 = sim_now_s();
  REQUIRE(eventually([&] { return sim_now_s() > t2 + 2.0; }, 10000ms));
  const auto [r_mid, p_mid] = counts();
  REQUIRE(eventually([&] { return counts().second >= p_mid + 3; }, 20000ms));
  {
    std::lock_guard lock(seen.m);
    const auto n = seen.published_ns.size();
    CHECK(static_cast<double>(seen.published_ns[n - 1] - seen.published_ns[n - 2]) * 1e-9 == Approx(0.5).margin(1e-6));
  }

  // Withdrawn (rate 0): the renders stop.
  ask("looker", 0.0f, 1000.0f);
  const double t3 = sim_now_s();
  REQUIRE(eventually([&] { return sim_now_s() > t3 + 0.5; }, 10000ms));
  const auto [r_after, p_after] = counts();
  const double t4 = sim_now_s();
  REQUIRE(eventually([&] { return sim_now_s() > t4 + 2.0; }, 10000ms));
  CHECK(counts().first == r_after);
  CHECK(counts().second == p_after);
  host.stop();
}
