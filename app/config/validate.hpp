// The validation toolkit every configuration file of forcelab goes through: the scenario, the
// gamepad mapping and the virtual-gamepad script. One error type, one way to say "found X; allowed
// Y" with the file, the dotted key and the line, one set of checks for numbers, ranges, lists and
// maps (unknown and repeated keys are errors), and one way to read a file (regular files only,
// size-limited, never a FIFO or a device); YAML text comes through app/config/yaml_load.hpp.
#pragma once

#include <yaml-cpp/yaml.h>

#include <cmath>
#include <cstddef>
#include <cstdio>
#include <functional>
#include <initializer_list>
#include <limits>
#include <optional>
#include <span>
#include <string>
#include <string_view>

#include "app/config/yaml_load.hpp"
#include "control/model/types.hpp"

namespace forcelab::app {

/// One problem in a configuration file.
struct ConfigError {
  std::string file, key;
  int line = 0;         // 1-based; 0 when unknown
  std::string message;  // "found X; allowed Y"
  std::string whole;    // a complete message from elsewhere (the URDF loader's), used as is
  /// One line for stderr: "FILE:LINE: key 'KEY': MESSAGE".
  [[nodiscard]] std::string str() const;
};

/// `s` with control characters escaped (\n, \r, \xNN): messages that quote input stay one line.
std::string oneLine(const std::string& s);

/// `s` as valid UTF-8: every byte that does not belong to a well-formed UTF-8 sequence (a Latin-1
/// file name, a truncated sequence, an overlong form, a surrogate) written as the text "\xNN".
/// Every string that reaches a JSON file goes through it (JSON holds Unicode text only, and
/// nlohmann::json::dump throws on anything else).
std::string utf8Escaped(std::string_view s);

/// Reads a whole file that must be a regular file of at most `max_bytes` (checked before reading:
/// a FIFO, a device such as /dev/zero or a folder is refused without blocking). `what` names the
/// file's role in messages ("scenario", "gamepad mapping"). On failure: nullopt and `err`.
std::optional<std::string> readConfigFile(const std::string& path, std::size_t max_bytes,
                                          std::string_view what, ConfigError& err);

namespace cfg {

constexpr double kInf = std::numeric_limits<double>::infinity();

/// Thrown inside a parser only; the parser's entry point turns it into the ConfigError.
struct Fail {
  std::string key;
  int line;
  std::string message;
  std::string whole = {};
};

/// An interval of accepted numbers and how to say it.
struct Range {
  double lo = -kInf, hi = kInf;
  bool lo_open = false, hi_open = false;
  std::string_view unit;

  [[nodiscard]] bool contains(double v) const {
    if (!std::isfinite(v)) return false;
    if (lo_open ? !(v > lo) : !(v >= lo)) return false;
    if (hi_open ? !(v < hi) : !(v <= hi)) return false;
    return true;
  }
  /// The interval alone, for tables: "[10, 20000] Hz", "(0, 2]", "integer >= 0".
  [[nodiscard]] std::string interval(bool integer = false) const {
    auto num = [](std::string& out, double v) {
      char buf[32];
      std::snprintf(buf, sizeof buf, "%g", v);
      out.append(buf);
    };
    std::string s = integer ? "integer " : "";
    if (std::isinf(lo) && std::isinf(hi)) {
      s.append("finite");
    } else if (std::isinf(hi)) {
      s.append(lo_open ? "> " : ">= ");
      num(s, lo);
    } else if (std::isinf(lo)) {
      s.append(hi_open ? "< " : "<= ");
      num(s, hi);
    } else {
      if (integer) s.append("in ");
      s.append(lo_open ? "(" : "[");
      num(s, lo);
      s.append(", ");
      num(s, hi);
      s.append(hi_open ? ")" : "]");
    }
    if (!unit.empty()) s.append(" ").append(unit);
    return s;
  }
  [[nodiscard]] std::string str(bool integer = false) const {
    std::string s = integer ? "an integer" : "a number";
    auto num = [](double v) {
      char buf[32];
      std::snprintf(buf, sizeof buf, "%g", v);
      return std::string(buf);
    };
    if (std::isinf(lo) && std::isinf(hi)) {
      s = integer ? "a finite integer" : "a finite number";
    } else if (std::isinf(hi)) {
      s += (lo_open ? " > " : " >= ") + num(lo);
    } else if (std::isinf(lo)) {
      s += (hi_open ? " < " : " <= ") + num(hi);
    } else {
      s += std::string(" in ") + (lo_open ? "(" : "[") + num(lo) + ", " + num(hi) +
           (hi_open ? ")" : "]");
    }
    if (!unit.empty()) s += " " + std::string(unit);
    return s;
  }
};

constexpr Range closed(double lo, double hi, std::string_view unit = {}) {
  return {lo, hi, false, false, unit};
}
constexpr Range positive(double hi, std::string_view unit = {}) {
  return {0, hi, true, false, unit};
}

/// `s` on one line and at most 40 characters, for quoting input.
std::string shorten(std::string s);
/// What a node is, for "found X".
std::string found(const YAML::Node& n);

/// A value with its dotted key path and a line to fall back on (the key's).
struct Val {
  YAML::Node node;
  std::string key;
  int key_line = 0;
  Val(YAML::Node n, std::string k, int kl) : node(std::move(n)), key(std::move(k)), key_line(kl) {}
  Val(const Val&) = default;
  /// Rebinds (YAML::Node's own operator= would overwrite the referenced node's value in the tree).
  Val& operator=(const Val& o) {
    node.reset(o.node);
    key = o.key;
    key_line = o.key_line;
    return *this;
  }
  [[nodiscard]] int line() const { return lineOf(node, key_line); }
  [[noreturn]] void fail(const std::string& msg) const { throw Fail{key, line(), msg}; }
  [[noreturn]] void fail(const std::string& what, const std::string& allowed) const {
    fail("found " + what + "; allowed " + allowed);
  }
  Val at(std::size_t i) const { return Val{node[i], key + "[" + std::to_string(i) + "]", line()}; }
};

/// Number syntax of YAML (decimal, exponent, .inf, .nan), strictly: the whole text.
bool parseDouble(const std::string& text, double& out);
bool parseInt(const std::string& text, long long& out);

double number(const Val& v, const Range& r);
long long integer(const Val& v, const Range& r);
bool boolean(const Val& v);
/// A non-empty scalar.
std::string text(const Val& v, std::string_view allowed);

/// A list of exactly N numbers; with `scalar_fills`, a single number fills all N.
template <int N>
Eigen::Matrix<double, N, 1> vec(const Val& v, const Range& r, bool scalar_fills) {
  Eigen::Matrix<double, N, 1> out;
  const std::string allowed = (scalar_fills ? std::string("a number or ") : std::string()) +
                              "a list of " + std::to_string(N) + " numbers, each " + r.str();
  if (scalar_fills && v.node.IsScalar()) {
    out.setConstant(number(v, r));
    return out;
  }
  if (!v.node.IsSequence() || v.node.size() != static_cast<std::size_t>(N))
    v.fail(found(v.node), allowed);
  for (int i = 0; i < N; ++i) out[i] = number(v.at(static_cast<std::size_t>(i)), r);
  return out;
}
/// A list of exactly n numbers (n <= kMaxJoints; "one per joint" in messages when `per_joint`);
/// with `scalar_fills`, a single number fills all n.
control::VecJ vecN(const Val& v, int n, const Range& r, bool scalar_fills, bool per_joint);

/// Walks a map, rejecting unknown and repeated keys; calls `fn(name, value)` for each entry. A
/// null value ("rates:" with nothing) calls nothing (every default).
void forEach(const Val& m, std::initializer_list<std::string_view> allowed,
             const std::function<void(const std::string&, const Val&)>& fn);
/// The same with the allowed names in a list made at run time (the key table's sections).
void forEach(const Val& m, std::span<const std::string_view> allowed,
             const std::function<void(const std::string&, const Val&)>& fn);

/// The deepest nesting of flow collections and of block sequence dashes on one line: a rough
/// pre-check so hostile input cannot make yaml-cpp recurse deeply.
int nestingDepth(const std::string& text);

/// The deepest nesting of XML elements (comments, CDATA, processing instructions, declarations and
/// quoted attribute values skipped; an unclosed construct counts to the end of the text): the same
/// pre-check for XML parsers that recurse per element (TinyXML under urdfdom). Stops counting once
/// past `stop_at` (the caller's limit), so hostile input costs one pass at most.
int xmlNestingDepth(std::string_view text, int stop_at);

/// What the same one pass finds of an XML document's shape, before a parser sees it: the deepest
/// nesting, the elements at the top level (and the name of the first), and how many elements of
/// `counted` (a name, such as "link") there are at any depth.
struct XmlOutline {
  int depth = 0;          // counted up to the pass's stop_at, as xmlNestingDepth
  int top_elements = 0;   // elements at depth 1 (a document has one: the root)
  std::string first_top;  // the first one's name
  long long counted = 0;  // elements named `counted`
};
XmlOutline xmlOutline(std::string_view text, int stop_at, std::string_view counted = {});

}  // namespace cfg
}  // namespace forcelab::app
