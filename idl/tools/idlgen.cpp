// lineup_idlgen: the data contract's companion code generator (a host tool, run at build time).
//
// It parses the IDL subset the contract uses and writes, next to fastddsgen's output:
//   <domain>.hpp   per IDL file: fastddsgen's header, type_info.hpp and the type_info<T>()
//                  declarations of the file's structs;
//   registry.cpp   one TypeInfo per struct (size, plain/bounded, type support factory,
//                  sample factory, JSON printer), all_types(), find_type(), and a
//                  static_assert on sizeof of every plain struct.
//
// It also enforces the contract's layout rule: a plain struct (only primitives, fixed arrays
// and nested plain structs; fastddsgen 2.3 then reports is_plain() and lets it travel by
// loans) must have a C++ layout identical to its CDR layout, with no padding at all and a size
// that is a multiple of 8. fastddsgen 2.3 does not check this (Fast-DDS-Gen#141), so a
// violation fails the build here, naming file, struct and member.
//
// Supported IDL: modules, `#include "file.idl"`, include guards (#ifndef/#define/#endif),
// `const` declarations of integer, floating-point and boolean type (value: a literal or the
// name of another constant, optionally negated), structs whose members are primitives
// (char, octet, boolean, [unsigned] short, [unsigned] long, [unsigned] long long, float,
// double), string<N>, sequence<T, N>, structs, with fixed array dimensions (multi-dimensional
// allowed; a dimension is a literal or a constant), escaped identifiers (`_name`), and // and
// /* */ comments. Anything else is an error with file:line.
//
// Usage: lineup_idlgen -o <outdir> [-I <dir>]... <file.idl>...

#include <algorithm>
#include <cctype>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <memory>
#include <optional>
#include <set>
#include <sstream>
#include <stdexcept>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

namespace fs = std::filesystem;

namespace {

// ---------------------------------------------------------------------------------------------
// Diagnostics

struct Location {
  std::string file;
  int line = 0;
};

std::string where(const Location& loc) { return loc.file + ":" + std::to_string(loc.line); }

// A fatal error in one file (syntax, unsupported construct): parsing of that file stops.
struct ParseError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

[[noreturn]] void fail(const Location& loc, const std::string& message) {
  throw ParseError(where(loc) + ": error: " + message);
}

std::vector<std::string> g_errors;  // non-fatal errors (layout rules); reported at the end

void report(const Location& loc, const std::string& message) {
  g_errors.push_back(where(loc) + ": error: " + message);
}

std::string lower(std::string_view s) {
  std::string r(s);
  for (char& c : r) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return r;
}

// ---------------------------------------------------------------------------------------------
// Types

enum class Prim { Char, Octet, Boolean, Short, UShort, Long, ULong, LongLong, ULongLong, Float, Double };

std::size_t prim_size(Prim p) {
  switch (p) {
    case Prim::Char:
    case Prim::Octet:
    case Prim::Boolean: return 1;
    case Prim::Short:
    case Prim::UShort: return 2;
    case Prim::Long:
    case Prim::ULong:
    case Prim::Float: return 4;
    case Prim::LongLong:
    case Prim::ULongLong:
    case Prim::Double: return 8;
  }
  return 0;
}

// Alignment of the primitive in C++ (x86-64 / aarch64 System V) ...
std::size_t prim_cpp_align(Prim p) { return prim_size(p); }
// ... and in CDR: min(size, 8) relative to the start of the payload (after the encapsulation).
std::size_t prim_cdr_align(Prim p) { return std::min<std::size_t>(prim_size(p), 8); }

const char* prim_idl(Prim p) {
  switch (p) {
    case Prim::Char: return "char";
    case Prim::Octet: return "octet";
    case Prim::Boolean: return "boolean";
    case Prim::Short: return "short";
    case Prim::UShort: return "unsigned short";
    case Prim::Long: return "long";
    case Prim::ULong: return "unsigned long";
    case Prim::LongLong: return "long long";
    case Prim::ULongLong: return "unsigned long long";
    case Prim::Float: return "float";
    case Prim::Double: return "double";
  }
  return "?";
}

struct StructDef;

struct TypeRef {
  enum class Kind { Primitive, String, Sequence, Struct };
  Kind kind = Kind::Primitive;
  Prim prim = Prim::Octet;                // Primitive
  std::uint64_t bound = 0;                // String, Sequence
  std::shared_ptr<TypeRef> element;       // Sequence
  const StructDef* def = nullptr;         // Struct
};

struct Member {
  std::string name;                       // C++ name (escape underscore removed)
  TypeRef type;
  std::vector<std::uint64_t> dims;        // fixed array dimensions, outermost first
  Location loc;
};

struct StructDef {
  std::string name;                       // e.g. "Odometry"
  std::string scoped;                     // e.g. "lineup::msg::Odometry"
  std::vector<Member> members;
  Location loc;
  int file = -1;
  bool plain = false;
  bool bounded = true;
  std::size_t cpp_size = 0;               // meaningful for plain structs
  std::size_t cpp_align = 1;
};

struct ConstDef {
  std::string scoped;
  Prim type = Prim::Long;
  bool is_integer = true;
  long double int_or_float = 0;           // value (integers are exact up to 2^64 in long double)
  Location loc;
  int file = -1;
};

struct IdlFile {
  fs::path path;
  std::string display;                    // path as given / as found, for messages
  std::string domain;                     // file stem, e.g. "people"
  bool input = false;                     // given on the command line
  std::vector<int> includes;              // direct includes (file indices)
  std::set<int> visible;                  // itself and everything it includes, transitively
  std::vector<StructDef*> structs;        // in definition order
};

// ---------------------------------------------------------------------------------------------
// Lexer

struct Token {
  enum class Kind { Ident, Int, Float, String, Punct, Directive, End };
  Kind kind = Kind::End;
  std::string text;                       // identifier (with any escape underscore), punct, directive line
  std::uint64_t int_value = 0;
  long double float_value = 0;
  int line = 0;
};

std::vector<Token> lex(const std::string& src, const std::string& file) {
  std::vector<Token> toks;
  std::size_t i = 0;
  int line = 1;
  bool line_start = true;
  const auto at = [&](std::size_t k) -> char { return k < src.size() ? src[k] : '\0'; };
  while (i < src.size()) {
    const char c = src[i];
    if (c == '\n') {
      ++line;
      ++i;
      line_start = true;
      continue;
    }
    if (std::isspace(static_cast<unsigned char>(c))) {
      ++i;
      continue;
    }
    if (c == '/' && at(i + 1) == '/') {
      while (i < src.size() && src[i] != '\n') ++i;
      continue;
    }
    if (c == '/' && at(i + 1) == '*') {
      const int start = line;
      i += 2;
      while (i < src.size() && !(src[i] == '*' && at(i + 1) == '/')) {
        if (src[i] == '\n') ++line;
        ++i;
      }
      if (i >= src.size()) fail({file, start}, "unterminated /* comment");
      i += 2;
      continue;
    }
    Token t;
    t.line = line;
    if (c == '#') {
      if (!line_start) fail({file, line}, "'#' must start a line (preprocessor directive)");
      std::string text;
      ++i;
      while (i < src.size() && src[i] != '\n') {
        if (src[i] == '/' && at(i + 1) == '/') {
          while (i < src.size() && src[i] != '\n') ++i;
          break;
        }
        if (src[i] == '/' && at(i + 1) == '*') {
          i += 2;
          while (i < src.size() && !(src[i] == '*' && at(i + 1) == '/')) {
            if (src[i] == '\n') fail({file, line}, "multi-line comment inside a preprocessor directive");
            ++i;
          }
          i += 2;
          text += ' ';
          continue;
        }
        if (src[i] == '\\' && at(i + 1) == '\n') fail({file, line}, "line continuation in a preprocessor directive");
        text += src[i++];
      }
      t.kind = Token::Kind::Directive;
      t.text = text;
      toks.push_back(t);
      continue;
    }
    line_start = false;
    if (std::isalpha(static_cast<unsigned char>(c)) || c == '_') {
      std::size_t j = i;
      while (j < src.size() && (std::isalnum(static_cast<unsigned char>(src[j])) || src[j] == '_')) ++j;
      t.kind = Token::Kind::Ident;
      t.text = src.substr(i, j - i);
      i = j;
      toks.push_back(t);
      continue;
    }
    if (std::isdigit(static_cast<unsigned char>(c)) || (c == '.' && std::isdigit(static_cast<unsigned char>(at(i + 1))))) {
      std::size_t j = i;
      bool is_float = false;
      if (c == '0' && (at(i + 1) == 'x' || at(i + 1) == 'X')) {
        j += 2;
        while (j < src.size() && std::isxdigit(static_cast<unsigned char>(src[j]))) ++j;
      } else {
        while (j < src.size() && (std::isdigit(static_cast<unsigned char>(src[j])) || src[j] == '.' || src[j] == 'e' ||
                                  src[j] == 'E' || ((src[j] == '+' || src[j] == '-') && (src[j - 1] == 'e' || src[j - 1] == 'E')))) {
          if (src[j] == '.' || src[j] == 'e' || src[j] == 'E') is_float = true;
          ++j;
        }
      }
      if (j < src.size() && (std::isalpha(static_cast<unsigned char>(src[j])) || src[j] == '_'))
        fail({file, line}, "unsupported numeric literal suffix in '" + src.substr(i, j + 1 - i) + "'");
      const std::string num = src.substr(i, j - i);
      i = j;
      try {
        if (is_float) {
          t.kind = Token::Kind::Float;
          t.float_value = std::stold(num);
        } else {
          t.kind = Token::Kind::Int;
          int base = 10;
          if (num.size() > 2 && (num[1] == 'x' || num[1] == 'X')) base = 16;
          else if (num.size() > 1 && num[0] == '0') base = 8;
          std::size_t used = 0;
          t.int_value = std::stoull(num, &used, base);
          if (used != num.size()) throw std::invalid_argument(num);
        }
      } catch (const std::exception&) {
        fail({file, line}, "invalid numeric literal '" + num + "'");
      }
      t.text = num;
      toks.push_back(t);
      continue;
    }
    if (c == '"') {
      std::string s;
      ++i;
      while (i < src.size() && src[i] != '"') {
        if (src[i] == '\n') fail({file, line}, "unterminated string literal");
        if (src[i] == '\\') fail({file, line}, "escape sequences in string literals are not supported");
        s += src[i++];
      }
      if (i >= src.size()) fail({file, line}, "unterminated string literal");
      ++i;
      t.kind = Token::Kind::String;
      t.text = s;
      toks.push_back(t);
      continue;
    }
    if (c == ':' && at(i + 1) == ':') {
      t.kind = Token::Kind::Punct;
      t.text = "::";
      i += 2;
      toks.push_back(t);
      continue;
    }
    static constexpr std::string_view punct = "{}[]<>;,:=()-+*/%&|^~@'";
    if (punct.find(c) != std::string_view::npos) {
      t.kind = Token::Kind::Punct;
      t.text = std::string(1, c);
      ++i;
      toks.push_back(t);
      continue;
    }
    fail({file, line}, std::string("unexpected character '") + c + "'");
  }
  Token end;
  end.kind = Token::Kind::End;
  end.line = line;
  toks.push_back(end);
  return toks;
}

// ---------------------------------------------------------------------------------------------
// Names

const std::set<std::string>& idl_keywords() {
  static const std::set<std::string> k = {
      "abstract", "any", "alias", "attribute", "bitfield", "bitmask", "bitset", "boolean", "case", "char",
      "component", "connector", "const", "consumes", "context", "custom", "default", "double", "exception",
      "emits", "enum", "eventtype", "factory", "false", "finder", "fixed", "float", "getraises", "getter",
      "home", "import", "in", "inout", "interface", "local", "long", "manages", "map", "mirrorport", "module",
      "multiple", "native", "object", "octet", "oneway", "out", "primarykey", "private", "port", "porttype",
      "provides", "public", "publishes", "raises", "readonly", "setraises", "setter", "sequence", "short",
      "string", "struct", "supports", "switch", "true", "truncatable", "typedef", "typeid", "typename",
      "typeprefix", "unsigned", "union", "uses", "valuebase", "valuetype", "void", "wchar", "wstring", "int8",
      "uint8", "int16", "int32", "int64", "uint16", "uint32", "uint64"};
  return k;
}

const std::set<std::string>& cpp_keywords() {
  static const std::set<std::string> k = {
      "alignas", "alignof", "and", "and_eq", "asm", "auto", "bitand", "bitor", "bool", "break", "case", "catch",
      "char", "char8_t", "char16_t", "char32_t", "class", "compl", "concept", "const", "consteval", "constexpr",
      "constinit", "const_cast", "continue", "co_await", "co_return", "co_yield", "decltype", "default",
      "delete", "do", "double", "dynamic_cast", "else", "enum", "explicit", "export", "extern", "false", "float",
      "for", "friend", "goto", "if", "inline", "int", "long", "mutable", "namespace", "new", "noexcept", "not",
      "not_eq", "nullptr", "operator", "or", "or_eq", "private", "protected", "public", "register",
      "reinterpret_cast", "requires", "return", "short", "signed", "sizeof", "static", "static_assert",
      "static_cast", "struct", "switch", "template", "this", "thread_local", "throw", "true", "try", "typedef",
      "typeid", "typename", "union", "unsigned", "using", "virtual", "void", "volatile", "wchar_t", "while",
      "xor", "xor_eq"};
  return k;
}

// Member functions of the classes fastddsgen generates: a member may not take these names.
const std::set<std::string>& generated_method_names() {
  static const std::set<std::string> k = {"serialize", "deserialize", "getMaxCdrSerializedSize",
                                          "getCdrSerializedSize", "getKeyMaxCdrSerializedSize",
                                          "isKeyDefined", "serializeKey", "swap"};
  return k;
}

// ---------------------------------------------------------------------------------------------
// Model

struct Model {
  std::vector<std::unique_ptr<IdlFile>> files;
  std::vector<std::unique_ptr<StructDef>> structs;
  std::map<std::string, ConstDef> consts;                 // by scoped name
  std::map<std::string, const StructDef*> struct_by_name; // by scoped name
  std::map<std::string, std::pair<std::string, Location>> declared_lower;  // lower(scoped) -> (scoped, where)
  std::vector<fs::path> include_dirs;
};

Model g_model;

int parse_file(const fs::path& path, const std::string& display, bool input, std::vector<int>& stack);

// ---------------------------------------------------------------------------------------------
// Parser (one file)

class Parser {
 public:
  Parser(int file_index, std::vector<Token> toks, std::vector<int>& stack)
      : file_(file_index), toks_(std::move(toks)), stack_(stack) {}

  void run() {
    IdlFile& f = *g_model.files[static_cast<std::size_t>(file_)];
    f.visible.insert(file_);
    parse_definitions(/*top_level=*/true);
    if (!guards_.empty()) fail(loc(peek().line), "missing #endif for #ifndef " + guards_.back());
  }

 private:
  int file_;
  std::vector<Token> toks_;
  std::size_t pos_ = 0;
  std::vector<std::string> scope_;   // enclosing module names
  std::vector<std::string> guards_;  // open #ifndef guards
  std::vector<int>& stack_;

  IdlFile& file() { return *g_model.files[static_cast<std::size_t>(file_)]; }
  Location loc(int line) { return {file().display, line}; }
  const Token& peek(std::size_t ahead = 0) const { return toks_[std::min(pos_ + ahead, toks_.size() - 1)]; }
  Token next() {
    Token t = peek();
    if (pos_ < toks_.size() - 1) ++pos_;
    return t;
  }
  bool is_punct(const Token& t, std::string_view p) const { return t.kind == Token::Kind::Punct && t.text == p; }
  bool is_ident(const Token& t, std::string_view w) const { return t.kind == Token::Kind::Ident && t.text == w; }

  static std::string describe(const Token& t) {
    switch (t.kind) {
      case Token::Kind::End: return "end of file";
      case Token::Kind::Directive: return "preprocessor directive";
      case Token::Kind::String: return "string literal";
      default: return "'" + t.text + "'";
    }
  }

  void expect_punct(std::string_view p) {
    const Token t = next();
    if (!is_punct(t, p)) fail(loc(t.line), "expected '" + std::string(p) + "', found " + describe(t));
  }

  // An identifier being declared: returns the C++ name (escape underscore removed).
  std::string declare_identifier(const char* what, bool* escaped = nullptr) {
    const Token t = next();
    if (t.kind != Token::Kind::Ident) fail(loc(t.line), std::string("expected ") + what + " name, found " + describe(t));
    std::string name = t.text;
    const bool esc = name.size() > 1 && name[0] == '_';
    if (esc) {
      name.erase(0, 1);
    } else if (idl_keywords().count(lower(name)) != 0) {
      fail(loc(t.line), std::string("'") + name + "' is an IDL keyword and cannot name a " + what +
                            " (IDL keywords are case-insensitive; escape it as '_" + name + "')");
    }
    if (name.empty() || name[0] == '_') fail(loc(t.line), "invalid identifier '" + t.text + "'");
    if (name.find("__") != std::string::npos) fail(loc(t.line), "identifier '" + name + "' contains '__' (reserved in C++)");
    if (cpp_keywords().count(name) != 0) fail(loc(t.line), "'" + name + "' is a C++ keyword and cannot name a " + what);
    if (escaped != nullptr) *escaped = esc;
    return name;
  }

  std::string scope_prefix() const {
    std::string s;
    for (const auto& m : scope_) s += m + "::";
    return s;
  }

  // Registers a module-level name (struct or constant), case-insensitively unique (IDL rule).
  void declare_scoped(const std::string& scoped, const Location& l) {
    const std::string key = lower(scoped);
    const auto it = g_model.declared_lower.find(key);
    if (it != g_model.declared_lower.end())
      fail(l, "'" + scoped + "' is already defined (as '" + it->second.first + "' at " + where(it->second.second) +
                  "; IDL identifiers are case-insensitive)");
    g_model.declared_lower.emplace(key, std::make_pair(scoped, l));
  }

  bool visible(int file_index) const {
    return g_model.files[static_cast<std::size_t>(file_)]->visible.count(file_index) != 0;
  }

  // Resolves a (possibly scoped) name by IDL rules: innermost enclosing scope first.
  template <class Map>
  auto resolve(const Map& map, const std::string& name, bool absolute) const -> decltype(&map.begin()->second) {
    std::vector<std::string> candidates;
    if (absolute) {
      candidates.push_back(name);
    } else {
      for (std::size_t n = scope_.size() + 1; n-- > 0;) {
        std::string prefix;
        for (std::size_t k = 0; k < n; ++k) prefix += scope_[k] + "::";
        candidates.push_back(prefix + name);
      }
    }
    for (const auto& c : candidates) {
      const auto it = map.find(c);
      if (it != map.end()) return &it->second;
    }
    return nullptr;
  }

  // ---- directives

  void directive(const Token& t) {
    std::istringstream in(t.text);
    std::string word;
    in >> word;
    std::string rest;
    std::getline(in, rest);
    const auto trim = [](std::string s) {
      const auto b = s.find_first_not_of(" \t\r");
      const auto e = s.find_last_not_of(" \t\r");
      return b == std::string::npos ? std::string() : s.substr(b, e - b + 1);
    };
    rest = trim(rest);
    if (word == "include") {
      if (!scope_.empty()) fail(loc(t.line), "#include inside a module is not supported");
      if (rest.size() < 2 || !((rest.front() == '"' && rest.back() == '"') || (rest.front() == '<' && rest.back() == '>')))
        fail(loc(t.line), "malformed #include (expected #include \"file.idl\")");
      const std::string name = rest.substr(1, rest.size() - 2);
      std::vector<fs::path> tries;
      if (rest.front() == '"') tries.push_back(file().path.parent_path() / name);
      for (const auto& d : g_model.include_dirs) tries.push_back(d / name);
      std::optional<fs::path> found;
      for (const auto& p : tries) {
        std::error_code ec;
        if (fs::is_regular_file(p, ec)) {
          found = p;
          break;
        }
      }
      if (!found) fail(loc(t.line), "cannot find included file '" + name + "'");
      const int idx = parse_file(*found, found->lexically_normal().string(), false, stack_);
      if (idx < 0) fail(loc(t.line), "included file '" + name + "' has errors");
      IdlFile& self = file();
      self.includes.push_back(idx);
      const auto& inc_visible = g_model.files[static_cast<std::size_t>(idx)]->visible;
      self.visible.insert(inc_visible.begin(), inc_visible.end());
      return;
    }
    if (word == "ifndef") {
      if (rest.empty() || rest.find_first_of(" \t") != std::string::npos) fail(loc(t.line), "malformed #ifndef");
      const Token& d = peek();
      std::istringstream def(d.kind == Token::Kind::Directive ? d.text : std::string());
      std::string def_word, def_name, def_extra;
      def >> def_word >> def_name >> def_extra;
      if (def_word != "define" || def_name != rest || !def_extra.empty())
        fail(loc(t.line), "only include guards are supported: #ifndef " + rest + " must be followed by #define " + rest);
      next();
      guards_.push_back(rest);
      return;
    }
    if (word == "endif") {
      if (guards_.empty()) fail(loc(t.line), "#endif without #ifndef");
      guards_.pop_back();
      return;
    }
    fail(loc(t.line), "unsupported preprocessor directive '#" + word +
                          "' (only #include and #ifndef/#define/#endif include guards are supported)");
  }

  // ---- definitions

  void parse_definitions(bool top_level) {
    for (;;) {
      const Token& t = peek();
      if (t.kind == Token::Kind::End) {
        if (!top_level) fail(loc(t.line), "unexpected end of file inside module '" + scope_.back() + "'");
        return;
      }
      if (t.kind == Token::Kind::Directive) {
        directive(next());
        continue;
      }
      if (is_punct(t, "}")) {
        if (top_level) fail(loc(t.line), "unexpected '}'");
        return;
      }
      if (is_punct(t, "@")) fail(loc(t.line), "annotations are not supported");
      if (t.kind != Token::Kind::Ident) fail(loc(t.line), "expected a definition, found " + describe(t));
      if (t.text == "module") {
        next();
        const std::string name = declare_identifier("module");
        expect_punct("{");
        scope_.push_back(name);
        parse_definitions(false);
        expect_punct("}");
        scope_.pop_back();
        expect_punct(";");
      } else if (t.text == "struct") {
        parse_struct();
      } else if (t.text == "const") {
        parse_const();
      } else if (t.text == "enum") {
        fail(loc(t.line), "enums are not allowed in the contract (fastddsgen 2.3 makes any struct with an enum "
                          "member unbounded): use an octet member and `const octet` constants");
      } else if (t.text == "union" || t.text == "typedef" || t.text == "interface" || t.text == "bitset" ||
                 t.text == "bitmask" || t.text == "exception" || t.text == "valuetype" || t.text == "native") {
        fail(loc(t.line), "'" + t.text + "' is not supported by lineup_idlgen");
      } else {
        fail(loc(t.line), "expected a definition (module, struct or const), found " + describe(t));
      }
    }
  }

  // ---- constants

  Prim parse_prim_type(const Token& first, bool allow_boolean) {
    const std::string& w = first.text;
    if (w == "char") return Prim::Char;
    if (w == "octet") return Prim::Octet;
    if (w == "boolean") {
      if (!allow_boolean) fail(loc(first.line), "boolean is not allowed here");
      return Prim::Boolean;
    }
    if (w == "float") return Prim::Float;
    if (w == "double") return Prim::Double;
    if (w == "short") return Prim::Short;
    if (w == "long") {
      if (is_ident(peek(), "long")) {
        next();
        return Prim::LongLong;
      }
      if (is_ident(peek(), "double")) fail(loc(first.line), "long double is not supported (its C++ and CDR layouts differ)");
      return Prim::Long;
    }
    if (w == "unsigned") {
      const Token t = next();
      if (is_ident(t, "short")) return Prim::UShort;
      if (is_ident(t, "long")) {
        if (is_ident(peek(), "long")) {
          next();
          return Prim::ULongLong;
        }
        return Prim::ULong;
      }
      fail(loc(t.line), "expected 'short' or 'long' after 'unsigned', found " + describe(t));
    }
    if (w == "wchar" || w == "wstring") fail(loc(first.line), "wide characters are not supported");
    if (w == "any" || w == "fixed" || w == "Object" || w == "ValueBase")
      fail(loc(first.line), "'" + w + "' is not supported");
    if (w == "int8" || w == "uint8" || w == "int16" || w == "uint16" || w == "int32" || w == "uint32" ||
        w == "int64" || w == "uint64")
      fail(loc(first.line), "'" + w + "' is not supported by fastddsgen 2.3; use the classic IDL integer types");
    fail(loc(first.line), "expected a type, found " + describe(first));
  }

  bool is_prim_start(const Token& t) const {
    static const std::set<std::string> words = {"char",  "octet", "boolean", "float",  "double", "short",
                                                "long",  "unsigned", "wchar", "wstring", "any", "fixed",
                                                "int8",  "uint8", "int16", "uint16", "int32", "uint32",
                                                "int64", "uint64"};
    return t.kind == Token::Kind::Ident && words.count(t.text) != 0;
  }

  // Value of a constant expression: a literal or a constant's name, optionally negated.
  struct Value {
    bool is_integer = true;
    bool negative = false;
    std::uint64_t magnitude = 0;  // integers
    long double f = 0;            // floats
    bool is_bool = false;
  };

  Value parse_value() {
    Value v;
    Token t = next();
    if (is_punct(t, "-")) {
      v.negative = true;
      t = next();
    }
    if (t.kind == Token::Kind::Int) {
      v.magnitude = t.int_value;
    } else if (t.kind == Token::Kind::Float) {
      v.is_integer = false;
      v.f = t.float_value;
    } else if (t.kind == Token::Kind::Ident && (t.text == "TRUE" || t.text == "FALSE")) {
      if (v.negative) fail(loc(t.line), "cannot negate a boolean");
      v.is_bool = true;
      v.magnitude = t.text == "TRUE" ? 1 : 0;
    } else if (t.kind == Token::Kind::Ident || is_punct(t, "::")) {
      const auto [name, absolute, line] = parse_scoped_name_from(t);
      const ConstDef* c = resolve(g_model.consts, name, absolute);
      if (c == nullptr || !visible(c->file)) fail(loc(line), "'" + name + "' is not a known constant");
      if (c->is_integer) {
        const long double x = c->int_or_float;
        const bool neg = x < 0;
        const std::uint64_t mag = static_cast<std::uint64_t>(neg ? -x : x);
        v.magnitude = mag;
        v.negative = v.negative != neg;
        v.is_bool = c->type == Prim::Boolean;
      } else {
        v.is_integer = false;
        v.f = v.negative ? -c->int_or_float : c->int_or_float;
        v.negative = false;
      }
    } else {
      fail(loc(t.line), "expected a literal or a constant name, found " + describe(t));
    }
    if (!v.is_integer && v.negative) {  // a negated float literal
      v.f = -v.f;
      v.negative = false;
    }
    const Token& after = peek();
    if (after.kind == Token::Kind::Punct && std::string_view("+-*/%&|^<()~").find(after.text) != std::string_view::npos)
      fail(loc(after.line), "constant expressions are not supported (use a literal or a constant name)");
    return v;
  }

  struct ScopedName {
    std::string name;
    bool absolute;
    int line;
  };

  ScopedName parse_scoped_name_from(Token t) {
    ScopedName r{"", false, t.line};
    if (is_punct(t, "::")) {
      r.absolute = true;
      t = next();
    }
    for (;;) {
      if (t.kind != Token::Kind::Ident) fail(loc(t.line), "expected a name, found " + describe(t));
      std::string part = t.text;
      if (part.size() > 1 && part[0] == '_') part.erase(0, 1);
      r.name += part;
      if (!is_punct(peek(), "::")) break;
      next();
      r.name += "::";
      t = next();
    }
    return r;
  }

  void parse_const() {
    const Token kw = next();  // const
    const Token first = next();
    if (first.kind != Token::Kind::Ident) fail(loc(first.line), "expected a constant type, found " + describe(first));
    if (first.text == "string" || first.text == "wstring")
      fail(loc(first.line), "string constants are not supported");
    if (!is_prim_start(first)) fail(loc(first.line), "constants must have a primitive type, found " + describe(first));
    const Prim type = parse_prim_type(first, /*allow_boolean=*/true);
    if (type == Prim::Char) fail(loc(first.line), "char constants are not supported");
    const int line = peek().line;
    const std::string name = declare_identifier("constant");
    expect_punct("=");
    const Value v = parse_value();
    expect_punct(";");
    ConstDef c;
    c.scoped = scope_prefix() + name;
    c.type = type;
    c.loc = loc(line);
    c.file = file_;
    if (type == Prim::Boolean) {
      if (!v.is_bool) fail(loc(line), "boolean constant '" + name + "' needs TRUE or FALSE");
      c.is_integer = true;
      c.int_or_float = static_cast<long double>(v.magnitude);
    } else if (type == Prim::Float || type == Prim::Double) {
      if (v.is_bool) fail(loc(line), "floating-point constant '" + name + "' needs a number");
      c.is_integer = false;
      c.int_or_float = v.is_integer ? (v.negative ? -static_cast<long double>(v.magnitude) : static_cast<long double>(v.magnitude)) : v.f;
    } else {
      if (!v.is_integer || v.is_bool) fail(loc(line), "integer constant '" + name + "' needs an integer value");
      const std::size_t bits = prim_size(type) * 8;
      const bool is_signed = type == Prim::Short || type == Prim::Long || type == Prim::LongLong;
      const std::uint64_t max_pos = is_signed ? (std::uint64_t{1} << (bits - 1)) - 1
                                              : (bits == 64 ? ~std::uint64_t{0} : (std::uint64_t{1} << bits) - 1);
      const std::uint64_t max_neg = is_signed ? (std::uint64_t{1} << (bits - 1)) : 0;
      if ((v.negative && v.magnitude > max_neg) || (!v.negative && v.magnitude > max_pos))
        fail(loc(line), "value of constant '" + name + "' does not fit its type " + prim_idl(type));
      c.is_integer = true;
      c.int_or_float = v.negative ? -static_cast<long double>(v.magnitude) : static_cast<long double>(v.magnitude);
    }
    (void)kw;
    declare_scoped(c.scoped, c.loc);
    g_model.consts.emplace(c.scoped, c);
  }

  // ---- structs

  std::uint64_t parse_bound(const char* what) {
    const int line = peek().line;
    const Value v = parse_value();
    if (!v.is_integer || v.is_bool || v.negative || v.magnitude == 0)
      fail(loc(line), std::string(what) + " must be a positive integer");
    if (v.magnitude > (std::uint64_t{1} << 31))
      fail(loc(line), std::string(what) + " is too large");
    return v.magnitude;
  }

  TypeRef parse_type() {
    const Token t = next();
    TypeRef r;
    if (t.kind == Token::Kind::Ident && t.text == "string") {
      r.kind = TypeRef::Kind::String;
      if (!is_punct(peek(), "<"))
        fail(loc(t.line), "unbounded string: every type of the contract must be bounded, use string<N>");
      next();
      r.bound = parse_bound("string bound");
      expect_punct(">");
      return r;
    }
    if (t.kind == Token::Kind::Ident && t.text == "sequence") {
      r.kind = TypeRef::Kind::Sequence;
      expect_punct("<");
      r.element = std::make_shared<TypeRef>(parse_type());
      if (!is_punct(peek(), ","))
        fail(loc(t.line), "unbounded sequence: every type of the contract must be bounded, use sequence<T, N>");
      next();
      r.bound = parse_bound("sequence bound");
      expect_punct(">");
      return r;
    }
    if (is_prim_start(t)) {
      r.kind = TypeRef::Kind::Primitive;
      r.prim = parse_prim_type(t, /*allow_boolean=*/true);
      return r;
    }
    if (t.kind == Token::Kind::Ident && (t.text == "enum" || t.text == "struct" || t.text == "union"))
      fail(loc(t.line), "anonymous or nested type definitions are not supported");
    if (t.kind == Token::Kind::Ident || is_punct(t, "::")) {
      const auto [name, absolute, line] = parse_scoped_name_from(t);
      const auto* def = resolve(g_model.struct_by_name, name, absolute);
      if (def == nullptr || !visible((*def)->file)) {
        if (resolve(g_model.consts, name, absolute) != nullptr) fail(loc(line), "'" + name + "' is a constant, not a type");
        fail(loc(line), "unknown type '" + name + "' (structs must be defined, or included, before use)");
      }
      r.kind = TypeRef::Kind::Struct;
      r.def = *def;
      return r;
    }
    fail(loc(t.line), "expected a type, found " + describe(t));
  }

  void parse_struct() {
    next();  // struct
    const int line = peek().line;
    const std::string name = declare_identifier("struct");
    if (is_punct(peek(), ";")) fail(loc(line), "forward declarations of structs are not supported");
    if (is_punct(peek(), ":")) fail(loc(line), "struct inheritance is not supported");
    auto def = std::make_unique<StructDef>();
    def->name = name;
    def->scoped = scope_prefix() + name;
    def->loc = loc(line);
    def->file = file_;
    expect_punct("{");
    std::map<std::string, Location> member_names;  // lower-case
    while (!is_punct(peek(), "}")) {
      const Token& t = peek();
      if (t.kind == Token::Kind::End) fail(loc(t.line), "unexpected end of file inside struct '" + name + "'");
      if (t.kind == Token::Kind::Directive) fail(loc(t.line), "preprocessor directives inside a struct are not supported");
      if (is_punct(t, "@")) fail(loc(t.line), "annotations (e.g. @key) are not supported");
      const TypeRef type = parse_type();
      for (;;) {
        const int mline = peek().line;
        bool escaped = false;
        Member m;
        m.name = declare_identifier("member", &escaped);
        m.type = type;
        m.loc = loc(mline);
        while (is_punct(peek(), "[")) {
          next();
          m.dims.push_back(parse_bound("array dimension"));
          expect_punct("]");
        }
        if (generated_method_names().count(m.name) != 0)
          fail(m.loc, "member name '" + m.name + "' clashes with a function fastddsgen generates");
        if (m.name == name) fail(m.loc, "member '" + m.name + "' has the name of its struct");
        const std::string key = lower(m.name);
        if (const auto it = member_names.find(key); it != member_names.end())
          fail(m.loc, "duplicate member '" + m.name + "' in struct '" + name + "' (first at " + where(it->second) +
                          "; IDL identifiers are case-insensitive)");
        member_names.emplace(key, m.loc);
        if (!escaped) {
          // fastddsgen 2.3 rejects a member named like a module-level type or constant
          // ("Illegal identifier: ... is already defined"); say so here, with the fix.
          const std::string scoped_key = lower(scope_prefix() + m.name);
          if (const auto it = g_model.declared_lower.find(scoped_key); it != g_model.declared_lower.end())
            fail(m.loc, "member '" + m.name + "' collides with '" + it->second.first +
                            "' (IDL identifiers are case-insensitive); write it as the escaped identifier '_" +
                            m.name + "'");
        }
        def->members.push_back(std::move(m));
        if (is_punct(peek(), ",")) {
          next();
          continue;
        }
        break;
      }
      expect_punct(";");
    }
    expect_punct("}");
    expect_punct(";");
    if (def->members.empty()) fail(def->loc, "struct '" + name + "' has no members");
    declare_scoped(def->scoped, def->loc);
    g_model.struct_by_name.emplace(def->scoped, def.get());
    file().structs.push_back(def.get());
    g_model.structs.push_back(std::move(def));
  }
};

std::string read_text(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  if (!in) throw std::runtime_error(p.string() + ": error: cannot read file");
  std::ostringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

// Parses a file once (and, first, what it includes). Returns its index, or -1 on error.
int parse_file(const fs::path& path, const std::string& display, bool input, std::vector<int>& stack) {
  std::error_code ec;
  const fs::path canonical = fs::weakly_canonical(path, ec);
  for (std::size_t i = 0; i < g_model.files.size(); ++i) {
    IdlFile& f = *g_model.files[i];
    if (f.path == canonical) {
      if (std::find(stack.begin(), stack.end(), static_cast<int>(i)) != stack.end())
        throw std::runtime_error(display + ": error: circular #include");
      if (input) f.input = true;
      return static_cast<int>(i);
    }
  }
  auto f = std::make_unique<IdlFile>();
  f->path = canonical;
  f->display = display;
  f->domain = canonical.stem().string();
  f->input = input;
  if (canonical.extension() != ".idl") throw std::runtime_error(display + ": error: expected a .idl file");
  for (const auto& other : g_model.files)
    if (other->domain == f->domain)
      throw std::runtime_error(display + ": error: two IDL files named '" + f->domain + ".idl' (" +
                               other->display + "); their generated headers would collide");
  const int index = static_cast<int>(g_model.files.size());
  g_model.files.push_back(std::move(f));
  stack.push_back(index);
  const std::string src = read_text(canonical);
  Parser parser(index, lex(src, display), stack);
  parser.run();
  stack.pop_back();
  return index;
}

// ---------------------------------------------------------------------------------------------
// Layout: plain / bounded, C++ layout and CDR layout

std::size_t align_up(std::size_t x, std::size_t a) { return (x + a - 1) / a * a; }

std::uint64_t element_count(const Member& m) {
  std::uint64_t n = 1;
  for (auto d : m.dims) n *= d;
  return n;
}

bool type_is_plain(const TypeRef& t) {
  switch (t.kind) {
    case TypeRef::Kind::Primitive: return true;
    case TypeRef::Kind::Struct: return t.def->plain;
    default: return false;
  }
}

// C++ size/alignment of one element of a member (plain types only).
std::pair<std::size_t, std::size_t> cpp_layout(const TypeRef& t) {
  if (t.kind == TypeRef::Kind::Primitive) return {prim_size(t.prim), prim_cpp_align(t.prim)};
  return {t.def->cpp_size, t.def->cpp_align};
}

// Walks the CDR layout of a plain type starting at `offset`; returns the offset after it.
// `cpp_base` is the C++ offset of the same element; every primitive's CDR offset is compared
// with its C++ offset, the first difference is recorded in `mismatch`.
struct Mismatch {
  std::string path;
  std::size_t cpp = 0;
  std::size_t cdr = 0;
};

std::size_t cdr_walk(const TypeRef& t, std::uint64_t count, std::size_t offset, std::size_t cpp_base,
                     const std::string& path, std::optional<Mismatch>& mismatch);

std::size_t cdr_walk_struct(const StructDef& s, std::size_t offset, std::size_t cpp_base, const std::string& path,
                            std::optional<Mismatch>& mismatch) {
  std::size_t cpp = 0;
  for (const Member& m : s.members) {
    const auto [size, align] = cpp_layout(m.type);
    cpp = align_up(cpp, align);
    offset = cdr_walk(m.type, element_count(m), offset, cpp_base + cpp, path + "." + m.name, mismatch);
    cpp += size * element_count(m);
  }
  return offset;
}

std::size_t cdr_walk(const TypeRef& t, std::uint64_t count, std::size_t offset, std::size_t cpp_base,
                     const std::string& path, std::optional<Mismatch>& mismatch) {
  if (t.kind == TypeRef::Kind::Primitive) {
    // fastcdr aligns a primitive array once, then writes the elements back to back
    // (size is a multiple of the alignment, so this equals per-element alignment).
    offset = align_up(offset, prim_cdr_align(t.prim));
    if (!mismatch && offset != cpp_base) mismatch = Mismatch{path, cpp_base, offset};
    return offset + prim_size(t.prim) * count;
  }
  // Nested struct (array): CDR has no alignment of its own for a struct, each member aligns.
  const std::size_t stride = t.def->cpp_size;
  for (std::uint64_t i = 0; i < count; ++i) {
    const std::string p = count > 1 ? path + "[" + std::to_string(i) + "]" : path;
    const std::size_t before = offset;
    offset = cdr_walk_struct(*t.def, offset, cpp_base + i * stride, p, mismatch);
    // Once the element lands where it lands in C++ and is as long, further elements repeat it.
    if (!mismatch && i > 0 && offset - before == stride && before == cpp_base + i * stride && before % 8 == 0 &&
        stride % 8 == 0) {
      offset += stride * (count - i - 1);
      break;
    }
  }
  return offset;
}

void compute_layouts() {
  for (const auto& up : g_model.structs) {
    StructDef& s = *up;
    s.plain = std::all_of(s.members.begin(), s.members.end(), [](const Member& m) { return type_is_plain(m.type); });
    s.bounded = true;  // unbounded strings and sequences are rejected by the parser
    if (!s.plain) continue;

    const std::string what = "plain struct " + s.scoped;
    bool ok = true;
    // Project rules first: no boolean; no padding at all in C++.
    std::size_t cpp = 0;
    std::size_t max_align = 1;
    for (const Member& m : s.members) {
      if (m.type.kind == TypeRef::Kind::Primitive && m.type.prim == Prim::Boolean) {
        report(m.loc, what + ": member '" + m.name + "' is boolean; use octet 0/1 in plain types (every byte "
                            "pattern must be a valid value)");
        ok = false;
      }
      const auto [size, align] = cpp_layout(m.type);
      max_align = std::max(max_align, align);
      const std::size_t at = align_up(cpp, align);
      if (at != cpp) {
        report(m.loc, what + ": " + std::to_string(at - cpp) + " byte(s) of C++ padding before member '" + m.name +
                          "' (offset " + std::to_string(cpp) + " -> " + std::to_string(at) +
                          "); order members by decreasing alignment (8, 4, 2, 1 bytes)");
        ok = false;
      }
      cpp = at + size * element_count(m);
    }
    s.cpp_align = max_align;
    s.cpp_size = align_up(cpp, max_align);
    if (s.cpp_size != cpp) {
      report(s.members.back().loc, what + ": " + std::to_string(s.cpp_size - cpp) +
                                       " byte(s) of trailing C++ padding after member '" + s.members.back().name +
                                       "' (sizeof " + std::to_string(s.cpp_size) + ", CDR size " +
                                       std::to_string(cpp) + "); add reserved octets");
      ok = false;
    }
    // CDR layout (payload offset 0) against the C++ layout.
    std::optional<Mismatch> mismatch;
    const std::size_t cdr_size = cdr_walk_struct(s, 0, 0, s.name, mismatch);
    if (mismatch) {
      // Name the top-level member the mismatching primitive belongs to.
      const std::string top = mismatch->path.substr(s.name.size() + 1);
      const std::string top_member = top.substr(0, top.find_first_of(".["));
      Location l = s.loc;
      for (const Member& m : s.members)
        if (m.name == top_member) l = m.loc;
      report(l, what + ": member '" + top + "': C++ layout differs from CDR layout (C++ offset " +
                    std::to_string(mismatch->cpp) + ", CDR offset " + std::to_string(mismatch->cdr) + ")");
      ok = false;
    } else if (cdr_size != s.cpp_size && ok) {
      report(s.loc, what + ": sizeof " + std::to_string(s.cpp_size) + " differs from the CDR size " +
                        std::to_string(cdr_size));
      ok = false;
    }
    if (ok && s.cpp_size % 8 != 0) {
      report(s.members.back().loc, what + ": size " + std::to_string(s.cpp_size) +
                                       " is not a multiple of 8; add reserved octets after member '" +
                                       s.members.back().name + "'");
    }
  }
}

// ---------------------------------------------------------------------------------------------
// Code generation

std::string ident_of(const std::string& scoped) {
  std::string r;
  for (std::size_t i = 0; i < scoped.size(); ++i) {
    if (scoped[i] == ':') {
      r += '_';
      ++i;
    } else {
      r += scoped[i];
    }
  }
  return r;
}

void write_file(const fs::path& path, const std::string& content) {
  // Always (re)written: the build system compares time stamps with the IDL files.
  const fs::path tmp = path.string() + ".tmp";
  {
    std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
    if (!out) throw std::runtime_error(path.string() + ": error: cannot write file");
    out << content;
    if (!out) throw std::runtime_error(path.string() + ": error: cannot write file");
  }
  fs::rename(tmp, path);
}

std::string banner(const std::string& from) {
  return "// Generated by lineup_idlgen from " + from + ". Do not edit.\n";
}

std::string generate_header(const IdlFile& f) {
  std::ostringstream o;
  o << banner(f.path.filename().string());
  o << "#pragma once\n\n";
  o << "#include \"" << f.domain << ".h\"\n\n";
  o << "#include <lineup/msg/type_info.hpp>\n";
  for (int inc : f.includes) o << "#include \"" << g_model.files[static_cast<std::size_t>(inc)]->domain << ".hpp\"\n";
  o << "\nnamespace lineup::msg {\n";
  for (const StructDef* s : f.structs) {
    o << "template <>\nconst TypeInfo& type_info<" << s->scoped << ">();";
    o << (s->plain ? "  // plain, " + std::to_string(s->cpp_size) + " bytes" : "  // bounded") << "\n";
  }
  o << "}  // namespace lineup::msg\n";
  return o.str();
}

const char* k_registry_prelude = R"(
#include <algorithm>
#include <array>
#include <charconv>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <string>
#include <string_view>
#include <system_error>
#include <vector>

namespace {

// ---- JSON printers of the primitive types

void put_escaped(std::string& out, const char* s, std::size_t n) {
  static constexpr char hex[] = "0123456789abcdef";
  out += '"';
  std::size_t i = 0;
  while (i < n) {
    const auto c = static_cast<unsigned char>(s[i]);
    if (c == '"' || c == '\\') {
      out += '\\';
      out += static_cast<char>(c);
      ++i;
    } else if (c < 0x20) {
      switch (c) {
        case '\n': out += "\\n"; break;
        case '\r': out += "\\r"; break;
        case '\t': out += "\\t"; break;
        case '\b': out += "\\b"; break;
        case '\f': out += "\\f"; break;
        default:
          out += "\\u00";
          out += hex[c >> 4];
          out += hex[c & 0xf];
      }
      ++i;
    } else if (c < 0x80) {
      out += static_cast<char>(c);
      ++i;
    } else {
      // Copy one well-formed UTF-8 sequence; anything else becomes U+FFFD, so the output is
      // valid JSON whatever the bytes are.
      std::size_t len = 0;
      std::uint32_t cp = 0;
      if (c >= 0xc2 && c <= 0xdf) {
        len = 2;
        cp = c & 0x1f;
      } else if (c >= 0xe0 && c <= 0xef) {
        len = 3;
        cp = c & 0x0f;
      } else if (c >= 0xf0 && c <= 0xf4) {
        len = 4;
        cp = c & 0x07;
      }
      bool ok = len != 0 && i + len <= n;
      for (std::size_t k = 1; ok && k < len; ++k) {
        const auto cc = static_cast<unsigned char>(s[i + k]);
        ok = (cc & 0xc0) == 0x80;
        cp = (cp << 6) | (cc & 0x3f);
      }
      if (ok) ok = !(len == 3 && (cp < 0x800 || (cp >= 0xd800 && cp <= 0xdfff))) && !(len == 4 && (cp < 0x10000 || cp > 0x10ffff));
      if (ok) {
        out.append(s + i, len);
        i += len;
      } else {
        out += "\xef\xbf\xbd";
        ++i;
      }
    }
  }
  out += '"';
}

template <class T>
void put_number(std::string& out, T v) {
  char buf[64];
  const auto r = std::to_chars(buf, buf + sizeof buf, v);
  out.append(buf, r.ptr);
}

template <class T>
void put_float(std::string& out, T v) {
  if (!std::isfinite(v)) {
    out += "null";
    return;
  }
  put_number(out, v);
}

[[maybe_unused]] void put(std::string& out, bool v) { out += v ? "true" : "false"; }
[[maybe_unused]] void put(std::string& out, char v) { put_escaped(out, &v, v == '\0' ? 0 : 1); }
[[maybe_unused]] void put(std::string& out, std::uint8_t v) { put_number(out, v); }
[[maybe_unused]] void put(std::string& out, std::int16_t v) { put_number(out, v); }
[[maybe_unused]] void put(std::string& out, std::uint16_t v) { put_number(out, v); }
[[maybe_unused]] void put(std::string& out, std::int32_t v) { put_number(out, v); }
[[maybe_unused]] void put(std::string& out, std::uint32_t v) { put_number(out, v); }
[[maybe_unused]] void put(std::string& out, std::int64_t v) { put_number(out, v); }
[[maybe_unused]] void put(std::string& out, std::uint64_t v) { put_number(out, v); }
[[maybe_unused]] void put(std::string& out, float v) { put_float(out, v); }
[[maybe_unused]] void put(std::string& out, double v) { put_float(out, v); }

// ---- containers (declared before the struct printers that use them)

template <std::size_t N>
void put(std::string& out, const eprosima::fastrtps::fixed_string<N>& s);
template <std::size_t N>
void put(std::string& out, const std::array<char, N>& a);
template <class T, std::size_t N>
void put(std::string& out, const std::array<T, N>& a);
template <class T>
void put(std::string& out, const std::vector<T>& v);
)";

const char* k_registry_containers = R"(
constexpr std::size_t k_max_full_array = 64;  // longer arrays are summarised
constexpr std::size_t k_summary_elements = 8;

template <class It>
void put_elements(std::string& out, It first, std::size_t n) {
  out += '[';
  for (std::size_t i = 0; i < n; ++i, ++first) {
    if (i != 0) out += ',';
    put(out, *first);
  }
  out += ']';
}

template <class It>
void put_range(std::string& out, It first, std::size_t n) {
  if (n <= k_max_full_array) {
    put_elements(out, first, n);
    return;
  }
  out += "{\"length\":";
  put_number(out, n);
  out += ",\"first\":";
  put_elements(out, first, k_summary_elements);
  out += '}';
}

template <std::size_t N>
void put(std::string& out, const eprosima::fastrtps::fixed_string<N>& s) {
  put_escaped(out, s.c_str(), s.size());
}

template <std::size_t N>
void put(std::string& out, const std::array<char, N>& a) {
  std::size_t n = 0;
  while (n < N && a[n] != '\0') ++n;
  put_escaped(out, a.data(), n);
}

template <class T, std::size_t N>
void put(std::string& out, const std::array<T, N>& a) {
  put_range(out, a.begin(), N);
}

template <class T>
void put(std::string& out, const std::vector<T>& v) {
  put_range(out, v.begin(), v.size());
}
)";

std::string generate_registry(const std::vector<const IdlFile*>& inputs) {
  std::vector<const StructDef*> all;
  for (const IdlFile* f : inputs)
    for (const StructDef* s : f->structs) all.push_back(s);
  std::vector<const StructDef*> sorted = all;
  std::sort(sorted.begin(), sorted.end(), [](const StructDef* a, const StructDef* b) { return a->scoped < b->scoped; });

  std::ostringstream o;
  o << banner("the contract's IDL files");
  o << "// The registry of the data contract: one TypeInfo per IDL struct.\n\n";
  for (const IdlFile* f : inputs) o << "#include \"" << f->domain << "PubSubTypes.h\"\n";
  o << "\n";
  for (const IdlFile* f : inputs) o << "#include \"" << f->domain << ".hpp\"\n";
  o << k_registry_prelude;
  o << "\n// ---- struct printers\n\n";
  for (const StructDef* s : all) o << "void put(std::string& out, const " << s->scoped << "& v);\n";
  o << k_registry_containers;
  o << "\n";
  for (const StructDef* s : all) {
    o << "void put(std::string& out, const " << s->scoped << "& v) {\n";
    bool first = true;
    for (const Member& m : s->members) {
      o << "  out += \"" << (first ? "{" : ",") << "\\\"" << m.name << "\\\":\";\n";
      o << "  put(out, v." << m.name << "());\n";
      first = false;
    }
    o << "  out += '}';\n}\n\n";
  }

  o << "// ---- layout checks: the generator's CDR layout of every plain struct equals its C++ layout\n\n";
  for (const StructDef* s : all) {
    if (!s->plain) continue;
    const IdlFile& f = *g_model.files[static_cast<std::size_t>(s->file)];
    o << "static_assert(sizeof(" << s->scoped << ") == " << s->cpp_size << ", \"" << s->scoped << " ("
      << f.path.filename().string() << "): C++ layout differs from the CDR layout computed by lineup_idlgen\");\n";
  }

  o << "\n// ---- type infos\n\n";
  for (const StructDef* s : all) {
    const std::string id = ident_of(s->scoped);
    o << "eprosima::fastdds::dds::TopicDataType* type_support_" << id << "() { return new " << s->scoped
      << "PubSubType(); }\n";
    o << "void* create_" << id << "() { return new " << s->scoped << "(); }\n";
    o << "void destroy_" << id << "(void* p) { delete static_cast<" << s->scoped << "*>(p); }\n";
    o << "void to_json_" << id << "(const void* p, std::string& out) { put(out, *static_cast<const " << s->scoped
      << "*>(p)); }\n";
    o << "constexpr lineup::msg::TypeInfo k_" << id << "{\"" << s->scoped << "\", sizeof(" << s->scoped << "), "
      << (s->plain ? "true" : "false") << ", " << (s->bounded ? "true" : "false") << ", &type_support_" << id
      << ", &create_" << id << ", &destroy_" << id << ", &to_json_" << id << "};\n\n";
  }
  o << "constexpr std::array<const lineup::msg::TypeInfo*, " << sorted.size() << "> k_all_types{{\n";
  for (const StructDef* s : sorted) o << "    &k_" << ident_of(s->scoped) << ",\n";
  o << "}};\n\n";
  o << "}  // namespace\n\n";
  o << "namespace lineup::msg {\n\n";
  for (const StructDef* s : all)
    o << "template <>\nconst TypeInfo& type_info<" << s->scoped << ">() {\n  return k_" << ident_of(s->scoped)
      << ";\n}\n\n";
  o << R"(std::span<const TypeInfo* const> all_types() { return k_all_types; }

const TypeInfo* find_type(std::string_view name) {
  const auto it = std::lower_bound(k_all_types.begin(), k_all_types.end(), name,
                                   [](const TypeInfo* t, std::string_view n) { return t->name < n; });
  return it != k_all_types.end() && (*it)->name == name ? *it : nullptr;
}

}  // namespace lineup::msg
)";
  return o.str();
}

int usage() {
  std::cerr << "usage: lineup_idlgen -o <outdir> [-I <dir>]... <file.idl>...\n";
  return 2;
}

}  // namespace

int main(int argc, char** argv) {
  fs::path outdir;
  std::vector<std::string> inputs;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "-o" && i + 1 < argc) {
      outdir = argv[++i];
    } else if (a == "-I" && i + 1 < argc) {
      g_model.include_dirs.emplace_back(argv[++i]);
    } else if (a.rfind("-I", 0) == 0 && a.size() > 2) {
      g_model.include_dirs.emplace_back(a.substr(2));
    } else if (!a.empty() && a[0] == '-') {
      return usage();
    } else {
      inputs.push_back(a);
    }
  }
  if (outdir.empty() || inputs.empty()) return usage();

  bool failed = false;
  for (const auto& in : inputs) {
    std::vector<int> stack;
    try {
      parse_file(in, in, true, stack);
    } catch (const std::exception& e) {
      std::cerr << e.what() << "\n";
      failed = true;
      break;  // later files would only report follow-up errors
    }
  }
  if (failed) return 1;

  std::vector<const IdlFile*> input_files;
  for (const auto& f : g_model.files) {
    if (!f->input) {
      std::cerr << f->display << ": error: included file is not among the inputs; pass it to lineup_idlgen "
                                 "(and fastddsgen) as well, so that its types are registered\n";
      failed = true;
    }
    input_files.push_back(f.get());
  }
  if (failed) return 1;

  compute_layouts();
  if (!g_errors.empty()) {
    for (const auto& e : g_errors) std::cerr << e << "\n";
    std::cerr << "lineup_idlgen: " << g_errors.size() << " error(s); see the layout rules in common.idl\n";
    return 1;
  }

  try {
    fs::create_directories(outdir);
    // Order: as given on the command line (the registry's includes follow it).
    std::vector<const IdlFile*> ordered;
    for (const auto& in : inputs) {
      std::error_code ec;
      const fs::path c = fs::weakly_canonical(in, ec);
      for (const IdlFile* f : input_files)
        if (f->path == c && std::find(ordered.begin(), ordered.end(), f) == ordered.end()) ordered.push_back(f);
    }
    for (const IdlFile* f : ordered) write_file(outdir / (f->domain + ".hpp"), generate_header(*f));
    write_file(outdir / "registry.cpp", generate_registry(ordered));
  } catch (const std::exception& e) {
    std::cerr << e.what() << "\n";
    return 1;
  }
  return 0;
}
