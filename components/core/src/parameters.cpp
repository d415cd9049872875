#include "lineup/core/parameters.hpp"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <charconv>
#include <cmath>
#include <set>
#include <sstream>
#include <type_traits>

namespace lineup {

struct Parameters::Impl {
  std::string owner;
  YAML::Node root;
  std::set<std::string> declared_keys;
  std::vector<ParameterInfo> declared;
};

namespace {

template <class T>
std::string type_name() {
  if constexpr (std::is_same_v<T, bool>)
    return "bool";
  else if constexpr (std::is_same_v<T, int> || std::is_same_v<T, std::int64_t>)
    return "int";
  else if constexpr (std::is_same_v<T, std::uint32_t>)
    return "unsigned int";
  else if constexpr (std::is_floating_point_v<T>)
    return "number";
  else if constexpr (std::is_same_v<T, std::string>)
    return "string";
  else if constexpr (std::is_same_v<T, std::vector<double>>)
    return "list of numbers";
  else if constexpr (std::is_same_v<T, std::vector<int>>)
    return "list of ints";
  else
    return "list of strings";
}

template <class T>
std::string to_yaml_text(const T& value) {
  if constexpr (std::is_arithmetic_v<T> && !std::is_same_v<T, bool>) {
    char buf[64];
    auto r = std::to_chars(buf, buf + sizeof buf, value);  // shortest text that reads back the same
    return std::string(buf, r.ptr);
  } else if constexpr (std::is_same_v<T, std::vector<double>> ||
                       std::is_same_v<T, std::vector<int>>) {
    std::string out = "[";
    for (std::size_t i = 0; i < value.size(); ++i) out += (i ? ", " : "") + to_yaml_text(value[i]);
    return out + "]";
  }
  YAML::Emitter out;
  out.SetSeqFormat(YAML::Flow);
  out << value;
  return out.c_str();
}

template <class T>
bool convert_strict(const YAML::Node& node, T& out) {
  if constexpr (std::is_same_v<T, std::string>) {
    if (!node.IsScalar()) return false;
    out = node.Scalar();
    return true;
  } else if constexpr (std::is_same_v<T, std::vector<double>> ||
                       std::is_same_v<T, std::vector<int>> ||
                       std::is_same_v<T, std::vector<std::string>>) {
    if (!node.IsSequence()) return false;
    T result;
    for (const auto& item : node) {
      typename T::value_type v{};
      if (!convert_strict(item, v)) return false;
      result.push_back(v);
    }
    out = std::move(result);
    return true;
  } else {
    if (!node.IsScalar()) return false;
    if constexpr (std::is_same_v<T, std::uint32_t>) {
      if (!node.Scalar().empty() && node.Scalar()[0] == '-') return false;
    }
    if constexpr (std::is_integral_v<T> && !std::is_same_v<T, bool>) {
      // yaml-cpp would accept "1.5" for an int by truncation on some paths; refuse it.
      if (node.Scalar().find_first_of(".eE") != std::string::npos &&
          node.Scalar().rfind("0x", 0) != 0) {
        return false;
      }
    }
    try {
      out = node.as<T>();
      return true;
    } catch (const YAML::Exception&) {
      return false;
    }
  }
}

}  // namespace

Parameters::Parameters() : impl_(std::make_unique<Impl>()) {}

Parameters::Parameters(std::string owner, const std::string& yaml)
    : impl_(std::make_unique<Impl>()) {
  impl_->owner = std::move(owner);
  if (yaml.empty()) return;
  try {
    impl_->root = YAML::Load(yaml);
  } catch (const YAML::Exception& e) {
    throw ConfigError("component '" + impl_->owner +
                      "': parameters are not valid YAML: " + e.what());
  }
  if (!impl_->root.IsNull() && !impl_->root.IsMap()) {
    throw ConfigError("component '" + impl_->owner + "': 'parameters' must be a map of key: value");
  }
}

Parameters::~Parameters() = default;
Parameters::Parameters(Parameters&&) noexcept = default;
Parameters& Parameters::operator=(Parameters&&) noexcept = default;

template <class T>
T Parameters::get(std::string_view key_view, const T& default_value, std::string_view description) {
  const std::string key(key_view);
  T value = default_value;
  bool from_config = false;
  if (impl_->root.IsMap()) {
    if (const YAML::Node node = impl_->root[key]; node.IsDefined() && !node.IsNull()) {
      if (!convert_strict(node, value)) {
        std::ostringstream got;
        got << node;
        fail(key, "must be a " + type_name<T>() + " (got '" + got.str() + "')");
      }
      from_config = true;
    }
  }
  if constexpr (std::is_floating_point_v<T>) {
    if (!std::isfinite(value)) fail(key, "must be a finite number");
  }
  if (impl_->declared_keys.insert(key).second) {
    impl_->declared.push_back(ParameterInfo{key, type_name<T>(), to_yaml_text(value),
                                            to_yaml_text(default_value), std::string(description),
                                            from_config});
  }
  return value;
}

template <class T>
T Parameters::get_in_range(std::string_view key, const T& default_value, const T& lo, const T& hi,
                           std::string_view description) {
  T value = get<T>(key, default_value, description);
  if (value < lo || value > hi) {
    fail(key, "must be in [" + to_yaml_text(lo) + ", " + to_yaml_text(hi) + "] (got " +
                  to_yaml_text(value) + ")");
  }
  return value;
}

void Parameters::fail(std::string_view key, std::string_view why) const {
  throw ConfigError("component '" + impl_->owner + "': parameter '" + std::string(key) + "' " +
                    std::string(why));
}

std::vector<std::string> Parameters::undeclared_keys() const {
  std::vector<std::string> out;
  if (!impl_->root.IsMap()) return out;
  for (const auto& kv : impl_->root) {
    const std::string key = kv.first.as<std::string>();
    if (impl_->declared_keys.count(key) == 0) out.push_back(key);
  }
  return out;
}

void Parameters::check_all_declared() const {
  const auto unknown = undeclared_keys();
  if (unknown.empty()) return;
  std::string list;
  for (const auto& k : unknown) list += (list.empty() ? "'" : ", '") + k + "'";
  std::string known;
  for (const auto& p : impl_->declared) known += (known.empty() ? "" : ", ") + p.key;
  throw ConfigError(
      "component '" + impl_->owner + "': unknown parameter " + list +
      (known.empty() ? std::string(" (it takes no parameters)") : " (known: " + known + ")"));
}

const std::vector<ParameterInfo>& Parameters::declared() const { return impl_->declared; }
const std::string& Parameters::owner() const { return impl_->owner; }

#define LINEUP_PARAM_INSTANTIATE(T)                                                          \
  template LINEUP_EXPORT T Parameters::get<T>(std::string_view, const T&, std::string_view); \
  template LINEUP_EXPORT T Parameters::get_in_range<T>(std::string_view, const T&, const T&, \
                                                       const T&, std::string_view);
LINEUP_PARAM_INSTANTIATE(bool)
LINEUP_PARAM_INSTANTIATE(int)
LINEUP_PARAM_INSTANTIATE(std::int64_t)
LINEUP_PARAM_INSTANTIATE(std::uint32_t)
LINEUP_PARAM_INSTANTIATE(double)
LINEUP_PARAM_INSTANTIATE(float)
LINEUP_PARAM_INSTANTIATE(std::string)
LINEUP_PARAM_INSTANTIATE(std::vector<double>)
LINEUP_PARAM_INSTANTIATE(std::vector<int>)
LINEUP_PARAM_INSTANTIATE(std::vector<std::string>)
#undef LINEUP_PARAM_INSTANTIATE

}  // namespace lineup
