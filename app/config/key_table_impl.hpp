// The key table's loop (included by key_table.hpp; see there). One function per binding kind and
// per thing the loop does with it: read, write, compare, list, give the whole list.
#pragma once

#include <algorithm>
#include <charconv>

namespace forcelab::app::keys {

// ---- helpers without templates (key_table.cpp) ------------------------------------------------

std::string strategyNames();
/// A strategy's gains map: every gain checked against `info` on an arm of `joints` joints.
void readGains(const cfg::Val& m, const control::StrategyInfo& info, int joints,
               std::map<std::string, control::GainValue>& out, std::map<std::string, int>* lines);
void emitGains(Out& out, const control::StrategyInfo& info,
               const std::map<std::string, control::GainValue>& g, int joints);
/// The whole value of gain `name` of `info` (set in `g`, else its default), as a YAML list.
std::optional<YAML::Node> gainList(const control::StrategyInfo& info,
                                   const std::map<std::string, control::GainValue>& g,
                                   const std::string& name, const Ctx& c, const std::string& key,
                                   std::string& why);
void readAxes(const cfg::Val& v, std::array<bool, control::kAxes>& axes);
void readJointInts(const cfg::Val& v, int n, const cfg::Range& r, bool fills,
                   std::array<int, control::kMaxJoints>& out);
std::string numberText(double v);
std::string joinNames(std::span<const std::string_view> names, std::string_view sep);
/// The stop check of the YAML reader, for loops over many entries.
void checkStop();

// ---- the rows of one level of a table -------------------------------------------------------

/// The names at the level of `prefix` ("" or "rates."), in the table's order: a row's key or the
/// name of a section.
template <class R>
std::vector<std::string_view> namesAt(std::span<const Row<R>> rows, std::string_view prefix) {
  std::vector<std::string_view> out;
  for (const Row<R>& row : rows) {
    if (row.key.substr(0, prefix.size()) != prefix || row.key.size() == prefix.size()) continue;
    std::string_view rest = row.key.substr(prefix.size());
    rest = rest.substr(0, rest.find('.'));
    if (std::find(out.begin(), out.end(), rest) == out.end()) out.push_back(rest);
  }
  return out;
}

template <class R>
const Row<R>* rowAt(std::span<const Row<R>> rows, std::string_view key) {
  for (const Row<R>& row : rows)
    if (row.key == key) return &row;
  return nullptr;
}

template <class T, class... Ts>
constexpr bool isOneOf = (std::is_same_v<T, Ts> || ...);

// ---- reading -----------------------------------------------------------------------------------

template <class R>
void readValue(const Row<R>& row, const cfg::Val& v, R& r, Ctx& c) {
  std::visit(
      [&](const auto& b) {
        using B = std::decay_t<decltype(b)>;
        if constexpr (std::is_same_v<B, Number<R>>) {
          b.at(r) = cfg::number(v, row.range);
        } else if constexpr (std::is_same_v<B, Whole<R>>) {
          b.at(r) = static_cast<int>(cfg::integer(v, row.range));
        } else if constexpr (std::is_same_v<B, Whole64<R>>) {
          b.at(r) = static_cast<std::uint64_t>(cfg::integer(v, row.range));
        } else if constexpr (isOneOf<B, Flag<R>, MaybeFlag<R>>) {
          b.at(r) = cfg::boolean(v);
        } else if constexpr (std::is_same_v<B, Text<R>>) {
          b.at(r) = cfg::text(v, b.allowed);
        } else if constexpr (std::is_same_v<B, StrategyName<R>>) {
          const std::string allowed = "one of " + strategyNames();
          std::string t = cfg::text(v, allowed);
          if (control::findStrategy(t) == nullptr) v.fail(cfg::found(v.node), allowed);
          b.at(r) = std::move(t);
        } else if constexpr (std::is_same_v<B, Choice<R>>) {
          std::span<const std::string_view> names(b.names.data(), b.names.size());
          while (!names.empty() && names.back().empty()) names = names.first(names.size() - 1);
          const std::string allowed = joinNames(names, " or ");
          const std::string w = cfg::text(v, allowed);
          int k = -1;
          for (std::size_t i = 0; i < names.size(); ++i)
            if (names[i] == w) k = static_cast<int>(i);
          if (k < 0 && !b.alias.empty() && w == b.alias) k = b.alias_of;
          if (k < 0) v.fail(cfg::found(v.node), allowed);
          b.set(r, k);
        } else if constexpr (std::is_same_v<B, Vec3<R>>) {
          b.at(r) = cfg::vec<3>(v, row.range, false);
        } else if constexpr (std::is_same_v<B, Vec6<R>>) {
          b.at(r) = cfg::vec<6>(v, row.range, false);
        } else if constexpr (std::is_same_v<B, Pair<R>>) {
          const Eigen::Vector2d p = cfg::vec<2>(v, row.range, false);
          b.at(r) = std::array<double, 2>{p[0], p[1]};
        } else if constexpr (std::is_same_v<B, Joints<R>>) {
          b.at(r) = cfg::vecN(v, c.joints(), row.range, b.fills, true);
        } else if constexpr (std::is_same_v<B, JointInts<R>>) {
          readJointInts(v, c.joints(), row.range, b.fills, b.at(r));
        } else if constexpr (std::is_same_v<B, AxisSet<R>>) {
          readAxes(v, b.at(r));
        } else if constexpr (std::is_same_v<B, Gains<R>>) {
          const control::StrategyInfo* law = b.law(r, c);
          if (law == nullptr) v.fail("no strategy to check the gains against", strategyNames());
          readGains(v, *law, c.joints(), b.at(r), b.lines ? &b.lines(r) : nullptr);
        } else if constexpr (std::is_same_v<B, Nested<R>>) {
          b.read(v, r, c, b);
        }
      },
      row.bind);
  if (row.check) row.check(v, r, c);
  if (row.after) row.after(r, c);
}

/// One level of map `m` (the table's keys under `prefix`), reading the rows of `phase`.
template <class R>
void readLevel(std::span<const Row<R>> rows, const cfg::Val& m, const std::string& prefix, R& r,
               Ctx& c, int phase) {
  const std::vector<std::string_view> names = namesAt(rows, prefix);
  cfg::forEach(m, names, [&](const std::string& name, const cfg::Val& v) {
    const std::string key = prefix + name;
    if (c.lines && phase == 0) (*c.lines)[v.key] = v.line();
    if (const Row<R>* row = rowAt(rows, key)) {
      if (row->phase == phase) readValue(*row, v, r, c);
    } else {
      readLevel(rows, v, key + ".", r, c, phase);
    }
  });
}

template <class R>
void readTable(std::span<const Row<R>> rows, const cfg::Val& m, R& r, Ctx& c,
               const std::string& what, void (*hook)(int, R&, Ctx&)) {
  if (!m.node.IsNull() && !m.node.IsMap()) m.fail(cfg::found(m.node), what);
  for (int phase = 0; phase < kPhases; ++phase) {
    readLevel(rows, m, "", r, c, phase);
    if (hook) hook(phase, r, c);
  }
}

// ---- writing -----------------------------------------------------------------------------------

template <class R>
bool present(const Row<R>& row, const R& r, const Ctx& c) {
  R& w = const_cast<R&>(r);  // the accessors are shared with reading; nothing is written here
  return std::visit(
      [&](const auto& b) -> bool {
        using B = std::decay_t<decltype(b)>;
        if constexpr (std::is_same_v<B, Flag<R>>) {
          return !b.only_true || b.at(w);
        } else if constexpr (isOneOf<B, MaybeFlag<R>, Pair<R>>) {
          return b.at(w).has_value();
        } else if constexpr (std::is_same_v<B, Text<R>>) {
          return !b.omit_empty || !b.at(w).empty();
        } else if constexpr (std::is_same_v<B, Choice<R>>) {
          return b.present == nullptr || b.present(r);
        } else if constexpr (std::is_same_v<B, Joints<R>>) {
          return b.at(w).size() == c.joints() && c.joints() > 0;
        } else if constexpr (std::is_same_v<B, JointInts<R>>) {
          return b.present == nullptr || b.present(r);
        } else if constexpr (std::is_same_v<B, Gains<R>>) {
          return !b.at(w).empty();
        } else if constexpr (std::is_same_v<B, Nested<R>>) {
          return b.present(r);
        } else {
          return true;
        }
      },
      row.bind);
}

template <class V>
void emitNumbers(Out& out, const V& v, int n) {
  out.e << YAML::Flow << YAML::BeginSeq;
  ++out.nodes;
  for (int i = 0; i < n; ++i) out.number(static_cast<double>(v[i]));
  out.e << YAML::EndSeq;
}

template <class R>
void emitValue(const Row<R>& row, Out& out, const R& r, Ctx& c) {
  R& w = const_cast<R&>(r);  // read only (see present())
  std::visit(
      [&](const auto& b) {
        using B = std::decay_t<decltype(b)>;
        if constexpr (std::is_same_v<B, Number<R>>) {
          out.number(b.at(w));
        } else if constexpr (isOneOf<B, Whole<R>, Whole64<R>>) {
          out.text(std::to_string(b.at(w)));
        } else if constexpr (std::is_same_v<B, Flag<R>>) {
          out.flag(b.at(w));
        } else if constexpr (std::is_same_v<B, MaybeFlag<R>>) {
          out.flag(*b.at(w));
        } else if constexpr (isOneOf<B, Text<R>, StrategyName<R>>) {
          out.text(b.at(w));
        } else if constexpr (std::is_same_v<B, Choice<R>>) {
          out.text(std::string(b.names[static_cast<std::size_t>(b.get(r))]));
        } else if constexpr (isOneOf<B, Vec3<R>, Vec6<R>>) {
          emitNumbers(out, b.at(w), static_cast<int>(b.at(w).size()));
        } else if constexpr (std::is_same_v<B, Pair<R>>) {
          emitNumbers(out, *b.at(w), 2);
        } else if constexpr (std::is_same_v<B, Joints<R>>) {
          emitNumbers(out, b.at(w), c.joints());
        } else if constexpr (std::is_same_v<B, JointInts<R>>) {
          emitNumbers(out, b.at(w), c.joints());
        } else if constexpr (std::is_same_v<B, AxisSet<R>>) {
          out.e << YAML::Flow << YAML::BeginSeq;
          ++out.nodes;
          for (int a = 0; a < control::kAxes; ++a)
            if (b.at(w)[static_cast<std::size_t>(a)])
              out.text(control::kTaskAxisNames[static_cast<std::size_t>(a)]);
          out.e << YAML::EndSeq;
        } else if constexpr (std::is_same_v<B, Gains<R>>) {
          const control::StrategyInfo* law = b.law(r, c);
          if (law != nullptr) emitGains(out, *law, b.at(w), c.joints());
        } else if constexpr (std::is_same_v<B, Nested<R>>) {
          b.emit(out, r, c);
        }
      },
      row.bind);
}

template <class R>
bool anyPresent(std::span<const Row<R>> rows, const std::string& prefix, const R& r, const Ctx& c) {
  for (const Row<R>& row : rows)
    if (row.key.substr(0, prefix.size()) == prefix && present(row, r, c)) return true;
  return false;
}

/// One level as a map: the top of a scenario a block map, everything below it flow.
template <class R>
void emitLevel(std::span<const Row<R>> rows, Out& out, const std::string& prefix, const R& r,
               Ctx& c, bool flow) {
  if (flow) out.e << YAML::Flow;
  out.e << YAML::BeginMap;
  ++out.nodes;
  for (const std::string_view name : namesAt(rows, prefix)) {
    const std::string key = prefix + std::string(name);
    if (const Row<R>* row = rowAt(rows, key)) {
      if (present(*row, r, c)) {
        out.key(name);
        emitValue(*row, out, r, c);
      }
      if (row->after) row->after(r, c);
    } else if (anyPresent(rows, key + ".", r, c)) {
      out.key(name);
      emitLevel(rows, out, key + ".", r, c, true);
    }
  }
  out.e << YAML::EndMap;
}

template <class R>
void emitTable(std::span<const Row<R>> rows, Out& out, const R& r, Ctx& c) {
  emitLevel(rows, out, "", r, c, !std::is_same_v<R, Scenario>);
}

// ---- comparing ---------------------------------------------------------------------------------

template <class R>
std::string valueText(const Row<R>& row, const R& r, Ctx& c) {
  if (!present(row, r, c)) return "(not set)";
  Out out;
  out.e << YAML::Flow;
  emitValue(row, out, r, c);
  return out.e.c_str();
}

template <class R>
void equalTable(std::span<const Row<R>> rows, const R& a, const R& b, Ctx& c,
                const std::string& prefix, Diff& d) {
  for (const Row<R>& row : rows) {
    if (d.any()) return;
    const std::string key = prefix + std::string(row.key);
    if (const auto* n = std::get_if<Nested<R>>(&row.bind)) {
      n->equal(a, b, c, key, d);
    } else {
      // Two values are the same when they read back the same: their YAML text is equal (the
      // shortest round-trip form of every number, so no difference is rounded away).
      const std::string ta = valueText(row, a, c), tb = valueText(row, b, c);
      if (ta != tb) d = Diff{key, ta, tb};
    }
    if (row.after) row.after(a, c);
  }
}

// ---- listing -----------------------------------------------------------------------------------

template <class R>
std::string shapeOf(const Row<R>& row) {
  return std::visit(
      [&](const auto& b) -> std::string {
        using B = std::decay_t<decltype(b)>;
        if constexpr (isOneOf<B, Flag<R>, MaybeFlag<R>>) {
          return "true or false";
        } else if constexpr (std::is_same_v<B, StrategyName<R>>) {
          return "a registered name";
        } else if constexpr (std::is_same_v<B, Choice<R>>) {
          std::span<const std::string_view> names(b.names.data(), b.names.size());
          while (!names.empty() && names.back().empty()) names = names.first(names.size() - 1);
          return joinNames(names, " or ");
        } else if constexpr (std::is_same_v<B, Vec3<R>>) {
          return "3 numbers";
        } else if constexpr (std::is_same_v<B, Vec6<R>>) {
          return "6 numbers";
        } else if constexpr (std::is_same_v<B, Pair<R>>) {
          return "2 numbers";
        } else if constexpr (isOneOf<B, Joints<R>, JointInts<R>>) {
          return b.fills ? "one number or one per joint" : "one per joint";
        } else if constexpr (std::is_same_v<B, AxisSet<R>>) {
          return "a list of x y z rx ry rz, each once";
        } else if constexpr (std::is_same_v<B, Gains<R>>) {
          return "each gain's range (`forcelab --list-controllers`)";
        } else {
          return {};
        }
      },
      row.bind);
}

template <class R>
void listTable(std::span<const Row<R>> rows, const std::string& prefix, std::vector<KeyInfo>& out) {
  for (const Row<R>& row : rows) {
    const std::string key = prefix + std::string(row.key);
    if (const auto* n = std::get_if<Nested<R>>(&row.bind); n && (n->list || n->expand)) {
      n->keys(out, n->list ? key + "[i]." : key + ".");
      continue;
    }
    KeyInfo k;
    k.key = key;
    k.meaning = std::string(row.meaning);
    k.range = row.range;
    k.numeric = std::visit(
        [](const auto& b) {
          using B = std::decay_t<decltype(b)>;
          return isOneOf<B, Number<R>, Whole<R>, Whole64<R>, Vec3<R>, Vec6<R>, Pair<R>, Joints<R>,
                         JointInts<R>>;
        },
        row.bind);
    k.integer = std::visit(
        [](const auto& b) {
          using B = std::decay_t<decltype(b)>;
          return isOneOf<B, Whole<R>, Whole64<R>, JointInts<R>>;
        },
        row.bind);
    if (k.numeric) k.accepted = row.range.interval(k.integer);
    for (const std::string& part : {shapeOf(row), std::string(row.also)})
      if (!part.empty()) k.accepted += (k.accepted.empty() ? "" : "; ") + part;
    out.push_back(std::move(k));
  }
}

// ---- the whole list a key holds (--set KEY[i]=V on a list the file leaves out) ----------------

/// A row's `after` hook, and those inside a nested struct: the context reading it would leave.
template <class R>
void replayRow(const Row<R>& row, const R& r, Ctx& c) {
  if (const auto* n = std::get_if<Nested<R>>(&row.bind)) n->replay(r, c);
  if (row.after) row.after(r, c);
}

template <class V>
YAML::Node numberList(const V& v, int n) {
  YAML::Node out(YAML::NodeType::Sequence);
  out.SetStyle(YAML::EmitterStyle::Flow);
  for (int i = 0; i < n; ++i) out.push_back(numberText(static_cast<double>(v[i])));
  return out;
}

template <class R>
std::optional<YAML::Node> listOfValue(const Row<R>& row, const R& r, Ctx& c, std::string_view rest,
                                      const std::string& key, std::string& why) {
  R& w = const_cast<R&>(r);  // read only (see present())
  const int n = c.joints();
  return std::visit(
      [&](const auto& b) -> std::optional<YAML::Node> {
        using B = std::decay_t<decltype(b)>;
        if constexpr (isOneOf<B, Vec3<R>, Vec6<R>>) {
          if (rest.empty()) return numberList(b.at(w), static_cast<int>(b.at(w).size()));
        } else if constexpr (std::is_same_v<B, Pair<R>>) {
          if (rest.empty() && b.at(w)) return numberList(*b.at(w), 2);
        } else if constexpr (std::is_same_v<B, Joints<R>>) {
          if (rest.empty()) {
            control::VecJ full(n);
            const control::VecJ& v = b.at(w);
            for (int j = 0; j < n; ++j)
              full[j] = v.size() == n ? v[j] : (b.fallback ? b.fallback(c, j) : 0.0);
            return numberList(full, n);
          }
        } else if constexpr (std::is_same_v<B, JointInts<R>>) {
          if (rest.empty()) return numberList(b.at(w), n);
        } else if constexpr (std::is_same_v<B, AxisSet<R>>) {
          if (rest.empty()) {
            YAML::Node out(YAML::NodeType::Sequence);
            for (int a = 0; a < control::kAxes; ++a)
              if (b.at(w)[static_cast<std::size_t>(a)])
                out.push_back(std::string(control::kTaskAxisNames[static_cast<std::size_t>(a)]));
            return out;
          }
        } else if constexpr (std::is_same_v<B, Gains<R>>) {
          const control::StrategyInfo* law = b.law(r, c);
          if (!rest.empty() && law != nullptr)
            return gainList(*law, b.at(w), std::string(rest), c, key, why);
        } else if constexpr (std::is_same_v<B, Nested<R>>) {
          return b.list_of(r, c, rest, why);
        }
        if (why.empty())
          why = "found an index into a key that is not a list; allowed " + key + "=VALUE";
        return std::nullopt;
      },
      row.bind);
}

template <class R>
std::optional<YAML::Node> listOfTable(std::span<const Row<R>> rows, const R& r, Ctx& c,
                                      std::string_view key, std::string& why) {
  for (const Row<R>& row : rows) {
    const std::string_view k = row.key;
    const bool exact = key == k;
    const bool below = key.size() > k.size() && key.substr(0, k.size()) == k &&
                       (key[k.size()] == '.' || key[k.size()] == '[');
    if (exact || below) {
      std::string_view rest = exact ? std::string_view{} : key.substr(k.size());
      if (!rest.empty() && rest.front() == '.') rest.remove_prefix(1);
      return listOfValue(row, r, c, rest, std::string(key), why);
    }
    replayRow(row, r, c);
  }
  why = "found an index into a key that is not a list; allowed " + std::string(key) + "=VALUE";
  return std::nullopt;
}

template <class R>
std::optional<double> numberOfTable(std::span<const Row<R>> rows, const R& r,
                                    std::string_view key) {
  const Row<R>* row = rowAt(rows, key);
  if (row == nullptr) return std::nullopt;
  if (const auto* b = std::get_if<Number<R>>(&row->bind)) return b->at(const_cast<R&>(r));
  return std::nullopt;
}

// ---- nested structs and lists of entries -------------------------------------------------------

template <class M>
struct MemberOf;
template <class C, class T>
struct MemberOf<T C::*> {
  using Class = C;
  using Type = T;
};
template <class T>
struct Unwrap {
  using Type = T;
};
template <class T>
struct Unwrap<std::optional<T>> {
  using Type = T;
};
template <class T>
struct Unwrap<std::vector<T>> {
  using Type = T;
};

/// The required keys `names` ("t, axes") and, with `one_action`, an action, present in `e`.
template <class S>
void checkEntry(std::span<const Row<S>> rows, const cfg::Val& e, std::string_view required,
                bool one_action, const std::string& shape) {
  std::string_view rest = required;
  while (!rest.empty()) {
    const std::size_t comma = rest.find(',');
    std::string_view name = rest.substr(0, comma);
    while (!name.empty() && name.front() == ' ') name.remove_prefix(1);
    if (!e.node[std::string(name)]) e.fail("no '" + std::string(name) + "'", shape);
    rest = comma == std::string_view::npos ? std::string_view{} : rest.substr(comma + 1);
  }
  if (!one_action) return;
  for (const Row<S>& row : rows)
    if (row.action && e.node[std::string(row.key)]) return;
  e.fail("no action", shape);
}

/// What an entry is: "a map with keys t, axes (t, axes required)", or for entries that need an
/// action "a map with t and one or more of controller, gains, ...".
template <class S>
std::string entryShape(std::span<const Row<S>> rows, std::string_view required, bool one_action) {
  if (one_action) {
    std::vector<std::string_view> actions;
    for (const Row<S>& row : rows)
      if (row.action) actions.push_back(row.key);
    return "a map with " + std::string(required) + " and one or more of " +
           joinNames(actions, ", ");
  }
  const std::vector<std::string_view> names = namesAt(rows, "");
  std::string s = "a map with keys " + joinNames(names, ", ");
  if (!required.empty()) s += " (" + std::string(required) + " required)";
  return s;
}

template <class S>
void readEntry(std::span<const Row<S>> rows, const cfg::Val& e, S& out, Ctx& c,
               std::string_view required, bool one_action) {
  const std::string shape = entryShape(rows, required, one_action);
  if (!e.node.IsMap()) e.fail(cfg::found(e.node), shape);
  if constexpr (requires { out.line; }) out.line = e.line();
  checkEntry(rows, e, required, false, shape);  // a switch's type before its gains are read
  auto* lines = c.lines;
  c.lines = nullptr;  // only the scenario's own keys are recorded
  readTable(rows, e, out, c, shape);
  c.lines = lines;
  checkEntry(rows, e, {}, one_action, shape);
}

template <auto M, const auto& Table>
struct NestedOps {
  using R = typename MemberOf<decltype(M)>::Class;
  using T = typename MemberOf<decltype(M)>::Type;
  using S = typename Unwrap<T>::Type;
  static constexpr bool kOptional = std::is_same_v<T, std::optional<S>>;
  static constexpr bool kList = std::is_same_v<T, std::vector<S>>;
  static std::span<const Row<S>> rows() { return {Table.data(), Table.size()}; }

  static void read(const cfg::Val& v, R& r, Ctx& c, const Nested<R>& n) {
    T& m = r.*M;
    if constexpr (kList) {
      m.clear();
      if (v.node.IsNull()) return;
      if (!v.node.IsSequence())
        v.fail(cfg::found(v.node), "a list of entries sorted by t, each " +
                                       entryShape(rows(), n.required, n.one_action));
      m.reserve(v.node.size());
      for (std::size_t i = 0; i < v.node.size(); ++i) {
        if (i % 4096 == 4095) checkStop();
        S e{};
        readEntry(rows(), v.at(i), e, c, n.required, n.one_action);
        m.push_back(std::move(e));
      }
    } else if constexpr (kOptional) {
      m.emplace();
      readEntry(rows(), v, *m, c, n.required, false);
    } else {
      readEntry(rows(), v, m, c, n.required, false);
    }
  }
  static void emitOne(Out& out, const S& e, Ctx& c) { emitTable(rows(), out, e, c); }
  static void emit(Out& out, const R& r, Ctx& c) {
    const T& m = r.*M;
    if constexpr (kList) {
      if (m.empty()) out.e << YAML::Flow;
      out.e << YAML::BeginSeq;
      ++out.nodes;
      for (const S& e : m) emitOne(out, e, c);
      out.e << YAML::EndSeq;
    } else if constexpr (kOptional) {
      if (m) emitOne(out, *m, c);
    } else {
      emitOne(out, m, c);
    }
  }
  static bool present(const R& r) {
    if constexpr (kOptional) {
      return (r.*M).has_value();
    } else {
      return true;  // an empty list is written as [] (it says: none)
    }
  }
  static void equal(const R& a, const R& b, Ctx& c, const std::string& key, Diff& d) {
    const T& x = a.*M;
    const T& y = b.*M;
    if constexpr (kList) {
      if (x.size() != y.size()) {
        d = Diff{key, std::to_string(x.size()) + " entries", std::to_string(y.size()) + " entries"};
        return;
      }
      for (std::size_t i = 0; i < x.size() && !d.any(); ++i)
        equalTable(rows(), x[i], y[i], c, key + "[" + std::to_string(i) + "].", d);
    } else if constexpr (kOptional) {
      if (x.has_value() != y.has_value()) {
        d = Diff{key, x ? "set" : "(not set)", y ? "set" : "(not set)"};
      } else if (x) {
        equalTable(rows(), *x, *y, c, key + ".", d);
      }
    } else {
      equalTable(rows(), x, y, c, key + ".", d);
    }
  }
  static void keys(std::vector<KeyInfo>& out, const std::string& prefix) {
    listTable(rows(), prefix, out);
  }
  static void replay(const R& r, Ctx& c) {
    const T& m = r.*M;
    auto one = [&](const S& e) {
      for (const Row<S>& row : rows()) replayRow(row, e, c);
    };
    if constexpr (kList) {
      for (const S& e : m) one(e);
    } else if constexpr (kOptional) {
      if (m) one(*m);
    } else {
      one(m);
    }
  }
  static std::optional<YAML::Node> listOf(const R& r, Ctx& c, std::string_view rest,
                                          std::string& why) {
    const T& m = r.*M;
    if constexpr (kList) {
      // rest: "[i].key"
      std::size_t i = 0;
      const auto p = std::from_chars(rest.data() + 1, rest.data() + rest.size(), i);
      if (rest.empty() || rest.front() != '[' || p.ec != std::errc() || i >= m.size() ||
          p.ptr + 2 > rest.data() + rest.size() || p.ptr[0] != ']' || p.ptr[1] != '.')
        return std::nullopt;
      // What the entries before it set up (the strategy running at an event).
      for (std::size_t k = 0; k < i; ++k)
        for (const Row<S>& row : rows()) replayRow(row, m[k], c);
      const std::string_view inner(p.ptr + 2, rest.data() + rest.size() - (p.ptr + 2));
      return listOfTable(rows(), m[i], c, inner, why);
    } else if constexpr (kOptional) {
      if (!m) return std::nullopt;
      return listOfTable(rows(), *m, c, rest, why);
    } else {
      return listOfTable(rows(), m, c, rest, why);
    }
  }
};

template <auto M, const auto& Table>
constexpr auto nestedMap(bool expand, std::string_view required) {
  using Ops = NestedOps<M, Table>;
  return Nested<typename Ops::R>{false,      expand,       required,      false,
                                 &Ops::read, &Ops::emit,   &Ops::present, &Ops::equal,
                                 &Ops::keys, &Ops::listOf, &Ops::replay};
}

template <auto M, const auto& Table>
constexpr auto nestedList(std::string_view required, bool one_action) {
  using Ops = NestedOps<M, Table>;
  return Nested<typename Ops::R>{true,       false,        required,      one_action,
                                 &Ops::read, &Ops::emit,   &Ops::present, &Ops::equal,
                                 &Ops::keys, &Ops::listOf, &Ops::replay};
}

}  // namespace forcelab::app::keys
