#include "app/config/overrides.hpp"

#include <cctype>
#include <charconv>

#include "app/config/scenario.hpp"

namespace forcelab::app {

namespace {

/// One step of a key: a map key and the list indices after it (`Kv[2]` is {"Kv", {2}}).
struct Segment {
  std::string name;
  std::vector<std::size_t> index;
};

constexpr const char* kKeySyntax =
    "a dotted scenario key with list indices, such as surface.stiffness or "
    "controller.gains.Kv[2]";

bool isNameChar(char c) { return std::isalnum(static_cast<unsigned char>(c)) != 0 || c == '_'; }

/// Splits a key into segments; false on bad syntax. An index is decimal digits (leading zeros
/// read as the same index: the canonical key has none).
bool splitKey(const std::string& key, std::vector<Segment>& out) {
  out.clear();
  std::size_t i = 0;
  while (true) {
    Segment s;
    while (i < key.size() && isNameChar(key[i])) s.name += key[i++];
    if (s.name.empty()) return false;
    while (i < key.size() && key[i] == '[') {
      ++i;
      std::size_t v = 0;
      if (i >= key.size() || key[i] < '0' || key[i] > '9') return false;  // no sign, no space
      const auto r = std::from_chars(key.data() + i, key.data() + key.size(), v);
      if (r.ec != std::errc() || r.ptr == key.data() + i) return false;
      i = static_cast<std::size_t>(r.ptr - key.data());
      if (i >= key.size() || key[i] != ']') return false;
      ++i;
      s.index.push_back(v);
    }
    out.push_back(std::move(s));
    if (i == key.size()) return true;
    if (key[i] != '.') return false;
    ++i;
  }
}

/// The key as segments say it: "arm.q0[00]" is "arm.q0[0]".
std::string canonical(const std::vector<Segment>& segs) {
  std::string k;
  for (const Segment& s : segs) {
    if (!k.empty()) k += '.';
    k += s.name;
    for (const std::size_t i : s.index) {
      k += '[';  // appended piece by piece: GCC 12 warns (-Wrestrict) on "[" + to_string(i)
      k += std::to_string(i);
      k += ']';
    }
  }
  return k;
}

std::string trim(const std::string& s) {
  std::size_t a = 0, b = s.size();
  while (a < b && std::isspace(static_cast<unsigned char>(s[a]))) ++a;
  while (b > a && std::isspace(static_cast<unsigned char>(s[b - 1]))) --b;
  return s.substr(a, b - a);
}

struct Failure {
  std::string key, message;
};

/// The effective controller type of a tree (the parser's default when absent).
std::string typeIn(const YAML::Node& root) {
  // A const lookup of a missing key gives an invalid node: test it before asking its type.
  if (root.IsMap()) {
    if (const YAML::Node c = root["controller"]; c && c.IsMap()) {
      if (const YAML::Node t = c["type"]; t && t.IsScalar()) return t.Scalar();
    }
  }
  return std::string(kDefaultStrategy);
}

/// The controller type an override sets, if it sets one.
std::optional<std::string> typeSetBy(const Override& o, const YAML::Node& value) {
  if (o.key == "controller.type" && value.IsScalar()) return value.Scalar();
  if (o.key == "controller" && value.IsMap()) {
    if (const YAML::Node t = value["type"]; t && t.IsScalar()) return t.Scalar();
  }
  return std::nullopt;
}

/// The replay rule: the original strategy's gains go (see the header).
void dropOriginalTuning(YAML::Node& root, bool keep_events) {
  const YAML::Node& view = root;  // const lookups: nothing is created
  if (!view.IsMap()) return;
  if (YAML::Node c = view["controller"]; c && c.IsMap() && c["gains"]) c.remove("gains");
  if (keep_events) return;
  const YAML::Node events = view["events"];
  if (!events || !events.IsSequence()) return;
  YAML::Node kept(YAML::NodeType::Sequence);
  bool switched = false;
  for (std::size_t i = 0; i < events.size(); ++i) {
    YAML::Node e = events[i];
    if (!switched && e.IsMap()) {
      if (e["controller"]) {
        switched = true;
      } else if (e["gains"]) {
        e.remove("gains");
        bool only_time = true;  // nothing left but when it happens: the event goes
        for (auto it = e.begin(); it != e.end(); ++it)
          only_time = only_time && it->first.IsScalar() && it->first.Scalar() == "t";
        if (only_time) continue;
      }
    }
    kept.push_back(e);
  }
  root["events"] = kept;
}

std::string indexed(const std::string& key, std::size_t i) {
  std::string s = key;
  s += '[';
  s += std::to_string(i);
  s += ']';
  return s;
}

/// Sets `value` at the key of `o` in `root`.
void setAt(YAML::Node& root, const Override& o, const YAML::Node& value, const ListOf& list_of) {
  std::vector<Segment> segs;
  if (!splitKey(o.key, segs))
    throw Failure{o.key, std::string("found a malformed key; allowed ") + kKeySyntax};
  YAML::Node cur;
  cur.reset(root);
  std::string path;
  for (std::size_t si = 0; si < segs.size(); ++si) {
    const Segment& s = segs[si];
    if (!cur.IsMap()) {
      if (cur.IsDefined() && !cur.IsNull())
        throw Failure{path, "found " + cfg::found(cur) + ", which has no key '" + s.name +
                                "'; allowed a key of a map"};
      cur = YAML::Node(YAML::NodeType::Map);  // absent or null: becomes a map, as in the file
    }
    path += (path.empty() ? "" : ".") + s.name;
    YAML::Node child = cur[s.name];
    cur.reset(child);
    for (std::size_t k = 0; k < s.index.size(); ++k) {
      const std::size_t i = s.index[k];
      const bool last = si + 1 == segs.size() && k + 1 == s.index.size();
      if (!cur.IsSequence()) {
        if (cur.IsMap() || !last)
          throw Failure{path, "found " +
                                  (cur.IsDefined() ? cfg::found(cur) : std::string("no list")) +
                                  " where an index [" + std::to_string(i) +
                                  "] needs a list; allowed an index into a list"};
        // A list key the file leaves out or gives as one number: the whole list first.
        std::string why;
        std::optional<YAML::Node> full = list_of(path, why);
        if (!full) throw Failure{path, why};
        cur = *full;
      }
      const std::string at = indexed(path, i);
      if (i >= cur.size())
        throw Failure{at, "found index " + std::to_string(i) + " beyond a list of " +
                              std::to_string(cur.size()) + "; allowed an index in 0.." +
                              std::to_string(cur.size() == 0 ? 0 : cur.size() - 1)};
      YAML::Node elem = cur[i];
      cur.reset(elem);
      path = at;
    }
  }
  cur = value;
}

/// An override's VALUE as YAML (empty: null), at most a few levels deep, through the one YAML
/// reader: without line marks (a value on the command line has no line in the file, so a message
/// about it falls back to the line of the nearest key the file has) and without anchors or
/// aliases (nine nested levels of ten aliases in 403 bytes would expand to 1e9 nodes).
std::optional<YAML::Node> loadValue(const std::string& text, std::string& why) {
  YamlLimits lim;
  lim.max_nesting = 8;
  lim.aliases = false;
  lim.marks = false;
  lim.allowed = "a YAML value (a number, a name, [a, b], {k: v})";
  ConfigError e;
  std::optional<YAML::Node> v = loadYamlText(text, "--set", lim, e);
  if (!v) why = e.message;
  return v;
}

}  // namespace

std::string yamlNumber(double v) {
  char buf[32];
  if (v == 0) v = 0;  // no "-0"
  const auto r = std::to_chars(buf, buf + sizeof buf, v);
  return std::string(buf, r.ptr);
}

Override makeOverride(const std::string& key, const std::string& value) {
  std::vector<Segment> segs;
  const std::string k = splitKey(key, segs) ? canonical(segs) : key;
  return Override{key + "=" + value, k, value};
}

std::string overrideLabel(const std::string& raw) { return "--set " + cfg::shorten(raw); }

bool parseOverride(const std::string& arg, Override& out, ConfigError& err) {
  err = ConfigError{};
  err.file = overrideLabel(arg);
  const std::size_t eq = arg.find('=');
  if (eq == std::string::npos) {
    err.message = "found no '='; allowed KEY=VALUE with KEY " + std::string(kKeySyntax);
    return false;
  }
  out.raw = arg;
  out.key = trim(arg.substr(0, eq));
  out.value = arg.substr(eq + 1);
  std::vector<Segment> segs;
  if (!splitKey(out.key, segs)) {
    err.key = cfg::shorten(out.key);
    err.message = "found a malformed key; allowed " + std::string(kKeySyntax);
    return false;
  }
  out.key = canonical(segs);
  return true;
}

bool addOverride(std::vector<Override>& list, const Override& o, ConfigError& err) {
  for (const Override& before : list) {
    if (before.key != o.key) continue;
    err = ConfigError{};
    err.file = overrideLabel(o.raw);
    err.key = cfg::shorten(o.key);
    err.message = "found a second override of the key (also " + overrideLabel(before.raw) +
                  "); allowed each key once";
    return false;
  }
  list.push_back(o);
  return true;
}

bool addOverrides(std::vector<Override>& list, const std::vector<std::string>& args,
                  ConfigError& err) {
  for (const std::string& arg : args) {
    Override o;
    if (!parseOverride(arg, o, err) || !addOverride(list, o, err)) return false;
  }
  return true;
}

bool applyOverrides(YAML::Node& root, const ParseOptions& opt, const ListOf& list_of,
                    ConfigError& err) {
  if (opt.overrides.empty()) return true;
  // Every value parsed first: a malformed one is reported before anything changes.
  std::vector<YAML::Node> values;
  for (const Override& o : opt.overrides) {
    std::string why;
    std::optional<YAML::Node> v = loadValue(o.value, why);
    if (!v) {
      err = ConfigError{};
      err.file = overrideLabel(o.raw);
      err.key = cfg::shorten(o.key);
      err.message = why;
      return false;
    }
    values.push_back(*v);
  }
  if (!root.IsMap() && root.IsDefined() && !root.IsNull()) return true;  // the parser says why
  if (!root.IsMap()) root = YAML::Node(YAML::NodeType::Map);
  const std::string original = typeIn(root);
  for (std::size_t k = 0; k < opt.overrides.size(); ++k) {
    const std::optional<std::string> t = typeSetBy(opt.overrides[k], values[k]);
    if (t && *t != original) {
      dropOriginalTuning(root, opt.keep_events);
      break;
    }
  }
  for (std::size_t k = 0; k < opt.overrides.size(); ++k) {
    try {
      setAt(root, opt.overrides[k], values[k], list_of);
    } catch (const Failure& f) {
      err = ConfigError{};
      err.file = overrideLabel(opt.overrides[k].raw);
      err.key = cfg::shorten(f.key);
      err.message = f.message;
      return false;
    }
  }
  return true;
}

int overrideFor(const ParseOptions& opt, const std::string& key) {
  auto within = [](const std::string& inner, const std::string& outer) {
    return inner.size() > outer.size() && inner.compare(0, outer.size(), outer) == 0 &&
           (inner[outer.size()] == '.' || inner[outer.size()] == '[');
  };
  // The override of that very key first: "surface=abc" then "surface.damping=20" fails on key
  // 'surface' while applying the second, and the first is the one to blame (a sweep's bad value
  // was blamed on the next axis).
  for (int k = static_cast<int>(opt.overrides.size()) - 1; k >= 0; --k)
    if (opt.overrides[static_cast<std::size_t>(k)].key == key) return k;
  for (int k = static_cast<int>(opt.overrides.size()) - 1; k >= 0; --k) {
    const std::string& ok = opt.overrides[static_cast<std::size_t>(k)].key;
    if (within(key, ok) || within(ok, key)) return k;
  }
  return -1;
}

}  // namespace forcelab::app
