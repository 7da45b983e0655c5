// The figures forcelab writes as PNG (compare.png, map.png), drawn by ui/charts through OSMesa
// like the app's own frames, and handed back as PNG bytes for an AtomicFile.
#pragma once

#include <cstdint>
#include <optional>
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

/// Why a figure was not drawn.
struct FigureError {
  enum Kind {
    kNone,
    kNoUi,      // built without the UI (FORCELAB_BUILD_UI=OFF): no PNG, not an error of the run
    kTooLarge,  // the input needs an image over kMaxFigurePixels a side (invalid input)
    kFailed,    // the renderer or the encoder failed
  } kind = kNone;
  std::string message;
};

/// The largest image forcelab draws, a side (OSMesa's limit here, and more than any screen).
inline constexpr int kMaxFigurePixels = 8192;

/// compare.png's size: the metrics table (one row per run and axis) in `blocks` groups of
/// columns side by side, each 1280 px wide, so that many runs make the image wider before they
/// make it taller than is readable. nullopt when even kMaxFigurePixels a side cannot hold them.
struct CompareLayout {
  int blocks = 1, width = 1280, height = 0, rows_per_block = 0;
};
std::optional<CompareLayout> compareLayout(std::size_t table_rows);
/// The most table rows compare.png can hold (a run has one per force-controlled axis).
std::size_t maxCompareRows();

/// A run's short label in compare.png: A..Z, then AA..ZZ, AAA... (never two runs the same).
std::string runLabel(std::size_t i);

/// compare.png: RefForc, MezForc and TrueForc of every run on one time axis per force-controlled
/// axis, and the metrics table. False with `err` (kNoUi when built without the UI, kTooLarge
/// before anything is drawn when the table would not fit). Drawing a figure watches the stop flag:
/// on SIGINT or SIGTERM it says "WHO: interrupted by ... while drawing FILE; nothing written" and
/// ends the program (exit 1) at once (nothing is written before the figures are drawn).
bool renderComparePng(const std::vector<CompareRun>& runs, std::vector<std::uint8_t>& png,
                      FigureError& err, const std::string& who = "forcelab");

/// map.png of a sweep (its spec and results). False with `err` (kNoUi without the UI).
bool renderMapPng(const sweep::Spec& spec, const sweep::Results& results,
                  std::vector<std::uint8_t>& png, FigureError& err,
                  const std::string& who = "forcelab");

#ifdef FORCELAB_HAVE_UI
/// The map of a sweep as ui::drawMap draws it: the desktop app draws it in a window, and the
/// MapHit's (col, row) goes to sweep::scenarioOfCell to load that point's scenario.
ui::MapFigure mapFigureOf(const sweep::Spec& spec, const sweep::Results& results,
                          const sweep::MapData& map);
#endif

}  // namespace forcelab::app
