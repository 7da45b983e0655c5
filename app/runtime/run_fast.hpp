// A scenario run as fast as the machine allows: the loop every headless front end shares (the
// command line's headless run, the sweep runner's points, the Python module's runs).
#pragma once

#include <atomic>

#include "app/runtime/simulation.hpp"

namespace forcelab::app {

/// Runs the simulation's cycles one after another on the calling thread (deterministic: the
/// same scenario gives the same log whoever calls it), timing each (RunStats::cycle_us), until
/// the run has run its duration, SIGINT or SIGTERM arrived (stop_signals::requested) or `cancel`
/// is set (a front end's own stop: the Python module's Ctrl-C). Both stops are read once a cycle.
/// True when the run reached its end. The caller measures RunStats::wall_s.
bool runFast(Simulation& sim, const std::atomic<bool>* cancel = nullptr) noexcept;

}  // namespace forcelab::app
