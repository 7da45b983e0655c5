// One control cycle of every strategy (the controller side of the cycle: sgtoft, eq. 27, fkjij,
// the 150 Hz process, the strategy and the safety filter), a whole simulated cycle (plus the
// simulator's steps), the headless real-time factor, and the real-time loop's period jitter at
// 1 kHz and 10 kHz with a busy UI thread.
#include <benchmark/benchmark.h>

#include <atomic>
#include <cstdlib>
#include <thread>

#include "app/config/scenario.hpp"
#include "app/runtime/live_session.hpp"
#include "app/runtime/simulation.hpp"

namespace {

using namespace forcelab;

/// The default press (the trigger at half, a 10 N command) with `type`; `press` false: no input.
std::string pressScenario(const std::string& type, double control_rate = 300,
                          double physics_rate = 3000, double duration = 4.0, bool press = true) {
  return "duration: " + std::to_string(duration) +
         "\nrates: {control: " + std::to_string(control_rate) +
         ", physics: " + std::to_string(physics_rate) + "}\ncontroller: {type: " + type + "}\n" +
         (press ? "input:\n  - {t: 0, axes: [0, 0, 0.5, 0, 0, 0]}\n" : "");
}

/// The same press on the seven-joint Panda (its shipped scenarios' start pose and table).
std::string pandaPressScenario(const std::string& type, bool press = true) {
  return pressScenario(type, 300, 3000, 4.0, press) +
         "arm: {model: assets/arms/panda.urdf, q0: [0.0, -0.4888, 0.0, -2.4342, 0.0, 1.9454, "
         "0.7854]}\nsurface: {position: [0.4, 0, 0.3], size: [0.5, 0.6, 0.05]}\n";
}

std::unique_ptr<app::Simulation> makeSim(const std::string& yaml) {
  app::ScenarioError err;
  auto sc = app::parseScenarioText(yaml, std::string(FORCELAB_ASSET_DIR) + "/scenarios/bench.yaml",
                                   FORCELAB_ASSET_DIR, err);
  if (!sc) {
    std::fprintf(stderr, "bench scenario: %s\n", err.str().c_str());
    std::abort();
  }
  std::string e;
  auto sim_made = app::Simulation::create(*sc);
  e = sim_made ? std::string() : sim_made.error();
  std::unique_ptr<app::Simulation> sim = sim_made ? std::move(*sim_made) : nullptr;
  if (!sim) {
    std::fprintf(stderr, "bench scenario: %s\n", e.c_str());
    std::abort();
  }
  return sim;
}

/// Whether `type` is a joint-space law: it has no force axis, so the trigger's press drives its
/// joint command into the table until the measured-force limit stops the arm (about 0.95 s on
/// the DD Arm II), and a cycle measured there would time the stop's hold, not the law.
bool jointSpace(const std::string& type) { return type.rfind("joint_", 0) == 0; }

/// The controller side of one cycle for `type` 1.5 s into a run: in steady contact under the
/// press for the task-space laws; holding the start pose in free air for the joint-space laws.
/// A run stopped by then is an error, not a figure.
void strategyCycle(benchmark::State& state, const std::string& type, bool seven = false) {
  const bool press = !jointSpace(type);
  auto sim =
      makeSim(seven ? pandaPressScenario(type, press) : pressScenario(type, 300, 3000, 4.0, press));
  while (sim->time() < 1.5) sim->cycle();
  auto& stack = sim->stack();
  if (stack.safety().stopped()) {
    state.SkipWithError(("the run stopped before the measurement (" + type + ")").c_str());
    return;
  }
  // The same joint reading each cycle, with a fresh sequence number (the resolver watchdog would
  // stop the arm on a frozen one, and a stopped arm runs the hold instead of the law).
  control::ResolverSample js = sim->world().readResolvers();
  double t = sim->time();
  const double dt = 1.0 / sim->scenario().rates.control;
  for (auto _ : state) {
    ++js.seq;
    const auto& r = stack.cycle(t, js);
    benchmark::DoNotOptimize(r.tau.data());
    t += dt;
  }
}

/// The safety filter alone (the paper's to320s: limits and hand-over).
void BM_to320s(benchmark::State& state) {
  auto sim = makeSim(pressScenario("integral"));
  while (sim->time() < 1.0) sim->cycle();
  control::SafetyFilter f;
  control::SafetyLimits lim;
  lim.torque_limit = sim->model().torque_limit;
  if (const std::string e = f.configure(&sim->model(), lim, 1.0 / 300); !e.empty()) {
    state.SkipWithError(e.c_str());
    return;
  }
  const auto& s = sim->stack().state();
  const control::VecJ tau0 = sim->stack().result().tau;
  f.reset(tau0);
  control::SafetyInput in{s.q, s.qd, s.sig.mez_forc, s.sig.mez_xvel, false};
  for (auto _ : state) {
    ++in.sensor_sets;  // fresh data every cycle: the watchdogs stay quiet, no hold
    ++in.resolver_seq;
    control::VecJ tau = tau0;
    f.apply(in, tau);
    benchmark::DoNotOptimize(tau.data());
  }
}
BENCHMARK(BM_to320s);

/// A whole simulated control cycle at 300 Hz: controller, actuators, 10 simulator steps, log.
void BM_sim_cycle(benchmark::State& state) {
  auto sim = makeSim(pressScenario("integral", 300, 3000, 3600));
  for (auto _ : state) sim->cycle();
  state.SetItemsProcessed(state.iterations());
}
BENCHMARK(BM_sim_cycle);

/// The default 4 s scenario headless, as fast as possible: simulated seconds per wall second.
void BM_headless_realtime_factor(benchmark::State& state) {
  double rtf = 0;
  for (auto _ : state) {
    state.PauseTiming();
    auto sim = makeSim(pressScenario("integral"));
    state.ResumeTiming();
    const auto t0 = std::chrono::steady_clock::now();
    while (!sim->finished()) sim->cycle();
    const double wall =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    rtf = sim->scenario().duration / wall;
  }
  state.counters["realtime_factor"] = rtf;
}
BENCHMARK(BM_headless_realtime_factor)->Unit(benchmark::kMillisecond)->Iterations(3);

/// The real-time loop at `rate` Hz (control and physics, or physics at 3 kHz below that) for
/// `seconds`, the 10 N press of the default scenario: with a UI thread busy copying frames and
/// draining telemetry (arg 2 = 1), or alone as `--headless --realtime` runs it (0; the telemetry
/// still drained, lightly). Reports the period jitter percentiles, the overrun fraction, the
/// whole cycle's time and the share of it the simulator's steps (Bullet) take.
void BM_realtime_loop(benchmark::State& state) {
  const double rate = static_cast<double>(state.range(0));
  const double seconds = static_cast<double>(state.range(1));
  const bool busy_ui = state.range(2) != 0;
  for (auto _ : state) {
    auto sim = makeSim(pressScenario("integral", rate, rate < 3000 ? 3000 : rate, seconds));
    app::LiveSession session(std::move(sim));
    std::string err;
    std::atomic<bool> done{false};
    double physics_sum = 0, cycle_sum = 0;
    long samples = 0;
    std::thread ui([&] {
      app::LiveFrame f;
      app::TelemetryPoint p;
      volatile double sink = 0;
      while (!done.load()) {
        session.latest(f);
        while (session.popTelemetry(p)) {
          sink = sink + p.sig.mez_forc[2];
          physics_sum += p.physics_us;
          cycle_sum += p.routine_us[static_cast<int>(control::Routine::kCycle)] + p.physics_us;
          ++samples;
        }
        if (busy_ui) {
          for (int i = 0; i < 20000; ++i) sink = sink + 1e-9 * i;  // the UI's own work
        } else {
          std::this_thread::sleep_for(std::chrono::milliseconds(5));
        }
      }
    });
    if (!session.start(true, err, true)) {
      state.SkipWithError(err.c_str());
      done = true;
      ui.join();
      break;
    }
    session.join();
    done = true;
    ui.join();
    const app::TimingStats& ts = *session.timing();
    state.counters["rate_hz"] = rate;
    state.counters["cycles"] = static_cast<double>(ts.cycles.load());
    state.counters["jitter_p50_us"] = ts.jitter_us.percentile(0.50);
    state.counters["jitter_p99_us"] = ts.jitter_us.percentile(0.99);
    state.counters["jitter_p999_us"] = ts.jitter_us.percentile(0.999);
    state.counters["jitter_max_us"] = ts.jitter_us.max();
    state.counters["cycle_mean_us"] = ts.cycle_us.mean();
    state.counters["cycle_p99_us"] = ts.cycle_us.percentile(0.99);
    state.counters["overrun_pct"] =
        100.0 * static_cast<double>(ts.overruns.load()) /
        static_cast<double>(std::max<std::uint64_t>(1, ts.cycles.load()));
    state.counters["bullet_share_pct"] = cycle_sum > 0 ? 100.0 * physics_sum / cycle_sum : 0;
    state.counters["fifo"] = session.rtStatus().fifo ? 1 : 0;
  }
}
// 1 and 10 kHz for 3 s with a busy UI thread; 20 kHz for 10 s as `--headless --realtime` (the
// issue's bar: under 0.1 % overruns on an idle two-core machine).
BENCHMARK(BM_realtime_loop)
    ->Args({1000, 3, 1})
    ->Args({10000, 3, 1})
    ->Args({20000, 10, 0})
    ->Iterations(1)
    ->UseRealTime()
    ->Unit(benchmark::kMillisecond);

/// One benchmark per registered strategy: BM_strategy_<type> (the DD Arm II) and
/// BM_strategy7_<type> (the seven-joint Panda, with its null-space posture task).
const bool kRegistered = [] {
  for (const auto& s : control::strategies()) {
    const std::string type(s.type);
    benchmark::RegisterBenchmark(("BM_strategy_" + type).c_str(),
                                 [type](benchmark::State& st) { strategyCycle(st, type); });
  }
  for (const auto& s : control::strategies()) {
    const std::string type(s.type);
    benchmark::RegisterBenchmark(("BM_strategy7_" + type).c_str(),
                                 [type](benchmark::State& st) { strategyCycle(st, type, true); });
  }
  return true;
}();

}  // namespace
