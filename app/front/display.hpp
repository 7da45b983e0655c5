// Whether the desktop app can open a window at all: checked once, before anything is read or
// drawn, so that a user on a server or over SSH without a display learns it at once.
#pragma once

#include <string>

namespace forcelab::app {

/// "" when there is a display to open the desktop app's window on (an X display or a Wayland
/// socket named by the environment, or SDL_VIDEODRIVER set on purpose), else the one line to
/// print: what is missing and the two ways to run without one (--headless, a virtual X display).
std::string noDisplayProblem();

}  // namespace forcelab::app
