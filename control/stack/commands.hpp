// The one command vocabulary: everything that can change a running control stack between two
// control cycles, as typed values, one small struct per kind. A scenario's events, the desktop
// app's panels and gamepad buttons, and a recorded session's events are all Actions, applied by the
// one Simulation::apply on the control thread. Nothing here allocates when copied or applied.
//
// Why here, in control/stack: the stack is what these commands act on (its strategy, gains,
// hybrid switch, sensor bias and safety hold), they are plain data over control's own types, and
// control/ is the one folder both ui/ (which emits them) and app/ (which applies, logs and records
// them) may include. The desktop's own requests (export, load, pause...) are not commands to the
// arm: they live with the panels, in ui/commands.hpp.
//
// What an applied command leaves behind, the log's `event` column and the plots' marker, comes from
// one table, kEvents, one row per kind: adding a command is its struct, its place in Action, its
// row, and its case in Simulation::apply (the compiler asks for each).
#pragma once

#include <array>
#include <cstdint>
#include <string>
#include <string_view>
#include <type_traits>
#include <variant>

#include "control/stack/safety_filter.hpp"
#include "control/strategies/params.hpp"

namespace forcelab::control {
class Strategy;
}

namespace forcelab::control::act {

/// Switch to a strategy built and configured outside the control thread (ownership passes with
/// the action; the old strategy is handed back to be destroyed outside the control thread). The
/// panels and the gamepad name only `type`: the app builds the strategy before posting it.
struct Switch {
  control::Strategy* strategy = nullptr;
  int type = -1;  // index in control::strategies()
  control::ParamValues params;
};
/// New gains for the running strategy. Rejected (not applied) unless `type` and `instance` name
/// the strategy running now: a request meant for a strategy that was switched away meanwhile must
/// never reach another law by position.
struct Gains {
  int type = -1;
  std::uint32_t instance = 0;  // Simulation::strategyInstance() when the request was made
  control::ParamValues params;
};
struct Bidirectional {
  bool on = true;
};
struct Thresholds {
  double to_force = 2, from_force = 1;  // N
};
struct ZeroSensor {};
struct SafetyStop {
  control::SafetyReason reason = control::SafetyReason::kOperator;
};
/// Ends a safety stop: the hold hands over bumplessly to the running strategy.
struct ClearStop {};
/// A fault of the plant's hardware (scenario events sensor_fault, resolver_fault): the force
/// sensor stops producing sets, or the resolvers freeze; `on` false ends the fault.
struct PlantFault {
  enum class Part : std::uint8_t { kForceSensor, kResolvers } part = Part::kForceSensor;
  bool on = true;
};

using Action = std::variant<Switch, Gains, Bidirectional, Thresholds, ZeroSensor, SafetyStop,
                            ClearStop, PlantFault>;

/// What happened at the start of a cycle, as the log's `event` column and the plots' markers
/// name it: each Action alternative (in Action's order, from 1), then the session's own events.
/// The numeric values are never written anywhere (the log writes the names).
enum class Event : std::uint8_t {
  kNone = 0,
  kSwitch,
  kGains,
  kSwitching,  // hybrid direction
  kThresholds,
  kZeroSensor,
  kSafetyStop,
  kClearStop,
  kPlantFault,
  kScript,  // the input script started (a session request, not an Action)
  kCount
};
inline constexpr int kEventCount = static_cast<int>(Event::kCount);

/// How an event's argument (the log row's event_arg, the marker's arg) is written.
enum class EventArg : std::uint8_t {
  kNone,
  kStrategy,  // an index in control::strategies(): its type
  kGain,      // an index in the running strategy's params: its name
  kOnOff,     // 1 or 0: `on` or `off` of the row
  kReason,    // a control::SafetyReason: its name
};

/// One row of the event table.
struct EventInfo {
  std::string_view log;  // the log's event column ("": the log shows none)
  EventArg log_arg = EventArg::kNone;
  std::string_view marker;  // the plots' label ("": no marker)
  EventArg marker_arg = EventArg::kNone;
  std::string_view on, off;   // kOnOff's words
  std::uint32_t rgba = 0;     // the marker's colour, 0xRRGGBBAA
  std::string_view sep = "";  // between the marker's word and its argument
};

inline constexpr std::array<EventInfo, kEventCount> kEvents = {{
    {},  // kNone
    {"switch", EventArg::kStrategy, "->", EventArg::kStrategy, "", "", 0x78C8FFFF, " "},
    {"gains", EventArg::kGain, "gains", EventArg::kGain, "", "", 0xC8C878FF, ": "},
    {"switching", EventArg::kOnOff, "switching", EventArg::kNone, "bidirectional", "unidirectional",
     0xFF963CFF},
    {"thresholds", EventArg::kNone, "switching", EventArg::kNone, "", "", 0xFF963CFF},
    {"zero_sensor", EventArg::kNone, "re-zero", EventArg::kNone, "", "", 0xA0FFA0FF},
    {"safety_stop", EventArg::kNone, "STOP", EventArg::kReason, "", "", 0xFF5046FF, ": "},
    {"clear_stop", EventArg::kNone, "stop cleared", EventArg::kNone, "", "", 0xFFAAA0FF},
    {},  // kPlantFault: a scenario's injected fault, in neither the log nor the plots
    {"script", EventArg::kNone, "script", EventArg::kNone, "", "", 0xC88CFFFF},
}};

/// The index of alternative T in the variant V.
template <class T, class V>
struct IndexIn;
template <class T, class... A>
struct IndexIn<T, std::variant<A...>> {
  static constexpr std::size_t value = [] {
    constexpr bool same[] = {std::is_same_v<T, A>...};
    for (std::size_t i = 0; i < sizeof...(A); ++i)
      if (same[i]) return i;
    return sizeof...(A);
  }();
};
/// The event action A leaves: Action's alternative i is Event i + 1.
template <class A>
inline constexpr Event kEventOf = static_cast<Event>(IndexIn<A, Action>::value + 1);
inline Event eventOf(const Action& a) noexcept { return static_cast<Event>(a.index() + 1); }
static_assert(std::variant_size_v<Action> == static_cast<std::size_t>(Event::kScript) - 1,
              "every Action alternative has its row in kEvents, and only those before kScript");
static_assert(kEventOf<Switch> == Event::kSwitch && kEventOf<Gains> == Event::kGains &&
              kEventOf<Bidirectional> == Event::kSwitching &&
              kEventOf<Thresholds> == Event::kThresholds &&
              kEventOf<ZeroSensor> == Event::kZeroSensor &&
              kEventOf<SafetyStop> == Event::kSafetyStop &&
              kEventOf<ClearStop> == Event::kClearStop &&
              kEventOf<PlantFault> == Event::kPlantFault);

inline const EventInfo& eventInfo(Event e) noexcept {
  const auto i = static_cast<std::size_t>(e);
  return kEvents[i < kEvents.size() ? i : 0];
}
/// Whether the event shows in the log's event column.
inline bool logged(Event e) noexcept { return !eventInfo(e).log.empty(); }

/// Appends the log's event column for an event ("switch:impact", "gains:Kfi", "zero_sensor",
/// "switching:unidirectional"...). `strategy` is the strategy running in that row (it names a
/// gain's index). Nothing for kNone and the events the log does not show.
void appendLogText(std::string& out, Event e, std::uint8_t arg, int strategy);
/// The plots' label of an event ("-> impact", "gains", "STOP: measured force limit"...); empty for
/// an event without a marker. `strategy`: the strategy running after it.
std::string markerText(Event e, std::uint8_t arg, int strategy);

}  // namespace forcelab::control::act
