// The sweep runner's workers: `n` independent jobs spread over worker threads that each take the
// next job index until none is left, a stop signal arrives (app::stop_signals) or a job says
// stop. Used by sweeps (one job per point) and `forcelab test` (one per scenario file).
#pragma once

#include <cstddef>
#include <functional>
#include <string>

namespace forcelab::app::sweep {

struct PoolStatus {
  std::size_t done = 0, running = 0, total = 0;
  double elapsed_s = 0;
};

/// Runs job(k) for k in [0, n) on min(workerCount(jobs), n) threads. A job returns false to stop
/// every worker from taking more. `tick` is called on the calling thread every `period_s` while
/// jobs run, and once at the end. True when every job ran and none said stop.
/// A worker thread that cannot be started (EAGAIN: `ulimit -u`, a container's pid limit) is no
/// crash: the jobs run on the threads that started, and `notice` says how many of how many; when
/// none started, `err` says why and the result is false.
bool runPool(std::size_t n, int jobs, const std::function<bool(std::size_t)>& job,
             const std::function<void(const PoolStatus&)>& tick, double period_s, std::string& err,
             const std::function<void(const std::string&)>& notice = {});

/// Worker threads for `jobs` (0: every core, at least 1).
int workerCount(int jobs);

}  // namespace forcelab::app::sweep
