#pragma once
// Typed component parameters. The host reads a component's `parameters:` map from the
// deployment YAML; the component declares each parameter it understands, with its type and
// default, while it configures. After configure the host rejects any key that was not
// declared, naming the component and the key. A value of the wrong type is an error that
// names the key and the expected type.

#include <cstdint>
#include <memory>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

#include "lineup/core/export.hpp"

namespace lineup {

// Thrown for bad configuration. The message is complete (it names the component and key).
class LINEUP_EXPORT ConfigError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// One declared parameter, for introspection (`lineup_host --describe`) and checks.
struct ParameterInfo {
  std::string key;
  std::string type;           // "bool", "int", "double", "string", "list<double>", ...
  std::string value;          // effective value, as YAML text
  std::string default_value;  // as YAML text
  std::string description;
  bool from_config = false;  // given in the deployment file (not the default)
};

class LINEUP_EXPORT Parameters {
 public:
  // `owner` names the component in messages, `yaml` is the YAML text of its parameter map
  // (empty for none). Throws ConfigError when the text is not a YAML map.
  Parameters(std::string owner, const std::string& yaml);
  Parameters();
  ~Parameters();
  Parameters(Parameters&&) noexcept;
  Parameters& operator=(Parameters&&) noexcept;

  // Supported T: bool, int, std::int64_t, std::uint32_t, double, float, std::string,
  // std::vector<double>, std::vector<int>, std::vector<std::string>.
  template <class T>
  T get(std::string_view key, const T& default_value, std::string_view description = {});

  // As get(), and throws ConfigError unless lo <= value <= hi.
  template <class T>
  T get_in_range(std::string_view key, const T& default_value, const T& lo, const T& hi,
                 std::string_view description = {});

  // Throws ConfigError naming `key` with `why`, e.g. from a component's own validation.
  [[noreturn]] void fail(std::string_view key, std::string_view why) const;

  // Keys present in the YAML but never declared through get().
  std::vector<std::string> undeclared_keys() const;
  // Throws ConfigError listing undeclared keys (the host calls it after configure).
  void check_all_declared() const;
  const std::vector<ParameterInfo>& declared() const;
  const std::string& owner() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace lineup
