// The accessor layer of forcelab.Scenario: a parsed scenario as one nested Python dict, key by
// key (sc["controller.gains.Kfi"], sc.surface.stiffness), read from the scenario key table's own
// YAML writer (app::scenarioYaml), so every key the table has is here and no list is kept twice.
#pragma once

#include <pybind11/pybind11.h>

#include "app/config/scenario.hpp"

namespace forcelab::python {

/// Every key of `sc` as app::scenarioYaml writes it, nested as the file nests it, except
/// controller.gains: every gain of the strategy with the value a run starts with (the file's, or
/// the default on this arm: app::startParams, as app::Simulation takes it). Events' gains are
/// the changes the file writes.
pybind11::dict scenarioValues(const app::Scenario& sc);

}  // namespace forcelab::python
