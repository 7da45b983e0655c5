// Running a sweep's points: each a headless run of the same app::Simulation, built from the base
// scenario's text with the point's overrides (the --set machinery), on worker threads that each
// own their world. A point is a pure function of (spec, index): results do not depend on the
// number of workers, nor on which shard or machine ran it. A worker keeps only the metrics of a
// run (its log ring is freed with the run) unless logs are asked for; the parsed URDF is shared
// between points through loadArmCached, and the workers share the powered-up plants through a
// PowerUpCache (a point whose arm and world were powered up before starts from that state, with
// the same bytes).
#pragma once

#include <array>
#include <atomic>
#include <cstddef>
#include <functional>
#include <string>
#include <vector>

#include "app/analysis/metrics.hpp"
#include "app/runtime/simulation.hpp"
#include "app/sweep/pool.hpp"
#include "app/sweep/spec.hpp"

namespace forcelab::app::sweep {

struct PointResult {
  std::size_t index = 0;
  analysis::Outcome cls = analysis::Outcome::kInvalid;
  std::string row;    // its results.csv row (empty: interrupted, or `error`)
  std::string error;  // its log could not be written (--keep-logs)
};

struct Progress {
  std::size_t done = 0, total = 0;
  double elapsed_s = 0;
  std::array<std::size_t, analysis::kOutcomeCount> classes{};  // by analysis::Outcome
};

struct RunOptions {
  int jobs = 0;                       // worker threads; 0: every core
  std::size_t shard = 0, shards = 1;  // run the points whose index mod shards is shard
  std::string logs_dir;               // non-empty: write each run's log there as INDEX.csv
  std::function<void(const Progress&)> progress;  // called on the calling thread
  /// Called on the calling thread with a line to tell the user (fewer workers than asked).
  std::function<void(const std::string&)> notice;
  double progress_period_s = 0.5;
  /// A stop of the caller's own besides SIGINT/SIGTERM (the Python module's Ctrl-C): when set,
  /// the workers stop within a cycle of their runs, as on a stop signal. nullptr: none.
  const std::atomic<bool>* cancel = nullptr;
};

class Runner {
 public:
  /// `base_text`: the base scenario's text (read once); `metric_axes`: the results' metric axes.
  Runner(const Spec& spec, std::string base_text, std::string asset_dir,
         std::vector<int> metric_axes);

  /// One point, start to end (thread-safe; nothing shared but read-only data). Stopped by a stop
  /// signal or `cancel` (see RunOptions::cancel): an empty row.
  [[nodiscard]] PointResult run(std::size_t index, const std::string& logs_dir = {},
                                const std::atomic<bool>* cancel = nullptr) const;
  /// The points of the shard, spread over the workers; results in index order. False when it
  /// stopped early: SIGINT or SIGTERM arrived (app::stop_signals) or opt.cancel was set (`err`
  /// empty both), or a log could not be written, or not one worker thread could be started
  /// (`err`). When only some could (a process limit: ulimit -u, a container's or Slurm's pid
  /// limit) the sweep runs on those, and `opt.notice` says so.
  bool runAll(const RunOptions& opt, std::vector<PointResult>& results, std::string& err) const;

  [[nodiscard]] const std::vector<int>& metricAxes() const { return metric_axes_; }
  /// The power-ups the points have kept and taken.
  [[nodiscard]] const PowerUpCache& powerUps() const { return power_ups_; }

 private:
  const Spec& spec_;
  std::string base_text_, asset_dir_;
  std::vector<int> metric_axes_;
  mutable PowerUpCache power_ups_;  // thread-safe
};

}  // namespace forcelab::app::sweep
