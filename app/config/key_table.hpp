// The machinery of the scenario's key table (app/config/scenario_keys.cpp holds the tables): a
// key is one row, and the row binds it to its member. One loop over the rows then reads a YAML
// map into the struct (with every check and message of app/config/validate.hpp), writes the
// struct back as YAML (through yaml-cpp's emitter), compares two structs key by key, lists the
// keys (`forcelab --list-keys`, README's table) and gives the whole list a key holds (for a
// --set index into a list the file leaves out).
//
// A row holds: the dotted key relative to the struct its table binds (`teleop.max_turn` in the
// scenario's table, `t` in an input entry's), its meaning, how it is bound (Binding: a typed
// accessor to the member, whose type gives the key's shape), the interval of numbers it accepts
// with its unit, what else it accepts, and optionally:
// - `phase`: when it is read (0 before the arm loads, 1 most keys, 2 after everything it may
//   depend on, 3 after the checks across the others: the expectations); within a phase, in the
//   order of the file;
// - `check`: a check of the value against what was read before (`events[i].t` <= duration);
// - `after`: what later rows need from it, on reading and on writing alike (the strategy running
//   from an event on, for the gains of the events after it);
// - `action`: the key is an action of an entry that must have at least one (an event).
// A row whose binding is Nested binds a struct or a list of entries with a table of its own:
// `input[i].*` and `events[i].*` are lists of typed entries, `events[i].controller` a map read by
// the controller's table. A new entry type (an expectation, say) is a struct, a table of rows
// and one Nested row: nothing here changes.
#pragma once

#include <yaml-cpp/yaml.h>

#include <array>
#include <cstdint>
#include <map>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <type_traits>
#include <variant>
#include <vector>

#include "app/config/overrides.hpp"
#include "app/config/scenario.hpp"
#include "app/config/scenario_keys.hpp"
#include "app/config/validate.hpp"
#include "control/strategies/strategy.hpp"

namespace forcelab::app::keys {

/// What reading, writing or comparing a row knows besides its own struct: the scenario (what is
/// read so far, while reading), so rows see the arm's joints and the duration, and the strategy
/// running at the event being read or written.
struct Ctx {
  const Scenario& s;
  std::string_view asset_dir;  // forcelab's assets (the arm's URDF is looked up there too)
  const control::StrategyInfo* running = nullptr;
  /// While the scenario's own table is read: the line of each key and section read, for the
  /// checks across keys after it.
  std::map<std::string, int, std::less<>>* lines = nullptr;
  [[nodiscard]] int joints() const { return s.arm.joints(); }
  /// The line recorded for `key`, else for its section, else `fallback`.
  [[nodiscard]] int lineOf(std::string_view key, int fallback = 0) const;
};

/// YAML out, counting the nodes written (the writer's bound is the reader's).
struct Out {
  YAML::Emitter e;
  std::size_t nodes = 0;
  void number(double v);
  void text(const std::string& s);
  void flag(bool b);
  void key(std::string_view k);
};

// ---- bindings: each a typed accessor; the member's type is the key's shape ----------------------

template <class R>
struct Number {
  double& (*at)(R&);
};
template <class R>
struct Whole {
  int& (*at)(R&);
};
template <class R>
struct Whole64 {
  std::uint64_t& (*at)(R&);
};
/// true or false; `only_true`: an action written only when true (`zero_sensor: true`).
template <class R>
struct Flag {
  bool& (*at)(R&);
  bool only_true = false;
};
template <class R>
struct MaybeFlag {
  std::optional<bool>& (*at)(R&);
};
/// A non-empty name or path; `allowed` for messages; `omit_empty`: not written when empty (the
/// loader chooses).
template <class R>
struct Text {
  std::string& (*at)(R&);
  const char* allowed = "a name";
  bool omit_empty = false;
};
/// A registered strategy's name.
template <class R>
struct StrategyName {
  std::string& (*at)(R&);
};
/// One of a few names, read and written through `get` / `set` (an enum, or a bool with names);
/// `present` (optional members): whether it is set. `alias` reads as `names[alias_of]`.
template <class R>
struct Choice {
  int (*get)(const R&);
  void (*set)(R&, int);
  std::array<std::string_view, 4> names{};
  bool (*present)(const R&) = nullptr;
  std::string_view alias{};
  int alias_of = 0;
};
template <class R>
struct Vec3 {
  control::Vec3& (*at)(R&);
};
template <class R>
struct Vec6 {
  control::Vec6& (*at)(R&);
};
/// An optional pair of numbers ([to_force, from_force]).
template <class R>
struct Pair {
  std::optional<std::array<double, 2>>& (*at)(R&);
};
/// One number per joint of the arm; `fills`: one number fills every joint. An empty member
/// means `fallback` (per joint; the URDF's effort, zero) and is not written.
template <class R>
struct Joints {
  control::VecJ& (*at)(R&);
  bool fills = false;
  double (*fallback)(const Ctx&, int joint) = nullptr;
};
/// One whole number per joint (the first joints() of the array); `fills` as above; `present`:
/// whether it is written (nullptr: always).
template <class R>
struct JointInts {
  std::array<int, control::kMaxJoints>& (*at)(R&);
  bool fills = false;
  bool (*present)(const R&) = nullptr;
};
/// A set of task axes, written as their names.
template <class R>
struct AxisSet {
  std::array<bool, control::kAxes>& (*at)(R&);
};
/// A strategy's gains {NAME: value}, checked against `law` (the strategy they belong to); the
/// line of each gain goes to `lines` when given.
template <class R>
struct Gains {
  std::map<std::string, control::GainValue>& (*at)(R&);
  const control::StrategyInfo* (*law)(const R&, const Ctx&);
  std::map<std::string, int>& (*lines)(R&) = nullptr;
};

/// The first difference two structs have, key by key.
struct Diff {
  std::string key, a, b;
  [[nodiscard]] bool any() const { return !key.empty(); }
};

/// A struct or a list of entries read by a table of its own (made by nestedMap / nestedList).
template <class R>
struct Nested {
  bool list = false;    // a list of entries ("input[i].t") or one map ("events[i].controller")
  bool expand = false;  // listed as its own keys ("controller.type") rather than as one key
  std::string_view required;  // keys each map must have: "t, axes"
  bool one_action = false;    // each entry needs a row marked `action`
  void (*read)(const cfg::Val&, R&, Ctx&, const Nested&);
  void (*emit)(Out&, const R&, Ctx&);
  bool (*present)(const R&);
  void (*equal)(const R&, const R&, Ctx&, const std::string& key, Diff&);
  void (*keys)(std::vector<KeyInfo>&, const std::string& prefix);
  std::optional<YAML::Node> (*list_of)(const R&, Ctx&, std::string_view rest, std::string& why);
  /// The rows' `after` hooks on what is set, as reading it would run them.
  void (*replay)(const R&, Ctx&);
};

template <class R>
using Binding = std::variant<Number<R>, Whole<R>, Whole64<R>, Flag<R>, MaybeFlag<R>, Text<R>,
                             StrategyName<R>, Choice<R>, Vec3<R>, Vec6<R>, Pair<R>, Joints<R>,
                             JointInts<R>, AxisSet<R>, Gains<R>, Nested<R>>;

inline constexpr int kPhases = 4;

template <class R>
struct Row {
  std::string_view key;  // dotted, relative to R
  std::string_view meaning;
  Binding<R> bind;
  cfg::Range range{};       // numbers: the interval accepted (unit inside)
  std::string_view also{};  // what else is accepted or required
  int phase = 1;            // 0: before the arm loads; 1: most; 2: after the rest; 3: last
  void (*check)(const cfg::Val&, R&, Ctx&) = nullptr;  // after the value is stored
  void (*after)(const R&, Ctx&) = nullptr;             // after it is read or written
  bool action = false;                                 // an entry's action

  constexpr Row phased(int p) const {
    Row r = *this;
    r.phase = p;
    return r;
  }
  constexpr Row checked(void (*f)(const cfg::Val&, R&, Ctx&)) const {
    Row r = *this;
    r.check = f;
    return r;
  }
  constexpr Row then(void (*f)(const R&, Ctx&)) const {
    Row r = *this;
    r.after = f;
    return r;
  }
  constexpr Row asAction() const {
    Row r = *this;
    r.action = true;
    return r;
  }
};

// ---- the loop --------------------------------------------------------------------------------

/// Reads map `m` into `r`: every key of the table, in phases; `hook(phase)` runs after each.
/// `what` says what the map is, for a value that is not one ("a map of scenario keys").
template <class R>
void readTable(std::span<const Row<R>> rows, const cfg::Val& m, R& r, Ctx& c,
               const std::string& what, void (*hook)(int, R&, Ctx&) = nullptr);
/// Writes every key of `r` that is set (sections as flow maps, lists of entries one a line).
template <class R>
void emitTable(std::span<const Row<R>> rows, Out& out, const R& r, Ctx& c);
/// Compares `a` and `b` key by key; the first difference goes to `d`.
template <class R>
void equalTable(std::span<const Row<R>> rows, const R& a, const R& b, Ctx& c,
                const std::string& prefix, Diff& d);
/// Appends the table's keys, each under `prefix`.
template <class R>
void listTable(std::span<const Row<R>> rows, const std::string& prefix, std::vector<KeyInfo>& out);
/// The whole list `key` (relative to R) holds in `r`, its default or scalar rule applied.
template <class R>
std::optional<YAML::Node> listOfTable(std::span<const Row<R>> rows, const R& r, Ctx& c,
                                      std::string_view key, std::string& why);
/// The number a Number row of `key` holds in `r` (a gain's ParamSpec::default_from); nullopt when
/// `key` is no such row.
template <class R>
std::optional<double> numberOfTable(std::span<const Row<R>> rows, const R& r, std::string_view key);

/// A Nested binding of member `M` (a struct, or std::optional of one) read by `Table`.
template <auto M, const auto& Table>
constexpr auto nestedMap(bool expand, std::string_view required = {});
/// A Nested binding of member `M` (a std::vector of entries) read by `Table`.
template <auto M, const auto& Table>
constexpr auto nestedList(std::string_view required, bool one_action = false);

}  // namespace forcelab::app::keys

#include "app/config/key_table_impl.hpp"
