#include "app/config/validate.hpp"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <set>
#include <sstream>

namespace forcelab::app {

std::string ConfigError::str() const {
  if (!whole.empty()) return oneLine(whole);
  std::string s = file.empty() ? std::string("<input>") : file;
  if (line > 0) s += ":" + std::to_string(line);
  s += ": ";
  if (!key.empty()) s += "key '" + key + "': ";
  s += message;
  return oneLine(s);
}

std::string oneLine(const std::string& s) {
  // Control characters quoted from the input are escaped, so a message stays one line.
  std::string out;
  out.reserve(s.size());
  for (const char c : s) {
    const auto u = static_cast<unsigned char>(c);
    if (c == '\n') {
      out += "\\n";
    } else if (c == '\r') {
      out += "\\r";
    } else if (u < 0x20 || u == 0x7f) {
      char buf[8];
      std::snprintf(buf, sizeof buf, "\\x%02x", u);
      out += buf;
    } else {
      out += c;
    }
  }
  return out;
}

std::string utf8Escaped(std::string_view s) {
  std::string out;
  out.reserve(s.size());
  std::size_t i = 0;
  while (i < s.size()) {
    const auto b = static_cast<unsigned char>(s[i]);
    // The length of a well-formed sequence starting here (Unicode 15, table 3-7), or 0.
    std::size_t len = 0;
    auto cont = [&](std::size_t k, unsigned lo = 0x80, unsigned hi = 0xBF) {
      if (i + k >= s.size()) return false;
      const auto c = static_cast<unsigned char>(s[i + k]);
      return c >= lo && c <= hi;
    };
    if (b < 0x80) {
      len = 1;
    } else if (b >= 0xC2 && b <= 0xDF) {
      len = cont(1) ? 2 : 0;
    } else if (b >= 0xE0 && b <= 0xEF) {
      const unsigned lo = b == 0xE0 ? 0xA0 : 0x80, hi = b == 0xED ? 0x9F : 0xBF;
      len = cont(1, lo, hi) && cont(2) ? 3 : 0;
    } else if (b >= 0xF0 && b <= 0xF4) {
      const unsigned lo = b == 0xF0 ? 0x90 : 0x80, hi = b == 0xF4 ? 0x8F : 0xBF;
      len = cont(1, lo, hi) && cont(2) && cont(3) ? 4 : 0;
    }
    if (len == 0) {
      char buf[8];
      std::snprintf(buf, sizeof buf, "\\x%02x", b);
      out += buf;
      ++i;
    } else {
      out.append(s.substr(i, len));
      i += len;
    }
  }
  return out;
}

std::optional<std::string> readConfigFile(const std::string& path, std::size_t max_bytes,
                                          std::string_view what, ConfigError& err) {
  err = ConfigError{};
  err.file = path;
  const std::string role(what);
  struct stat st {};
  if (path.empty()) {
    err.message = "found an empty file name; allowed a path to a " + role + " file";
    return std::nullopt;
  }
  if (::stat(path.c_str(), &st) != 0) {
    err.message = std::string("found no file there (") + std::strerror(errno) +
                  "); allowed a path to an existing " + role + " file";
    return std::nullopt;
  }
  if (!S_ISREG(st.st_mode)) {
    err.message = std::string("found ") +
                  (S_ISDIR(st.st_mode)    ? "a folder"
                   : S_ISFIFO(st.st_mode) ? "a FIFO"
                   : S_ISCHR(st.st_mode)  ? "a character device"
                   : S_ISBLK(st.st_mode)  ? "a block device"
                   : S_ISSOCK(st.st_mode) ? "a socket"
                                          : "a special file") +
                  "; allowed a regular " + role + " file";
    return std::nullopt;
  }
  if (static_cast<std::size_t>(st.st_size) > max_bytes) {
    err.message = "found a file of " + std::to_string(st.st_size) + " bytes; allowed a " + role +
                  " file of at most " + std::to_string(max_bytes) + " bytes";
    return std::nullopt;
  }
  // O_NONBLOCK: should the path have become a FIFO since stat(), open() does not wait for a
  // writer; fstat() then checks what was actually opened.
  const int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC | O_NONBLOCK | O_NOCTTY);
  if (fd < 0) {
    err.message = std::string("found a file that cannot be opened (") + std::strerror(errno) +
                  "); allowed a readable " + role + " file";
    return std::nullopt;
  }
  struct stat fst {};
  if (::fstat(fd, &fst) != 0 || !S_ISREG(fst.st_mode)) {
    ::close(fd);
    err.message = "found a file that changed into a special file while opened; allowed a regular " +
                  role + " file";
    return std::nullopt;
  }
  // Sized from stat() (one more byte shows growth), grown up to one byte past the limit.
  std::string text(std::min(static_cast<std::size_t>(st.st_size), max_bytes) + 1, '\0');
  std::size_t n = 0;
  for (;;) {
    if (n == text.size()) {
      if (text.size() > max_bytes) break;
      text.resize(std::min(text.size() * 2, max_bytes + 1));
    }
    const ssize_t r = ::read(fd, text.data() + n, text.size() - n);
    if (r < 0 && errno == EINTR) continue;
    if (r < 0) {
      const int e = errno;
      ::close(fd);
      err.message = std::string("found a file that cannot be read (") + std::strerror(e) +
                    "); allowed a readable " + role + " file";
      return std::nullopt;
    }
    if (r == 0) break;
    n += static_cast<std::size_t>(r);
  }
  ::close(fd);
  if (n > max_bytes) {  // grew while we read it
    err.message = "found a file of more than " + std::to_string(max_bytes) + " bytes; allowed a " +
                  role + " file of at most " + std::to_string(max_bytes) + " bytes";
    return std::nullopt;
  }
  text.resize(n);
  return text;
}

namespace cfg {

std::string shorten(std::string s) {
  for (char& c : s)
    if (c == '\n' || c == '\r' || c == '\t') c = ' ';
  if (s.size() > 40) s = s.substr(0, 37) + "...";
  return s;
}

/// What a node is, for "found X".
std::string found(const YAML::Node& n) {
  switch (n.Type()) {
    case YAML::NodeType::Scalar:
      return n.Scalar().empty() ? std::string("an empty string") : shorten(n.Scalar());
    case YAML::NodeType::Sequence:
      return "a list of " + std::to_string(n.size()) + (n.size() == 1 ? " item" : " items");
    case YAML::NodeType::Map:
      return "a map";
    case YAML::NodeType::Null:
      return "nothing (null)";
    default:
      return "an undefined value";
  }
}

bool parseDouble(const std::string& text, double& out) {
  std::string_view s(text);
  while (!s.empty() && (s.front() == ' ')) s.remove_prefix(1);
  while (!s.empty() && (s.back() == ' ')) s.remove_suffix(1);
  if (s == ".nan" || s == ".NaN" || s == ".NAN") {
    out = std::numeric_limits<double>::quiet_NaN();
    return true;
  }
  bool neg = false;
  if (!s.empty() && (s.front() == '+' || s.front() == '-')) {
    neg = s.front() == '-';
    s.remove_prefix(1);
  }
  if (s == ".inf" || s == ".Inf" || s == ".INF") {
    out = neg ? -kInf : kInf;
    return true;
  }
  if (s.empty() || s.front() == '+' || s.front() == '-') return false;
  double v = 0;
  const auto r = std::from_chars(s.data(), s.data() + s.size(), v, std::chars_format::general);
  if (r.ec == std::errc::result_out_of_range) {
    out = neg ? -kInf : kInf;  // rejected as non-finite by the caller
    return r.ptr == s.data() + s.size();
  }
  if (r.ec != std::errc() || r.ptr != s.data() + s.size()) return false;
  out = neg ? -v : v;
  return true;
}

bool parseInt(const std::string& text, long long& out) {
  std::string_view s(text);
  if (!s.empty() && s.front() == '+') s.remove_prefix(1);
  if (s.empty()) return false;
  const auto r = std::from_chars(s.data(), s.data() + s.size(), out);
  return r.ec == std::errc() && r.ptr == s.data() + s.size();
}

double number(const Val& v, const Range& r) {
  if (!v.node.IsScalar()) v.fail(found(v.node), r.str());
  double x = 0;
  if (!parseDouble(v.node.Scalar(), x)) v.fail(found(v.node), r.str());
  if (!r.contains(x)) v.fail(found(v.node), r.str());
  return x;
}

long long integer(const Val& v, const Range& r) {
  if (!v.node.IsScalar()) v.fail(found(v.node), r.str(true));
  long long x = 0;
  if (!parseInt(v.node.Scalar(), x)) v.fail(found(v.node), r.str(true));
  if (!r.contains(static_cast<double>(x))) v.fail(found(v.node), r.str(true));
  // Above 2^53 the conversion to double may round onto a bound: compare with the whole bounds too.
  constexpr double kLl = 9.2e18;  // inside long long's range
  if (std::isfinite(r.hi) && std::fabs(r.hi) < kLl && x > static_cast<long long>(std::floor(r.hi)))
    v.fail(found(v.node), r.str(true));
  if (std::isfinite(r.lo) && std::fabs(r.lo) < kLl && x < static_cast<long long>(std::ceil(r.lo)))
    v.fail(found(v.node), r.str(true));
  return x;
}

bool boolean(const Val& v) {
  bool b = false;
  if (!v.node.IsScalar() || !YAML::convert<bool>::decode(v.node, b))
    v.fail(found(v.node), "true or false");
  return b;
}

std::string text(const Val& v, std::string_view allowed) {
  if (!v.node.IsScalar() || v.node.Scalar().empty()) v.fail(found(v.node), std::string(allowed));
  return v.node.Scalar();
}

/// A list of exactly n numbers (n <= kMaxJoints; "one per joint" in messages when `per_joint`);
/// with `scalar_fills`, a single number fills all n.
control::VecJ vecN(const Val& v, int n, const Range& r, bool scalar_fills, bool per_joint) {
  control::VecJ out(n);
  const std::string what = per_joint ? " (one per joint of the arm)" : "";
  const std::string allowed = (scalar_fills ? std::string("a number or ") : std::string()) +
                              "a list of " + std::to_string(n) + " numbers" + what + ", each " +
                              r.str();
  if (scalar_fills && v.node.IsScalar()) {
    out.setConstant(number(v, r));
    return out;
  }
  if (!v.node.IsSequence() || v.node.size() != static_cast<std::size_t>(n))
    v.fail(found(v.node), allowed);
  for (int i = 0; i < n; ++i) out[i] = number(v.at(static_cast<std::size_t>(i)), r);
  return out;
}

/// Walks a map, rejecting unknown and repeated keys; calls `fn(name, value)` for each entry.
void forEach(const Val& m, std::initializer_list<std::string_view> allowed,
             const std::function<void(const std::string&, const Val&)>& fn) {
  forEach(m, std::span<const std::string_view>(allowed.begin(), allowed.size()), fn);
}

void forEach(const Val& m, std::span<const std::string_view> allowed,
             const std::function<void(const std::string&, const Val&)>& fn) {
  std::string list;
  for (auto a : allowed) list += (list.empty() ? "" : ", ") + std::string(a);
  if (m.node.IsNull()) return;  // "rates:" with nothing: every default
  if (!m.node.IsMap()) m.fail(found(m.node), "a map with keys " + list);
  std::set<std::string> seen;
  for (auto it = m.node.begin(); it != m.node.end(); ++it) {
    const YAML::Node k = it->first;
    const int kl = lineOf(k, m.line());
    const std::string prefix = m.key.empty() ? "" : m.key + ".";
    if (!k.IsScalar())
      throw Fail{m.key, kl, "found a key that is " + found(k) + "; allowed one of " + list};
    const std::string name = k.Scalar();
    bool known = false;
    for (auto a : allowed) known = known || a == name;
    if (!known)
      throw Fail{prefix + shorten(name), kl, "found an unknown key; allowed one of " + list};
    if (!seen.insert(name).second)
      throw Fail{prefix + name, kl, "found the key a second time; allowed once"};
    fn(name, Val{it->second, prefix + name, kl});
  }
}
/// Rough pre-check so hostile input cannot make yaml-cpp recurse deeply: the deepest nesting of
/// flow collections and of block sequence dashes on one line.
int nestingDepth(const std::string& text) {
  int depth = 0, max_depth = 0;
  char quote = 0;
  bool comment = false;
  for (std::size_t i = 0; i < text.size(); ++i) {
    const char c = text[i];
    if (c == '\n') {
      comment = false;
      if (quote == 0) continue;
    }
    if (comment) continue;
    if (quote) {
      if (c == quote) quote = 0;
      continue;
    }
    if (c == '#') {
      comment = true;
    } else if (c == '"' || c == '\'') {
      quote = c;
    } else if (c == '[' || c == '{') {
      max_depth = std::max(max_depth, ++depth);
    } else if (c == ']' || c == '}') {
      depth = std::max(0, depth - 1);
    }
  }
  // Leading whitespace is bounded by the line length, and block nesting needs indentation, except
  // for compact "- - - x" sequences: count dashes at the start of each line.
  int dashes_max = 0;
  std::size_t i = 0;
  while (i < text.size()) {
    int dashes = 0;
    std::size_t j = i;
    while (j < text.size() && text[j] != '\n') {
      if (text[j] == '-' && j + 1 < text.size() && (text[j + 1] == ' ' || text[j + 1] == '\t')) {
        ++dashes;
        j += 2;
      } else if (text[j] == ' ' || text[j] == '\t') {
        ++j;
      } else {
        break;
      }
    }
    dashes_max = std::max(dashes_max, dashes);
    while (j < text.size() && text[j] != '\n') ++j;
    i = j + 1;
  }
  return std::max(max_depth, dashes_max);
}

int xmlNestingDepth(std::string_view text, int stop_at) { return xmlOutline(text, stop_at).depth; }

XmlOutline xmlOutline(std::string_view text, int stop_at, std::string_view counted) {
  XmlOutline out;
  int depth = 0;
  std::size_t i = 0;
  const std::size_t n = text.size();
  auto skipPast = [&](std::string_view end) {
    const std::size_t k = text.find(end, i);
    i = k == std::string_view::npos ? n : k + end.size();
  };
  auto nameAt = [&](std::size_t k) {
    std::size_t e = k;
    while (e < n && text[e] != '>' && text[e] != '/' && text[e] != ' ' && text[e] != '\t' &&
           text[e] != '\n' && text[e] != '\r')
      ++e;
    return text.substr(k, e - k);
  };
  while (i < n && out.depth <= stop_at) {
    const std::size_t lt = text.find('<', i);
    if (lt == std::string_view::npos) break;
    i = lt + 1;
    const std::string_view rest = text.substr(i);
    if (rest.substr(0, 3) == "!--") {
      skipPast("-->");
    } else if (rest.substr(0, 8) == "![CDATA[") {
      skipPast("]]>");
    } else if (!rest.empty() && (rest[0] == '?' || rest[0] == '!')) {
      skipPast(">");  // <?xml ...?>, <!DOCTYPE ...> (an internal subset's brackets are not nesting)
    } else if (!rest.empty() && rest[0] == '/') {
      depth = std::max(0, depth - 1);
      skipPast(">");
    } else {
      // A start tag: its name, then to its '>' outside quoted attribute values; "/>" closes it.
      const std::string_view name = nameAt(i);
      if (depth == 0) {
        if (out.top_elements == 0) out.first_top = std::string(name);
        ++out.top_elements;
      }
      if (!counted.empty() && name == counted) ++out.counted;
      char quote = 0;
      bool self_closing = false;
      while (i < n) {
        const char c = text[i++];
        if (quote) {
          if (c == quote) quote = 0;
        } else if (c == '"' || c == '\'') {
          quote = c;
        } else if (c == '>') {
          self_closing = i >= 2 && text[i - 2] == '/';
          break;
        }
      }
      if (!self_closing) out.depth = std::max(out.depth, ++depth);
    }
  }
  return out;
}

}  // namespace cfg
}  // namespace forcelab::app
