// The accessor layer of forcelab.Scenario: a parsed scenario as one nested Python dict, key by
// key (sc["controller.gains.Kfi"], sc.surface.stiffness). Kept in one place on purpose: when the
// scenario key table binds every key to its member (issue 19), this becomes that table's loop.
#pragma once

#include <pybind11/pybind11.h>

#include "app/config/scenario.hpp"

namespace forcelab::python {

/// Every key of `sc` as the parser left it, nested as the file nests it. Lists per joint are as
/// parsed (empty: not given, the key's default rule applies; README "Scenario files"), except
/// controller.gains: every gain of the strategy with the value a run starts with (the file's, or
/// the default on this arm: app::startParams, as app::Simulation takes it). Events' gains are
/// the changes the file writes.
pybind11::dict scenarioValues(const app::Scenario& sc);

}  // namespace forcelab::python
