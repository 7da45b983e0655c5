// A scenario's expectations (app/config/expectations.hpp) judged on a run: pure functions over the
// run's signals (RunSignals, from the log ring or a log.csv) and its metrics (computeMetrics), the
// same after a headless run, in `forcelab test`, in a sweep's points and live in the desktop app
// (there on a copied snapshot of the log ring, on a thread of its own, never the control thread).
//
// Events come from what the log records: strategy switches and gain changes from its `event`
// column, mode switches from SHybrid (each axis that changes mode in a row is one), contacts and
// contact losses from `contact`, safety stops from `safety` (the rows where it becomes set).
// A window holds the rows with from <= t <= to. Checks on a run still going on (`complete`
// false: the desktop app's live session, an interrupted run) are pending while what they measure
// can still change: a window not yet over, a metric, a count still below its maximum, a stop
// that may still come; a count past its maximum, a stop that `none` forbids and a closed window
// are final at once.
#pragma once

#include <cstddef>
#include <vector>

#include "app/analysis/metrics.hpp"
#include "app/config/expectations.hpp"

namespace forcelab::app::analysis {

/// Whether the expectations read columns that RunSignals keeps only with all_signals
/// (Filter_Forc, Fdot, MezXVel, MezP, Tau, RefP).
bool expectNeedsAllSignals(const std::vector<Expectation>& ex);

/// The rows at which `e` happened in the run, in order (a row twice when two axes switched mode
/// in it).
std::vector<std::size_t> eventRows(const RunSignals& s, ExpectEvent e);

/// Judges every expectation. `m` is computeMetrics(s).
std::vector<ExpectResult> evaluateExpectations(const std::vector<Expectation>& ex,
                                               const RunSignals& s, const RunMetrics& m,
                                               bool complete);

struct ExpectTally {
  int met = 0, failed = 0, pending = 0;
  const ExpectResult* first_failed = nullptr;
};
ExpectTally tally(const std::vector<ExpectResult>& r);

/// "3/3 expectations met", or "expectation failed (line 14): TEXT; measured VALUE" (the first
/// that failed), or "2/3 expectations met, 1 not judged (interrupted)"; empty without any.
std::string expectSummary(const std::vector<ExpectResult>& r);

/// Whether a safety stop that happened is one the expectations ask for (a passed safety_stop
/// entry naming a reason or any): then it is not a failure of the run.
bool stopExpected(const std::vector<Expectation>& ex, const std::vector<ExpectResult>& r);

}  // namespace forcelab::app::analysis
