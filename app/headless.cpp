#include "app/headless.hpp"

#include <chrono>
#include <cstdio>
#include <filesystem>

#include "app/rt.hpp"
#include "app/simulation.hpp"

namespace forcelab::app {

namespace {

using Clock = std::chrono::steady_clock;

/// Runs every cycle as fast as the machine allows (single thread: deterministic).
void runFast(Simulation& sim) {
  while (!sim.finished() && !stop_signals::requested()) {
    const auto t0 = Clock::now();
    sim.cycle();
    sim.recordCycleTime(std::chrono::duration<double, std::micro>(Clock::now() - t0).count());
  }
}

/// Runs the same cycles in the periodic real-time thread, paced at the control rate.
bool runRealtime(Simulation& sim, std::string& err) {
  PeriodicConfig pc;
  pc.rate_hz = sim.scenario().rates.control;
  pc.watchdog_overruns = sim.scenario().safety.overrun_limit;
  PeriodicThread th(pc);
  auto work = [&sim](const CycleInfo&) {
    if (sim.finished() || stop_signals::requested()) return false;
    const auto t0 = Clock::now();
    sim.cycle();
    sim.recordCycleTime(std::chrono::duration<double, std::micro>(Clock::now() - t0).count());
    return !sim.finished();
  };
  auto watchdog = [&sim](std::uint64_t) {
    sim.stack().tripSafety(control::SafetyReason::kWatchdog);
  };
  if (!th.start(work, watchdog, err)) return false;
  th.join();
  sim.stats().overruns = static_cast<long>(th.stats().overruns.load());
  return true;
}

}  // namespace

int runHeadless(const Scenario& sc, const Options& o) {
  std::string err;
  std::unique_ptr<Simulation> sim = Simulation::create(sc, err);
  if (!sim) {
    std::fprintf(stderr, "forcelab: %s\n", err.c_str());
    return 2;
  }
  stop_signals::install();
  const auto w0 = Clock::now();
  if (o.realtime) {
    if (!runRealtime(*sim, err)) {
      std::fprintf(stderr, "forcelab: real-time thread: %s\n", err.c_str());
      return 1;
    }
  } else {
    runFast(*sim);
  }
  sim->stats().wall_s = std::chrono::duration<double>(Clock::now() - w0).count();
  stop_signals::restore();
  if (stop_signals::requested()) {
    std::fprintf(stderr, "forcelab: interrupted at t = %.3f s; writing what was logged\n",
                 sim->time());
  }
  if (!sim->writeOutputs(o.out, err)) {
    std::fprintf(stderr, "forcelab: %s\n", err.c_str());
    return 1;
  }
  if (!o.screenshot.empty()) {
    if (!renderScreenshot(*sim, o.screenshot, err)) {
      std::fprintf(stderr, "forcelab: screenshot: %s\n", err.c_str());
      return 1;
    }
  }
  if (sim->stats().safety) {
    std::fprintf(stderr, "forcelab: safety stop: %s (t = %.3f s)\n",
                 std::string(control::safetyReasonName(*sim->stats().safety)).c_str(), sim->time());
    return 3;
  }
  return 0;
}

}  // namespace forcelab::app
