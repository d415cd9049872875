#pragma once
// Strict YAML reading for the map, places and scenario files: every error names the file and
// the entry. Used by lineup_map and lineup_sim (not installed).

#include <yaml-cpp/yaml.h>

#include <cmath>
#include <filesystem>
#include <initializer_list>
#include <optional>
#include <sstream>
#include <stdexcept>
#include <string>
#include <utility>

namespace lineup::map::detail {

class YamlReader {
 public:
  explicit YamlReader(std::string file) : file_(std::move(file)) {}

  const std::string& file() const { return file_; }

  // Parses the whole file; a missing file or a syntax error names the file (and line).
  YAML::Node load() const {
    std::error_code ec;
    if (!std::filesystem::is_regular_file(file_, ec)) throw std::runtime_error(file_ + ": cannot open file");
    try {
      return YAML::LoadFile(file_);
    } catch (const YAML::ParserException& e) {
      throw std::runtime_error(file_ + ": malformed YAML at line " + std::to_string(e.mark.line + 1) + ": " + e.msg);
    } catch (const YAML::Exception& e) {
      throw std::runtime_error(file_ + ": " + e.what());
    }
  }

  [[noreturn]] void fail(const std::string& entry, const std::string& why) const {
    throw std::runtime_error(file_ + ": " + (entry.empty() ? std::string() : entry + ": ") + why);
  }

  static std::string join(const std::string& entry, const std::string& key) {
    return entry.empty() ? key : entry + "." + key;
  }
  static std::string index(const std::string& entry, std::size_t i) {
    return entry + "[" + std::to_string(i) + "]";
  }

  void expect_map(const YAML::Node& node, const std::string& entry) const {
    if (!node.IsMap()) fail(entry, "must be a mapping of keys to values");
  }
  void expect_sequence(const YAML::Node& node, const std::string& entry) const {
    if (!node.IsSequence()) fail(entry, "must be a list");
  }

  void check_keys(const YAML::Node& map, const std::string& entry, std::initializer_list<const char*> known) const {
    expect_map(map, entry.empty() ? "(top level)" : entry);
    for (const auto& kv : map) {
      const std::string key = kv.first.Scalar();
      bool ok = false;
      for (const char* k : known) ok = ok || key == k;
      if (!ok) {
        std::string list;
        for (const char* k : known) list += (list.empty() ? "" : ", ") + std::string(k);
        fail(join(entry, key), "unknown key (known: " + list + ")");
      }
    }
  }

  static bool has(const YAML::Node& map, const char* key) {
    const YAML::Node n = map[key];
    return n.IsDefined() && !n.IsNull();
  }

  double number(const YAML::Node& node, const std::string& entry, double lo, double hi) const {
    if (!node.IsScalar()) fail(entry, "must be a number");
    double v = 0.0;
    try {
      v = node.as<double>();
    } catch (const YAML::Exception&) {
      fail(entry, "must be a number (got '" + node.Scalar() + "')");
    }
    if (!std::isfinite(v)) fail(entry, "must be a finite number (got '" + node.Scalar() + "')");
    if (v < lo || v > hi) fail(entry, "must be in [" + fmt(lo) + ", " + fmt(hi) + "] (got " + fmt(v) + ")");
    return v;
  }

  double get_number(const YAML::Node& map, const std::string& entry, const char* key, std::optional<double> fallback,
                    double lo, double hi) const {
    if (!has(map, key)) {
      if (!fallback) fail(join(entry, key), "missing (a number in [" + fmt(lo) + ", " + fmt(hi) + "])");
      return *fallback;
    }
    return number(map[key], join(entry, key), lo, hi);
  }

  long long get_integer(const YAML::Node& map, const std::string& entry, const char* key, std::optional<long long> fallback,
                        long long lo, long long hi) const {
    const std::string e = join(entry, key);
    if (!has(map, key)) {
      if (!fallback) fail(e, "missing (an integer in [" + std::to_string(lo) + ", " + std::to_string(hi) + "])");
      return *fallback;
    }
    const YAML::Node n = map[key];
    long long v = 0;
    if (!n.IsScalar()) fail(e, "must be an integer");
    try {
      v = n.as<long long>();
    } catch (const YAML::Exception&) {
      fail(e, "must be an integer (got '" + n.Scalar() + "')");
    }
    if (v < lo || v > hi) {
      fail(e, "must be in [" + std::to_string(lo) + ", " + std::to_string(hi) + "] (got " + std::to_string(v) + ")");
    }
    return v;
  }

  std::uint64_t get_u64(const YAML::Node& map, const std::string& entry, const char* key, std::uint64_t fallback) const {
    if (!has(map, key)) return fallback;
    const YAML::Node n = map[key];
    if (!n.IsScalar() || n.Scalar().empty() || n.Scalar()[0] == '-') fail(join(entry, key), "must be a non-negative integer");
    try {
      return n.as<std::uint64_t>();
    } catch (const YAML::Exception&) {
      fail(join(entry, key), "must be a non-negative integer (got '" + n.Scalar() + "')");
    }
  }

  bool get_bool(const YAML::Node& map, const std::string& entry, const char* key, std::optional<bool> fallback) const {
    if (!has(map, key)) {
      if (!fallback) fail(join(entry, key), "missing (true or false)");
      return *fallback;
    }
    const YAML::Node n = map[key];
    try {
      if (!n.IsScalar()) throw YAML::Exception(YAML::Mark::null_mark(), "");
      return n.as<bool>();
    } catch (const YAML::Exception&) {
      fail(join(entry, key), "must be true or false");
    }
  }

  std::string get_string(const YAML::Node& map, const std::string& entry, const char* key,
                         std::optional<std::string> fallback) const {
    if (!has(map, key)) {
      if (!fallback) fail(join(entry, key), "missing (a string)");
      return *fallback;
    }
    const YAML::Node n = map[key];
    if (!n.IsScalar()) fail(join(entry, key), "must be a string");
    return n.Scalar();
  }

  // A number x (meaning [x, x]) or a pair [lo, hi] with lo <= hi, each within [min, max].
  std::pair<double, double> get_range(const YAML::Node& map, const std::string& entry, const char* key,
                                      std::pair<double, double> fallback, double min, double max) const {
    if (!has(map, key)) return fallback;
    const YAML::Node n = map[key];
    const std::string e = join(entry, key);
    if (n.IsScalar()) {
      const double v = number(n, e, min, max);
      return {v, v};
    }
    if (!n.IsSequence() || n.size() != 2) fail(e, "must be a number or a pair [low, high]");
    const double lo = number(n[0], index(e, 0), min, max);
    const double hi = number(n[1], index(e, 1), min, max);
    if (lo > hi) fail(e, "low (" + fmt(lo) + ") is above high (" + fmt(hi) + ")");
    return {lo, hi};
  }

  static std::string fmt(double v) {
    std::ostringstream s;
    s.precision(6);
    s << v;
    return s.str();
  }

 private:
  std::string file_;
};

}  // namespace lineup::map::detail
