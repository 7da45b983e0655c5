// The desktop app's UI frame while the control loop runs at 1 kHz: one iteration is one frame of
// the app's own render path (take the newest frame, drain telemetry and markers into the model,
// fill the panels, draw the 3-D view and the panels through forcelab's renderer) at 1280x800 on
// Mesa's llvmpipe through OSMesa (no display needed; the SDL window under Xvfb uses the same
// renderer and the same software rasteriser). Reports the frame time, frames per second and the
// control loop's period jitter measured meanwhile. BM_ui_frame_stages_1280x800 splits the same
// frame into its stages (ImGui's CPU side, the clear, the 3-D view, the panels' fill), each ended
// by a glFinish, and counts ImGui's vertices: where a frame's time goes.
#include <benchmark/benchmark.h>

#include <cstdlib>
#include <memory>
#include <optional>

#include "app/config/scenario.hpp"
#include "app/front/timing_window.hpp"
#include "app/front/ui_bridge.hpp"
#include "app/input/reader.hpp"
#include "app/runtime/live_session.hpp"
#include "app/runtime/simulation.hpp"
#include "ui/offscreen.hpp"

namespace {

using namespace forcelab;

/// The bench scenario pressing the table at 1 kHz in a live session, drawn as the app draws it.
class UiLoop {
 public:
  /// Empty on success, else what failed.
  std::string start() {
    app::ScenarioError se;
    auto sc = app::parseScenarioText("rates: {control: 1000, physics: 3000}\n",
                                     std::string(FORCELAB_ASSET_DIR) + "/scenarios/bench.yaml",
                                     FORCELAB_ASSET_DIR, se);
    if (!sc) return se.str();
    app::Simulation::Options so;
    so.mode = app::RunMode::kSession;
    auto made = app::Simulation::create(*sc, so);
    if (!made) return made.error();
    std::unique_ptr<app::Simulation> sim = std::move(*made);
    std::string err;
    sim->setLiveInput(&live_);
    control::Vec6 down = control::Vec6::Zero();
    down[2] = 0.5;
    live_.publish(down, true);
    raw_ = sim.get();
    session_.emplace(std::move(sim));
    if (!off_.init(1280, 800, err) || !session_->start(false, err, true)) return err;
    scene_ = app::sceneOf(*raw_);
    model_.strategies = ui::strategyEntries();
    return {};
  }

  /// One frame; false with `err` when the renderer failed.
  bool frame(std::string& err) {
    app::LiveSession& s = *session_;
    s.latest(frame_);
    app::TelemetryPoint tp;
    while (s.popTelemetry(tp)) {
      model_.history.push(app::sampleOf(tp));
      timing_.add(tp, 0.0);
    }
    app::Marker mk;
    while (s.popMarker(mk)) model_.marks.push_back(app::markOf(mk));
    app::fillModel(model_, frame_, *raw_, s.timing());
    if (frames_++ % 15 == 0) model_.timing = app::timingRows(timing_, frame_.strategy);
    req_.clear();
    const bool ok = off_.render(scene_, app::snapshotOf(frame_, *raw_), model_, req_, err, 1);
    s.collectRetired();
    return ok;
  }

  /// Stops the control thread and reports its jitter and overruns into `state`.
  void stop(benchmark::State& state) {
    session_->stop();
    const app::TimingStats& ts = *session_->timing();
    state.counters["fps"] =
        benchmark::Counter(static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
    state.counters["loop_jitter_p50_us"] = ts.jitter_us.percentile(0.50);
    state.counters["loop_jitter_p99_us"] = ts.jitter_us.percentile(0.99);
    state.counters["loop_jitter_max_us"] = ts.jitter_us.max();
    state.counters["loop_overrun_pct"] =
        100.0 * static_cast<double>(ts.overruns.load()) /
        static_cast<double>(std::max<std::uint64_t>(1, ts.cycles.load()));
  }

  ui::OffscreenRenderer& renderer() { return off_; }

 private:
  app::LiveInput live_;
  const app::Simulation* raw_ = nullptr;
  std::optional<app::LiveSession> session_;
  ui::OffscreenRenderer off_;
  ui::Scene scene_;
  ui::UiModel model_;
  app::TimingWindow timing_;
  app::LiveFrame frame_;
  ui::UiRequests req_;
  int frames_ = 0;
};

/// Frames of the app as fast as they come; with `stages`, each one's stages are timed too.
void uiFrames(benchmark::State& state, bool stages) {
  UiLoop loop;
  if (const std::string e = loop.start(); !e.empty()) {
    state.SkipWithError(e.c_str());
    return;
  }
  ui::FrameStages st;
  if (stages) loop.renderer().frame().profile(&st);
  double build = 0, clear = 0, scene = 0, imgui = 0, vtx = 0, idx = 0, cmds = 0;
  std::string err;
  for (auto _ : state) {
    if (!loop.frame(err)) {
      state.SkipWithError(err.c_str());
      break;
    }
    build += st.build_ms, clear += st.clear_ms, scene += st.scene_ms, imgui += st.imgui_ms;
    vtx += st.vertices, idx += st.indices, cmds += st.commands;
  }
  loop.renderer().frame().profile(nullptr);
  if (stages) {
    const double n =
        static_cast<double>(std::max<benchmark::IterationCount>(1, state.iterations()));
    state.counters["build_ms"] = build / n;
    state.counters["clear_ms"] = clear / n;
    state.counters["scene_ms"] = scene / n;
    state.counters["imgui_ms"] = imgui / n;
    state.counters["imgui_vertices"] = vtx / n;
    state.counters["imgui_indices"] = idx / n;
    state.counters["imgui_commands"] = cmds / n;
  }
  loop.stop(state);
}

void BM_ui_frame_1280x800_with_1kHz_loop(benchmark::State& state) { uiFrames(state, false); }
BENCHMARK(BM_ui_frame_1280x800_with_1kHz_loop)
    ->UseRealTime()
    ->Unit(benchmark::kMillisecond)
    ->MinTime(5.0);

void BM_ui_frame_stages_1280x800(benchmark::State& state) { uiFrames(state, true); }
BENCHMARK(BM_ui_frame_stages_1280x800)->UseRealTime()->Unit(benchmark::kMillisecond)->MinTime(3.0);

}  // namespace
