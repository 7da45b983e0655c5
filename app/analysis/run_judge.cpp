#include "app/analysis/run_judge.hpp"

#include <chrono>

namespace forcelab::app::analysis {

Judgement judgeRun(const Simulation& sim) {
  const auto t0 = std::chrono::steady_clock::now();
  Judgement j;
  const std::vector<Expectation>& ex = sim.scenario().expect;
  if (ex.empty()) return j;  // nothing to judge: no copy of the log
  const RunSignals s = signalsOf(sim.log(), SIZE_MAX, expectNeedsAllSignals(ex));
  j.metrics = computeMetrics(s);
  j.results = evaluateExpectations(ex, s, j.metrics, sim.finished());
  j.stop_expected = sim.stats().safety && stopExpected(ex, j.results);
  j.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return j;
}

}  // namespace forcelab::app::analysis
