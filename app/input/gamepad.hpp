// Teleoperation input from a device: a gamepad through SDL2's GameController API (hot-plug, dead
// zone, the mapping of app/input/mapping.hpp, rumble), the keyboard as a fallback with the same
// meaning, and SDL's community mappings (gamecontrollerdb.txt). The device is read on the thread
// that runs SDL's event loop (the UI's); its deflections reach the control thread through
// LiveInput and the 30 Hz reader (app/input/reader.hpp), the same path the scripted input takes.
//
// This header does not include SDL. Thread use: an InputDevice belongs to one thread.
#pragma once

#include <cstddef>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "app/input/mapping.hpp"
#include "control/model/types.hpp"

union SDL_Event;

namespace forcelab::app {

/// Largest SDL game controller mapping database accepted (SDL's community file is about 0.5 MB).
inline constexpr std::size_t kMaxControllerDbBytes = 8u << 20;

/// Dead zone that keeps the output continuous and reaching +-1: 0 for |v| <= dz, else
/// sign(v) (|v| - dz) / (1 - dz). Input clamped to [-1, 1].
double applyDeadzone(double v, double dz) noexcept;

/// One read of the input: deflections after dead zone and mapping, per task axis in [-1, 1].
struct InputSample {
  control::Vec6 axes = control::Vec6::Zero();
  bool connected = false;     // a gamepad is open (false: keyboard fallback or nothing)
  bool keyboard = false;      // the axes came from the keyboard fallback
  std::uint32_t actions = 0;  // bit (1 << PadAction) set when pressed since the previous read
  int select = -1;            // strategies[select] chosen by a button/key since the last read
  [[nodiscard]] bool has(PadAction a) const noexcept {
    return (actions >> static_cast<int>(a)) & 1u;
  }
};

/// The gamepad (SDL GameController) with hot-plug, and the keyboard fallback.
class InputDevice {
 public:
  explicit InputDevice(Mapping mapping = defaultMapping());
  ~InputDevice();
  InputDevice(const InputDevice&) = delete;
  InputDevice& operator=(const InputDevice&) = delete;

  /// Initialises SDL's joystick, game controller and event subsystems (reference counted: safe
  /// when the UI has initialised SDL already) and opens the first game controller present.
  bool init(std::string& err);

  /// Loads SDL community mappings (gamecontrollerdb.txt format; a regular file of at most
  /// kMaxControllerDbBytes). Returns how many were added or updated; -1 with `err` naming the
  /// file and the reason. Call after init().
  int addMappingsFromFile(const std::string& path, std::string& err);

  /// For a thread that owns no other SDL event loop: SDL_PumpEvents, then takes the game
  /// controller, joystick and keyboard events from SDL's queue and handles them.
  void pump();
  /// For a thread that runs its own SDL_PollEvent loop (the UI): pass every event here.
  void handleEvent(const SDL_Event& e);

  /// The present deflections; actions pressed since the previous read(). A gamepad that vanished
  /// reads as disconnected (zero deflections) even before its REMOVED event was handled.
  InputSample read();
  /// The raw values of the open pad's axes (SDL order leftx lefty rightx righty lefttrigger
  /// righttrigger, -1..1 and 0..1 before dead zone and mapping); zero without a pad.
  [[nodiscard]] std::array<double, 6> rawAxes() const;

  /// Rumble: both motors at `intensity` in [0, 1] (0 stops it), held for `ms` milliseconds
  /// unless renewed. False when the pad has no rumble (or none is open).
  bool rumble(double intensity, int ms) noexcept;
  /// Whether the open pad has rumble motors (SDL_GameControllerHasRumble).
  [[nodiscard]] bool hasRumble() const noexcept;

  [[nodiscard]] bool connected() const noexcept;
  /// "gamepad NAME", "keyboard" (fallback), for display.
  [[nodiscard]] std::string name() const;
  /// Connect / disconnect / unmapped-joystick messages since the last call (for the UI and log).
  std::vector<std::string> takeMessages();
  [[nodiscard]] const Mapping& mapping() const noexcept { return mapping_; }

 private:
  struct Impl;
  Mapping mapping_;
  std::unique_ptr<Impl> impl_;
};

}  // namespace forcelab::app
