// A scenario run headless (fast or --realtime), and what the program says around any run.
#pragma once

#include <memory>
#include <string>

#include "app/config/scenario.hpp"
#include "app/front/options.hpp"

namespace forcelab::app {

class Simulation;

/// The exit status of a run whose expectations failed (README, "Scenarios as tests"): not 0, 1, 2
/// or 3. A safety stop the file does not expect stays 3.
inline constexpr int kExitExpectationFailed = 4;

/// Runs the scenario headless and writes DIR/log.csv and DIR/summary.json. Returns the exit
/// status (0, 1, 2 or 3 as the contract says).
int runHeadless(const Scenario& sc, const Options& o);

/// Runs every cycle of a scenario run as fast as the machine allows (single thread:
/// deterministic) until its end or a stop signal. `progress`: keep a line on stderr current with
/// the simulated time and the real-time factor (a terminal only: progressTerminal()).
void runFast(Simulation& sim, bool progress);
/// Whether stderr is a terminal (progress lines go there, never into a pipe or a file).
bool progressTerminal();

/// The exit of a program stopped by SIGINT or SIGTERM before its run started (while the scenario,
/// the URDF or the power-up loaded): one line on stderr, nothing written, exit status 1.
int interruptedAtStart();

/// The line a headless run prints on stdout at the end (README, "Command line").
/// `expect`: the summary of its expectations (analysis::expectSummary), ending the line.
std::string runSummaryLine(const Simulation& sim, const std::string& out_dir,
                           const std::string& expect = {});

/// The exit status of a finished run: 3 for a safety stop the expectations do not ask for, else
/// kExitExpectationFailed when one failed, else 0.
int runExitStatus(const Simulation& sim, bool stop_expected, bool expectation_failed);

/// Prints the simulation's notices (Simulation::notices) to stderr, "forcelab: note: ..." one
/// line each, each distinct line once per process (a reset or a reload of the same arm repeats
/// nothing).
void printNotices(const Simulation& sim);

}  // namespace forcelab::app
