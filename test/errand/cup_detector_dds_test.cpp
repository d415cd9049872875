// The cup_detector component in an in-process host: rendered cup-holder images on cup/image
// (the simulator's renderer, published from the test) become cup/state with every field
// filled; a requested reference restarts it; malformed images are dropped; without images the
// holder is reported not visible while the last answer is kept.
#include <catch2/catch.hpp>
#include <lineup/core/header.hpp>
#include <lineup/core/host.hpp>
#include <lineup/topics.hpp>

#include <chrono>
#include <memory>
#include <mutex>
#include <optional>

#include "lineup/sim/render/cup_holder.hpp"
#include "support/eventually.hpp"
#include "support/observer.hpp"

using lineup::test::eventually;
using namespace std::chrono_literals;
namespace msg = lineup::msg;

namespace {

constexpr int kDomain = 192;

lineup::HostConfig detector_host() {
  return lineup::parse_host_config(
      "host: {name: cup_detector_test, domain: " + std::to_string(kDomain) +
          "}\n"
          "components:\n"
          "  - {name: cup, library: cup_detector, parameters: {debounce_frames: 3, "
          "image_timeout_s: 0.5}}\n",
      "<test>");
}

struct Camera {
  lineup::Publisher<msg::MonoImage> pub;
  std::uint64_t seq = 0;
  std::unique_ptr<msg::MonoImage> m =
      std::make_unique<msg::MonoImage>();  // 300 kB: not on the stack

  void send(lineup::Context& ctx, bool cup, std::uint8_t encoding = msg::IMAGE_ENCODING_MONO8) {
    const auto img = lineup::sim::render::render_cup_holder(cup, seq);
    lineup::stamp(m->header(), ctx.now(), seq++, "cup_camera");
    m->width(static_cast<std::uint32_t>(img.width));
    m->height(static_cast<std::uint32_t>(img.height));
    m->step(static_cast<std::uint32_t>(img.width));
    m->data_size(static_cast<std::uint32_t>(img.data.size()));
    m->encoding(encoding);
    std::copy(img.data.begin(), img.data.end(), m->data().begin());
    pub.publish(*m);
  }
};

}  // namespace

TEST_CASE(
    "cup_detector over DDS: placed and removed on cup/state, reference on request, bad images "
    "dropped") {
  lineup::test::Observer obs(kDomain);
  std::mutex mu;
  std::optional<msg::CupState> last;
  std::uint64_t states = 0;
  auto sub = obs.context.subscribe(lineup::topics::kCupState, [&](const msg::CupState& s) {
    std::lock_guard<std::mutex> lock(mu);
    last = s;
    ++states;
  });
  auto latest = [&] {
    std::lock_guard<std::mutex> lock(mu);
    return last;
  };
  auto count = [&] {
    std::lock_guard<std::mutex> lock(mu);
    return states;
  };
  Camera cam{obs.context.publisher(lineup::topics::kCupImage)};
  auto cmd = obs.context.publisher(lineup::topics::kCupCommand);
  lineup::Host host(detector_host());
  host.start();
  REQUIRE(eventually([&] { return cam.pub.matched() > 0 && cmd.matched() > 0; }));

  // Frames one at a time, each answered, so that none is lost on the best-effort topic.
  auto frame = [&](bool cup, std::uint8_t enc = msg::IMAGE_ENCODING_MONO8) {
    const auto n = count();
    cam.send(obs.context, cup, enc);
    return eventually([&] { return count() > n && latest()->holder_visible() == 1; }, 2s);
  };
  auto frames = [&](bool cup, int n) {
    for (int i = 0; i < n; ++i) {
      if (!frame(cup)) return false;
    }
    return true;
  };
  REQUIRE(eventually([&] { return frame(false) && latest()->reference_valid() == 1; }, 10s));
  REQUIRE(frames(false, 3));
  CHECK(latest()->cup_present() == 0);
  CHECK(latest()->change_score() < 0.1f);
  CHECK(latest()->threshold() == Approx(0.5f));
  CHECK(latest()->frames_evaluated() >= 3);

  REQUIRE(frames(true, 3));
  {
    const auto s = *latest();
    CHECK(s.cup_present() == 1);
    CHECK(s.change_score() > 0.9f);
    CHECK(s.confidence() > 0.9f);
    CHECK(s.holder_visible() == 1);
    CHECK(s.reference_valid() == 1);
    CHECK(lineup::frame_id(s.header()) == "cup_holder");
  }

  // A frame in another encoding is dropped: it is not evaluated.
  const auto evaluated = latest()->frames_evaluated();
  cam.send(obs.context, false, 7);
  REQUIRE(frame(true));
  CHECK(latest()->frames_evaluated() == evaluated + 1);
  CHECK(latest()->cup_present() == 1);

  REQUIRE(frames(false, 3));
  CHECK(latest()->cup_present() == 0);

  // A requested reference: not valid until reference_frames (3) images came.
  msg::CupCommand c;
  c.action(msg::CUP_ACTION_TAKE_REFERENCE);
  cmd.publish(c);
  REQUIRE(eventually([&] { return frame(false) && latest()->reference_valid() == 0; }, 5s));
  REQUIRE(eventually([&] { return frame(false) && latest()->reference_valid() == 1; }, 5s));

  // No more images: holder_visible drops to 0, the last answer is kept.
  REQUIRE(frames(true, 3));
  REQUIRE(latest()->cup_present() == 1);
  REQUIRE(eventually([&] { return latest()->holder_visible() == 0; }, 5s));
  CHECK(latest()->cup_present() == 1);
  host.stop();
}
