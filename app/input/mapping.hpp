// The gamepad and keyboard mapping (assets/mappings/default.yaml documents the format): which
// stick, trigger or button drives which task axis, which button does which action, and the
// keyboard fallback. Names are SDL's GameController names; the file is validated with the
// toolkit every configuration file uses (app/config/validate.hpp).
#pragma once

#include <array>
#include <cstdint>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "app/config/validate.hpp"
#include "control/model/paper_signals.hpp"

namespace forcelab::app {

/// What a gamepad button (or key) can do, as the mapping file names it. Edge-triggered: a press
/// is reported once. The desktop app turns each into a command (an act::Action, or a switch to
/// another strategy in the mapping's list).
enum class PadAction : std::uint8_t {
  kNextStrategy = 0,
  kPreviousStrategy,
  kToggleSwitching,  // uni- <-> bidirectional hybrid switching
  kZeroSensor,       // re-zero the force sensor bias
  kStop,             // safety stop: the arm holds
  kCount
};
inline constexpr int kPadActionCount = static_cast<int>(PadAction::kCount);
/// The mapping file's names for the actions, indexed by PadAction.
inline constexpr std::array<const char*, kPadActionCount> kPadActionNames = {
    "next_strategy", "previous_strategy", "toggle_switching", "zero_sensor", "stop"};

/// One term of a task axis: scale * value(source). Sources are SDL's GameController names:
/// sticks leftx lefty rightx righty (-1..1, dead zone applied), triggers lefttrigger righttrigger
/// (0..1, trigger dead zone applied), or any button (a b x y back start leftshoulder dpup ...:
/// 0/1).
struct AxisTerm {
  bool is_button = false;
  int source = 0;  // SDL_GameControllerAxis or SDL_GameControllerButton
  double scale = 1.0;
};

struct Mapping {
  std::string file;                // where it was loaded from (empty: built in)
  double deadzone = 0.15;          // sticks, fraction of full deflection
  double trigger_deadzone = 0.05;  // triggers
  std::array<std::vector<AxisTerm>, control::kAxes> axes;  // summed, then clamped to [-1, 1]
  std::array<std::vector<int>, kPadActionCount> buttons;   // SDL_GameControllerButton per action
  std::vector<std::string> strategies;                     // the list next/previous cycle through
  std::vector<std::pair<int, int>> select_buttons;         // (button, index into strategies)
  // Keyboard fallback (SDL scancodes).
  double key_deflection = 1.0;  // a held key's deflection
  std::array<std::vector<int>, control::kAxes> key_plus, key_minus;
  std::array<std::vector<int>, kPadActionCount> keys;
  std::vector<std::pair<int, int>> select_keys;  // (scancode, index into strategies)
};

using MappingError = ConfigError;

/// Largest mapping file accepted, and its deepest nesting.
inline constexpr std::size_t kMaxMappingBytes = 64u << 10;
inline constexpr int kMaxMappingNesting = 8;

/// Loads and validates a mapping file. Unknown keys, unknown sources, buttons, keys or strategies
/// and bad numbers are errors naming the file, the key (dotted path) and the line.
std::optional<Mapping> loadMapping(const std::string& path, MappingError& err);
std::optional<Mapping> parseMapping(const std::string& yaml_text, const std::string& path,
                                    MappingError& err);
/// The built-in default (same as assets/mappings/default.yaml).
Mapping defaultMapping();

/// The mapping as the Input panel's table shows it.
struct MappingRow {
  std::string what;    // task axis ("z") or action ("stop"), or "select integral"
  std::string source;  // "righttrigger", "-lefttrigger", "b, start", "key E / Q"
  double scale = 1;    // axes: the term's scale (actions: 1)
};
std::vector<MappingRow> describeAxes(const Mapping& m);
std::vector<MappingRow> describeActions(const Mapping& m);

}  // namespace forcelab::app
