#include "app/runtime/run_fast.hpp"

#include <chrono>

#include "app/runtime/rt.hpp"

namespace forcelab::app {

bool runFast(Simulation& sim, const std::atomic<bool>* cancel,
             const std::function<void()>& every256) {
  using Clock = std::chrono::steady_clock;
  auto stopped = [cancel] {
    return stop_signals::requested() ||
           (cancel != nullptr && cancel->load(std::memory_order_relaxed));
  };
  while (!sim.finished() && !stopped()) {
    const auto t0 = Clock::now();
    sim.cycle();
    sim.recordCycleTime(std::chrono::duration<double, std::micro>(Clock::now() - t0).count());
    if (every256 && (sim.cycleIndex() & 255) == 0) every256();
  }
  return sim.finished();
}

}  // namespace forcelab::app
