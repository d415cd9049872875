// Occupancy-grid maps (YAML + PGM), places, ray casts, and the generated floor plan.
#include <catch2/catch.hpp>

#include <fstream>

#include "lineup/sim/body.hpp"
#include "lineup/sim/map.hpp"
#include "lineup/sim/map_generator.hpp"
#include "sim_test_support.hpp"

using namespace lineup::sim;
using lineup::sim::test::TempDir;
using lineup::sim::test::write_file;

namespace {

std::string load_error(const std::filesystem::path& p) {
  try {
    (void)load_map(p);
  } catch (const std::runtime_error& e) {
    return e.what();
  }
  return "(no error)";
}

const char* kGoodYaml =
    "image: m.pgm\nresolution: 0.1\norigin: [1.0, 2.0, 0.0]\nnegate: 0\noccupied_thresh: 0.65\nfree_thresh: 0.196\n";

}  // namespace

TEST_CASE("a map survives a save and load unchanged", "[map]") {
  TempDir dir;
  OccupancyMap m = lineup::sim::test::box_map(1.0, 0.5, 0.1);
  m.origin = {-2.0, 3.5, 0.0};
  m.occupancy[13] = kUnknown;
  save_map(m, dir / "room.yaml");
  const OccupancyMap back = load_map(dir / "room.yaml");
  CHECK(back.name == "room");
  CHECK(back.width == m.width);
  CHECK(back.height == m.height);
  CHECK(back.resolution_m == Approx(0.1));
  CHECK(back.origin.x_m == -2.0);
  CHECK(back.origin.y_m == 3.5);
  CHECK(back.occupancy == m.occupancy);
}

TEST_CASE("the PGM's first row is the top of the map; negate flips the meaning", "[map]") {
  TempDir dir;
  // 2 x 2: top row black (occupied) and white; bottom row white and mid-grey (unknown).
  const std::string pgm = std::string("P5\n# test\n2 2\n255\n") + std::string("\x00\xff\xff\x80", 4);
  write_file(dir / "m.pgm", pgm);
  write_file(dir / "m.yaml", kGoodYaml);
  OccupancyMap m = load_map(dir / "m.yaml");
  CHECK(m.at(0, 1) == kOccupied);
  CHECK(m.at(1, 1) == kFree);
  CHECK(m.at(0, 0) == kFree);
  CHECK(m.at(1, 0) == kUnknown);
  CHECK(blocked_at(m, {1.05, 2.05}) == false);
  CHECK(blocked_at(m, {1.05, 2.15}) == true);
  CHECK(blocked_at(m, {0.9, 2.1}) == true);  // outside
  std::string neg = kGoodYaml;
  neg.replace(neg.find("negate: 0"), 9, "negate: 1");
  write_file(dir / "n.yaml", neg);
  m = load_map(dir / "n.yaml");
  CHECK(m.at(0, 1) == kFree);
  CHECK(m.at(1, 1) == kOccupied);
}

TEST_CASE("bad map files are refused with the file and the key", "[map][errors]") {
  TempDir dir;
  write_file(dir / "m.pgm", std::string("P5\n2 2\n255\n") + std::string(4, '\xff'));
  struct Case {
    const char* name;
    std::string from;
    std::string to;
    const char* expect;
  };
  const Case cases[] = {
      {"unknown_key", "resolution: 0.1", "resoltion: 0.1", "resoltion: unknown key"},
      {"missing_key", "free_thresh: 0.196\n", "", "free_thresh: missing"},
      {"bad_number", "resolution: 0.1", "resolution: fine", "resolution: must be a number (got 'fine')"},
      {"negative", "resolution: 0.1", "resolution: -0.1", "resolution: must be in"},
      {"negate", "negate: 0", "negate: 2", "negate: must be in [0, 1]"},
      {"origin", "origin: [1.0, 2.0, 0.0]", "origin: [1.0, 2.0]", "origin: must be a list"},
      {"yaw", "origin: [1.0, 2.0, 0.0]", "origin: [1.0, 2.0, 0.5]", "origin[2]: only a yaw of 0"},
      {"thresholds", "free_thresh: 0.196", "free_thresh: 0.9", "free_thresh: must not be above occupied_thresh"},
      {"no_image", "image: m.pgm", "image: nothing.pgm", "image: file"},
      {"mode", "negate: 0", "negate: 0\nmode: scale", "mode: only 'trinary'"},
  };
  for (const Case& c : cases) {
    std::string text = kGoodYaml;
    text.replace(text.find(c.from), c.from.size(), c.to);
    const auto file = dir / (std::string(c.name) + ".yaml");
    write_file(file, text);
    const std::string msg = load_error(file);
    INFO(c.name << ": " << msg);
    CHECK(msg.find(file.string() + ": ") == 0);
    CHECK(msg.find(c.expect) != std::string::npos);
  }
  write_file(dir / "p2.pgm", "P2\n2 2\n255\n0 0 0 0\n");
  write_file(dir / "short.pgm", std::string("P5\n2 2\n255\n") + std::string(3, '\xff'));
  std::string t = kGoodYaml;
  t.replace(t.find("m.pgm"), 5, "p2.pgm");
  write_file(dir / "p2.yaml", t);
  CHECK(load_error(dir / "p2.yaml").find("not a binary PGM (P5)") != std::string::npos);
  t = kGoodYaml;
  t.replace(t.find("m.pgm"), 5, "short.pgm");
  write_file(dir / "short.yaml", t);
  CHECK(load_error(dir / "short.yaml").find("PGM data has 3 bytes, expected 4") != std::string::npos);
  CHECK(load_error(dir / "absent.yaml").find("absent.yaml: cannot open file") != std::string::npos);
  write_file(dir / "broken.yaml", "image: [m.pgm\n");
  CHECK(load_error(dir / "broken.yaml").find("broken.yaml: malformed YAML at line") != std::string::npos);
}

TEST_CASE("ray casts through the grid are exact at cell faces", "[map]") {
  const OccupancyMap m = lineup::sim::test::box_map(4.0, 3.0);
  auto hit = cast_ray(m, {1.0, 1.0}, 0.0, 10.0);
  REQUIRE(hit);
  CHECK(hit->range_m == Approx(3.0).margin(1e-12));
  CHECK(hit->normal.x_m == -1.0);
  hit = cast_ray(m, {1.0, 1.0}, 0.5 * std::numbers::pi, 10.0);
  REQUIRE(hit);
  CHECK(hit->range_m == Approx(2.0).margin(1e-12));
  // Diagonal to the corner region: the east wall at 45 degrees from (3, 1) is 1 / cos 45 away.
  hit = cast_ray(m, {3.0, 1.0}, 0.25 * std::numbers::pi, 10.0);
  REQUIRE(hit);
  CHECK(hit->range_m == Approx(std::sqrt(2.0)).margin(1e-9));
  CHECK_FALSE(cast_ray(m, {1.0, 1.0}, 0.0, 2.5));  // beyond max range
  std::vector<Vec2> contacts;
  CHECK(circle_hits_map(m, {{3.8, 1.5}, 0.31}, &contacts));
  CHECK_FALSE(circle_hits_map(m, {{3.6, 1.5}, 0.31}));
}

TEST_CASE("the committed floor plan is what the generator makes", "[map][floor]") {
  const Floor f = make_xavier_floor();
  const auto yaml = lineup::sim::test::config_dir() / "maps" / "xavier_floor.yaml";
  const OccupancyMap m = load_map(yaml);
  CHECK(m.width == 600);
  CHECK(m.height == 400);
  CHECK(m.resolution_m == 0.05);
  CHECK(m.occupancy == f.map.occupancy);
  const Places p = load_places(places_path_for(yaml));
  CHECK(p.poses.size() == f.places.poses.size());
  for (const auto& [name, pose] : f.places.poses) {
    INFO(name);
    REQUIRE(p.has(name));
    CHECK(p.pose(name).x_m == Approx(pose.x_m));
    CHECK(p.pose(name).y_m == Approx(pose.y_m));
    CHECK(wrap_angle(p.pose(name).theta_rad - pose.theta_rad) == Approx(0.0).margin(1e-9));
  }
  CHECK(p.counter.size_y_m == Approx(3.0));
  // The counter is an obstacle; the point of service, attendant and other places are free, and
  // the point of service faces the counter.
  CHECK(blocked_at(m, position(p.counter.centre)));
  for (const auto& [name, pose] : p.poses) {
    if (name == "counter") continue;
    INFO(name);
    Person someone;
    someone.pose = pose;
    CHECK_FALSE(ellipse_hits_map(m, body_footprint(someone)));
  }
  const Pose2 pos = p.pose("point_of_service");
  const auto ahead = cast_ray(m, position(pos), pos.theta_rad, 2.0);
  REQUIRE(ahead);
  CHECK(ahead->range_m == Approx(0.5).margin(0.03));
}

TEST_CASE("bad places files are refused with the file and the entry", "[map][errors]") {
  TempDir dir;
  lineup::sim::test::write_file(dir / "m.yaml", "x");  // only needs to exist
  const std::string good =
      "map: m.yaml\ncounter: {x_m: 1, y_m: 1, size_x_m: 0.8, size_y_m: 2}\n"
      "poses:\n  point_of_service: {x_m: 0, y_m: 1, theta_deg: 0}\n  attendant: {x_m: 2, y_m: 1, theta_deg: 180}\n";
  write_file(dir / "ok.places.yaml", good);
  CHECK(load_places(dir / "ok.places.yaml").pose("attendant").theta_rad == Approx(std::numbers::pi));
  auto err = [&](const std::string& text) {
    write_file(dir / "bad.places.yaml", text);
    try {
      (void)load_places(dir / "bad.places.yaml");
    } catch (const std::runtime_error& e) {
      return std::string(e.what());
    }
    return std::string("(no error)");
  };
  std::string t = good;
  t.replace(t.find("  attendant"), std::string::npos, "");
  CHECK(err(t).find("bad.places.yaml: poses.attendant: missing") != std::string::npos);
  t = good;
  t.replace(t.find("theta_deg: 0}"), 13, "theta: 0}");
  CHECK(err(t).find("bad.places.yaml: poses.point_of_service.theta: unknown key") != std::string::npos);
  t = good;
  t.replace(t.find("m.yaml"), 6, "gone.yaml");
  CHECK(err(t).find("bad.places.yaml: map: file") != std::string::npos);
}
