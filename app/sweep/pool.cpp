#include "app/sweep/pool.hpp"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <condition_variable>
#include <mutex>
#include <string>
#include <system_error>
#include <thread>
#include <vector>

#include "app/runtime/rt.hpp"

namespace forcelab::app::sweep {

int workerCount(int jobs) {
  if (jobs > 0) return jobs;
  return static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
}

bool runPool(std::size_t n, int jobs, const std::function<bool(std::size_t)>& job,
             const std::function<void(const PoolStatus&)>& tick, double period_s, std::string& err,
             const std::function<void(const std::string&)>& notice) {
  std::atomic<std::size_t> next{0}, done{0}, running{0};
  std::atomic<bool> stopped{false};
  std::mutex mu;
  std::condition_variable cv;
  auto worker = [&] {
    while (!stop_signals::requested() && !stopped.load()) {
      const std::size_t k = next.fetch_add(1);
      if (k >= n) break;
      running.fetch_add(1);
      const bool go_on = job(k);
      running.fetch_sub(1);
      if (!go_on) {
        stopped.store(true);
        std::lock_guard<std::mutex> lock(mu);
        cv.notify_all();
        break;
      }
      if (done.fetch_add(1) + 1 == n) {
        std::lock_guard<std::mutex> lock(mu);
        cv.notify_all();
      }
    }
  };
  const int threads_n =
      std::min<int>(workerCount(jobs), static_cast<int>(std::max<std::size_t>(1, n)));
  const auto t0 = std::chrono::steady_clock::now();
  auto report = [&] {
    if (!tick) return;
    PoolStatus p;
    p.done = done.load();
    p.running = running.load();
    p.total = n;
    p.elapsed_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    tick(p);
  };
  std::vector<std::thread> threads;
  threads.reserve(static_cast<std::size_t>(threads_n));
  std::string why;
  for (int i = 0; i < threads_n; ++i) {
    try {
      threads.emplace_back(worker);
    } catch (const std::system_error& e) {
      why = e.what();  // EAGAIN: the process or user may not have more threads
      break;
    }
  }
  if (threads.empty()) {
    err = "cannot start a worker thread (" + why +
          "): the process may start no more threads (ulimit -u, a container's pid limit)";
    return false;
  }
  if (static_cast<int>(threads.size()) < threads_n && notice)
    notice("started " + std::to_string(threads.size()) + " of " + std::to_string(threads_n) +
           " worker threads (" + why + "); the jobs run on those");
  {
    std::unique_lock<std::mutex> lock(mu);
    while (true) {
      cv.wait_for(lock, std::chrono::duration<double>(period_s));
      if (done.load() == n || stop_signals::requested() || stopped.load()) break;
      lock.unlock();
      report();
      lock.lock();
    }
  }
  for (auto& t : threads) t.join();
  report();
  return !stop_signals::requested() && !stopped.load() && done.load() == n;
}

}  // namespace forcelab::app::sweep
