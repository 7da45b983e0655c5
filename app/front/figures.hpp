// The figures forcelab writes as PNG (compare.png, map.png), drawn by ui/charts through OSMesa
// like the app's own frames, and handed back as PNG bytes for an AtomicFile.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "app/analysis/metrics.hpp"
#include "app/sweep/results.hpp"
#include "app/sweep/spec.hpp"

namespace forcelab::ui {
struct MapFigure;
}

namespace forcelab::app {

/// One run of a comparison: its name (the RUN as given), signals and metrics.
struct CompareRun {
  std::string name;
  const analysis::RunSignals* signals = nullptr;
  const analysis::RunMetrics* metrics = nullptr;
};

/// compare.png: RefForc, MezForc and TrueForc of every run on one time axis per force-controlled
/// axis, and the metrics table. False with `err` (also when built without the UI).
bool renderComparePng(const std::vector<CompareRun>& runs, std::vector<std::uint8_t>& png,
                      std::string& err);

/// map.png of a sweep (its spec and results). False with `err` (also when built without the UI).
bool renderMapPng(const sweep::Spec& spec, const sweep::Results& results,
                  std::vector<std::uint8_t>& png, std::string& err);

#ifdef FORCELAB_HAVE_UI
/// The map of a sweep as ui::drawMap draws it: the desktop app draws it in a window, and the
/// MapHit's (col, row) goes to sweep::scenarioOfCell to load that point's scenario.
ui::MapFigure mapFigureOf(const sweep::Spec& spec, const sweep::Results& results,
                          const sweep::MapData& map);
#endif

}  // namespace forcelab::app
