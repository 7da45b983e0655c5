#include "app/sweep/runner.hpp"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <condition_variable>
#include <filesystem>
#include <mutex>
#include <thread>

#include "app/analysis/expect_eval.hpp"
#include "app/config/scenario.hpp"
#include "app/output/log_csv.hpp"
#include "app/runtime/rt.hpp"
#include "app/runtime/run_fast.hpp"
#include "app/runtime/simulation.hpp"
#include "app/sweep/pool.hpp"
#include "app/sweep/results.hpp"

namespace forcelab::app::sweep {

Runner::Runner(const Spec& spec, std::string base_text, std::string asset_dir,
               std::vector<int> metric_axes)
    : spec_(spec),
      base_text_(std::move(base_text)),
      asset_dir_(std::move(asset_dir)),
      metric_axes_(std::move(metric_axes)) {}

PointResult Runner::run(std::size_t index, const std::string& logs_dir,
                        const std::atomic<bool>* cancel) const {
  PointResult out;
  out.index = index;
  auto invalid = [&](const std::string& reason) {
    out.cls = analysis::Outcome::kInvalid;
    out.row = resultsRow(spec_, index, metric_axes_, nullptr, out.cls, reason);
    return out;
  };
  ParseOptions po;
  po.overrides = spec_.overrides(index);
  // Unless the sweep classifies by them, a point's expectations are not read (a duration on an
  // axis must not make a point invalid for a window it does not judge).
  if (!spec_.by_expectations) po.overrides.push_back(dropExpectations());
  ScenarioError se;
  const std::optional<Scenario> sc =
      parseScenarioText(base_text_, spec_.scenario_path, asset_dir_, se, po);
  if (!sc) return invalid(se.str());
  Simulation::Options so;
  so.power_ups = &power_ups_;
  auto made = Simulation::create(*sc, so);
  if (!made) return invalid(oneLine(made.error()));
  std::unique_ptr<Simulation> sim = std::move(*made);
  // A sweep point runs to its end unless the user interrupts.
  if (!runFast(*sim, cancel)) return out;
  const analysis::RunSignals s =
      analysis::signalsOf(sim->log(), SIZE_MAX, analysis::expectNeedsAllSignals(sc->expect));
  const analysis::RunMetrics m = analysis::computeMetrics(s);
  out.cls = analysis::classify(m);
  std::vector<ExpectResult> judged;
  if (spec_.by_expectations) {
    judged = analysis::evaluateExpectations(sc->expect, s, m, true);
    if (analysis::tally(judged).failed > 0) out.cls = analysis::Outcome::kFailedExpectation;
  }
  out.row = resultsRow(spec_, index, metric_axes_, &m, out.cls, "",
                       spec_.by_expectations ? &judged : nullptr);
  if (!logs_dir.empty()) {
    std::string err;
    const std::string path =
        (std::filesystem::path(logs_dir) / (std::to_string(index) + ".csv")).string();
    if (!writeLogCsv(sim->log(), sim->joints(), path, err)) {
      out.row.clear();
      out.error = err;
    }
  }
  return out;
}

bool Runner::runAll(const RunOptions& opt, std::vector<PointResult>& results,
                    std::string& err) const {
  err.clear();
  std::vector<std::size_t> indices;
  for (std::size_t i = opt.shard; i < spec_.points(); i += opt.shards) indices.push_back(i);
  results.assign(indices.size(), PointResult{});
  std::array<std::atomic<std::size_t>, analysis::kOutcomeCount> classes{};
  std::mutex mu;
  auto job = [&](std::size_t k) {
    if (opt.cancel != nullptr && opt.cancel->load()) return false;  // the front end's own stop
    PointResult r = run(indices[k], opt.logs_dir, opt.cancel);
    if (r.row.empty()) {  // interrupted mid-run, or its log could not be written
      if (!r.error.empty()) {
        std::lock_guard<std::mutex> lock(mu);
        if (err.empty()) err = r.error;
        return false;
      }
      // A stop signal: the pool stops taking points by itself; the front end's cancel stops it.
      return opt.cancel == nullptr || !opt.cancel->load();
    }
    classes[static_cast<std::size_t>(r.cls)].fetch_add(1);
    results[k] = std::move(r);
    return true;
  };
  auto tick = [&](const PoolStatus& ps) {
    if (!opt.progress) return;
    Progress p;
    p.done = ps.done;
    p.total = ps.total;
    p.elapsed_s = ps.elapsed_s;
    for (std::size_t c = 0; c < classes.size(); ++c) p.classes[c] = classes[c].load();
    opt.progress(p);
  };
  std::string pool_err;
  const bool complete =
      runPool(indices.size(), opt.jobs, job, tick, opt.progress_period_s, pool_err, opt.notice);
  if (!pool_err.empty()) err = pool_err;
  return complete && err.empty();
}

}  // namespace forcelab::app::sweep
