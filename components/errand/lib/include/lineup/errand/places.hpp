#pragma once
// Named places of a map (`<map>.places.yaml`, config/maps/): poses in the map frame, read with
// degrees in the file and radians in code.
//   poses:
//     line_approach: {x_m: 25.6, y_m: 12.5, theta_deg: 90}
//     ...
// Other top-level keys (map, counter) belong to the simulator and are not read here.

#include <map>
#include <string>

#include "lineup/errand/errand.hpp"

namespace lineup::errand {

class Places {
 public:
  // Throws std::runtime_error naming the file and the key when the file is unreadable, has no
  // `poses` map, or a pose lacks x_m, y_m or theta_deg (or has a non-numeric one).
  static Places load(const std::string& path);

  // Throws std::runtime_error naming the file, the place and the places it has.
  const Pose2& pose(const std::string& name) const;
  bool has(const std::string& name) const { return poses_.count(name) != 0; }
  const std::map<std::string, Pose2>& poses() const { return poses_; }
  const std::string& file() const { return file_; }

 private:
  std::string file_;
  std::map<std::string, Pose2> poses_;
};

}  // namespace lineup::errand
