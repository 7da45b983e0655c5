// Sweep speed: runs per second of the default press scenario (4 s, as shipped) through the sweep
// runner at 1 and 2 workers, and what a point costs beyond its simulated cycles (the scenario
// parsed with the point's overrides, the URDF from the cache, the Simulation built with its 0.5 s
// power-up on the brakes, or with the power-up restored as the sweep's workers do, and the
// metrics from the log ring).
#include <benchmark/benchmark.h>

#include <string>

#include "app/analysis/metrics.hpp"
#include "app/config/scenario.hpp"
#include "app/config/validate.hpp"
#include "app/runtime/simulation.hpp"
#include "app/sweep/runner.hpp"
#include "app/sweep/spec.hpp"

namespace {

namespace app = forcelab::app;

const std::string kAssets = FORCELAB_ASSET_DIR;
const std::string kPress = kAssets + "/scenarios/default.yaml";

std::string pressText() {
  app::ConfigError e;
  return app::readConfigFile(kPress, app::kMaxScenarioBytes, "scenario", e).value_or("");
}

/// A spec of `n` points: the default press at n seeds.
app::sweep::Spec pressSpec(int n) {
  app::ConfigError e;
  auto s = app::sweep::parseSpecText("scenario: default.yaml\nseeds: " + std::to_string(n) +
                                         "\naxes:\n  surface.stiffness: [1.0e4]\n"
                                         "  sensor.noise: [0.1]\n"
                                         "map: {x: surface.stiffness, y: sensor.noise}\n",
                                     kAssets + "/sweeps/bench.yaml", kAssets, e);
  return s ? *s : app::sweep::Spec{};
}

/// Runs per second at state.range(0) workers: each iteration runs 8 points (4 per worker at 2).
void BM_sweep_runs(benchmark::State& state) {
  const app::sweep::Spec spec = pressSpec(8);
  if (spec.points() != 8) {
    state.SkipWithError("spec");
    return;
  }
  const app::sweep::Runner runner(spec, pressText(), kAssets, {2});
  app::sweep::RunOptions opt;
  opt.jobs = static_cast<int>(state.range(0));
  std::vector<app::sweep::PointResult> out;
  std::string err;
  for (auto _ : state) {
    if (!runner.runAll(opt, out, err)) state.SkipWithError("interrupted");
    benchmark::DoNotOptimize(out.data());
  }
  state.SetItemsProcessed(state.iterations() * 8);
  state.counters["runs_per_s"] =
      benchmark::Counter(static_cast<double>(state.iterations() * 8), benchmark::Counter::kIsRate);
}
BENCHMARK(BM_sweep_runs)->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond)->UseRealTime();

/// Set-up of a point: its scenario parsed from the base text with its overrides (the URDF from
/// loadArmCached) and the Simulation built, with the power-up from `cache` when there is one.
void pointSetup(benchmark::State& state, app::PowerUpCache* cache) {
  const app::sweep::Spec spec = pressSpec(1);
  const std::string text = pressText();
  app::Simulation::Options so;
  so.power_ups = cache;
  for (auto _ : state) {
    app::ParseOptions po;
    po.overrides = spec.overrides(0);
    app::ScenarioError se;
    auto sc = app::parseScenarioText(text, spec.scenario_path, kAssets, se, po);
    std::string err;
    auto sim_made =
        sc ? app::Simulation::create(*sc, so)
           : forcelab::Result<std::unique_ptr<app::Simulation>>(forcelab::Error{se.str()});
    err = sim_made ? std::string() : sim_made.error();
    std::unique_ptr<app::Simulation> sim = sim_made ? std::move(*sim_made) : nullptr;
    if (!sim) state.SkipWithError("create");
    benchmark::DoNotOptimize(sim.get());
  }
}

/// A point's set-up with its 0.5 s power-up on the brakes simulated.
void BM_sweep_point_setup(benchmark::State& state) { pointSetup(state, nullptr); }
BENCHMARK(BM_sweep_point_setup)->Unit(benchmark::kMillisecond);

/// The same set-up as a sweep's worker does it: the power-up restored from the worker's
/// PowerUpCache (kept by the first point of this arm and world) instead of simulated again.
void BM_sweep_point_setup_kept(benchmark::State& state) {
  app::PowerUpCache cache;
  pointSetup(state, &cache);
  state.counters["restored"] = static_cast<double>(cache.restored());
  state.counters["simulated"] = static_cast<double>(cache.simulated());
}
BENCHMARK(BM_sweep_point_setup_kept)->Unit(benchmark::kMillisecond);

/// Of that set-up, the part before the Simulation: parsing the scenario with the overrides.
void BM_sweep_point_parse(benchmark::State& state) {
  const app::sweep::Spec spec = pressSpec(1);
  const std::string text = pressText();
  for (auto _ : state) {
    app::ParseOptions po;
    po.overrides = spec.overrides(0);
    app::ScenarioError se;
    auto sc = app::parseScenarioText(text, spec.scenario_path, kAssets, se, po);
    if (!sc) state.SkipWithError("parse");
    benchmark::DoNotOptimize(sc->duration);
  }
}
BENCHMARK(BM_sweep_point_parse)->Unit(benchmark::kMillisecond);

/// The simulated cycles of a point (4 s at 300 Hz: 1201 cycles).
void BM_sweep_point_cycles(benchmark::State& state) {
  app::ScenarioError se;
  auto sc = app::parseScenario(kPress, kAssets, se);
  for (auto _ : state) {
    state.PauseTiming();
    std::string err;
    auto sim_made = app::Simulation::create(*sc);
    err = sim_made ? std::string() : sim_made.error();
    std::unique_ptr<app::Simulation> sim = sim_made ? std::move(*sim_made) : nullptr;
    state.ResumeTiming();
    while (!sim->finished()) sim->cycle();
    benchmark::DoNotOptimize(sim->time());
    state.PauseTiming();
    sim.reset();
    state.ResumeTiming();
  }
}
BENCHMARK(BM_sweep_point_cycles)->Unit(benchmark::kMillisecond);

/// The metrics of a finished point, from its log ring.
void BM_sweep_point_metrics(benchmark::State& state) {
  app::ScenarioError se;
  auto sc = app::parseScenario(kPress, kAssets, se);
  std::string err;
  auto sim_made = app::Simulation::create(*sc);
  err = sim_made ? std::string() : sim_made.error();
  std::unique_ptr<app::Simulation> sim = sim_made ? std::move(*sim_made) : nullptr;
  while (!sim->finished()) sim->cycle();
  for (auto _ : state) {
    const auto m = app::analysis::computeMetrics(app::analysis::signalsOf(sim->log()));
    benchmark::DoNotOptimize(m.axes.data());
  }
}
BENCHMARK(BM_sweep_point_metrics)->Unit(benchmark::kMillisecond);

}  // namespace
