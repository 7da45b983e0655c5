#include "app/sweep/runner.hpp"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <condition_variable>
#include <filesystem>
#include <mutex>
#include <thread>

#include "app/config/scenario.hpp"
#include "app/output/log_csv.hpp"
#include "app/runtime/rt.hpp"
#include "app/runtime/run_fast.hpp"
#include "app/runtime/simulation.hpp"
#include "app/sweep/results.hpp"

namespace forcelab::app::sweep {

int workerCount(int jobs) {
  if (jobs > 0) return jobs;
  return static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
}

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
  ScenarioError se;
  const std::optional<Scenario> sc =
      parseScenarioText(base_text_, spec_.scenario_path, asset_dir_, se, po);
  if (!sc) return invalid(se.str());
  std::string err;
  std::unique_ptr<Simulation> sim = Simulation::create(*sc, err);
  if (!sim) return invalid(oneLine(err));
  // A sweep point runs to its end unless the user interrupts.
  if (!runFast(*sim, cancel)) return out;
  const analysis::RunMetrics m = analysis::computeMetrics(analysis::signalsOf(sim->log()));
  out.cls = analysis::classify(m);
  out.row = resultsRow(spec_, index, metric_axes_, &m, out.cls, "");
  if (!logs_dir.empty()) {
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
  std::atomic<std::size_t> next{0}, done{0};
  std::array<std::atomic<std::size_t>, 5> classes{};
  std::atomic<bool> failed{false};
  std::mutex mu;
  std::condition_variable cv;
  auto stopped = [&opt] {
    return stop_signals::requested() || (opt.cancel != nullptr && opt.cancel->load());
  };
  auto worker = [&] {
    while (!stopped() && !failed.load()) {
      const std::size_t k = next.fetch_add(1);
      if (k >= indices.size()) break;
      PointResult r = run(indices[k], opt.logs_dir, opt.cancel);
      if (r.row.empty()) {  // interrupted mid-run, or its log could not be written
        if (!r.error.empty()) {
          std::lock_guard<std::mutex> lock(mu);
          if (err.empty()) err = r.error;
          failed.store(true);
        }
        break;
      }
      classes[static_cast<std::size_t>(r.cls)].fetch_add(1);
      results[k] = std::move(r);
      if (done.fetch_add(1) + 1 == indices.size()) {
        std::lock_guard<std::mutex> lock(mu);
        cv.notify_all();
      }
    }
  };
  const int n = std::min<int>(workerCount(opt.jobs),
                              static_cast<int>(std::max<std::size_t>(1, indices.size())));
  const auto t0 = std::chrono::steady_clock::now();
  auto report = [&] {
    if (!opt.progress) return;
    Progress p;
    p.done = done.load();
    p.total = indices.size();
    p.elapsed_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    for (std::size_t c = 0; c < classes.size(); ++c) p.classes[c] = classes[c].load();
    opt.progress(p);
  };
  std::vector<std::thread> threads;
  threads.reserve(static_cast<std::size_t>(n));
  for (int i = 0; i < n; ++i) threads.emplace_back(worker);
  {
    std::unique_lock<std::mutex> lock(mu);
    while (true) {
      cv.wait_for(lock, std::chrono::duration<double>(opt.progress_period_s));
      if (done.load() == indices.size() || stopped() || failed.load()) break;
      lock.unlock();
      report();
      lock.lock();
    }
  }
  for (auto& t : threads) t.join();
  report();
  return !stopped() && !failed.load() && done.load() == indices.size();
}

}  // namespace forcelab::app::sweep
