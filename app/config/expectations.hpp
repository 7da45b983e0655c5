// A scenario's `expect:` list: the checks its run must pass (README, "Scenarios as tests"). This
// module parses and validates the entries at load, with the validation toolkit
// (app/config/validate.hpp); app/analysis/expect_eval.hpp evaluates them on a run's signals.
//
// Four kinds, one key naming each:
//   - {metric: steady_error, axis: z, min: -0.2, max: 0.2}      a metric of app/analysis/metrics
//   - {signal: TrueForc, axis: z, stat: mean, last: 0.5, near: 10, tol: 0.2}
//                                                             a statistic of a log column
//   - {count: contact_losses, max: 0}                          how often an event happened
//   - {safety_stop: none} | {safety_stop: measured force limit, from: 0.5, to: 4}
// Bounds: `min` and/or `max` (inclusive), or `near` with `tol` (|value - near| <= tol), or
// `equal` (counts). Windows (signal, safety_stop): `from`/`to` in s, each a number, `end` or
// `end-X` (the run's last row minus X s); `last: X` is from end-X to end; with `after: EVENT`
// (and `index: N`, 0 = the first) the numbers are offsets from that event's row instead
// (negative: before it). Without a window the whole run.
//
// What is checked at load (exit 2): every field and its value (an unknown column, metric, axis,
// joint, statistic, event, reason; NaN, negative tolerances, min above max), an absolute window
// outside [0, duration] or holding no control cycle, a metric's axis that the scenario's hybrid
// switch can never make force-controlled, and an event index the run cannot reach: a strategy
// switch or gain change is the scenario's own `events:` entry, so its time and count are known
// (and its window is checked against the duration too). Mode switches, contacts, contact losses
// and safety stops happen in the run: their index and window are checked after it (the check
// fails, naming why).
#pragma once

#include <array>
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "app/config/overrides.hpp"
#include "app/config/validate.hpp"

namespace forcelab::app {

struct Scenario;

enum class ExpectKind : std::uint8_t { kMetric, kSignal, kCount, kSafetyStop };

/// Statistics of a column over a window.
enum class ExpectStat : std::uint8_t { kMean, kMin, kMax, kRms, kStd, kFinal };
inline constexpr std::array<std::string_view, 6> kExpectStatNames = {"mean", "min", "max",
                                                                     "rms",  "std", "final"};

/// What happened in a run, as the log records it (act::Event rows, SHybrid, contact, safety).
enum class ExpectEvent : std::uint8_t {
  kSwitch,       // a strategy switch (a `controller` event; the log's switch rows)
  kGains,        // a gain change (a `gains` event; the log's gains rows)
  kModeSwitch,   // the hybrid switch changed an axis's mode (SHybrid changed)
  kSafetyStop,   // a safety stop began (the safety column became set)
  kContact,      // the tool touched the surface (contact 0 -> 1; index 0: first contact)
  kContactLoss,  // the tool left the surface (contact 1 -> 0)
};
struct ExpectEventName {
  ExpectEvent event;
  std::string_view name;   // for `after:`
  std::string_view count;  // for `count:`
};
inline constexpr std::array<ExpectEventName, 6> kExpectEvents = {{
    {ExpectEvent::kSwitch, "switch", "switches"},
    {ExpectEvent::kGains, "gains", "gain_changes"},
    {ExpectEvent::kModeSwitch, "mode_switch", "mode_switches"},
    {ExpectEvent::kSafetyStop, "safety_stop", "safety_stops"},
    {ExpectEvent::kContact, "contact", "contacts"},
    {ExpectEvent::kContactLoss, "contact_loss", "contact_losses"},
}};

/// The log columns a `signal:` may name: per task axis (x .. rz), per joint, or one column.
enum class ColumnShape : std::uint8_t { kAxis, kJoint, kScalar };
struct ExpectColumn {
  std::string_view name;
  ColumnShape shape;
  std::string_view unit;      // on the translational axes (and joints)
  std::string_view rot_unit;  // on the rotational axes
};
inline constexpr std::array<ExpectColumn, 11> kExpectColumns = {{
    {"RefForc", ColumnShape::kAxis, "N", "N m"},
    {"MezForc", ColumnShape::kAxis, "N", "N m"},
    {"Filter_Forc", ColumnShape::kAxis, "N", "N m"},
    {"Fdot", ColumnShape::kAxis, "N/s", "N m/s"},
    {"MezXVel", ColumnShape::kAxis, "m/s", "rad/s"},
    {"MezP", ColumnShape::kAxis, "m", "rad"},
    {"SHybrid", ColumnShape::kAxis, "", ""},
    {"TrueForc", ColumnShape::kAxis, "N", "N m"},
    {"contact", ColumnShape::kScalar, "", ""},
    {"Tau", ColumnShape::kJoint, "N m", "N m"},
    {"RefP", ColumnShape::kAxis, "m", "rad"},
}};

/// The metrics of a force-controlled axis (app/analysis/metrics.hpp defines them; results.csv and
/// compare.json give them in this order), each with its unit on a translational axis.
inline constexpr std::array<std::string_view, 7> kMetricNames = {
    "peak_force",  "overshoot",      "settle_time",  "steady_error",
    "ringing_rms", "contact_losses", "first_contact"};
inline constexpr std::array<std::string_view, 7> kMetricUnits = {"N", "%", "s", "N", "N", "", "s"};

/// The fields of an entry, as data: its name and the kinds that take it (what each means and
/// accepts is its row expect[i].NAME in the scenario key table, app/config/scenario_keys.hpp).
struct ExpectFieldSpec {
  std::string_view name;
  bool metric, signal, count, safety_stop;  // the kinds that take it
};
inline constexpr std::array<ExpectFieldSpec, 17> kExpectFields = {{
    {"metric", true, false, false, false},
    {"signal", false, true, false, false},
    {"count", false, false, true, false},
    {"safety_stop", false, false, false, true},
    {"axis", true, true, false, false},
    {"joint", false, true, false, false},
    {"stat", false, true, false, false},
    {"from", false, true, false, true},
    {"to", false, true, false, true},
    {"last", false, true, false, true},
    {"after", false, true, false, true},
    {"index", false, true, false, true},
    {"min", true, true, true, false},
    {"max", true, true, true, false},
    {"near", true, true, true, false},
    {"tol", true, true, true, false},
    {"equal", false, false, true, false},
}};

/// The fields as keys (expect[i].NAME in `forcelab --list-keys` and README's table; the `expect`
/// row of the scenario key table lists these): meaning, the interval of numbers accepted, what
/// else. The entries keep their own grammar (parseExpectations); these are its ranges.
struct ExpectKey {
  std::string_view name, meaning;
  cfg::Range range{};
  bool numeric = false, integer = false;
  std::string_view also{};
};
namespace expect_keys {
inline constexpr cfg::Range kAtLeast0{0, cfg::kInf, false, false, {}};
constexpr ExpectKey num(std::string_view k, std::string_view meaning, cfg::Range r,
                        std::string_view also = {}) {
  return {k, meaning, r, true, false, also};
}
constexpr ExpectKey whole(std::string_view k, std::string_view meaning, cfg::Range r,
                          std::string_view also = {}) {
  return {k, meaning, r, true, true, also};
}
constexpr ExpectKey other(std::string_view k, std::string_view meaning, std::string_view also) {
  return {k, meaning, {}, false, false, also};
}
}  // namespace expect_keys
inline constexpr std::array kExpectKeys = {
    // One kind key per entry: metric, signal, count or safety_stop.
    expect_keys::other("metric", "a metric of the run on a force axis (README \"Metrics\")",
                       "peak_force overshoot settle_time steady_error ringing_rms contact_losses "
                       "first_contact"),
    expect_keys::other("signal", "a statistic of a log column over a window",
                       "RefForc MezForc Filter_Forc Fdot MezXVel MezP SHybrid TrueForc contact Tau "
                       "RefP"),
    expect_keys::other("count", "how many times something happened in the run (or the window)",
                       "switches gain_changes mode_switches safety_stops contacts contact_losses"),
    expect_keys::other(
        "safety_stop",
        "the safety stop: none in the window, or one with this reason (any: whichever)",
        "none, any or a stop's name (README \"Safety filter\")"),
    expect_keys::other("axis",
                       "task axis of the metric or column (a metric's default: the first of "
                       "hybrid.force_axes)",
                       "x y z rx ry rz; a metric's: one of hybrid.force_axes"),
    expect_keys::whole("joint", "joint of a per-joint column (Tau)", cfg::closed(0, 6),
                       "below the arm's joint count"),
    expect_keys::other("stat", "statistic of the column over the window",
                       "mean min max rms std final"),
    expect_keys::other("from", "s, start of the window (default: the run's start, or the event)",
                       "a number, end or end-X; inside [0, duration]"),
    expect_keys::other("to", "s, end of the window (default: the run's end)",
                       "a number, end or end-X; after from, inside [0, duration]"),
    expect_keys::num("last", "s, the window is the run's last this many seconds",
                     cfg::positive(3600, "s"), "<= duration; not with from or to"),
    expect_keys::other("after", "the window's numbers are offsets (s) from this event's row",
                       "switch gains mode_switch safety_stop contact contact_loss"),
    expect_keys::whole("index", "which occurrence of the event (0: the first)", cfg::closed(0, 1e6),
                       "a switch or gain change the scenario's events hold"),
    expect_keys::num("min", "the lowest value that passes", cfg::Range{}),
    expect_keys::num("max", "the highest value that passes", cfg::Range{}, ">= min"),
    expect_keys::num("near", "the value expected, within tol", cfg::Range{},
                     "with tol; not with min or max"),
    expect_keys::num("tol", "how far from near still passes", expect_keys::kAtLeast0, "with near"),
    expect_keys::whole("equal", "the count expected (count only)", cfg::closed(0, 1e9)),
};
/// The interval field `name` accepts; a field that is not a number does not compile.
consteval cfg::Range expectRange(std::string_view name) {
  for (const ExpectKey& k : kExpectKeys)
    if (k.name == name && k.numeric) return k.range;
  throw "an expect field that is not a number";
}

/// A window bound: an absolute time, or relative to the run's end, or an offset from an event.
struct ExpectTime {
  double value = 0;       // s
  bool from_end = false;  // value is end + value (value <= 0)
};

struct Expectation {
  int line = 0;        // of the entry in the scenario file
  std::string text;    // the entry in words ("mean TrueForc z over the last 0.5 s = 10 +- 0.2 N")
  std::string source;  // the entry as YAML in flow style, as written (a writer can copy it)
  ExpectKind kind = ExpectKind::kMetric;
  // kMetric: one of analysis::kAxisMetricNames; kCount: the event counted.
  std::string metric;
  int column = -1;  // kSignal: index into kExpectColumns
  int axis = -1;    // task axis (x .. rz), or joint (Tau), or -1 (a one-column signal)
  ExpectStat stat = ExpectStat::kMean;
  ExpectEvent counted = ExpectEvent::kContactLoss;  // kCount
  // The window (kSignal, kSafetyStop). Without `after`, times are absolute (or from the end).
  std::optional<ExpectTime> from, to;
  std::optional<ExpectEvent> after;
  int index = 0;
  // Bounds.
  std::optional<double> min, max, near, tol;
  // kSafetyStop: no reason (none expected), or the reason expected ("any": whichever).
  bool stop_none = false;
  std::string reason;  // a control::safetyReasonName, or "any"
  std::string unit;    // of the value checked ("N", "%", "s", ...)
};

/// An expectation judged on a run (app/analysis/expect_eval.hpp): pending while its window or the
/// run is still going on (the desktop app's live view, an interrupted run), then pass or fail.
enum class ExpectState : std::uint8_t { kPending, kPass, kFail };
struct ExpectResult {
  int line = 0;
  std::string text;  // Expectation::text
  ExpectState state = ExpectState::kPending;
  std::optional<double> measured;  // none: no value (a metric without one, an empty window)
  std::string
      measured_text;  // the value in words ("9.98 N", "none", "measured force limit at 1.23 s")
  std::string why;    // what failed or is awaited, when the value alone does not say
};
std::string_view stateName(ExpectState s);

/// Parses the `expect:` list of scenario `s` (read after every other key: it checks against the
/// duration, the rates, the force axes, the joints and the events). Throws cfg::Fail.
std::vector<Expectation> parseExpectations(const cfg::Val& list, const Scenario& s);

/// The override that drops a scenario's expectations before it is read (as `--set expect=`):
/// `--no-expect`, and a sweep's points when the sweep does not classify by them.
Override dropExpectations();

/// "1st", "2nd", ... for an event index i (0-based).
std::string ordinal(int i);

/// The name of a statistic or an event.
std::string_view statName(ExpectStat s);
std::string_view eventName(ExpectEvent e);

}  // namespace forcelab::app
