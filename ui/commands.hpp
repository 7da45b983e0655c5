// What the panels ask for: commands to the arm (control::act::Action, the one command vocabulary
// the scenario, the gamepad and the recorded session share) and the desktop's own requests (export,
// load, pause...), which are not commands to the arm and never reach the control thread as such.
// Each desktop request has one row in kDeskRequests (its widget's id, label and tooltip), read by
// the panels that draw it and by the scripted driver that clicks it; the desktop app has one
// handler per request (a visit: a request without one does not compile).
#pragma once

#include <array>
#include <string>
#include <string_view>
#include <type_traits>
#include <variant>
#include <vector>

#include "control/stack/commands.hpp"

namespace forcelab::ui {

namespace act = control::act;

namespace desk {
struct Pause {
  bool on = true;  // false: resume
};
struct Step {};  // one control cycle while paused
struct Reset {};
struct PlayScript {};  // the scenario's input script, from now
struct Record {
  bool on = true;
};
struct LoadScenario {
  std::string path;
};
struct ExportLog {
  std::string path;  // relative paths resolve in the app's output folder
};
struct SaveSession {
  std::string path;  // as ExportLog
};
struct LoadReference {
  std::string path;
};
struct PreviousReference {};  // the run before the last reset, load or replay
struct ClearReference {};
struct ReplayWith {
  std::string strategy;
};
struct OpenSweep {
  std::string path;  // a sweep's results.csv or its folder
};
struct LoadSweepCell {
  int col = 0, row = 0;
};
struct Rumble {
  bool on = true;
};
struct ResetView {};

using Request = std::variant<Pause, Step, Reset, PlayScript, Record, LoadScenario, ExportLog,
                             SaveSession, LoadReference, PreviousReference, ClearReference,
                             ReplayWith, OpenSweep, LoadSweepCell, Rumble, ResetView>;

/// One row per request, in Request's order.
struct RequestInfo {
  std::string_view widget;  // the id of the widget that asks for it ("button:export CSV")
  std::string_view label;   // its label
  std::string_view tip;     // its tooltip ("": none)
};
inline constexpr std::array<RequestInfo, std::variant_size_v<Request>> kRequests = {{
    {"button:pause", "pause", "pause the control thread (the arm holds its last command)"},
    {"button:step", "step", "run one control cycle (while paused)"},
    {"button:reset", "reset", "start the scenario again (this run becomes the previous run)"},
    {"button:play script", "play script",
     "play the scenario's input script from now (the gamepad is ignored until it ends)"},
    {"checkbox:record", "record", "keep the log's rows (off: the ring keeps what it has)"},
    {"button:load", "load", "load the scenario file named in the field"},
    {"button:export CSV", "export CSV",
     "write the log so far as CSV while the arm runs (a relative name goes to the output folder)"},
    {"button:save session", "save session",
     "write this session as a scenario: replayed headless it gives the same log"},
    {"button:load reference", "load", "draw a run's log.csv under the live lines"},
    {"button:previous run", "previous run", "the run before the last reset, load or replay"},
    {"button:clear reference", "clear", "no reference run"},
    {"button:replay", "replay with it", ""},  // its tooltip names the strategy chosen
    {"button:open sweep", "open", "open a sweep's results.csv (or its folder) as a stability map"},
    {"cell", "", "click: load this run into the session"},
    {"checkbox:rumble", "rumble on contact", "the pad rumbles with the measured contact force"},
    {"button:reset view", "reset view (R)", "the 3-D view's camera as it started"},
}};
template <class R>
constexpr std::size_t indexOf() {
  return Request(R{}).index();
}
template <class R>
constexpr const RequestInfo& infoOf() {
  return kRequests[indexOf<R>()];
}
}  // namespace desk

/// One command from the UI: to the arm, or to the desktop app.
using Command = std::variant<act::Action, desk::Request>;

/// Whether T is one of the variant V's alternatives.
template <class T, class V>
struct IsAlternative : std::false_type {};
template <class T, class... A>
struct IsAlternative<T, std::variant<A...>> : std::bool_constant<(std::is_same_v<T, A> || ...)> {};

/// The command as a T (an Action or a desk::Request alternative), or nullptr.
template <class T>
const T* commandAs(const Command& c) {
  if constexpr (IsAlternative<T, act::Action>::value) {
    const auto* a = std::get_if<act::Action>(&c);
    return a ? std::get_if<T>(a) : nullptr;
  } else {
    static_assert(IsAlternative<T, desk::Request>::value, "T is a command");
    const auto* r = std::get_if<desk::Request>(&c);
    return r ? std::get_if<T>(r) : nullptr;
  }
}

/// What the user asked for during one frame, in the order asked. The app applies them in order.
struct UiRequests {
  std::vector<Command> commands;

  void push(act::Action a) { commands.emplace_back(std::move(a)); }
  void push(desk::Request r) { commands.emplace_back(std::move(r)); }
  [[nodiscard]] bool any() const { return !commands.empty(); }
  void clear() { commands.clear(); }
  /// The last command of type T asked for, or nullptr.
  template <class T>
  [[nodiscard]] const T* last() const {
    for (auto it = commands.rbegin(); it != commands.rend(); ++it)
      if (const T* t = commandAs<T>(*it)) return t;
    return nullptr;
  }
  /// How many commands of type T were asked for.
  template <class T>
  [[nodiscard]] int count() const {
    int n = 0;
    for (const auto& c : commands) n += commandAs<T>(c) != nullptr ? 1 : 0;
    return n;
  }
};

}  // namespace forcelab::ui
