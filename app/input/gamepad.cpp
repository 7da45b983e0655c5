#include "app/input/gamepad.hpp"

#include <SDL.h>

#include <algorithm>
#include <cmath>
#include <optional>

namespace forcelab::app {

double applyDeadzone(double v, double dz) noexcept {
  v = std::clamp(v, -1.0, 1.0);
  const double a = std::fabs(v);
  if (a <= dz) return 0.0;
  return std::copysign((a - dz) / (1.0 - dz), v);
}

// ============================================================================ InputDevice
struct InputDevice::Impl {
  bool inited = false;
  SDL_GameController* gc = nullptr;
  SDL_JoystickID id = -1;
  std::string gc_name;
  std::array<bool, SDL_NUM_SCANCODES> keys{};
  std::uint32_t pending_actions = 0;
  int pending_select = -1;
  std::vector<std::string> messages;

  void open(int device_index) {
    SDL_GameController* c = SDL_GameControllerOpen(device_index);
    if (!c) {
      messages.push_back(std::string("gamepad: cannot open device ") +
                         std::to_string(device_index) + ": " + SDL_GetError());
      return;
    }
    gc = c;
    id = SDL_JoystickInstanceID(SDL_GameControllerGetJoystick(c));
    const char* nm = SDL_GameControllerName(c);
    gc_name = nm ? nm : "unnamed";
    messages.push_back("gamepad connected: " + gc_name);
  }
  void openFirst() {
    for (int i = 0; i < SDL_NumJoysticks() && !gc; ++i)
      if (SDL_IsGameController(i)) open(i);
  }
  void close(const char* why) {
    if (!gc) return;
    SDL_GameControllerClose(gc);
    gc = nullptr;
    id = -1;
    messages.push_back("gamepad " + std::string(why) + ": " + gc_name +
                       "; deflections set to zero (the arm holds)");
    gc_name.clear();
  }
  void press(std::uint32_t action_bit) { pending_actions |= action_bit; }
};

InputDevice::InputDevice(Mapping mapping)
    : mapping_(std::move(mapping)), impl_(std::make_unique<Impl>()) {}

InputDevice::~InputDevice() {
  if (!impl_) return;
  if (impl_->gc) SDL_GameControllerClose(impl_->gc);
  if (impl_->inited)
    SDL_QuitSubSystem(SDL_INIT_JOYSTICK | SDL_INIT_GAMECONTROLLER | SDL_INIT_EVENTS);
}

bool InputDevice::init(std::string& err) {
  if (impl_->inited) return true;
  if (SDL_InitSubSystem(SDL_INIT_JOYSTICK | SDL_INIT_GAMECONTROLLER | SDL_INIT_EVENTS) != 0) {
    err = std::string("gamepad: SDL joystick/game controller init failed: ") + SDL_GetError();
    return false;
  }
  impl_->inited = true;
  impl_->openFirst();
  return true;
}

int InputDevice::addMappingsFromFile(const std::string& path, std::string& err) {
  // Read as every configuration file is (regular file, size-limited, never blocking), then handed
  // to SDL from memory: SDL never opens the path itself.
  ConfigError ce;
  const std::optional<std::string> text =
      readConfigFile(path, kMaxControllerDbBytes, "game controller mapping database", ce);
  if (!text) {
    err = ce.str();
    return -1;
  }
  SDL_RWops* rw = SDL_RWFromConstMem(text->data(), static_cast<int>(text->size()));
  const int n = rw ? SDL_GameControllerAddMappingsFromRW(rw, 1) : -1;
  if (n < 0) {
    err = path + ": found a file SDL cannot read as game controller mappings (" +
          std::string(SDL_GetError()) + "); allowed SDL's gamecontrollerdb.txt format";
    return -1;
  }
  // A pad that had no mapping before may be a game controller now.
  if (!impl_->gc && impl_->inited) impl_->openFirst();
  return n;
}

void InputDevice::pump() {
  SDL_PumpEvents();
  SDL_Event ev[32];
  for (;;) {
    const int n = SDL_PeepEvents(ev, 32, SDL_GETEVENT, SDL_JOYAXISMOTION, SDL_FINGERDOWN - 1);
    if (n <= 0) break;
    for (int i = 0; i < n; ++i) handleEvent(ev[i]);
  }
  for (;;) {
    const int n = SDL_PeepEvents(ev, 32, SDL_GETEVENT, SDL_KEYDOWN, SDL_KEYUP);
    if (n <= 0) break;
    for (int i = 0; i < n; ++i) handleEvent(ev[i]);
  }
}

void InputDevice::handleEvent(const SDL_Event& e) {
  Impl& d = *impl_;
  switch (e.type) {
    case SDL_CONTROLLERDEVICEADDED:
      if (!d.gc) d.open(e.cdevice.which);
      break;
    case SDL_CONTROLLERDEVICEREMOVED:
      if (d.gc && e.cdevice.which == d.id) {
        d.close("disconnected");
        d.openFirst();
      }
      break;
    case SDL_CONTROLLERDEVICEREMAPPED:
      if (d.gc && e.cdevice.which == d.id)
        d.messages.push_back("gamepad mapping updated: " + d.gc_name);
      break;
    case SDL_JOYDEVICEADDED:
      if (!SDL_IsGameController(e.jdevice.which)) {
        char guid[64];
        SDL_JoystickGetGUIDString(SDL_JoystickGetDeviceGUID(e.jdevice.which), guid, sizeof guid);
        const char* nm = SDL_JoystickNameForIndex(e.jdevice.which);
        d.messages.push_back(std::string("joystick '") + (nm ? nm : "unnamed") + "' (GUID " + guid +
                             ") has no game controller mapping: add its line from a "
                             "gamecontrollerdb.txt");
      }
      break;
    case SDL_CONTROLLERBUTTONDOWN:
      if (d.gc && e.cbutton.which == d.id) {
        const int b = e.cbutton.button;
        for (int a = 0; a < kPadActionCount; ++a) {
          const auto& list = mapping_.buttons[static_cast<std::size_t>(a)];
          if (std::find(list.begin(), list.end(), b) != list.end()) d.press(1u << a);
        }
        for (const auto& [btn, idx] : mapping_.select_buttons)
          if (btn == b) d.pending_select = idx;
      }
      break;
    case SDL_KEYDOWN:
    case SDL_KEYUP: {
      const int sc = e.key.keysym.scancode;
      if (sc <= 0 || sc >= SDL_NUM_SCANCODES) break;
      const bool down = e.type == SDL_KEYDOWN;
      d.keys[static_cast<std::size_t>(sc)] = down;
      if (down && e.key.repeat == 0) {
        // Key actions work with or without a gamepad (Escape stops whatever is connected).
        for (int a = 0; a < kPadActionCount; ++a) {
          const auto& list = mapping_.keys[static_cast<std::size_t>(a)];
          if (std::find(list.begin(), list.end(), sc) != list.end()) d.press(1u << a);
        }
        for (const auto& [key, idx] : mapping_.select_keys)
          if (key == sc) d.pending_select = idx;
      }
      break;
    }
    default:
      break;
  }
}

InputSample InputDevice::read() {
  Impl& d = *impl_;
  if (d.gc && !SDL_GameControllerGetAttached(d.gc)) {
    d.close("disconnected");
    d.openFirst();
  }
  InputSample s;
  if (d.gc) {
    s.connected = true;
    for (std::size_t i = 0; i < static_cast<std::size_t>(control::kAxes); ++i) {
      double v = 0;
      for (const AxisTerm& t : mapping_.axes[i]) {
        double x = 0;
        if (t.is_button) {
          x = SDL_GameControllerGetButton(d.gc, static_cast<SDL_GameControllerButton>(t.source))
                  ? 1.0
                  : 0.0;
        } else {
          const auto ax = static_cast<SDL_GameControllerAxis>(t.source);
          const double raw = SDL_GameControllerGetAxis(d.gc, ax) / 32767.0;
          const bool trigger =
              ax == SDL_CONTROLLER_AXIS_TRIGGERLEFT || ax == SDL_CONTROLLER_AXIS_TRIGGERRIGHT;
          x = trigger ? applyDeadzone(std::max(raw, 0.0), mapping_.trigger_deadzone)
                      : applyDeadzone(raw, mapping_.deadzone);
        }
        v += t.scale * x;
      }
      s.axes[static_cast<Eigen::Index>(i)] = std::clamp(v, -1.0, 1.0);
    }
  } else {
    s.keyboard = true;
    for (std::size_t i = 0; i < static_cast<std::size_t>(control::kAxes); ++i) {
      double v = 0;
      for (int sc : mapping_.key_plus[i])
        if (d.keys[static_cast<std::size_t>(sc)]) {
          v += 1;
          break;
        }
      for (int sc : mapping_.key_minus[i])
        if (d.keys[static_cast<std::size_t>(sc)]) {
          v -= 1;
          break;
        }
      s.axes[static_cast<Eigen::Index>(i)] = v * mapping_.key_deflection;
    }
  }
  s.actions = d.pending_actions;
  s.select = d.pending_select;
  d.pending_actions = 0;
  d.pending_select = -1;
  return s;
}

std::array<double, 6> InputDevice::rawAxes() const {
  std::array<double, 6> a{};
  if (!impl_->gc) return a;
  for (int i = 0; i < 6; ++i) {
    const auto ax = static_cast<SDL_GameControllerAxis>(i);
    const double raw = SDL_GameControllerGetAxis(impl_->gc, ax) / 32767.0;
    a[static_cast<std::size_t>(i)] = std::clamp(raw, -1.0, 1.0);
  }
  return a;
}

bool InputDevice::rumble(double intensity, int ms) noexcept {
  if (!impl_->gc) return false;
  const auto level = static_cast<Uint16>(std::lround(std::clamp(intensity, 0.0, 1.0) * 65535.0));
  return SDL_GameControllerRumble(impl_->gc, level, level, static_cast<Uint32>(std::max(ms, 0))) ==
         0;
}

bool InputDevice::hasRumble() const noexcept {
  return impl_->gc != nullptr && SDL_GameControllerHasRumble(impl_->gc) == SDL_TRUE;
}

bool InputDevice::connected() const noexcept { return impl_->gc != nullptr; }

std::string InputDevice::name() const {
  return impl_->gc ? "gamepad " + impl_->gc_name : std::string("keyboard");
}

std::vector<std::string> InputDevice::takeMessages() {
  std::vector<std::string> out;
  out.swap(impl_->messages);
  return out;
}

}  // namespace forcelab::app
