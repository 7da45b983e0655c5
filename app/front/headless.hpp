// The two ways a scenario runs: headless (fast or --realtime) and the desktop app.
#pragma once

#include <memory>
#include <string>

#include "app/config/scenario.hpp"
#include "app/input/gamepad.hpp"

namespace forcelab::app {

class Simulation;
class VirtualPad;

/// The exit status of a run whose expectations failed (README, "Scenarios as tests"): not 0, 1, 2
/// or 3. A safety stop the file does not expect stays 3.
inline constexpr int kExitExpectationFailed = 4;

struct Options {
  bool headless = false, realtime = false, quiet = false;
  bool play_script = false;  // desktop app: play the scenario's input script from the start
  double log_memory_mb = 0;  // desktop app: the log ring's size (0: the scenario's log.memory_mb)
  std::string scenario, out, screenshot;
  std::string record_session;  // desktop app: write the session as a scenario when it closes
  std::string reference;       // desktop app: a log.csv drawn as the reference run
  std::string sweep_results;   // desktop app: a sweep's results.csv to show as a map
  Mapping mapping = defaultMapping();  // gamepad and keyboard (desktop app)
  std::string controller_db;           // SDL gamecontrollerdb.txt to load (desktop app)
  std::shared_ptr<VirtualPad> pad;     // scripted SDL virtual gamepad, parsed (desktop app)
  ParseOptions parse;                  // --set KEY=VALUE overrides, --keep-events, --no-expect
};


/// Runs the scenario headless and writes DIR/log.csv and DIR/summary.json. Returns the exit
/// status (0, 1, 2 or 3 as the contract says).
int runHeadless(const Scenario& sc, const Options& o);
/// Runs every cycle of a scenario run as fast as the machine allows (single thread:
/// deterministic) until its end or a stop signal. `progress`: keep a line on stderr current with
/// the simulated time and the real-time factor (a terminal only: progressTerminal()).
void runFast(Simulation& sim, bool progress);
/// Whether stderr is a terminal (progress lines go there, never into a pipe or a file).
bool progressTerminal();
/// Opens the desktop app on the scenario.
int runDesktop(const Scenario& sc, const Options& o);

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
