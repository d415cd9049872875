#include "lineup/line_model/personal_space.hpp"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>

namespace lineup::line {
namespace {

constexpr double kMaxRadiusM = 5.0;
constexpr double kDegToRad = kPi / 180.0;

std::string num(double v) {
  std::ostringstream o;
  o << v;
  return o.str();
}

}  // namespace

PersonalSpace::PersonalSpace()
    : PersonalSpace(std::vector<RadiusKnot>{{0.0, DefaultRadii::kFrontM},
                                            {0.25 * kPi, DefaultRadii::kFrontDiagonalM},
                                            {0.5 * kPi, DefaultRadii::kSideM},
                                            {0.75 * kPi, DefaultRadii::kBackDiagonalM},
                                            {kPi, DefaultRadii::kBackM}}) {}

PersonalSpace::PersonalSpace(std::vector<RadiusKnot> knots) : knots_(std::move(knots)) {
  if (knots_.size() < 2) throw std::invalid_argument("personal space: needs at least 2 knots (front and back)");
  for (std::size_t i = 0; i < knots_.size(); ++i) {
    const auto& k = knots_[i];
    const std::string at = "personal space: knot " + std::to_string(i) + ": ";
    if (!std::isfinite(k.radius_m) || k.radius_m <= 0.0 || k.radius_m > kMaxRadiusM) {
      throw std::invalid_argument(at + "radius must be in (0, 5] m (got " + num(k.radius_m) + ")");
    }
    if (!std::isfinite(k.direction_rad) || k.direction_rad < -1e-9 || k.direction_rad > kPi + 1e-9) {
      throw std::invalid_argument(at + "direction must be in [0, pi] (got " + num(k.direction_rad) + ")");
    }
    if (i > 0 && k.direction_rad <= knots_[i - 1].direction_rad) {
      throw std::invalid_argument(at + "directions must increase strictly");
    }
  }
  if (std::abs(knots_.front().direction_rad) > 1e-9) {
    throw std::invalid_argument("personal space: the first knot must be the front (direction 0)");
  }
  if (std::abs(knots_.back().direction_rad - kPi) > 1e-9) {
    throw std::invalid_argument("personal space: the last knot must be the back (direction pi)");
  }
  knots_.front().direction_rad = 0.0;
  knots_.back().direction_rad = kPi;
}

PersonalSpace PersonalSpace::from_radii(double front_m, double front_diagonal_m, double side_m,
                                        double back_diagonal_m, double back_m) {
  return PersonalSpace(std::vector<RadiusKnot>{{0.0, front_m},
                                               {0.25 * kPi, front_diagonal_m},
                                               {0.5 * kPi, side_m},
                                               {0.75 * kPi, back_diagonal_m},
                                               {kPi, back_m}});
}

double PersonalSpace::radius_m(double bearing_rad) const {
  const double a = std::min(kPi, std::abs(wrap_angle(bearing_rad)));  // [0, pi], mirrored
  std::size_t i = 1;
  while (i + 1 < knots_.size() && knots_[i].direction_rad < a) ++i;
  const RadiusKnot& k0 = knots_[i - 1];
  const RadiusKnot& k1 = knots_[i];
  const double t = std::clamp((a - k0.direction_rad) / (k1.direction_rad - k0.direction_rad), 0.0, 1.0);
  const double w = 0.5 * (1.0 - std::cos(kPi * t));  // cosine ease: C1 at the knots, no overshoot
  return k0.radius_m + (k1.radius_m - k0.radius_m) * w;
}

double PersonalSpace::radius_toward_m(const Pose2& self, Vec2 other) const {
  const Vec2 d = other - position(self);
  if (norm(d) < 1e-9) return radius_m(0.0);
  return radius_m(heading(position(self), other) - self.theta_rad);
}

double PersonalSpace::max_radius_m() const {
  double r = 0.0;
  for (const auto& k : knots_) r = std::max(r, k.radius_m);
  return r;
}

double PersonalSpace::min_radius_m() const {
  double r = kMaxRadiusM;
  for (const auto& k : knots_) r = std::min(r, k.radius_m);
  return r;
}

// --- config/personal_space.yaml ---

namespace {

class Reader {
 public:
  explicit Reader(std::string name) : name_(std::move(name)) {}
  [[noreturn]] void fail(const std::string& key, const std::string& why) const {
    throw std::runtime_error(name_ + ": " + (key.empty() ? "" : key + ": ") + why);
  }
  void only_keys(const YAML::Node& map, const std::string& where, std::initializer_list<const char*> known) const {
    if (!map.IsMap()) fail(where.empty() ? "(top level)" : where, "must be a mapping of keys to values");
    for (const auto& kv : map) {
      const std::string key = kv.first.Scalar();
      if (std::none_of(known.begin(), known.end(), [&](const char* k) { return key == k; })) {
        std::string list;
        for (const char* k : known) list += (list.empty() ? "" : ", ") + std::string(k);
        fail(where.empty() ? key : where + "." + key, "unknown key (known: " + list + ")");
      }
    }
  }
  double number(const YAML::Node& map, const std::string& where, const char* key, double lo, double hi,
                bool lo_open) const {
    const std::string k = where + "." + key;
    const YAML::Node n = map[key];
    if (!n.IsDefined() || n.IsNull()) fail(k, "missing");
    const std::string range = std::string(lo_open ? "(" : "[") + num(lo) + ", " + num(hi) + "]";
    double v = 0.0;
    try {
      if (!n.IsScalar()) throw YAML::Exception(YAML::Mark(), "not a scalar");
      v = n.as<double>();
    } catch (const YAML::Exception&) {
      fail(k, "must be a number in " + range + " (got '" + (n.IsScalar() ? n.Scalar() : std::string("a non-scalar")) + "')");
    }
    if (!std::isfinite(v) || v > hi || v < lo || (lo_open && v == lo)) {
      fail(k, "must be a number in " + range + " (got " + num(v) + ")");
    }
    return v;
  }

 private:
  std::string name_;
};

}  // namespace

PersonalSpace parse_personal_space(const std::string& yaml_text, const std::string& name) {
  const Reader r(name);
  YAML::Node root;
  try {
    root = YAML::Load(yaml_text);
  } catch (const YAML::ParserException& e) {
    r.fail("", "malformed YAML at line " + std::to_string(e.mark.line + 1) + ": " + e.msg);
  }
  r.only_keys(root, "", {"provenance", "radii"});
  if (root["provenance"].IsDefined() && !root["provenance"].IsScalar()) r.fail("provenance", "must be text");
  const YAML::Node radii = root["radii"];
  if (!radii.IsDefined() || radii.IsNull()) r.fail("radii", "missing (a list of {direction_deg, radius_m})");
  if (!radii.IsSequence()) r.fail("radii", "must be a list of {direction_deg, radius_m}");
  if (radii.size() < 2) r.fail("radii", "needs at least the front (0 deg) and the back (180 deg)");
  std::vector<RadiusKnot> knots;
  for (std::size_t i = 0; i < radii.size(); ++i) {
    const std::string where = "radii[" + std::to_string(i) + "]";
    r.only_keys(radii[i], where, {"direction_deg", "radius_m"});
    const double deg = r.number(radii[i], where, "direction_deg", 0.0, 180.0, false);
    const double radius = r.number(radii[i], where, "radius_m", 0.0, kMaxRadiusM, true);
    if (i == 0 && deg != 0.0) r.fail(where + ".direction_deg", "the first entry must be the front, 0 (got " + num(deg) + ")");
    if (i + 1 == radii.size() && deg != 180.0) {
      r.fail(where + ".direction_deg", "the last entry must be the back, 180 (got " + num(deg) + ")");
    }
    if (!knots.empty() && deg * kDegToRad <= knots.back().direction_rad) {
      r.fail(where + ".direction_deg", "directions must increase strictly (got " + num(deg) + " after " +
                                           num(knots.back().direction_rad / kDegToRad) + ")");
    }
    knots.push_back({i + 1 == radii.size() ? kPi : deg * kDegToRad, radius});
  }
  return PersonalSpace(std::move(knots));
}

PersonalSpace load_personal_space(const std::string& path) {
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec)) throw std::runtime_error(path + ": cannot open file");
  std::ifstream in(path);
  std::stringstream text;
  text << in.rdbuf();
  if (!in && !in.eof()) throw std::runtime_error(path + ": cannot read file");
  return parse_personal_space(text.str(), path);
}

}  // namespace lineup::line
