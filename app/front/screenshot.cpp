#include "app/front/screenshot.hpp"

#include "app/output/atomic_file.hpp"

#ifdef FORCELAB_HAVE_UI
#include "app/front/ui_bridge.hpp"
#include "ui/offscreen.hpp"
#endif

namespace forcelab::app {

#ifndef FORCELAB_HAVE_UI

bool renderScreenshot(const Simulation&, const std::string&, std::string& err) {
  err = "built without the UI (FORCELAB_BUILD_UI=OFF)";
  return false;
}

#else

bool renderScreenshot(const Simulation& sim, const std::string& path, std::string& err) {
  ui::UiModel model;
  const LiveFrame f = frameOf(sim);
  fillModel(model, f, sim, nullptr);
  // The plots show the run's last seconds from the log.
  const RunLog& log = sim.log();
  LogRow r;
  for (std::uint64_t i = log.first(); i < log.written(); ++i) {
    if (!log.read(i, r)) continue;
    TelemetryPoint p;
    p.t = r.t;
    p.sig = r.sig;
    p.true_force = r.true_forc;
    p.strategy = r.controller;
    model.history.push(sampleOf(p));
  }
  model.run.message = "headless run of " + sim.scenario().file;
  std::vector<std::uint8_t> png;
  if (!ui::renderToPngBytes(sceneOf(sim), snapshotOf(f, sim), model, 1280, 800, png, err))
    return false;
  return writeFileAtomic(
      path, std::string_view(reinterpret_cast<const char*>(png.data()), png.size()), err);
}

#endif

}  // namespace forcelab::app
