// A finished (or interrupted) Simulation judged against its scenario's expectations: what a
// headless run, `forcelab test` and a sweep's point each do after the last cycle.
#pragma once

#include <vector>

#include "app/analysis/expect_eval.hpp"
#include "app/runtime/simulation.hpp"

namespace forcelab::app::analysis {

struct Judgement {
  std::vector<ExpectResult> results;  // one per expectation, in the file's order
  RunMetrics metrics;
  double wall_s = 0;           // s the evaluation took (signals copied, metrics, checks)
  bool stop_expected = false;  // the run's safety stop is one an expectation asks for
  [[nodiscard]] bool failed() const { return tally(results).failed > 0; }
};

/// Copies the run's signals from its log, computes the metrics and judges the expectations
/// (complete when the run reached its duration).
Judgement judgeRun(const Simulation& sim);

}  // namespace forcelab::app::analysis
