// Stereo pairing by time stamp: match_pairs and the StereoAssembler.
#include <catch2/catch.hpp>

#include "lineup/hal/camera/pairing.hpp"

using lineup::Nanos;
using namespace lineup::hal::camera;
using namespace std::chrono_literals;

namespace {
std::vector<Nanos> ms(std::initializer_list<int> v) {
  std::vector<Nanos> out;
  for (int x : v) out.push_back(std::chrono::milliseconds(x));
  return out;
}
using Pairs = std::vector<std::pair<std::size_t, std::size_t>>;
}  // namespace

TEST_CASE("match_pairs pairs frames within the skew and keeps the unmatched tail waiting") {
  const auto m = match_pairs(ms({0, 33, 66, 100}), ms({5, 38, 70}), 10ms);
  CHECK(m.pairs == Pairs{{0, 0}, {1, 1}, {2, 2}});
  CHECK(m.consumed_left == 3);  // left 100 waits for a right frame
  CHECK(m.consumed_right == 3);
}

TEST_CASE("match_pairs drops frames that can never pair and frames beyond the skew") {
  // Right camera lost frame 33: left 33 is older than right 70 by more than the skew -> dropped.
  const auto m = match_pairs(ms({0, 33, 66}), ms({2, 70}), 10ms);
  CHECK(m.pairs == Pairs{{0, 0}, {2, 1}});
  CHECK(m.consumed_left == 3);
  CHECK(m.consumed_right == 2);
  // Skew of 20 ms with a 10 ms limit: nothing pairs, the older frame is dropped each time.
  const auto n = match_pairs(ms({0, 40}), ms({20, 60}), 10ms);
  CHECK(n.pairs.empty());
  CHECK(n.consumed_left == 2);
  CHECK(n.consumed_right == 1);  // right 60 may still meet a later left frame
}

TEST_CASE("match_pairs prefers the closer of two candidates") {
  // Left 10 is within 10 ms of right 2 and right 11: it takes 11, and right 2 is dropped.
  const auto m = match_pairs(ms({10}), ms({2, 11}), 10ms);
  CHECK(m.pairs == Pairs{{0, 1}});
  CHECK(m.consumed_right == 2);
  // Symmetric on the left.
  const auto n = match_pairs(ms({2, 11}), ms({10}), 10ms);
  CHECK(n.pairs == Pairs{{1, 0}});
  CHECK(n.consumed_left == 2);
  // Nothing waiting on one side: nothing decided.
  const auto e = match_pairs(ms({1, 2, 3}), {}, 10ms);
  CHECK(e.pairs.empty());
  CHECK(e.consumed_left == 0);
}

TEST_CASE("StereoAssembler pairs frames from two sides and drops the oldest when one side stalls") {
  StereoAssembler a(5ms, 4);
  auto frame = [](int t_ms, std::uint8_t v) {
    lineup::hal::MonoFrame f;
    f.capture_stamp = std::chrono::milliseconds(t_ms);
    f.data = {v};
    return f;
  };
  CHECK(a.push(true, frame(0, 1)).empty());
  auto p = a.push(false, frame(2, 2));
  REQUIRE(p.size() == 1);
  CHECK(p[0].left.data[0] == 1);
  CHECK(p[0].right.data[0] == 2);
  CHECK(p[0].skew == 2ms);
  // The right camera stalls: left frames wait, at most 4, the oldest dropped.
  for (int i = 1; i <= 6; ++i) CHECK(a.push(true, frame(33 * i, 10)).empty());
  CHECK(a.stats().dropped_left == 2);
  // It comes back at 200 ms: the waiting left frame of 198 ms pairs, older ones are dropped.
  p = a.push(false, frame(200, 3));
  REQUIRE(p.size() == 1);
  CHECK(p[0].left.capture_stamp == 198ms);
  CHECK(a.stats().pairs == 2);
  CHECK(a.stats().dropped_left == 5);
}
