// A recorded desktop session written as a scenario (--record-session, the Run panel's "save
// session"): the arm, world, rates, seed and filters the session ran with; the strategy and gains
// at the start; every 30 Hz reader sample that changed as `input:` entries (the deflections after
// dead zone and mapping, exactly as the controller saw them); every applied action (strategy
// switch, gain change, hybrid switching direction and thresholds, sensor re-zero, safety stop and
// clear, and the scenario's own events) as `events:`. Times are the control cycles at which each
// took effect (t = cycle / rate, written in shortest round-trip form), so nothing is rounded away:
// `forcelab --headless --scenario FILE --out DIR` reproduces the session's log.csv byte for byte
// (while "record" stayed on and the log ring did not wrap).
#pragma once

#include <string>

#include "app/runtime/simulation.hpp"

namespace forcelab::app {

/// The simulation's session record as a scenario (the simulation must have one:
/// Simulation::Options::record_inputs > 0): its scenario, with the record's length, start strategy
/// and gains, inputs and actions (a gain change as the gains it changed).
Scenario sessionScenario(const Simulation& sim);
/// That scenario's text, through the key table's writer (scenarioYaml). `note` goes into the
/// file's first comment; `nodes` receives the count of YAML nodes written.
std::string sessionScenarioText(const Simulation& sim, const std::string& note,
                                std::size_t* nodes = nullptr);

/// Writes it atomically. False with `err` naming the file (or saying why there is nothing to
/// write, or that the text is more than the scenario reader takes: kMaxScenarioBytes or
/// kMaxScenarioNodes); `warning` receives a line when the record is incomplete (inputs or
/// actions beyond its capacity).
bool writeSessionScenario(const Simulation& sim, const std::string& path, std::string& err,
                          std::string* warning = nullptr);

}  // namespace forcelab::app
