#include <yaml-cpp/yaml.h>

#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>

#include "lineup/core/host.hpp"

namespace lineup {

namespace {

class Reader {
 public:
  explicit Reader(std::string source) : source_(std::move(source)) {}

  [[noreturn]] void fail(const std::string& key, const std::string& why) const {
    throw ConfigError(source_ + ": " + key + ": " + why);
  }

  void check_keys(const YAML::Node& map, const std::string& where,
                  const std::set<std::string>& known) const {
    for (const auto& kv : map) {
      const std::string key = kv.first.Scalar();
      if (known.count(key) == 0) {
        std::string list;
        for (const auto& k : known) list += (list.empty() ? "" : ", ") + k;
        fail(where.empty() ? key : where + "." + key, "unknown key (known: " + list + ")");
      }
    }
  }

  template <class T>
  T get(const YAML::Node& map, const std::string& where, const std::string& key, T fallback,
        const char* expected) const {
    const YAML::Node node = map[key];
    if (!node.IsDefined() || node.IsNull()) return fallback;
    if (!node.IsScalar()) fail(where + key, std::string("must be ") + expected);
    try {
      return node.as<T>();
    } catch (const YAML::Exception&) {
      fail(where + key, std::string("must be ") + expected + " (got '" + node.Scalar() + "')");
    }
  }

 private:
  std::string source_;
};

std::string machine_host_name() {
  char buf[256] = {};
  if (::gethostname(buf, sizeof buf - 1) != 0) return "localhost";
  return buf;
}

}  // namespace

HostConfig parse_host_config(const std::string& text, const std::string& source) {
  Reader r(source);
  YAML::Node root;
  try {
    root = YAML::Load(text);
  } catch (const YAML::ParserException& e) {
    throw ConfigError(source + ": malformed YAML at line " + std::to_string(e.mark.line + 1) +
                      ", column " + std::to_string(e.mark.column + 1) + ": " + e.msg);
  }
  if (!root.IsMap())
    throw ConfigError(source + ": a deployment file must be a map with 'host' and 'components'");
  r.check_keys(root, "", {"host", "components"});

  HostConfig c;
  c.source = source;
  const std::string base_dir = source.front() == '<'
                                   ? std::filesystem::current_path().string()
                                   : std::filesystem::absolute(source).parent_path().string();
  auto relative_to_file = [&](const std::string& p) {
    return (p.empty() || p.front() == '/') ? p : base_dir + "/" + p;
  };

  if (const YAML::Node host = root["host"]; host.IsDefined() && !host.IsNull()) {
    if (!host.IsMap()) r.fail("host", "must be a map");
    r.check_keys(host, "host",
                 {"name", "domain", "dds_profile", "dds_profiles_file", "shm_dir", "clock",
                  "heartbeat_period_s", "transition_timeout_s", "component_path"});
    c.name = r.get<std::string>(host, "host.", "name", "", "a string");
    c.domain_id = r.get<int>(host, "host.", "domain", 0, "an integer 0..232");
    if (c.domain_id < 0 || c.domain_id > 232) r.fail("host.domain", "must be in 0..232");
    c.dds_profile = r.get<std::string>(host, "host.", "dds_profile", "", "a string");
    c.dds_profiles_file =
        relative_to_file(r.get<std::string>(host, "host.", "dds_profiles_file", "", "a path"));
    c.shm_dir = r.get<std::string>(host, "host.", "shm_dir", "", "a path");
    const std::string clock = r.get<std::string>(host, "host.", "clock", "wall", "'wall' or 'sim'");
    if (clock != "wall" && clock != "sim")
      r.fail("host.clock", "must be 'wall' or 'sim' (got '" + clock + "')");
    c.simulated_clock = clock == "sim";
    c.heartbeat_period_s =
        r.get<double>(host, "host.", "heartbeat_period_s", 1.0, "a number of seconds");
    if (!(c.heartbeat_period_s >= 0.01 && c.heartbeat_period_s <= 60)) {
      r.fail("host.heartbeat_period_s", "must be in [0.01, 60]");
    }
    c.transition_timeout_s =
        r.get<double>(host, "host.", "transition_timeout_s", 10.0, "a number of seconds");
    if (!(c.transition_timeout_s > 0 && c.transition_timeout_s <= 600)) {
      r.fail("host.transition_timeout_s", "must be in (0, 600]");
    }
    if (const YAML::Node path = host["component_path"]; path.IsDefined()) {
      if (!path.IsSequence()) r.fail("host.component_path", "must be a list of directories");
      for (const auto& p : path) c.component_path.push_back(relative_to_file(p.Scalar()));
    }
  }
  if (c.name.empty()) c.name = machine_host_name();

  const YAML::Node comps = root["components"];
  if (!comps.IsDefined() || comps.IsNull())
    r.fail("components", "missing (a list of components to load)");
  if (!comps.IsSequence()) r.fail("components", "must be a list");
  std::set<std::string> names;
  for (std::size_t i = 0; i < comps.size(); ++i) {
    const YAML::Node n = comps[i];
    const std::string where = "components[" + std::to_string(i) + "]";
    if (!n.IsMap()) r.fail(where, "must be a map with 'name' and 'library'");
    r.check_keys(n, where, {"name", "library", "parameters", "remap"});
    ComponentConfig cc;
    cc.name = r.get<std::string>(n, where + ".", "name", "", "a string");
    cc.library = r.get<std::string>(n, where + ".", "library", "", "a string");
    if (cc.name.empty()) r.fail(where + ".name", "missing");
    if (cc.library.empty()) r.fail(where + ".library", "missing");
    if (!names.insert(cc.name).second)
      r.fail(where + ".name", "instance name '" + cc.name + "' is used twice");
    if (cc.library.find('/') != std::string::npos) cc.library = relative_to_file(cc.library);
    if (const YAML::Node p = n["parameters"]; p.IsDefined() && !p.IsNull()) {
      if (!p.IsMap()) r.fail(where + ".parameters", "must be a map of key: value");
      YAML::Emitter out;
      out << p;
      cc.parameters_yaml = out.c_str();
    }
    if (const YAML::Node m = n["remap"]; m.IsDefined() && !m.IsNull()) {
      if (!m.IsMap()) r.fail(where + ".remap", "must be a map of topic: new_topic");
      for (const auto& kv : m) {
        if (!kv.second.IsScalar())
          r.fail(where + ".remap." + kv.first.Scalar(), "must be a topic name");
        cc.remaps.emplace_back(kv.first.Scalar(), kv.second.Scalar());
      }
    }
    c.components.push_back(std::move(cc));
  }
  return c;
}

HostConfig load_host_config(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw ConfigError(path + ": cannot read the deployment file");
  std::stringstream text;
  text << in.rdbuf();
  return parse_host_config(text.str(), path);
}

}  // namespace lineup
