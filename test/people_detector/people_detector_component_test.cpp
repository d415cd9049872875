// The people_detector component alone in an in-process host, fed by this test: good rendered
// frames give detections in the robot frame (turned by the head state), malformed frames and
// head states are dropped without output and without stopping the component, and frames sent
// faster than the detector works are replaced by the newest (never queued).
#include <catch2/catch.hpp>
#include <lineup/core/header.hpp>
#include <lineup/core/host.hpp>
#include <lineup/topics.hpp>

#include <cmath>
#include <cstring>
#include <functional>
#include <limits>
#include <mutex>
#include <set>
#include <vector>

#include "lineup/sim/render/stereo_renderer.hpp"
#include "scenes.hpp"
#include "stereo_calibration.hpp"
#include "support/eventually.hpp"
#include "support/observer.hpp"

using namespace std::chrono_literals;
using lineup::test::eventually;
namespace msg = lineup::msg;
namespace lr = lineup::sim::render;

namespace {

constexpr int kDomain = 143;
constexpr double kPi = 3.14159265358979323846;

void calibrate(msg::CameraCalibration& c, const lr::StereoFrame& f, bool right) {
  const auto& k = f.intrinsics;
  lineup::test::rectified_calibration(c, k.fx_px, k.cx_px, k.cy_px, f.baseline_m,
                                      static_cast<std::uint32_t>(k.width_px),
                                      static_cast<std::uint32_t>(k.height_px), right);
}

struct Output {
  std::uint64_t source_seq;
  std::vector<std::array<double, 2>> xy;
  std::vector<std::uint32_t> ids;
};

struct Fixture {
  lineup::test::Observer obs{kDomain};
  lr::StereoFrame rendered;
  std::mutex m;
  std::vector<Output> outputs;
  lineup::Publisher<msg::StereoFrame> frames = obs.context.publisher(lineup::topics::kCameraStereo);
  lineup::Publisher<msg::PanTiltState> heads = obs.context.publisher(lineup::topics::kHeadState);
  lineup::Subscription sub;
  std::uint64_t seq = 0;

  Fixture() {
    lr::StereoRenderer renderer{lr::StereoCameraConfig{}};
    const lr::StaticScene room{lr::test::room_map(10.0, 8.0, -2.0, -4.0)};
    const std::vector<lineup::sim::Person> people{lr::test::person(1, 2.5, 0.3, kPi, 71)};
    rendered = renderer.render(room, people, {0.0, 0.0, 0.0}, lr::HeadState{0.0, 0.0}, 5);
    sub = obs.context.subscribe(lineup::topics::kPeople, [this](const msg::People& p) {
      Output o{p.source_seq(), {}, {}};
      for (const auto& d : p.people()) {
        o.xy.push_back({d.position().x_m(), d.position().y_m()});
        o.ids.push_back(d.id());
      }
      std::lock_guard<std::mutex> lock(m);
      outputs.push_back(std::move(o));
    });
  }

  // Publishes the rendered pair with seq and stamp = seq, after `spoil` had its way.
  template <class Spoil>
  void send(Spoil spoil) {
    lineup::Loan<msg::StereoFrame> loan;
    REQUIRE(eventually([&] { return static_cast<bool>(loan = frames.loan()); }, 5s));
    msg::StereoFrame& f = *loan;
    lineup::stamp(f.header(), lineup::Nanos(1'000'000'000 + seq * 200'000'000), seq, "stereo_left");
    ++seq;
    calibrate(f.left_calibration(), rendered, false);
    calibrate(f.right_calibration(), rendered, true);
    const auto w = static_cast<std::uint32_t>(rendered.left.width);
    const auto h = static_cast<std::uint32_t>(rendered.left.height);
    f.left_width(w);
    f.left_height(h);
    f.left_step(w);
    f.right_width(w);
    f.right_height(h);
    f.right_step(w);
    std::memcpy(f.left().data(), rendered.left.data.data(), static_cast<std::size_t>(w) * h);
    std::memcpy(f.right().data(), rendered.right.data.data(), static_cast<std::size_t>(w) * h);
    spoil(f);
    REQUIRE(loan.publish());
  }
  void send() {
    send([](msg::StereoFrame&) {});
  }

  void head(double pan, double tilt, std::uint64_t stamp_ns) {
    msg::PanTiltState s;
    lineup::stamp(s.header(), lineup::Nanos(static_cast<std::int64_t>(stamp_ns)), 0, "base");
    s.pan_rad(static_cast<float>(pan));
    s.tilt_rad(static_cast<float>(tilt));
    heads.publish(s);
  }

  bool output_for(std::uint64_t source_seq, std::chrono::milliseconds timeout = 15s) {
    return eventually(
        [&] {
          std::lock_guard<std::mutex> lock(m);
          for (const auto& o : outputs) {
            if (o.source_seq == source_seq) return true;
          }
          return false;
        },
        timeout);
  }
  // Sends good frames until one is answered (best effort: the first samples after discovery
  // may be lost); returns its seq.
  std::uint64_t answered_frame() {
    for (int attempt = 0; attempt < 10; ++attempt) {
      const std::uint64_t s = seq;
      send();
      if (output_for(s, 6s)) return s;
    }
    FAIL("no frame answered in 10 attempts");
    return 0;
  }
  Output output(std::uint64_t source_seq) {
    std::lock_guard<std::mutex> lock(m);
    for (const auto& o : outputs) {
      if (o.source_seq == source_seq) return o;
    }
    return {};
  }
};

}  // namespace

TEST_CASE("people_detector: good frames detected, malformed ones dropped, newest frame kept") {
  Fixture fx;
  lineup::Host host(lineup::parse_host_config(
      "host: {name: pd_component_test, domain: " + std::to_string(kDomain) +
          "}\ncomponents:\n  - {name: detector, library: people_detector,\n"
          "     parameters: {track_gate_m: 0.4, log_every_s: 0.5}}\n",
      "<test>"));
  host.start();
  REQUIRE(eventually([&] { return fx.frames.matched() > 0 && fx.heads.matched() > 0; }, 10s));

  // A good frame, no head state yet: pan 0 assumed. The person at (2.5, 0.3) in the robot frame.
  Output o = fx.output(fx.answered_frame());
  REQUIRE(o.xy.size() == 1);
  CHECK(std::hypot(o.xy[0][0] - 2.5, o.xy[0][1] - 0.3) <= 0.12);
  const std::uint32_t id = o.ids[0];
  CHECK(id >= 1);

  // Malformed frames, each followed by a good one: no output for the bad ones, and the good one
  // after each is still processed (the component keeps running).
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const std::vector<std::pair<const char*, std::function<void(msg::StereoFrame&)>>> spoils{
      {"mismatched sizes", [](msg::StereoFrame& f) { f.right_width(320); }},
      {"step < width", [](msg::StereoFrame& f) { f.left_step(100); }},
      {"zero size", [](msg::StereoFrame& f) { f.left_width(0); f.right_width(0); }},
      {"too large", [](msg::StereoFrame& f) { f.left_height(4000); f.right_height(4000); }},
      {"calibration not valid", [](msg::StereoFrame& f) { f.left_calibration().valid(0); }},
      {"NaN focal length", [nan](msg::StereoFrame& f) { f.right_calibration().K()[0] = nan; }},
      {"NaN baseline", [nan](msg::StereoFrame& f) { f.left_calibration().baseline_m(nan); }},
      {"distorted", [](msg::StereoFrame& f) { f.left_calibration().D()[1] = 0.2; }},
  };
  std::set<std::uint64_t> bad;
  for (const auto& [what, spoil] : spoils) {
    INFO(what);
    bad.insert(fx.seq);
    fx.send(spoil);
    const Output g = fx.output(fx.answered_frame());
    REQUIRE(g.xy.size() == 1);
    CHECK(g.ids[0] == id);  // the same person, the same track
  }

  // A turned head turns the detections. The frame still shows the head straight ahead, so a
  // pan of 0.3 rad claimed for it must rotate the person's position by 0.3 rad about the pan
  // axis (here the base centre). Head states and frames travel on different topics (and
  // head/state keeps only its last sample): resend until the state came first.
  auto rotated = [&](const Output& t) {
    if (t.xy.size() != 1) return false;
    const double a = std::atan2(t.xy[0][1], t.xy[0][0]) - std::atan2(o.xy[0][1], o.xy[0][0]);
    return std::abs(a - 0.3) < 0.02 &&
           std::abs(std::hypot(t.xy[0][0], t.xy[0][1]) - std::hypot(o.xy[0][0], o.xy[0][1])) < 0.05;
  };
  bool turned = false;
  for (int attempt = 0; attempt < 8 && !turned; ++attempt) {
    fx.head(0.3, 0.0, 1'000'000'000 + fx.seq * 200'000'000);
    turned = rotated(fx.output(fx.answered_frame()));
  }
  CHECK(turned);
  // Non-finite head states at the frames' stamps are dropped: the 0.3 rad state stays in use
  // (were a NaN kept, the detection would be dropped as non-finite).
  for (int i = 0; i < 3; ++i) {
    fx.head(nan, nan, 1'000'000'000 + fx.seq * 200'000'000);
    CHECK(rotated(fx.output(fx.answered_frame())));
  }

  // A burst faster than the detector: the component keeps the newest and drops the rest, so
  // the last frame of the burst is answered and the number of outputs stays below the burst.
  // camera/stereo is best effort: under load the transport itself may lose a sample of a burst
  // (the component counts it as "lost in transport"), the last one included. So a burst whose
  // last frame goes unanswered is tried again, up to three bursts; every burst must answer
  // fewer frames than it sent, and one of them its last frame.
  bool newest_answered = false;
  for (int burst = 0; burst < 3 && !newest_answered; ++burst) {
    std::size_t before = 0;
    {
      std::lock_guard<std::mutex> lock(fx.m);
      before = fx.outputs.size();
    }
    const std::uint64_t first = fx.seq;
    for (int i = 0; i < 12; ++i) fx.send();
    const std::uint64_t last = fx.seq - 1;
    newest_answered = fx.output_for(last, 20s);
    std::size_t answered = 0;
    {
      std::lock_guard<std::mutex> lock(fx.m);
      answered = fx.outputs.size() - before;
    }
    INFO("burst " << burst << " of " << last - first + 1 << " frames, " << answered
                  << " answered, last " << (newest_answered ? "answered" : "not answered"));
    CHECK(answered < last - first + 1);
    if (!newest_answered) WARN("last frame of burst " << burst << " not answered (lost?)");
  }
  CHECK(newest_answered);
  {
    std::lock_guard<std::mutex> lock(fx.m);
    for (const auto& out : fx.outputs) CHECK(bad.count(out.source_seq) == 0);
  }

  for (const auto& s : host.status()) CHECK(s.state == lineup::ComponentState::kActive);
  host.stop();
}
