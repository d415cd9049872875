// The stereo camera on demand (stereo_camera on_demand: true, docs/components/stereo_camera.md):
// the simulator renders nothing while nobody asks for pairs, renders and the driver publishes at
// the asked rate while a demand lives, and stops again when the demand is withdrawn or expires.
// A malformed demand is dropped. The cup-holder camera on demand (cup_camera on_demand: true) the
// same way. One in-process host: simulator (small images) and the driver; the test is the
// consumer, stamping its demands with the simulated clock it hears.
#include <catch2/catch.hpp>
#include <lineup/core/header.hpp>
#include <lineup/core/host.hpp>
#include <lineup/topics.hpp>

#include <algorithm>
#include <cmath>
#include <mutex>
#include <string>
#include <utility>
#include <vector>

#include "support/eventually.hpp"
#include "support/observer.hpp"

using lineup::test::eventually;
using namespace std::chrono_literals;
namespace msg = lineup::msg;
namespace topics = lineup::topics;

namespace {

constexpr int kDomain = 207;

// The test's side: the simulated clock it hears, the stamps of the images the simulator
// rendered (`rendered`) and the driver published (`published`), and demands it sends stamped with
// that clock.
class Rig {
 public:
  template <class Image>
  Rig(const lineup::Topic<Image>& rendered, const lineup::Topic<Image>& published,
      const lineup::Topic<msg::CameraDemand>& demand)
      : obs_(kDomain), demand_pub_(obs_.context.publisher(demand)) {
    subs_.push_back(obs_.context.subscribe(topics::kClock, [this](const msg::Clock& c) {
      std::lock_guard lock(m_);
      now_ns_ = c.now_ns();
    }));
    subs_.push_back(obs_.context.subscribe(rendered, [this](const Image& f) {
      std::lock_guard lock(m_);
      rendered_ns_.push_back(f.header().stamp_ns());
    }));
    subs_.push_back(obs_.context.subscribe(published, [this](const Image& f) {
      std::lock_guard lock(m_);
      published_ns_.push_back(f.header().stamp_ns());
    }));
  }
  void ask(const char* who, float rate_hz, float hold_s) {
    msg::CameraDemand d;
    const std::uint64_t now = now_ns();
    lineup::stamp(d.header(), lineup::Nanos(static_cast<std::int64_t>(now)), seq_++, "base");
    d.requester(who);
    d.rate_hz(rate_hz);
    d.hold_s(hold_s);
    REQUIRE(demand_pub_.publish(d));
  }
  bool heard() const { return demand_pub_.matched() > 0; }
  double sim_now_s() { return static_cast<double>(now_ns()) * 1e-9; }
  std::pair<std::size_t, std::size_t> counts() {
    std::lock_guard lock(m_);
    return {rendered_ns_.size(), published_ns_.size()};
  }
  // Waits (wall time bounded) until `s` more simulated seconds have passed.
  void wait_sim_s(double s) {
    const double t0 = sim_now_s();
    REQUIRE(eventually([&] { return sim_now_s() > t0 + s; }, 10000ms));
  }
  // Once the host runs: nobody asks, and for 2 simulated seconds nothing is rendered (5 Hz would
  // have given 10; the image of the first instant may be rendered before the driver's first
  // "none" arrives). The count rendered so far.
  std::size_t nothing_unasked() {
    REQUIRE(eventually([&] { return heard() && sim_now_s() > 0.5; }, 10000ms));
    const auto [r0, p0] = counts();
    CHECK(r0 <= 1);
    CHECK(p0 == 0);
    wait_sim_s(2.0);
    CHECK(counts().first == r0);
    CHECK(counts().second == 0);
    return r0;
  }
  // After the demand is withdrawn: once the last image in flight is in, nothing more.
  void nothing_after_withdrawal() {
    wait_sim_s(0.5);
    const auto after = counts();
    wait_sim_s(2.0);
    CHECK(counts() == after);
  }
  std::vector<std::uint64_t> rendered_ns() {
    std::lock_guard lock(m_);
    return rendered_ns_;
  }
  std::vector<std::uint64_t> published_ns() {
    std::lock_guard lock(m_);
    return published_ns_;
  }

 private:
  std::uint64_t now_ns() {
    std::lock_guard lock(m_);
    return now_ns_;
  }
  lineup::test::Observer obs_;
  lineup::Publisher<msg::CameraDemand> demand_pub_;
  std::vector<lineup::Subscription> subs_;
  std::mutex m_;
  std::uint64_t now_ns_ = 0;
  std::vector<std::uint64_t> rendered_ns_, published_ns_;
  std::uint64_t seq_ = 0;
};

// Every gap between successive stamps from index `from` on, in seconds, is `period_s`.
void check_period(const std::vector<std::uint64_t>& stamps_ns, std::size_t from, double period_s) {
  for (std::size_t i = std::max<std::size_t>(from, 1); i < stamps_ns.size(); ++i) {
    CHECK(static_cast<double>(stamps_ns[i] - stamps_ns[i - 1]) * 1e-9 == Approx(period_s).margin(1e-6));
  }
}

// The host's config: the simulator at real time x4 (so that the test's demands land at known
// simulated times) and the driver.
std::string host_config(const std::string& name, const std::string& sim_params, const std::string& driver) {
  return "host: {name: " + name + ", domain: " + std::to_string(kDomain) +
         ", clock: sim}\n"
         "components:\n"
         "  - name: simulator\n"
         "    library: simulator\n"
         "    parameters: {scenario: scenarios/line_of_3.yaml, real_time_factor: 4.0, " +
         sim_params + "}\n  - " + driver + "\n";
}

void start(lineup::Host& host) {
  host.start();
  for (const auto& s : host.status()) REQUIRE(s.state == lineup::ComponentState::kActive);
}

}  // namespace

TEST_CASE("stereo camera on demand: nothing rendered unless asked, the asked rate, then nothing") {
  Rig rig(topics::kSimCameraStereo, topics::kCameraStereo, topics::kCameraStereoDemand);
  lineup::Host host(lineup::parse_host_config(
      host_config("camera_demand",
                  "camera_rate_hz: 5.0, camera_width_px: 64, camera_height_px: 48, camera_focal_px: 50.0",
                  "{name: stereo, library: stereo_camera, parameters: {backend: sim, on_demand: true}}"),
      "<test>"));
  start(host);
  const std::size_t r0 = rig.nothing_unasked();

  // A malformed demand is dropped: still nothing.
  rig.ask("bad", std::nanf(""), 10.0f);
  rig.wait_sim_s(1.0);
  CHECK(rig.counts().first == r0);

  // 2 Hz asked of a 5 Hz camera (not a divisor of it): a pair 0.5 s apart in simulated time, and
  // every pair rendered is published (none rendered for the driver to drop).
  rig.ask("looker", 2.0f, 1000.0f);
  REQUIRE(eventually([&] { return rig.counts().second >= 6; }, 20000ms));
  check_period(rig.rendered_ns(), r0 + 1, 0.5);
  check_period(rig.published_ns(), 1, 0.5);
  // Each render of the demand's time was published (the last may still be on its way).
  CHECK(rig.counts().first - r0 <= rig.counts().second + 1);

  // A second requester wants more: the highest live demand counts (5 Hz, 0.2 s apart).
  rig.ask("driver", 5.0f, 1.0f);  // holds 1 simulated second only
  const auto p_before = rig.counts().second;
  REQUIRE(eventually([&] { return rig.counts().second >= p_before + 4; }, 20000ms));
  {
    const auto p = rig.published_ns();
    CHECK(static_cast<double>(p[p.size() - 1] - p[p.size() - 2]) * 1e-9 == Approx(0.2).margin(1e-6));
  }
  // ... and when it expires (not refreshed), back to 2 Hz.
  rig.wait_sim_s(2.0);
  const auto p_mid = rig.counts().second;
  REQUIRE(eventually([&] { return rig.counts().second >= p_mid + 3; }, 20000ms));
  {
    const auto p = rig.published_ns();
    CHECK(static_cast<double>(p[p.size() - 1] - p[p.size() - 2]) * 1e-9 == Approx(0.5).margin(1e-6));
  }

  // Withdrawn (rate 0): the renders stop.
  rig.ask("looker", 0.0f, 1000.0f);
  rig.nothing_after_withdrawal();
  host.stop();
}

// The cup-holder camera on demand (cup_camera on_demand: true): the same demands, on
// camera/cup/demand; the simulator renders only the images asked for.
TEST_CASE("cup camera on demand: nothing rendered unless asked, the asked rate, then nothing") {
  Rig rig(topics::kSimCupImage, topics::kCupImage, topics::kCameraCupDemand);
  lineup::Host host(lineup::parse_host_config(
      host_config("cup_demand", "camera_rate_hz: 0.0, cup_camera_rate_hz: 5.0",
                  "{name: cup, library: cup_camera, parameters: {backend: sim, on_demand: true}}"),
      "<test>"));
  start(host);
  const std::size_t r0 = rig.nothing_unasked();

  // 2.5 Hz asked: images 0.4 s apart, every one rendered published.
  rig.ask("errand", 2.5f, 1000.0f);
  REQUIRE(eventually([&] { return rig.counts().second >= 6; }, 20000ms));
  check_period(rig.rendered_ns(), r0 + 1, 0.4);
  check_period(rig.published_ns(), 1, 0.4);

  // Withdrawn (rate 0): the images stop.
  rig.ask("errand", 0.0f, 0.0f);
  rig.nothing_after_withdrawal();
  host.stop();
}
