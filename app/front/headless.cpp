#include "app/front/headless.hpp"

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <mutex>
#include <set>

#include "app/front/report.hpp"
#include "app/output/run_outputs.hpp"
#include "app/output/screenshot.hpp"
#include "app/runtime/live_session.hpp"
#include "app/runtime/rt.hpp"
#include "app/runtime/run_fast.hpp"
#include "app/runtime/simulation.hpp"

namespace forcelab::app {

namespace {

using Clock = std::chrono::steady_clock;

/// Runs the same cycles in the periodic real-time thread, paced at the control rate.
bool runRealtime(std::unique_ptr<Simulation>& sim, std::string& timing, std::string& err) {
  LiveSession session(std::move(sim));
  if (!session.start(/*stop_at_end=*/true, err)) return false;
  session.join();
  const TimingStats* ts = session.timing();
  if (ts != nullptr) timing = ts->summary();
  sim = session.releaseSim();
  return true;
}

std::string count(long n, const char* one, const char* many) {
  return std::to_string(n) + " " + (n == 1 ? one : many);
}

}  // namespace

int interruptedAtStart() {
  sayError(std::string("interrupted by ") + stop_signals::name(stop_signals::signal()) +
           " during start-up; nothing written");
  return 1;
}

std::string runSummaryLine(const Simulation& sim, const std::string& out_dir) {
  const RunStats& st = sim.stats();
  // The real-time factor as summary.json has it (cycles over the control rate); the simulated time
  // is the last cycle's (the log's last t).
  const double rate = sim.scenario().rates.control;
  const double sim_s = static_cast<double>(st.cycles) / rate;
  const double last_t = st.cycles > 0 ? static_cast<double>(st.cycles - 1) / rate : 0.0;
  std::string s = sim.activeController() + ": " + fmt("%.3f", last_t) + " s simulated in " +
                  fmt("%.3f", st.wall_s) + " s wall";
  if (st.wall_s > 0) s += " (" + fmt("%.3g", sim_s / st.wall_s) + "x real time)";
  const control::PaperSignals& z = sim.stack().signals();
  const control::Vec6& truth = sim.world().truth().contact_wrench_task;
  std::string forces;
  for (int i = 0; i < control::kAxes; ++i) {
    if (!sim.scenario().hybrid.force_axes[static_cast<std::size_t>(i)]) continue;
    const char* unit = i < 3 ? "N" : "N m";
    forces += std::string(forces.empty() ? "" : ", ") + "final force " +
              control::kTaskAxisNames[static_cast<std::size_t>(i)] + " " + fmt("%.2f", truth[i]) +
              " " + unit + " against reference " + fmt("%.2f", z.ref_forc[i]) + " " + unit;
  }
  s += "; " + (forces.empty() ? std::string("no force axis") : forces);
  s += "; " + count(st.mode_switches, "mode switch", "mode switches") + ", " +
       count(st.contact_losses, "contact loss", "contact losses");
  if (st.safety) {
    s += "; safety stop: " + std::string(control::safetyReasonName(*st.safety)) +
         " at t = " + fmt("%.3f", st.safety_t) + " s";
  } else {
    s += "; no safety stop";
  }
  if (sim.mode() == RunMode::kScenario && !sim.finished())
    s += "; interrupted at t = " + fmt("%.3f", sim.time()) + " s";
  s += "; wrote " + out_dir + "/log.csv and " + out_dir + "/summary.json";
  return s;
}

void printNotices(const Simulation& sim) {
  static std::mutex mu;
  static std::set<std::string> printed;
  std::lock_guard<std::mutex> lock(mu);
  for (const std::string& n : sim.notices())
    if (printed.insert(n).second) std::fprintf(stderr, "forcelab: note: %s\n", oneLine(n).c_str());
}

int runHeadless(const Scenario& sc, const Options& o) {
  std::string err;
  // --out first: a folder that cannot take the outputs is found before the run, not after.
  if (!checkOutputDir(o.out, err)) {
    sayError(err);
    return 2;
  }
  Simulation::Options so;
  so.locks_memory = o.realtime;
  std::unique_ptr<Simulation> sim = Simulation::create(sc, err, so);
  if (!sim) {
    sayError(err);
    return 2;
  }
  if (stop_signals::requested()) return interruptedAtStart();
  printNotices(*sim);
  const auto w0 = Clock::now();
  std::string timing;
  if (o.realtime) {
    if (!runRealtime(sim, timing, err)) {
      sayError("real-time thread: " + err);
      return 1;
    }
  } else {
    runFast(*sim);
  }
  sim->stats().wall_s = std::chrono::duration<double>(Clock::now() - w0).count();
  if (stop_signals::requested()) {
    sayError("interrupted at t = " + fmt("%.3f", sim->time()) + " s; writing what was logged");
  }
  // The outputs before anything else is said: a closed stdout or stderr cannot cost the files.
  // The stop handler stays installed: a second Ctrl-C during the write lets it finish.
  if (!writeRunOutputs(*sim, o.out, err)) {
    sayError(err);
    return 1;
  }
  if (!o.screenshot.empty()) {
    if (!renderScreenshot(*sim, o.screenshot, err)) {
      sayError("screenshot: " + err);
      return 1;
    }
  }
  if (!timing.empty() && !o.quiet) sayError("real-time thread: " + timing);
  if (!o.quiet) sayOut(runSummaryLine(*sim, o.out) + "\n");
  if (sim->stats().safety) {
    sayError("safety stop: " + std::string(control::safetyReasonName(*sim->stats().safety)) +
             " (t = " + fmt("%.3f", sim->stats().safety_t) + " s)");
    return 3;
  }
  return 0;
}

}  // namespace forcelab::app
