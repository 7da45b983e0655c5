// A frame of the app (3-D view and panels) rendered offscreen through OSMesa to a PNG: the
// headless --screenshot.
#pragma once

#include <string>

#include "app/runtime/simulation.hpp"

namespace forcelab::app {

/// Renders the simulation's present frame (its log's last seconds in the plots) to `path`.
bool renderScreenshot(const Simulation& sim, const std::string& path, std::string& err);

}  // namespace forcelab::app
