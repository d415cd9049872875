#include "lineup/errand/places.hpp"

#include <yaml-cpp/yaml.h>

#include <cmath>
#include <numbers>
#include <stdexcept>

namespace lineup::errand {

Places Places::load(const std::string& path) {
  YAML::Node root;
  try {
    root = YAML::LoadFile(path);
  } catch (const YAML::BadFile&) {
    throw std::runtime_error("places file '" + path + "': cannot be read");
  } catch (const YAML::Exception& e) {
    throw std::runtime_error("places file '" + path + "': malformed YAML: " + e.what());
  }
  const YAML::Node poses = root["poses"];
  if (!poses || !poses.IsMap())
    throw std::runtime_error("places file '" + path + "': no 'poses' map");
  Places out;
  out.file_ = path;
  for (const auto& kv : poses) {
    const std::string name = kv.first.as<std::string>();
    const YAML::Node& p = kv.second;
    auto number = [&](const char* key) {
      const std::string where = "places file '" + path + "': poses." + name + "." + key;
      if (!p.IsMap() || !p[key]) throw std::runtime_error(where + " is missing");
      try {
        const double v = p[key].as<double>();
        if (!std::isfinite(v)) throw std::runtime_error(where + " must be finite");
        return v;
      } catch (const YAML::Exception&) {
        throw std::runtime_error(where + " must be a number");
      }
    };
    out.poses_[name] =
        Pose2{number("x_m"), number("y_m"), number("theta_deg") * std::numbers::pi / 180.0};
  }
  return out;
}

const Pose2& Places::pose(const std::string& name) const {
  auto it = poses_.find(name);
  if (it != poses_.end()) return it->second;
  std::string known;
  for (const auto& [n, p] : poses_) known += (known.empty() ? "" : ", ") + n;
  throw std::runtime_error("places file '" + file_ + "': no place '" + name +
                           "' (it has: " + known + ")");
}

}  // namespace lineup::errand
