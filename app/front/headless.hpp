// A scenario run headless (fast or --realtime), and what the program says around any run.
#pragma once

#include <memory>
#include <string>

#include "app/config/scenario.hpp"
#include "app/front/options.hpp"

namespace forcelab::app {

class Simulation;

/// Runs the scenario headless and writes DIR/log.csv and DIR/summary.json. Returns the exit
/// status (0, 1, 2 or 3 as the contract says).
int runHeadless(const Scenario& sc, const Options& o);

/// The exit of a program stopped by SIGINT or SIGTERM before its run started (while the scenario,
/// the URDF or the power-up loaded): one line on stderr, nothing written, exit status 1.
int interruptedAtStart();

/// The line a headless run prints on stdout at the end (README, "Command line").
std::string runSummaryLine(const Simulation& sim, const std::string& out_dir);

/// Prints the simulation's notices (Simulation::notices) to stderr, "forcelab: note: ..." one
/// line each, each distinct line once per process (a reset or a reload of the same arm repeats
/// nothing).
void printNotices(const Simulation& sim);

}  // namespace forcelab::app
