#include "lineup/sim/scenario.hpp"

#include <map>
#include <numbers>
#include <stdexcept>

#include "lineup/sim/world.hpp"
#include <lineup/map/yaml_reader.hpp>

namespace lineup::sim {

namespace fs = std::filesystem;
using map::detail::YamlReader;

namespace {

constexpr double kRadPerDeg = std::numbers::pi / 180.0;
constexpr double kBig = 1e6;

template <class E>
E get_enum(const YamlReader& r, const YAML::Node& map, const std::string& entry, const char* key, E fallback,
           const std::map<std::string, E>& values) {
  if (!YamlReader::has(map, key)) return fallback;
  const std::string v = r.get_string(map, entry, key, std::nullopt);
  const auto it = values.find(v);
  if (it == values.end()) {
    std::string list;
    for (const auto& kv : values) list += (list.empty() ? "" : ", ") + kv.first;
    r.fail(YamlReader::join(entry, key), "unknown value '" + v + "' (one of: " + list + ")");
  }
  return it->second;
}

BodyOverride read_body(const YamlReader& r, const YAML::Node& n, const std::string& entry) {
  r.check_keys(n, entry, {"height_m", "girth", "head_radius_m", "hat"});
  BodyOverride o;
  if (YamlReader::has(n, "height_m")) o.height_m = r.get_number(n, entry, "height_m", std::nullopt, 1.0, 2.3);
  if (YamlReader::has(n, "girth")) o.girth = r.get_number(n, entry, "girth", std::nullopt, 0.0, 1.0);
  if (YamlReader::has(n, "head_radius_m")) o.head_radius_m = r.get_number(n, entry, "head_radius_m", std::nullopt, 0.06, 0.14);
  if (YamlReader::has(n, "hat")) o.hat = r.get_bool(n, entry, "hat", std::nullopt);
  return o;
}

Pose2 read_pose(const YamlReader& r, const YAML::Node& n, const std::string& entry, const Places& places,
                const std::string& places_file) {
  if (YamlReader::has(n, "place")) {
    r.check_keys(n, entry, {"place"});
    const std::string name = r.get_string(n, entry, "place", std::nullopt);
    if (!places.has(name)) r.fail(entry + ".place", "no place named '" + name + "' in " + places_file);
    return places.pose(name);
  }
  r.check_keys(n, entry, {"x_m", "y_m", "theta_deg"});
  return {r.get_number(n, entry, "x_m", std::nullopt, -kBig, kBig), r.get_number(n, entry, "y_m", std::nullopt, -kBig, kBig),
          r.get_number(n, entry, "theta_deg", 0.0, -360.0, 360.0) * kRadPerDeg};
}

void read_robot(const YamlReader& r, const YAML::Node& n, Scenario& s) {
  const std::string e = "robot";
  r.check_keys(n, e, {"start", "radius_m", "max_speed_mps", "max_rotation_deg_s", "acceleration_mps2",
                      "rotation_acceleration_deg_s2", "bump_panels", "odometry", "sonar", "laser"});
  if (!YamlReader::has(n, "start")) r.fail("robot.start", "missing ({place: name} or {x_m, y_m, theta_deg})");
  s.robot.start = read_pose(r, n["start"], "robot.start", s.places, s.places_path.string());
  RobotParams& p = s.robot.params;
  p.radius_m = r.get_number(n, e, "radius_m", p.radius_m, 0.05, 2.0);
  p.limits.max_speed_mps = r.get_number(n, e, "max_speed_mps", p.limits.max_speed_mps, 0.0, 5.0);
  p.limits.max_rotation_rad_s =
      r.get_number(n, e, "max_rotation_deg_s", p.limits.max_rotation_rad_s / kRadPerDeg, 0.0, 720.0) * kRadPerDeg;
  p.limits.acceleration_mps2 = r.get_number(n, e, "acceleration_mps2", p.limits.acceleration_mps2, 0.01, 20.0);
  p.limits.rotation_acceleration_rad_s2 =
      r.get_number(n, e, "rotation_acceleration_deg_s2", p.limits.rotation_acceleration_rad_s2 / kRadPerDeg, 1.0, 7200.0) *
      kRadPerDeg;
  p.bump_panels = static_cast<int>(r.get_integer(n, e, "bump_panels", p.bump_panels, 1, 32));
  p.odometry = OdometryNoise::typical();
  if (YamlReader::has(n, "odometry")) {
    const YAML::Node o = n["odometry"];
    const std::string oe = "robot.odometry";
    if (o.IsScalar()) {
      if (o.Scalar() == "exact") {
        p.odometry = OdometryNoise{};
      } else if (o.Scalar() != "typical") {
        r.fail(oe, "must be 'exact', 'typical' or a mapping of noise parameters (got '" + o.Scalar() + "')");
      }
    } else {
      r.check_keys(o, oe, {"distance_scale_sigma", "distance_sigma_m_per_sqrt_m", "heading_scale_sigma",
                           "heading_sigma_rad_per_sqrt_rad", "heading_drift_rad_per_sqrt_m"});
      OdometryNoise& q = p.odometry;
      q.distance_scale_sigma = r.get_number(o, oe, "distance_scale_sigma", q.distance_scale_sigma, 0.0, 0.5);
      q.distance_sigma_m_per_sqrt_m = r.get_number(o, oe, "distance_sigma_m_per_sqrt_m", q.distance_sigma_m_per_sqrt_m, 0.0, 1.0);
      q.heading_scale_sigma = r.get_number(o, oe, "heading_scale_sigma", q.heading_scale_sigma, 0.0, 0.5);
      q.heading_sigma_rad_per_sqrt_rad =
          r.get_number(o, oe, "heading_sigma_rad_per_sqrt_rad", q.heading_sigma_rad_per_sqrt_rad, 0.0, 1.0);
      q.heading_drift_rad_per_sqrt_m =
          r.get_number(o, oe, "heading_drift_rad_per_sqrt_m", q.heading_drift_rad_per_sqrt_m, 0.0, 1.0);
    }
  }
  s.robot.sonar.ring_radius_m = p.radius_m;
  if (YamlReader::has(n, "sonar")) {
    const YAML::Node o = n["sonar"];
    const std::string oe = "robot.sonar";
    r.check_keys(o, oe, {"count", "ring_radius_m", "height_m", "beam_width_deg", "rays_per_beam", "min_range_m",
                         "max_range_m", "miss_probability", "grazing_deg", "noise_sigma_m", "noise_fraction"});
    SonarParams& q = s.robot.sonar;
    q.count = static_cast<int>(r.get_integer(o, oe, "count", q.count, 1, 64));
    q.ring_radius_m = r.get_number(o, oe, "ring_radius_m", q.ring_radius_m, 0.0, 2.0);
    q.height_m = r.get_number(o, oe, "height_m", q.height_m, 0.0, 3.0);
    q.beam_width_rad = r.get_number(o, oe, "beam_width_deg", q.beam_width_rad / kRadPerDeg, 0.0, 90.0) * kRadPerDeg;
    q.rays_per_beam = static_cast<int>(r.get_integer(o, oe, "rays_per_beam", q.rays_per_beam, 1, 64));
    q.min_range_m = r.get_number(o, oe, "min_range_m", q.min_range_m, 0.0, 10.0);
    q.max_range_m = r.get_number(o, oe, "max_range_m", q.max_range_m, 0.01, 50.0);
    q.miss_probability = r.get_number(o, oe, "miss_probability", q.miss_probability, 0.0, 1.0);
    q.grazing_angle_rad = r.get_number(o, oe, "grazing_deg", q.grazing_angle_rad / kRadPerDeg, 0.0, 90.0) * kRadPerDeg;
    q.noise_sigma_m = r.get_number(o, oe, "noise_sigma_m", q.noise_sigma_m, 0.0, 1.0);
    q.noise_fraction = r.get_number(o, oe, "noise_fraction", q.noise_fraction, 0.0, 0.5);
    if (q.min_range_m >= q.max_range_m) r.fail(oe + ".min_range_m", "must be below max_range_m");
  }
  if (YamlReader::has(n, "laser")) {
    const YAML::Node o = n["laser"];
    const std::string oe = "robot.laser";
    r.check_keys(o, oe, {"rays", "fov_deg", "height_m", "mount_x_m", "min_range_m", "max_range_m", "miss_probability",
                         "noise_sigma_m"});
    LaserParams& q = s.robot.laser;
    q.rays = static_cast<int>(r.get_integer(o, oe, "rays", q.rays, 1, 4096));
    q.fov_rad = r.get_number(o, oe, "fov_deg", q.fov_rad / kRadPerDeg, 0.0, 360.0) * kRadPerDeg;
    q.height_m = r.get_number(o, oe, "height_m", q.height_m, 0.0, 3.0);
    q.mount_R.x_m = r.get_number(o, oe, "mount_x_m", q.mount_R.x_m, -2.0, 2.0);
    q.min_range_m = r.get_number(o, oe, "min_range_m", q.min_range_m, 0.0, 10.0);
    q.max_range_m = r.get_number(o, oe, "max_range_m", q.max_range_m, 0.01, 50.0);
    q.miss_probability = r.get_number(o, oe, "miss_probability", q.miss_probability, 0.0, 1.0);
    q.noise_sigma_m = r.get_number(o, oe, "noise_sigma_m", q.noise_sigma_m, 0.0, 1.0);
    if (q.min_range_m >= q.max_range_m) r.fail(oe + ".min_range_m", "must be below max_range_m");
  }
}

void read_line(const YamlReader& r, const YAML::Node& n, Scenario& s) {
  const std::string e = "line";
  r.check_keys(n, e, {"count", "spacing", "orientation_sigma_deg", "sideways_probability", "backwards_probability",
                      "facings", "bend_deg_per_person", "polyline", "direction_deg", "bodies", "join_tolerance_m",
                      "lateral_tolerance_m"});
  LineSpec& l = s.line;
  l.count = static_cast<int>(r.get_integer(n, e, "count", 0, 0, 40));
  l.spacing = get_enum<SpacingPolicy>(r, n, e, "spacing", l.spacing,
                                      {{"closest", SpacingPolicy::kClosest},
                                       {"middle", SpacingPolicy::kMiddle},
                                       {"farthest", SpacingPolicy::kFarthest},
                                       {"uniform", SpacingPolicy::kUniform}});
  l.orientation_sigma_rad =
      r.get_number(n, e, "orientation_sigma_deg", l.orientation_sigma_rad / kRadPerDeg, 0.0, 60.0) * kRadPerDeg;
  l.sideways_probability = r.get_number(n, e, "sideways_probability", 0.0, 0.0, 1.0);
  l.backwards_probability = r.get_number(n, e, "backwards_probability", 0.0, 0.0, 1.0);
  if (l.sideways_probability + l.backwards_probability > 1.0) {
    r.fail("line.backwards_probability", "sideways_probability + backwards_probability must not exceed 1");
  }
  if (YamlReader::has(n, "facings")) {
    const YAML::Node f = n["facings"];
    r.expect_sequence(f, "line.facings");
    if (static_cast<int>(f.size()) > l.count) r.fail("line.facings", "lists more people than line.count");
    const std::map<std::string, Facing> values{{"forward", Facing::kForward},   {"left", Facing::kLeft},
                                               {"right", Facing::kRight},       {"sideways", Facing::kSideways},
                                               {"backwards", Facing::kBackwards}};
    for (std::size_t i = 0; i < f.size(); ++i) {
      const std::string fe = YamlReader::index("line.facings", i);
      if (!f[i].IsScalar() || values.count(f[i].Scalar()) == 0) {
        r.fail(fe, "must be one of: backwards, forward, left, right, sideways");
      }
      l.facings.push_back(values.at(f[i].Scalar()));
    }
  }
  l.bend_rad_per_person = r.get_number(n, e, "bend_deg_per_person", 0.0, -60.0, 60.0) * kRadPerDeg;
  if (YamlReader::has(n, "polyline")) {
    const YAML::Node pl = n["polyline"];
    r.expect_sequence(pl, "line.polyline");
    if (pl.size() == 0) r.fail("line.polyline", "must list at least one point [x_m, y_m]");
    for (std::size_t i = 0; i < pl.size(); ++i) {
      const std::string pe = YamlReader::index("line.polyline", i);
      if (!pl[i].IsSequence() || pl[i].size() != 2) r.fail(pe, "must be a point [x_m, y_m]");
      l.polyline.push_back({r.number(pl[i][0], pe + "[0]", -kBig, kBig), r.number(pl[i][1], pe + "[1]", -kBig, kBig)});
    }
    if (l.bend_rad_per_person != 0.0) r.fail("line.polyline", "give either polyline or bend_deg_per_person, not both");
  }
  if (YamlReader::has(n, "direction_deg")) {
    l.direction_rad = r.get_number(n, e, "direction_deg", std::nullopt, -360.0, 360.0) * kRadPerDeg;
  }
  if (YamlReader::has(n, "bodies")) {
    const YAML::Node b = n["bodies"];
    r.expect_sequence(b, "line.bodies");
    if (static_cast<int>(b.size()) > l.count) r.fail("line.bodies", "lists more people than line.count");
    for (std::size_t i = 0; i < b.size(); ++i) l.bodies.push_back(read_body(r, b[i], YamlReader::index("line.bodies", i)));
  }
  l.join_tolerance_m = r.get_number(n, e, "join_tolerance_m", l.join_tolerance_m, 0.0, 5.0);
  l.lateral_tolerance_m = r.get_number(n, e, "lateral_tolerance_m", l.lateral_tolerance_m, 0.05, 5.0);
}

}  // namespace

Scenario make_scenario(OccupancyMap map, Places places, std::string file) {
  Scenario s;
  s.file = std::move(file);
  s.name = s.file;
  s.map = std::move(map);
  s.places = std::move(places);
  s.robot.params.odometry = OdometryNoise::typical();
  if (s.places.has("foyer_entrance")) {
    s.robot.start = s.places.pose("foyer_entrance");
  } else {
    const Pose2 pos = s.places.pose("point_of_service");
    s.robot.start = compose(pos, {-2.0, 0.0, 0.0});
  }
  return s;
}

Scenario load_scenario(const fs::path& path) {
  const YamlReader r(path.string());
  const YAML::Node root = r.load();
  r.check_keys(root, "", {"name", "description", "map", "places", "seed", "time_limit_s", "step_s", "robot", "line",
                          "late_joiners", "bystanders", "people", "service", "walking", "bodies", "personal_space"});
  Scenario s;
  s.file = path.string();
  s.name = r.get_string(root, "", "name", path.stem().string());
  r.get_string(root, "", "description", std::string());
  const std::string map_file = r.get_string(root, "", "map", std::nullopt);
  s.map_path = fs::path(map_file).is_relative() ? path.parent_path() / map_file : fs::path(map_file);
  std::error_code ec;
  if (!fs::is_regular_file(s.map_path, ec)) r.fail("map", "file '" + s.map_path.string() + "' not found");
  try {
    s.map = load_map(s.map_path);
  } catch (const std::runtime_error& err) {
    r.fail("map", err.what());
  }
  if (YamlReader::has(root, "places")) {
    const std::string pf = r.get_string(root, "", "places", std::nullopt);
    s.places_path = fs::path(pf).is_relative() ? path.parent_path() / pf : fs::path(pf);
  } else {
    s.places_path = places_path_for(s.map_path);
  }
  if (!fs::is_regular_file(s.places_path, ec)) r.fail("places", "file '" + s.places_path.string() + "' not found");
  try {
    s.places = load_places(s.places_path);
  } catch (const std::runtime_error& err) {
    r.fail("places", err.what());
  }
  s.seed = r.get_u64(root, "", "seed", 1);
  s.time_limit_s = r.get_number(root, "", "time_limit_s", std::nullopt, 0.001, 1e6);
  s.step_s = r.get_number(root, "", "step_s", s.step_s, 1e-4, 0.1);

  if (!YamlReader::has(root, "robot")) r.fail("robot", "missing (at least robot.start)");
  read_robot(r, root["robot"], s);
  if (YamlReader::has(root, "line")) read_line(r, root["line"], s);

  if (YamlReader::has(root, "late_joiners")) {
    const YAML::Node lj = root["late_joiners"];
    r.expect_sequence(lj, "late_joiners");
    for (std::size_t i = 0; i < lj.size(); ++i) {
      const std::string e = YamlReader::index("late_joiners", i);
      r.check_keys(lj[i], e, {"time_s", "count", "from", "interval_s", "robot_within_m"});
      LateJoinerSpec l;
      l.time_s = r.get_number(lj[i], e, "time_s", std::nullopt, 0.0, 1e6);
      l.count = static_cast<int>(r.get_integer(lj[i], e, "count", 1, 1, 40));
      l.from_place = r.get_string(lj[i], e, "from", l.from_place);
      l.interval_s = r.get_number(lj[i], e, "interval_s", l.interval_s, 0.0, 1e4);
      l.robot_within_m = r.get_number(lj[i], e, "robot_within_m", l.robot_within_m, 0.0, 100.0);
      s.late_joiners.push_back(l);
    }
  }
  if (YamlReader::has(root, "bystanders")) {
    const YAML::Node bs = root["bystanders"];
    r.expect_sequence(bs, "bystanders");
    for (std::size_t i = 0; i < bs.size(); ++i) {
      const std::string e = YamlReader::index("bystanders", i);
      r.check_keys(bs[i], e, {"near", "side", "offset_m", "along_m", "facing", "body"});
      BystanderSpec b;
      b.near = get_enum<BystanderNear>(r, bs[i], e, "near", b.near, {{"last", BystanderNear::kLast}, {"head", BystanderNear::kHead}});
      b.side = get_enum<BystanderSide>(r, bs[i], e, "side", b.side,
                                       {{"left", BystanderSide::kLeft}, {"right", BystanderSide::kRight}, {"random", BystanderSide::kRandom}});
      b.offset_m = r.get_range(bs[i], e, "offset_m", b.offset_m, 0.0, 20.0);
      b.along_m = r.get_range(bs[i], e, "along_m", b.along_m, -20.0, 20.0);
      b.facing = get_enum<BystanderFacing>(r, bs[i], e, "facing", b.facing,
                                           {{"line", BystanderFacing::kLine}, {"away", BystanderFacing::kAway},
                                            {"along", BystanderFacing::kAlong}, {"random", BystanderFacing::kRandom}});
      if (YamlReader::has(bs[i], "body")) b.body = read_body(r, bs[i]["body"], e + ".body");
      s.bystanders.push_back(b);
    }
  }
  if (YamlReader::has(root, "people")) {
    const YAML::Node ps = root["people"];
    r.expect_sequence(ps, "people");
    for (std::size_t i = 0; i < ps.size(); ++i) {
      const std::string e = YamlReader::index("people", i);
      r.check_keys(ps[i], e, {"x_m", "y_m", "theta_deg", "place", "body"});
      PersonSpec p;
      YAML::Node pose_node = YAML::Clone(ps[i]);
      pose_node.remove("body");
      p.pose = read_pose(r, pose_node, e, s.places, s.places_path.string());
      if (YamlReader::has(ps[i], "body")) p.body = read_body(r, ps[i]["body"], e + ".body");
      s.people.push_back(p);
    }
  }
  if (YamlReader::has(root, "service")) {
    const YAML::Node n = root["service"];
    const std::string e = "service";
    r.check_keys(n, e, {"time_s", "first_time_s", "robot_time_s", "radius_m", "leave_route"});
    s.service.time_s = r.get_range(n, e, "time_s", s.service.time_s, 0.0, 1e5);
    if (YamlReader::has(n, "first_time_s")) {
      s.service.first_time_s = r.get_range(n, e, "first_time_s", s.service.time_s, 0.0, 1e5);
    }
    s.service.robot_time_s = r.get_range(n, e, "robot_time_s", s.service.robot_time_s, 0.0, 1e5);
    s.service.radius_m = r.get_number(n, e, "radius_m", s.service.radius_m, 0.05, 5.0);
    if (YamlReader::has(n, "leave_route")) {
      const YAML::Node lr = n["leave_route"];
      r.expect_sequence(lr, "service.leave_route");
      s.service.leave_route.clear();
      for (std::size_t i = 0; i < lr.size(); ++i) {
        const std::string le = YamlReader::index("service.leave_route", i);
        if (!lr[i].IsScalar()) r.fail(le, "must be a place name");
        if (!s.places.has(lr[i].Scalar())) r.fail(le, "no place named '" + lr[i].Scalar() + "' in " + s.places_path.string());
        s.service.leave_route.push_back(lr[i].Scalar());
      }
    }
  }
  if (YamlReader::has(root, "walking")) {
    const YAML::Node n = root["walking"];
    const std::string e = "walking";
    r.check_keys(n, e, {"speed_mps", "acceleration_mps2", "turn_rate_deg_s", "reaction_s", "move_threshold_m",
                        "robot_clearance_m", "join_radius_m"});
    WalkSpec& w = s.walking;
    w.speed_mps = r.get_number(n, e, "speed_mps", w.speed_mps, 0.05, 5.0);
    w.acceleration_mps2 = r.get_number(n, e, "acceleration_mps2", w.acceleration_mps2, 0.05, 20.0);
    w.turn_rate_rad_s = r.get_number(n, e, "turn_rate_deg_s", w.turn_rate_rad_s / kRadPerDeg, 1.0, 3600.0) * kRadPerDeg;
    w.reaction_s = r.get_range(n, e, "reaction_s", w.reaction_s, 0.0, 60.0);
    w.move_threshold_m = r.get_number(n, e, "move_threshold_m", w.move_threshold_m, 0.01, 2.0);
    w.robot_clearance_m = r.get_number(n, e, "robot_clearance_m", w.robot_clearance_m, 0.0, 2.0);
    w.join_radius_m = r.get_number(n, e, "join_radius_m", w.join_radius_m, 0.0, 2.0);
  }
  if (YamlReader::has(root, "bodies")) {
    const YAML::Node n = root["bodies"];
    const std::string e = "bodies";
    r.check_keys(n, e, {"height_m", "girth", "head_radius_m", "hat_probability"});
    BodyDistribution& b = s.bodies;
    b.height_m = r.get_range(n, e, "height_m", b.height_m, 1.0, 2.3);
    b.girth = r.get_range(n, e, "girth", b.girth, 0.0, 1.0);
    b.head_radius_m = r.get_range(n, e, "head_radius_m", b.head_radius_m, 0.06, 0.14);
    b.hat_probability = r.get_number(n, e, "hat_probability", b.hat_probability, 0.0, 1.0);
  }
  if (YamlReader::has(root, "personal_space")) {
    const YAML::Node n = root["personal_space"];
    const std::string e = "personal_space";
    r.check_keys(n, e, {"front_m", "front_diagonal_m", "side_m", "back_diagonal_m", "back_m"});
    PersonalSpace& p = s.personal_space;
    p.front_m = r.get_number(n, e, "front_m", p.front_m, 0.1, 3.0);
    p.front_diagonal_m = r.get_number(n, e, "front_diagonal_m", p.front_diagonal_m, 0.1, 3.0);
    p.side_m = r.get_number(n, e, "side_m", p.side_m, 0.1, 3.0);
    p.back_diagonal_m = r.get_number(n, e, "back_diagonal_m", p.back_diagonal_m, 0.1, 3.0);
    p.back_m = r.get_number(n, e, "back_m", p.back_m, 0.1, 3.0);
  }

  // Build the world once: people in walls, on the counter or on each other are refused here.
  const World probe(s);
  return s;
}

}  // namespace lineup::sim
