// A scenario run as fast as the machine allows: the loop every headless front end shares (the
// command line's headless run, forcelab test, the sweep runner's points, the Python module's
// runs).
#pragma once

#include <atomic>
#include <functional>

#include "app/runtime/simulation.hpp"

namespace forcelab::app {

/// Runs the simulation's cycles one after another on the calling thread (deterministic: the
/// same scenario gives the same log whoever calls it), timing each (RunStats::cycle_us), until
/// the run has run its duration, SIGINT or SIGTERM arrived (stop_signals::requested) or `cancel`
/// is set (a front end's own stop: the Python module's Ctrl-C). Both stops are read once a cycle.
/// `every256`, when set, is called after every 256th cycle, outside the cycle (the command line's
/// progress line). True when the run reached its end. The caller measures RunStats::wall_s.
bool runFast(Simulation& sim, const std::atomic<bool>* cancel = nullptr,
             const std::function<void()>& every256 = {});

}  // namespace forcelab::app
