#pragma once
// The composable host: one DDS participant, the components a deployment file lists (each in
// its own executor thread), their lifecycle, and a heartbeat with every component's state.
// apps/lineup_host is a thin main() around this class; tests use it in-process too.

#include <chrono>
#include <cstdint>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "lineup/core/export.hpp"
#include "lineup/core/parameters.hpp"

namespace lineup {

class Participant;

struct ComponentConfig {
  std::string name;     // instance name, unique in the host
  std::string library;  // "talker" (searched), or a path to the .so (relative to the config file)
  std::string parameters_yaml;  // the component's parameter map as YAML text
  std::vector<std::pair<std::string, std::string>> remaps;
};

struct HostConfig {
  std::string source;  // file the config came from ("<string>" when parsed from text)
  std::string name;    // host name in heartbeats; default: the machine's host name
  int domain_id = 0;
  std::string dds_profile;        // empty: the default loopback profile
  std::string dds_profiles_file;  // empty: the project's config/dds/lineup.xml
  std::string shm_dir;            // empty: /dev/shm/lineup_<uid>
  bool simulated_clock = false;   // clock: sim | wall
  double heartbeat_period_s = 1.0;
  double transition_timeout_s = 10.0;
  std::vector<std::string> component_path;
  std::vector<ComponentConfig> components;
};

// Strict parsing: unknown keys, wrong types and missing required keys throw ConfigError with a
// message naming the file and the key.
LINEUP_EXPORT HostConfig parse_host_config(const std::string& yaml_text, const std::string& source);
LINEUP_EXPORT HostConfig load_host_config(const std::string& path);

// Mirrors msg::ComponentStatus's state constants.
enum class ComponentState : std::uint8_t {
  kUnloaded = 0,
  kUnconfigured = 1,
  kInactive = 2,
  kActive = 3,
  kFinalized = 4,
  kError = 5,
};
LINEUP_EXPORT const char* to_string(ComponentState state);

struct ComponentStatusInfo {
  std::string name;
  std::string type_name;
  ComponentState state = ComponentState::kUnloaded;
  std::string error;
};

class LINEUP_EXPORT Host {
 public:
  explicit Host(HostConfig config);
  ~Host();  // stop()
  Host(const Host&) = delete;
  Host& operator=(const Host&) = delete;

  // Creates the participant, loads every component in order, configures them all, then
  // activates them all, and starts the heartbeat. On any failure it stops what it started and
  // throws std::runtime_error whose message names the component and the reason.
  void start();
  // Deactivates, cleans up and unloads in reverse order. Idempotent.
  void stop();

  std::vector<ComponentStatusInfo> status() const;
  const HostConfig& config() const;
  Participant& participant();

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace lineup
