// The desktop app's UI frame while the control loop runs at 1 kHz: one iteration is one frame of
// the app's own render path (take the newest frame, drain telemetry and markers into the model,
// fill the panels, draw the 3-D view and the panels through forcelab's renderer) at 1280x800 on
// Mesa's llvmpipe through OSMesa (no display needed; the SDL window under Xvfb uses the same
// renderer and the same software rasteriser). Reports the frame time, frames per second and the
// control loop's period jitter measured meanwhile.
#include <benchmark/benchmark.h>

#include <cstdlib>

#include "app/config/scenario.hpp"
#include "app/front/timing_window.hpp"
#include "app/front/ui_bridge.hpp"
#include "app/input/reader.hpp"
#include "app/runtime/live_session.hpp"
#include "app/runtime/simulation.hpp"
#include "ui/offscreen.hpp"

namespace {

using namespace forcelab;

void BM_ui_frame_1280x800_with_1kHz_loop(benchmark::State& state) {
  app::ScenarioError se;
  auto sc = app::parseScenarioText("rates: {control: 1000, physics: 3000}\n",
                                   std::string(FORCELAB_ASSET_DIR) + "/scenarios/bench.yaml",
                                   FORCELAB_ASSET_DIR, se);
  if (!sc) {
    state.SkipWithError(se.str().c_str());
    return;
  }
  app::Simulation::Options so;
  so.mode = app::RunMode::kSession;
  std::string err;
  auto sim_made = app::Simulation::create(*sc, so);
  err = sim_made ? std::string() : sim_made.error();
  std::unique_ptr<app::Simulation> sim = sim_made ? std::move(*sim_made) : nullptr;
  if (!sim) {
    state.SkipWithError(err.c_str());
    return;
  }
  app::LiveInput live;
  sim->setLiveInput(&live);
  control::Vec6 down = control::Vec6::Zero();
  down[2] = 0.5;
  live.publish(down, true);
  const app::Simulation* raw = sim.get();
  app::LiveSession session(std::move(sim));
  ui::OffscreenRenderer off;
  if (!off.init(1280, 800, err) || !session.start(false, err, true)) {
    state.SkipWithError(err.c_str());
    return;
  }
  const ui::Scene scene = app::sceneOf(*raw);
  ui::UiModel model;
  model.strategies = ui::strategyEntries();
  app::TimingWindow timing;
  app::LiveFrame frame;
  ui::UiRequests req;
  int frames = 0;
  for (auto _ : state) {
    session.latest(frame);
    app::TelemetryPoint tp;
    while (session.popTelemetry(tp)) {
      model.history.push(app::sampleOf(tp));
      timing.add(tp, 0.0);
    }
    app::Marker mk;
    while (session.popMarker(mk)) model.marks.push_back(app::markOf(mk));
    app::fillModel(model, frame, *raw, session.timing());
    if (frames++ % 15 == 0) model.timing = app::timingRows(timing, frame.strategy);
    req.clear();
    off.render(scene, app::snapshotOf(frame, *raw), model, req, err, 1);
    session.collectRetired();
  }
  session.stop();
  const app::TimingStats& ts = *session.timing();
  state.counters["fps"] =
      benchmark::Counter(static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
  state.counters["loop_jitter_p50_us"] = ts.jitter_us.percentile(0.50);
  state.counters["loop_jitter_p99_us"] = ts.jitter_us.percentile(0.99);
  state.counters["loop_jitter_max_us"] = ts.jitter_us.max();
  state.counters["loop_overrun_pct"] =
      100.0 * static_cast<double>(ts.overruns.load()) /
      static_cast<double>(std::max<std::uint64_t>(1, ts.cycles.load()));
}
BENCHMARK(BM_ui_frame_1280x800_with_1kHz_loop)
    ->UseRealTime()
    ->Unit(benchmark::kMillisecond)
    ->MinTime(5.0);

}  // namespace
