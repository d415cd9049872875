// Golden images: fixed renders (golden_renders.hpp) hashed and compared with the hashes recorded
// from the renderer as it was before its speed-ups, so any change of a grey level, a depth bit or
// a label fails here. The renderer's arithmetic is deterministic (no fast-math, no FMA in the
// x86-64 baseline build); a compiler or platform that rounds differently would need the hashes
// recorded again: the failure message prints the new ones.
#include <catch2/catch.hpp>

#include <cstdio>
#include <set>

#include "golden_renders.hpp"

namespace lr = lineup::sim::render;

namespace {

struct Expected {
  const char* name;
  std::uint64_t left, right, geometry;
};

// Recorded with the renderer of commit 01924c5 (before any speed-up).
constexpr Expected kExpected[] = {
    {"room_empty_level", 0xc953fd779603d55cull, 0x06c58b601a7ba9f8ull, 0x1d2bc06f8fe1d2ebull},
    {"room_six_tilt_down", 0x03aa09484609bbc3ull, 0xae6c4ad45e7c7575ull, 0x111c6b9e765d3e6aull},
    {"room_three_tilt_up", 0x9cad798cc6f7bedfull, 0xabf871b7e30b5c22ull, 0x7d30e638c112fbc0ull},
    {"room_six_panned", 0x6cf32e9b44da2ad1ull, 0x53e67aa5173f7db0ull, 0x7f638b22cdd97d71ull},
    {"room_near_steep", 0xbd3e1237cf545e30ull, 0x385a1576a4907435ull, 0xec95596b22ab403dull},
    {"room_back_opening", 0x585c2d019605c525ull, 0x383bd4fb24a6c2daull, 0x1e88552b2a1c2e10ull},
    {"open_six", 0x74e87bdbf5b1c9c4ull, 0x3e2d43a5928056b0ull, 0xb1934a45bbd97032ull},
    {"open_outside", 0x799e28b1a6fa1ec3ull, 0xc57cd36e4d292667ull, 0xcace91af5db4e084ull},
    {"no_map", 0x68d1e2d409ceaaecull, 0x8b7ddb20d3459f5bull, 0x828367b0256cb11eull},
    {"room_six_ss2_half", 0x070f73f04802f4c9ull, 0x78534cc376a872f3ull, 0xc69d81ed032d1595ull},
};

const Expected* expected(const std::string& name) {
  for (const Expected& e : kExpected) {
    if (name == e.name) return &e;
  }
  return nullptr;
}

}  // namespace

TEST_CASE("golden renders are unchanged, bit for bit, for one and two threads", "[renderer][golden]") {
  const std::vector<lr::StaticScene> scenes = lr::test::golden_scenes();
  std::set<lr::SurfaceKind> kinds;
  std::set<lr::BodyPart> parts;
  for (const lr::test::GoldenCase& c : lr::test::golden_cases()) {
    lr::StereoRenderer one(c.config);
    const lr::StereoFrame f = one.render(scenes[static_cast<std::size_t>(c.scene)], c.people,
                                         c.robot, c.head, c.seed);
    const lr::test::FrameHashes h = lr::test::hash_frame(f);
    char line[160];
    std::snprintf(line, sizeof line, "{\"%s\", 0x%016llxull, 0x%016llxull, 0x%016llxull},",
                  c.name.c_str(), static_cast<unsigned long long>(h.left),
                  static_cast<unsigned long long>(h.right),
                  static_cast<unsigned long long>(h.geometry));
    INFO("case " << c.name << ", now " << line);
    const Expected* e = expected(c.name);
    REQUIRE(e != nullptr);
    CHECK(h.left == e->left);
    CHECK(h.right == e->right);
    CHECK(h.geometry == e->geometry);
    lr::StereoCameraConfig two_cfg = c.config;
    two_cfg.threads = 2;
    lr::StereoRenderer two(two_cfg);
    const lr::StereoFrame g = two.render(scenes[static_cast<std::size_t>(c.scene)], c.people,
                                         c.robot, c.head, c.seed);
    const lr::test::FrameHashes h2 = lr::test::hash_frame(g);
    CHECK(h2.left == h.left);
    CHECK(h2.right == h.right);
    CHECK(h2.geometry == h.geometry);
    for (lr::Label l : f.labels.data) {
      kinds.insert(lr::label_kind(l));
      if (lr::label_kind(l) == lr::SurfaceKind::kPerson) parts.insert(lr::label_part(l));
    }
    if (c.name == "room_empty_level") {
      // One grey level more in one pixel is another hash.
      lr::StereoFrame changed = f;
      changed.left.data[12345] ^= 1;
      CHECK(lr::test::hash_frame(changed).left != h.left);
    }
  }
  // The cases see every kind of surface and every body part.
  CHECK(kinds.size() == 6);
  CHECK(parts.size() == 6);
}
