// The desktop app: the live session in an SDL2 window, with the panels and plots of ui/.
#pragma once

#include "app/config/scenario.hpp"
#include "app/front/options.hpp"

namespace forcelab::app {

/// Opens the desktop app on the scenario; returns the exit status when the window closes.
int runDesktop(const Scenario& sc, const Options& o);

}  // namespace forcelab::app
