#include "lineup/map/occupancy_map.hpp"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <iomanip>
#include <numbers>
#include <sstream>
#include <stdexcept>

#include "lineup/map/yaml_reader.hpp"

namespace lineup::map {

namespace fs = std::filesystem;
using detail::YamlReader;
using geom::unit;

namespace {

constexpr double kDegPerRad = 180.0 / std::numbers::pi;

struct Pgm {
  int width = 0;
  int height = 0;
  int maxval = 255;
  std::vector<std::uint8_t> pixels;  // row-major, first row = top of the image
};

Pgm read_pgm(const fs::path& path, const std::string& yaml_file) {
  const std::string where = yaml_file + ": image '" + path.string() + "'";
  std::ifstream in(path, std::ios::binary);
  if (!in) throw std::runtime_error(where + ": cannot open file");
  std::string data((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  std::size_t pos = 0;
  auto skip_space_and_comments = [&] {
    while (pos < data.size()) {
      if (data[pos] == '#') {
        while (pos < data.size() && data[pos] != '\n') ++pos;
      } else if (std::isspace(static_cast<unsigned char>(data[pos]))) {
        ++pos;
      } else {
        break;
      }
    }
  };
  auto read_int = [&](const char* what) {
    skip_space_and_comments();
    std::size_t start = pos;
    while (pos < data.size() && std::isdigit(static_cast<unsigned char>(data[pos]))) ++pos;
    if (start == pos || pos - start > 9) throw std::runtime_error(where + ": bad PGM header (" + what + ")");
    return std::stoi(data.substr(start, pos - start));
  };
  if (data.size() < 2 || data[0] != 'P' || data[1] != '5') {
    throw std::runtime_error(where + ": not a binary PGM (P5) file");
  }
  pos = 2;
  Pgm pgm;
  pgm.width = read_int("width");
  pgm.height = read_int("height");
  pgm.maxval = read_int("maxval");
  if (pgm.width <= 0 || pgm.height <= 0) throw std::runtime_error(where + ": bad PGM size");
  if (pgm.maxval <= 0 || pgm.maxval > 255) {
    throw std::runtime_error(where + ": PGM maxval must be in [1, 255] (got " + std::to_string(pgm.maxval) + ")");
  }
  if (pos >= data.size() || !std::isspace(static_cast<unsigned char>(data[pos]))) {
    throw std::runtime_error(where + ": bad PGM header (no whitespace after maxval)");
  }
  ++pos;
  const std::size_t n = static_cast<std::size_t>(pgm.width) * static_cast<std::size_t>(pgm.height);
  if (data.size() - pos != n) {
    throw std::runtime_error(where + ": PGM data has " + std::to_string(data.size() - pos) + " bytes, expected " +
                             std::to_string(n) + " (" + std::to_string(pgm.width) + " x " +
                             std::to_string(pgm.height) + ")");
  }
  pgm.pixels.assign(data.begin() + static_cast<std::ptrdiff_t>(pos), data.end());
  return pgm;
}

std::string fmt(double v) {
  std::ostringstream s;
  s << std::setprecision(10) << v;
  return s.str();
}

}  // namespace

OccupancyMap load_map(const fs::path& yaml_path) {
  const YamlReader r(yaml_path.string());
  const YAML::Node root = r.load();
  r.check_keys(root, "", {"image", "resolution", "origin", "negate", "occupied_thresh", "free_thresh", "mode"});
  OccupancyMap map;
  map.name = yaml_path.stem().string();
  const std::string image = r.get_string(root, "", "image", std::nullopt);
  if (image.empty()) r.fail("image", "must not be empty");
  map.resolution_m = r.get_number(root, "", "resolution", std::nullopt, 1e-4, 10.0);
  const YAML::Node origin = root["origin"];
  if (!origin.IsDefined() || origin.IsNull()) r.fail("origin", "missing ([x_m, y_m, yaw_rad])");
  if (!origin.IsSequence() || origin.size() != 3) r.fail("origin", "must be a list [x_m, y_m, yaw_rad]");
  map.origin.x_m = r.number(origin[0], "origin[0]", -1e6, 1e6);
  map.origin.y_m = r.number(origin[1], "origin[1]", -1e6, 1e6);
  const double yaw = r.number(origin[2], "origin[2]", -10.0, 10.0);
  if (yaw != 0.0) r.fail("origin[2]", "only a yaw of 0 is supported (got " + YamlReader::fmt(yaw) + ")");
  const long long negate = r.get_integer(root, "", "negate", std::nullopt, 0, 1);
  const double occupied_thresh = r.get_number(root, "", "occupied_thresh", std::nullopt, 0.0, 1.0);
  const double free_thresh = r.get_number(root, "", "free_thresh", std::nullopt, 0.0, 1.0);
  if (free_thresh > occupied_thresh) {
    r.fail("free_thresh", "must not be above occupied_thresh (" + YamlReader::fmt(occupied_thresh) + ")");
  }
  const std::string mode = r.get_string(root, "", "mode", std::string("trinary"));
  if (mode != "trinary") r.fail("mode", "only 'trinary' is supported (got '" + mode + "')");

  fs::path image_path = image;
  if (image_path.is_relative()) image_path = yaml_path.parent_path() / image_path;
  std::error_code ec;
  if (!fs::is_regular_file(image_path, ec)) r.fail("image", "file '" + image_path.string() + "' not found");
  const Pgm pgm = read_pgm(image_path, yaml_path.string());
  map.width = pgm.width;
  map.height = pgm.height;
  map.occupancy.resize(pgm.pixels.size());
  for (int img_row = 0; img_row < pgm.height; ++img_row) {
    const int row = pgm.height - 1 - img_row;
    for (int col = 0; col < pgm.width; ++col) {
      const double p = static_cast<double>(pgm.pixels[static_cast<std::size_t>(img_row) * pgm.width + col]) / pgm.maxval;
      const double occ = negate ? p : 1.0 - p;
      std::uint8_t v = kUnknown;
      if (occ > occupied_thresh) {
        v = kOccupied;
      } else if (occ < free_thresh) {
        v = kFree;
      }
      map.occupancy[static_cast<std::size_t>(row) * map.width + col] = v;
    }
  }
  return map;
}

void save_map(const OccupancyMap& map, const fs::path& yaml_path) {
  if (map.width <= 0 || map.height <= 0 || map.occupancy.size() != static_cast<std::size_t>(map.width) * map.height) {
    throw std::runtime_error(yaml_path.string() + ": cannot save: map size and cell count disagree");
  }
  fs::path pgm_path = yaml_path;
  pgm_path.replace_extension(".pgm");
  {
    std::ofstream out(pgm_path, std::ios::binary);
    if (!out) throw std::runtime_error(pgm_path.string() + ": cannot write");
    out << "P5\n# " << map.name << ", " << fmt(map.resolution_m) << " m/cell\n"
        << map.width << " " << map.height << "\n255\n";
    std::vector<char> row_bytes(static_cast<std::size_t>(map.width));
    for (int img_row = 0; img_row < map.height; ++img_row) {
      const int row = map.height - 1 - img_row;
      for (int col = 0; col < map.width; ++col) {
        const std::uint8_t v = map.at(col, row);
        row_bytes[static_cast<std::size_t>(col)] = static_cast<char>(v == kFree ? 254 : v == kOccupied ? 0 : 205);
      }
      out.write(row_bytes.data(), static_cast<std::streamsize>(row_bytes.size()));
    }
    if (!out) throw std::runtime_error(pgm_path.string() + ": write failed");
  }
  std::ofstream out(yaml_path);
  if (!out) throw std::runtime_error(yaml_path.string() + ": cannot write");
  out << "image: " << pgm_path.filename().string() << "\n"
      << "resolution: " << fmt(map.resolution_m) << "\n"
      << "origin: [" << fmt(map.origin.x_m) << ", " << fmt(map.origin.y_m) << ", 0.0]\n"
      << "negate: 0\n"
      << "occupied_thresh: 0.65\n"
      << "free_thresh: 0.196\n";
  if (!out) throw std::runtime_error(yaml_path.string() + ": write failed");
}

Cell cell_of(const OccupancyMap& map, Vec2 p_W) {
  return {static_cast<int>(std::floor((p_W.x_m - map.origin.x_m) / map.resolution_m)),
          static_cast<int>(std::floor((p_W.y_m - map.origin.y_m) / map.resolution_m))};
}

Vec2 cell_centre(const OccupancyMap& map, Cell c) {
  return {map.origin.x_m + (c.col + 0.5) * map.resolution_m, map.origin.y_m + (c.row + 0.5) * map.resolution_m};
}

bool blocked(const OccupancyMap& map, Cell c) {
  return !map.inside(c.col, c.row) || map.at(c.col, c.row) != kFree;
}

bool blocked_at(const OccupancyMap& map, Vec2 p_W) { return blocked(map, cell_of(map, p_W)); }

std::optional<RayHit> cast_ray(const OccupancyMap& map, Vec2 origin, double direction_rad, double max_range_m) {
  const Vec2 d = unit(direction_rad);
  Cell c = cell_of(map, origin);
  if (blocked(map, c)) return RayHit{0.0, -1.0 * d};
  const double res = map.resolution_m;
  const int step_x = d.x_m > 0.0 ? 1 : (d.x_m < 0.0 ? -1 : 0);
  const int step_y = d.y_m > 0.0 ? 1 : (d.y_m < 0.0 ? -1 : 0);
  const double inf = std::numeric_limits<double>::infinity();
  // Distance along the ray to the next vertical (x) and horizontal (y) cell boundary.
  double t_max_x = inf;
  double t_max_y = inf;
  if (step_x != 0) {
    const double bx = map.origin.x_m + (c.col + (step_x > 0 ? 1 : 0)) * res;
    t_max_x = (bx - origin.x_m) / d.x_m;
  }
  if (step_y != 0) {
    const double by = map.origin.y_m + (c.row + (step_y > 0 ? 1 : 0)) * res;
    t_max_y = (by - origin.y_m) / d.y_m;
  }
  const double t_delta_x = step_x != 0 ? res / std::abs(d.x_m) : inf;
  const double t_delta_y = step_y != 0 ? res / std::abs(d.y_m) : inf;
  // Cells are visited in order of the boundary crossed; the crossing distance is recomputed
  // from the boundary coordinate (not accumulated) so that long rays stay exact.
  int n_x = 0;
  int n_y = 0;
  const double t_first_x = t_max_x;
  const double t_first_y = t_max_y;
  for (;;) {
    double t = 0.0;
    Vec2 normal;
    if (t_max_x < t_max_y) {
      t = t_max_x;
      c.col += step_x;
      ++n_x;
      t_max_x = t_first_x + n_x * t_delta_x;
      normal = {-static_cast<double>(step_x), 0.0};
    } else {
      t = t_max_y;
      c.row += step_y;
      ++n_y;
      t_max_y = t_first_y + n_y * t_delta_y;
      normal = {0.0, -static_cast<double>(step_y)};
    }
    if (t > max_range_m) return std::nullopt;
    if (blocked(map, c)) return RayHit{std::max(0.0, t), normal};
  }
}

bool circle_hits_map(const OccupancyMap& map, const Circle& circle, std::vector<Vec2>* contacts) {
  const double r = circle.radius_m;
  const Cell lo = cell_of(map, circle.centre - Vec2{r, r});
  const Cell hi = cell_of(map, circle.centre + Vec2{r, r});
  bool hit = false;
  const double res = map.resolution_m;
  for (int row = lo.row; row <= hi.row; ++row) {
    for (int col = lo.col; col <= hi.col; ++col) {
      if (!blocked(map, {col, row})) continue;
      const double x0 = map.origin.x_m + col * res;
      const double y0 = map.origin.y_m + row * res;
      const Vec2 q{std::clamp(circle.centre.x_m, x0, x0 + res), std::clamp(circle.centre.y_m, y0, y0 + res)};
      const Vec2 dq = q - circle.centre;
      if (dot(dq, dq) < r * r) {
        hit = true;
        if (!contacts) return true;
        contacts->push_back(q);
      }
    }
  }
  return hit;
}

bool ellipse_hits_map(const OccupancyMap& map, const Ellipse& e) {
  // The centre and 48 points around the rim, at most ~3 cm apart for a body-sized ellipse.
  if (blocked_at(map, e.centre)) return true;
  const Pose2 X_WE{e.centre.x_m, e.centre.y_m, e.theta_rad};
  constexpr int kN = 48;
  for (int i = 0; i < kN; ++i) {
    const double a = 2.0 * std::numbers::pi * i / kN;
    for (double s : {1.0, 0.5}) {
      if (blocked_at(map, to_world(X_WE, {s * e.a_m * std::cos(a), s * e.b_m * std::sin(a)}))) return true;
    }
  }
  return false;
}

const Pose2& Places::pose(const std::string& name) const {
  const auto it = poses.find(name);
  if (it == poses.end()) throw std::out_of_range("no place named '" + name + "'");
  return it->second;
}

fs::path places_path_for(const fs::path& map_yaml_path) {
  fs::path p = map_yaml_path;
  p.replace_extension();
  return fs::path(p.string() + ".places.yaml");
}

Places load_places(const fs::path& yaml_path) {
  const YamlReader r(yaml_path.string());
  const YAML::Node root = r.load();
  r.check_keys(root, "", {"map", "counter", "poses"});
  Places places;
  places.map_file = r.get_string(root, "", "map", std::nullopt);
  std::error_code ec;
  const fs::path map_path = fs::path(places.map_file).is_relative() ? yaml_path.parent_path() / places.map_file
                                                                     : fs::path(places.map_file);
  if (!fs::is_regular_file(map_path, ec)) r.fail("map", "file '" + map_path.string() + "' not found");
  if (!YamlReader::has(root, "counter")) r.fail("counter", "missing");
  const YAML::Node counter = root["counter"];
  r.check_keys(counter, "counter", {"x_m", "y_m", "theta_deg", "size_x_m", "size_y_m", "height_m"});
  places.counter.centre.x_m = r.get_number(counter, "counter", "x_m", std::nullopt, -1e6, 1e6);
  places.counter.centre.y_m = r.get_number(counter, "counter", "y_m", std::nullopt, -1e6, 1e6);
  places.counter.centre.theta_rad = r.get_number(counter, "counter", "theta_deg", 0.0, -360.0, 360.0) / kDegPerRad;
  places.counter.size_x_m = r.get_number(counter, "counter", "size_x_m", std::nullopt, 0.01, 100.0);
  places.counter.size_y_m = r.get_number(counter, "counter", "size_y_m", std::nullopt, 0.01, 100.0);
  places.counter_height_m = r.get_number(counter, "counter", "height_m", 1.05, 0.1, 3.0);
  if (!YamlReader::has(root, "poses")) r.fail("poses", "missing");
  const YAML::Node poses = root["poses"];
  r.expect_map(poses, "poses");
  for (const auto& kv : poses) {
    const std::string name = kv.first.Scalar();
    const std::string entry = "poses." + name;
    r.check_keys(kv.second, entry, {"x_m", "y_m", "theta_deg"});
    Pose2 p;
    p.x_m = r.get_number(kv.second, entry, "x_m", std::nullopt, -1e6, 1e6);
    p.y_m = r.get_number(kv.second, entry, "y_m", std::nullopt, -1e6, 1e6);
    p.theta_rad = r.get_number(kv.second, entry, "theta_deg", std::nullopt, -360.0, 360.0) / kDegPerRad;
    places.poses[name] = p;
  }
  for (const char* required : {"point_of_service", "attendant"}) {
    if (!places.has(required)) r.fail(std::string("poses.") + required, "missing (a required place)");
  }
  return places;
}

void save_places(const Places& places, const fs::path& yaml_path) {
  std::ofstream out(yaml_path);
  if (!out) throw std::runtime_error(yaml_path.string() + ": cannot write");
  auto deg = [](double rad) { return fmt(std::round(rad * kDegPerRad * 1e6) / 1e6); };
  out << "# Named places on the map (metres, degrees counter-clockwise from +x).\n"
      << "# point_of_service: where the head of the line stands, facing the counter.\n"
      << "map: " << places.map_file << "\n"
      << "counter: {x_m: " << fmt(places.counter.centre.x_m) << ", y_m: " << fmt(places.counter.centre.y_m)
      << ", theta_deg: " << deg(places.counter.centre.theta_rad) << ", size_x_m: " << fmt(places.counter.size_x_m)
      << ", size_y_m: " << fmt(places.counter.size_y_m) << ", height_m: " << fmt(places.counter_height_m) << "}\n"
      << "poses:\n";
  for (const auto& [name, p] : places.poses) {
    out << "  " << name << ": {x_m: " << fmt(p.x_m) << ", y_m: " << fmt(p.y_m) << ", theta_deg: " << deg(p.theta_rad)
        << "}\n";
  }
  if (!out) throw std::runtime_error(yaml_path.string() + ": write failed");
}

}  // namespace lineup::map
