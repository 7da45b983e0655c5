#include "app/front/headless.hpp"

#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <mutex>
#include <set>

#include "app/analysis/run_judge.hpp"
#include "app/front/report.hpp"
#include "app/front/screenshot.hpp"
#include "app/output/run_outputs.hpp"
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

void runFast(Simulation& sim, bool progress) {
  // The progress line: only on a terminal, checked every 256 cycles (outside the cycle), first
  // drawn after a second of wall time, then four times a second; erased at the end.
  const auto t0 = Clock::now();
  auto next = t0 + std::chrono::seconds(1);
  bool drawn = false;
  const double rate = sim.scenario().rates.control;
  auto line = [&] {
    const auto now = Clock::now();
    if (now < next) return;
    const double wall = std::chrono::duration<double>(now - t0).count();
    const double simulated = static_cast<double>(sim.cycleIndex()) / rate;
    std::fprintf(stderr, "\r\033[Kforcelab: %.1f of %.1f s simulated, %.3gx real time", simulated,
                 sim.scenario().duration, simulated / wall);
    std::fflush(stderr);
    drawn = true;
    next = now + std::chrono::milliseconds(250);
  };
  app::runFast(sim, nullptr, progress ? std::function<void()>(line) : std::function<void()>());
  if (drawn) {
    std::fputs("\r\033[K", stderr);
    std::fflush(stderr);
  }
}

bool progressTerminal() { return ::isatty(2) != 0; }

int interruptedAtStart() {
  sayError(std::string("interrupted by ") + stop_signals::name(stop_signals::signal()) +
           " during start-up; nothing written");
  return 1;
}

int runExitStatus(const Simulation& sim, bool stop_expected, bool expectation_failed) {
  if (sim.stats().safety && !stop_expected) return 3;
  return expectation_failed ? kExitExpectationFailed : 0;
}

std::string runSummaryLine(const Simulation& sim, const std::string& out_dir,
                           const std::string& expect) {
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
  if (!expect.empty()) s += "; " + expect;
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
  auto made = Simulation::create(sc, so);
  if (!made) {
    sayError(made.error());
    return 2;
  }
  std::unique_ptr<Simulation> sim = std::move(*made);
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
    runFast(*sim, !o.quiet && progressTerminal());
  }
  sim->stats().wall_s = std::chrono::duration<double>(Clock::now() - w0).count();
  if (stop_signals::requested()) {
    sayError("interrupted at t = " + fmt("%.3f", sim->time()) + " s; writing what was logged");
  }
  // The outputs before anything else is said: a closed stdout or stderr cannot cost the files.
  // The stop handler stays installed: a second Ctrl-C during the write lets it finish.
  const analysis::Judgement verdict = analysis::judgeRun(*sim);
  const ExpectReport report{sim->scenario().expect.empty() ? nullptr : &verdict.results,
                            verdict.wall_s};
  if (!writeRunOutputs(*sim, o.out, err, false, nullptr, report)) {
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
  const std::string expect = analysis::expectSummary(verdict.results);
  if (!o.quiet) sayOut(runSummaryLine(*sim, o.out, expect) + "\n");
  if (sim->stats().safety) {
    sayError("safety stop: " + std::string(control::safetyReasonName(*sim->stats().safety)) +
             " (t = " + fmt("%.3f", sim->stats().safety_t) + " s)" +
             (verdict.stop_expected ? ", as the scenario expects" : ""));
  }
  if (verdict.failed()) sayError(expect);
  return runExitStatus(*sim, verdict.stop_expected, verdict.failed());
}

}  // namespace forcelab::app
