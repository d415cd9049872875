// In-process host on the simulated clock with the simulator, the speech driver and the
// cup_camera driver (backends: sim): cup/image carries the rendered holder at the simulated
// camera rate; it is dark (an empty hole) until the attendant has heard the order through the
// simulated speech device and put a cup in, then the lid is bright. The lighting flickers from
// frame to frame. cup_camera does not publish cup/state (cup_detector does).
#include <catch2/catch.hpp>
#include <lineup/core/context.hpp>
#include <lineup/core/host.hpp>
#include <lineup/topics.hpp>

#include <chrono>
#include <cmath>
#include <mutex>
#include <vector>

#include "support/eventually.hpp"
#include "support/observer.hpp"

using lineup::test::eventually;
using namespace std::chrono_literals;

namespace {

constexpr int kDomain = 200;

struct Image {
  std::uint64_t stamp_ns = 0;
  std::uint32_t width = 0, height = 0, step = 0, size = 0;
  std::uint8_t encoding = 0;
  double centre_mean = 0;  // 20 x 20 px around the centre: the hole, or the cup's lid
  double mean = 0;
};

lineup::HostConfig cup_host() {
  return lineup::parse_host_config(
      "host: {name: cup_camera_sim_test, domain: " + std::to_string(kDomain) +
          ", clock: sim}\n"
          "components:\n"
          "  - {name: simulator, library: simulator,\n"
          "     parameters: {scenario: '" LINEUP_TEST_SCENARIO_DIR "/at_counter.yaml',\n"
          "                  real_time_factor: 4.0, camera_rate_hz: 0, cup_camera_rate_hz: 5}}\n"
          "  - {name: speech, library: speech, parameters: {backend: sim}}\n"
          "  - {name: cup, library: cup_camera, parameters: {backend: sim}}\n",
      "<test>");
}

}  // namespace

TEST_CASE("cup/image shows the holder empty, then the cup the attendant puts in after the order") {
  lineup::test::Observer obs(kDomain);
  std::mutex m;
  std::vector<Image> images;
  auto image_sub = obs.context.subscribe(lineup::topics::kCupImage, [&](const lineup::msg::MonoImage& im) {
    Image r;
    r.stamp_ns = im.header().stamp_ns();
    r.width = im.width();
    r.height = im.height();
    r.step = im.step();
    r.size = im.data_size();
    r.encoding = im.encoding();
    double c = 0, all = 0;
    for (std::uint32_t v = 0; v < r.height; ++v) {
      for (std::uint32_t u = 0; u < r.width; ++u) {
        const double g = im.data()[v * r.step + u];
        all += g;
        if (std::abs(static_cast<int>(u) - static_cast<int>(r.width / 2)) < 10 &&
            std::abs(static_cast<int>(v) - static_cast<int>(r.height / 2)) < 10)
          c += g;
      }
    }
    r.centre_mean = c / 400.0;
    r.mean = all / (r.width * r.height);
    std::lock_guard<std::mutex> lock(m);
    images.push_back(r);
  });
  auto cup_state_sub = obs.context.subscribe(lineup::topics::kCupState, [](const lineup::msg::CupState&) {});
  auto say = obs.context.publisher(lineup::topics::kSpeechRequest);

  lineup::Host host(cup_host());
  host.start();
  for (const auto& s : host.status()) REQUIRE(s.state == lineup::ComponentState::kActive);
  auto count = [&] {
    std::lock_guard<std::mutex> lock(m);
    return images.size();
  };
  REQUIRE(eventually([&] { return count() >= 12; }, 10s));
  std::vector<Image> before;
  {
    std::lock_guard<std::mutex> lock(m);
    before = images;
  }
  double sum = 0, sum2 = 0;
  for (std::size_t i = 1; i < before.size(); ++i) {
    const auto& im = before[i];
    CHECK(im.width == 160);
    CHECK(im.height == 120);
    CHECK(im.step == 160);
    CHECK(im.size == 160 * 120);
    CHECK(im.encoding == lineup::msg::IMAGE_ENCODING_MONO8);
    CHECK(im.stamp_ns % 200'000'000 == 0);  // 5 Hz in simulated time
    CHECK(im.stamp_ns > before[i - 1].stamp_ns);
    CHECK(im.centre_mean < 60.0);  // the empty hole
    sum += im.mean;
    sum2 += im.mean * im.mean;
  }
  const double n = static_cast<double>(before.size() - 1);
  const double sd = std::sqrt(std::max(0.0, sum2 / n - (sum / n) * (sum / n)));
  CHECK(sd > 1.0);  // the lighting flickers: whole-image means vary by more than the noise allows

  // The order, through speech: the sim speech device lets the attendant hear it; 1 s later
  // (at_counter.yaml) the cup is in the holder.
  lineup::msg::SpeechRequest req;
  req.request_id(1);
  req.action(lineup::msg::SPEECH_ACTION_SAY);
  req.text("one coffee please");
  say.publish(req);
  REQUIRE(eventually([&] {
    std::lock_guard<std::mutex> lock(m);
    return images.back().centre_mean > 150.0;
  }, 20s));
  {
    std::lock_guard<std::mutex> lock(m);
    CHECK(images.back().stamp_ns > before.back().stamp_ns + 1'000'000'000);  // heard, then 1 s
  }
  CHECK(cup_state_sub.matched() == 0);  // nobody in this host publishes cup/state
  host.stop();
}
