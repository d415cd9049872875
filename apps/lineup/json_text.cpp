#include "json_text.hpp"

#include <cctype>

namespace lineup::cli {

namespace {

struct Parser {
  const std::string& s;
  std::size_t i = 0;
  std::string out;

  void skip() {
    while (i < s.size() && std::isspace(static_cast<unsigned char>(s[i]))) ++i;
  }
  std::string token() {  // a string (with quotes) or a bare scalar
    skip();
    std::size_t start = i;
    if (i < s.size() && s[i] == '"') {
      ++i;
      while (i < s.size() && s[i] != '"') i += (s[i] == '\\') ? 2 : 1;
      ++i;
    } else {
      while (i < s.size() && s[i] != ',' && s[i] != '}' && s[i] != ']' && s[i] != ':') ++i;
    }
    return s.substr(start, i - start);
  }
  static std::string unquote(const std::string& t) {
    return (t.size() >= 2 && t.front() == '"') ? t.substr(1, t.size() - 2) : t;
  }
  bool simple_array() {  // an array of scalars only
    int depth = 0;
    for (std::size_t j = i; j < s.size(); ++j) {
      if (s[j] == '"') {
        for (++j; j < s.size() && s[j] != '"'; ++j) j += (s[j] == '\\') ? 1 : 0;
        continue;
      }
      if (s[j] == '[') ++depth;
      if (s[j] == ']' && --depth == 0) return true;
      if (s[j] == '{' || (s[j] == '[' && depth > 1)) return false;
    }
    return true;
  }
  std::string raw_until_matching() {
    std::size_t start = i;
    int depth = 0;
    for (; i < s.size(); ++i) {
      if (s[i] == '"') {
        for (++i; i < s.size() && s[i] != '"'; ++i) i += (s[i] == '\\') ? 1 : 0;
        continue;
      }
      if (s[i] == '[') ++depth;
      if (s[i] == ']' && --depth == 0) {
        ++i;
        break;
      }
    }
    return s.substr(start, i - start);
  }
  void value(int indent) {
    skip();
    if (i >= s.size()) return;
    if (s[i] == '{') {
      out += '\n';
      object(indent + 1);
    } else if (s[i] == '[') {
      if (simple_array()) {
        out += ' ' + raw_until_matching() + '\n';
        return;
      }
      ++i;
      out += '\n';
      skip();
      while (i < s.size() && s[i] != ']') {
        out += std::string(static_cast<std::size_t>(indent + 1) * 2, ' ') + "-";
        value(indent + 1);
        skip();
        if (i < s.size() && s[i] == ',') ++i;
        skip();
      }
      ++i;
    } else {
      out += ' ' + token() + '\n';
    }
  }
  void object(int indent) {
    skip();
    ++i;  // '{'
    skip();
    while (i < s.size() && s[i] != '}') {
      const std::string key = unquote(token());
      skip();
      ++i;  // ':'
      out += std::string(static_cast<std::size_t>(indent) * 2, ' ') + key + ':';
      value(indent);
      skip();
      if (i < s.size() && s[i] == ',') ++i;
      skip();
    }
    ++i;
  }
};

}  // namespace

std::string json_to_text(const std::string& json) {
  Parser p{json};
  p.skip();
  if (p.i < json.size() && json[p.i] == '{') {
    p.object(0);
  } else {
    p.out = json + '\n';
  }
  return p.out;
}

}  // namespace lineup::cli
