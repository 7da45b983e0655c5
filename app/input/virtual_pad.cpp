#include "app/input/virtual_pad.hpp"

#include <SDL.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <optional>
#include <sstream>

#include "app/config/validate.hpp"

namespace forcelab::app {

namespace {
int SDLCALL onRumble(void* user, Uint16 low, Uint16 high) {
  auto* level = static_cast<std::atomic<int>*>(user);
  level->store(std::max<int>(low, high), std::memory_order_relaxed);
  return 0;
}
/// The rest of a click, widgets or drag line (after T and the word), or false with why not.
bool parseGuiStep(const std::string& what, std::istringstream& ss, GuiStep& g, std::string& why) {
  if (what == "drag") {
    double dx = 0, dy = 0;
    if (!(ss >> g.widget >> dx >> dy) || !std::isfinite(dx) || !std::isfinite(dy) ||
        std::abs(dx) > 10000 || std::abs(dy) > 10000) {
      why = "drag needs a WIDGET id and DX DY in pixels (at most 10000)";
      return false;
    }
    g.kind = GuiStep::Kind::kDrag;
    g.dx = static_cast<float>(dx);
    g.dy = static_cast<float>(dy);
    return true;
  }
  std::string rest;
  std::getline(ss, rest);
  const auto b = rest.find_first_not_of(" \t");
  const auto e = rest.find_last_not_of(" \t\r");
  if (b == std::string::npos) {
    why = what + (what == "click" ? " needs a WIDGET id (e.g. button:pause)" : " needs a FILE");
    return false;
  }
  g.kind = what == "click" ? GuiStep::Kind::kClick : GuiStep::Kind::kWidgets;
  (what == "click" ? g.widget : g.file) = rest.substr(b, e - b + 1);
  return true;
}

}  // namespace

std::unique_ptr<VirtualPad> VirtualPad::load(const std::string& path, std::string& err) {
  ConfigError ce;
  const std::optional<std::string> text =
      readConfigFile(path, kMaxVirtualPadBytes, "virtual gamepad script", ce);
  if (!text) {
    err = ce.str();
    return nullptr;
  }
  return parse(*text, path, err);
}

std::unique_ptr<VirtualPad> VirtualPad::parse(const std::string& text, const std::string& path,
                                              std::string& err) {
  std::istringstream f(text);
  std::unique_ptr<VirtualPad> pad(new VirtualPad());
  std::string line;
  int n = 0;
  double last_t = 0;
  while (std::getline(f, line)) {
    ++n;
    if (auto h = line.find('#'); h != std::string::npos) line.resize(h);
    std::istringstream ss(line);
    double t = 0;
    std::string what, name;
    if (!(ss >> t)) {
      if (line.find_first_not_of(" \t\r") == std::string::npos) continue;
      err = path + ":" + std::to_string(n) + ": found '" + line +
            "'; allowed 'T axis|press|click|drag|widgets|quit'";
      return nullptr;
    }
    if (!std::isfinite(t) || t < last_t) {
      err = path + ":" + std::to_string(n) + ": time must be finite and non-decreasing";
      return nullptr;
    }
    last_t = t;
    ss >> what;
    Step s{t, Step::Kind::kQuit, 0, 0};
    if (what == "axis") {
      double v = 0;
      if (!(ss >> name >> v) || !std::isfinite(v) || v < -1 || v > 1) {
        err = path + ":" + std::to_string(n) + ": axis needs NAME and a VALUE in [-1, 1]";
        return nullptr;
      }
      const SDL_GameControllerAxis a = SDL_GameControllerGetAxisFromString(name.c_str());
      if (a == SDL_CONTROLLER_AXIS_INVALID) {
        err = path + ":" + std::to_string(n) + ": found axis '" + name +
              "'; allowed leftx lefty rightx righty lefttrigger righttrigger";
        return nullptr;
      }
      s.kind = Step::Kind::kAxis;
      s.id = a;
      s.value = v;
    } else if (what == "press") {
      const SDL_GameControllerButton b = (ss >> name)
                                             ? SDL_GameControllerGetButtonFromString(name.c_str())
                                             : SDL_CONTROLLER_BUTTON_INVALID;
      if (b == SDL_CONTROLLER_BUTTON_INVALID) {
        err = path + ":" + std::to_string(n) + ": found button '" + name +
              "'; allowed an SDL game controller button name (a, b, rightshoulder, ...)";
        return nullptr;
      }
      s.kind = Step::Kind::kPress;
      s.id = b;
      pad->steps_.push_back(s);
      s.t = t + 0.1;  // held for 0.1 s, then released
      s.kind = Step::Kind::kRelease;
    } else if (what == "click" || what == "widgets" || what == "drag") {
      std::string why;
      if (!parseGuiStep(what, ss, s.gui, why)) {
        err = path + ":" + std::to_string(n) + ": " + why;
        return nullptr;
      }
      s.kind = Step::Kind::kGui;
    } else if (what != "quit") {
      err = path + ":" + std::to_string(n) + ": found '" + what +
            "'; allowed axis, press, click, drag, widgets, quit";
      return nullptr;
    }
    pad->steps_.push_back(s);
  }
  std::stable_sort(pad->steps_.begin(), pad->steps_.end(),
                   [](const Step& a, const Step& b) { return a.t < b.t; });
  return pad;
}

VirtualPad::~VirtualPad() {
  if (joy_ != nullptr) SDL_JoystickClose(static_cast<SDL_Joystick*>(joy_));
  if (index_ >= 0) SDL_JoystickDetachVirtual(index_);
}

bool VirtualPad::attach(std::string& err) {
  SDL_VirtualJoystickDesc desc;
  SDL_zero(desc);
  desc.version = SDL_VIRTUAL_JOYSTICK_DESC_VERSION;
  desc.type = SDL_JOYSTICK_TYPE_GAMECONTROLLER;
  desc.naxes = SDL_CONTROLLER_AXIS_MAX;
  desc.nbuttons = SDL_CONTROLLER_BUTTON_MAX;
  desc.name = "forcelab virtual gamepad";
  desc.userdata = &rumble_;
  desc.Rumble = onRumble;
  index_ = SDL_JoystickAttachVirtualEx(&desc);
  if (index_ < 0) {
    err = std::string("cannot attach a virtual gamepad: ") + SDL_GetError();
    return false;
  }
  SDL_Joystick* j = SDL_JoystickOpen(index_);
  if (j == nullptr) {
    err = std::string("cannot open the virtual gamepad: ") + SDL_GetError();
    return false;
  }
  joy_ = j;
  // Triggers rest at raw -32768 (SDL maps -32768..32767 to 0..32767 for triggers).
  SDL_JoystickSetVirtualAxis(j, SDL_CONTROLLER_AXIS_TRIGGERLEFT, -32768);
  SDL_JoystickSetVirtualAxis(j, SDL_CONTROLLER_AXIS_TRIGGERRIGHT, -32768);
  return true;
}

bool VirtualPad::play(double t) {
  auto* j = static_cast<SDL_Joystick*>(joy_);
  bool go_on = true;
  ++calls_since_press_;
  while (next_ < steps_.size() && steps_[next_].t <= t) {
    // SDL turns a virtual button's state into an event when it next pumps; a press and its
    // release within one pump would coalesce into no event at all, so a release waits until the
    // app has run a few frames (pumps) since the press, however slow its frames are.
    if (steps_[next_].kind == Step::Kind::kRelease && calls_since_press_ < 3) break;
    const Step& s = steps_[next_++];
    switch (s.kind) {
      case Step::Kind::kAxis: {
        const bool trigger =
            s.id == SDL_CONTROLLER_AXIS_TRIGGERLEFT || s.id == SDL_CONTROLLER_AXIS_TRIGGERRIGHT;
        // Triggers: 0..1 -> raw -32768..32767; sticks: -1..1 -> raw.
        const double raw = trigger ? -32768.0 + s.value * 65535.0 : s.value * 32767.0;
        if (j) SDL_JoystickSetVirtualAxis(j, s.id, static_cast<Sint16>(std::lround(raw)));
        break;
      }
      case Step::Kind::kPress:
        if (j) SDL_JoystickSetVirtualButton(j, s.id, 1);
        calls_since_press_ = 0;
        break;
      case Step::Kind::kRelease:
        if (j) SDL_JoystickSetVirtualButton(j, s.id, 0);
        break;
      case Step::Kind::kGui:
        gui_.push_back(s.gui);
        break;
      case Step::Kind::kQuit: {
        SDL_Event e;
        SDL_zero(e);
        e.type = SDL_QUIT;
        SDL_PushEvent(&e);
        go_on = false;
        break;
      }
    }
  }
  return go_on;
}

}  // namespace forcelab::app
