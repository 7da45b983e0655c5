#include "app/front/display.hpp"

#include <cstdlib>

namespace forcelab::app {

std::string noDisplayProblem() {
  auto set = [](const char* name) {
    const char* v = std::getenv(name);
    return v != nullptr && *v != '\0';
  };
  // SDL picks X11 through DISPLAY and Wayland through WAYLAND_DISPLAY; a driver chosen by name
  // (SDL_VIDEODRIVER=offscreen, kmsdrm...) is the user's decision. Without any of them SDL's
  // video start-up has nothing to connect to (and on some systems waits for a Wayland compositor
  // that never comes).
  if (set("DISPLAY") || set("WAYLAND_DISPLAY") || set("SDL_VIDEODRIVER")) return {};
  return "found no display (DISPLAY and WAYLAND_DISPLAY are not set); allowed the desktop app on "
         "a desktop session, or without a window: forcelab --headless --scenario FILE --out DIR, "
         "or under a virtual X display: xvfb-run -a forcelab ...";
}

}  // namespace forcelab::app
