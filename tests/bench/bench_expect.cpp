// What judging a run by its expectations costs beside the run itself: the shipped integral press
// (4 s, 1201 rows) run once, then its expect: block judged from its log ring (the rows copied,
// the metrics computed, the six checks), as every headless run and every `forcelab test` case
// does after its last cycle; and the checks alone on copied signals (force_steps.yaml's, with
// event-relative windows). The run they add to is BM_sweep_point_cycles (the same 1201 cycles of
// the default press).
#include <benchmark/benchmark.h>

#include <memory>
#include <string>

#include "app/analysis/expect_eval.hpp"
#include "app/analysis/run_judge.hpp"
#include "app/config/scenario.hpp"
#include "app/runtime/simulation.hpp"

namespace {

namespace app = forcelab::app;
namespace an = forcelab::app::analysis;

const std::string kAssets = FORCELAB_ASSET_DIR;

std::unique_ptr<app::Simulation> ranScenario(const std::string& file) {
  app::ScenarioError e;
  auto sc = app::parseScenario(kAssets + "/scenarios/" + file, kAssets, e);
  if (!sc) return nullptr;
  std::string err;
  auto sim_made = app::Simulation::create(*sc);
  err = sim_made ? std::string() : sim_made.error();
  std::unique_ptr<app::Simulation> sim = sim_made ? std::move(*sim_made) : nullptr;
  if (!sim) return nullptr;
  while (!sim->finished()) sim->cycle();
  return sim;
}

/// The judgement of a finished run, from its log ring (what runHeadless adds to a run).
void BM_expect_judge_run(benchmark::State& state) {
  const auto sim = ranScenario("integral.yaml");
  if (!sim || sim->scenario().expect.empty()) {
    state.SkipWithError("scenario");
    return;
  }
  for (auto _ : state) {
    an::Judgement j = an::judgeRun(*sim);
    benchmark::DoNotOptimize(j.results.data());
  }
  state.counters["rows"] = static_cast<double>(sim->log().size());
  state.counters["checks"] = static_cast<double>(sim->scenario().expect.size());
}
BENCHMARK(BM_expect_judge_run)->Unit(benchmark::kMicrosecond);

/// The checks alone on signals already copied (the desktop app's live view does this twice a
/// second): force_steps.yaml's six, two of them windows after the strategy switch.
void BM_expect_evaluate(benchmark::State& state) {
  const auto sim = ranScenario("force_steps.yaml");
  if (!sim || sim->scenario().expect.empty()) {
    state.SkipWithError("scenario");
    return;
  }
  const an::RunSignals s = an::signalsOf(sim->log());
  const an::RunMetrics m = an::computeMetrics(s);
  for (auto _ : state) {
    auto r = an::evaluateExpectations(sim->scenario().expect, s, m, true);
    benchmark::DoNotOptimize(r.data());
  }
  state.counters["rows"] = static_cast<double>(s.size());
}
BENCHMARK(BM_expect_evaluate)->Unit(benchmark::kMicrosecond);

}  // namespace
