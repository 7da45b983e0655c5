// A sweep's results: results.csv (one row per point), the folder's sweep.json, the shards'
// shard.csv and shard.json, the map's cells, and the way back from a cell to its point's scenario
// (the desktop app loads it into the live session).
//
// results.csv: a header, then one row per point in index order:
//   <every axis key as written in the spec>, seed, class, safety_stop,
//   <for each force axis A of the base scenario, each metric M of analysis::kAxisMetricNames> A.M,
//   <with classify: expectations, one column per expectation of the base scenario> expect[i],
//   reason
// Metrics with 6 significant digits (empty where a metric has no value), `reason` the one-line
// message of an invalid point (empty otherwise), cells quoted as RFC 4180 when they hold a comma
// or a quote.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "app/analysis/metrics.hpp"
#include "app/config/scenario.hpp"
#include "app/sweep/spec.hpp"

namespace forcelab::app::sweep {

/// The header row (with its newline). `metric_axes`: task axis indices, ascending.
std::string resultsHeader(const Spec& spec, const std::vector<int>& metric_axes);
/// Point `index`'s row (with its newline): from its metrics, or invalid with `reason`.
/// `expect`: the point's expectations judged (a sweep that classifies by them; each column the
/// value measured, empty where none).
std::string resultsRow(const Spec& spec, std::size_t index, const std::vector<int>& metric_axes,
                       const analysis::RunMetrics* metrics, analysis::Outcome cls,
                       const std::string& reason,
                       const std::vector<ExpectResult>* expect = nullptr);

/// One row of results.csv, read back.
struct ResultRow {
  std::vector<std::string> values;  // each axis value as written
  std::uint64_t seed = 0;
  analysis::Outcome cls = analysis::Outcome::kInvalid;
  std::string safety_stop, reason;
  std::vector<std::array<std::optional<double>, 7>> metrics;  // per metric axis
};

struct Results {
  std::vector<std::string> axis_keys;
  std::vector<int> metric_axes;
  std::vector<ResultRow> rows;
  /// The value of metric `name` ("steady_error": the first metric axis; or "z.steady_error").
  [[nodiscard]] std::optional<double> metric(const ResultRow& r, const std::string& name) const;
};

/// Reads results.csv text (as written by resultsHeader/resultsRow). False with `err` naming
/// `file` and the line.
bool parseResults(const std::string& text, const std::string& file, Results& out, std::string& err);

/// The map of a sweep: one cell per (x value, y value), holding the worst class of its rows
/// (invalid > safety_stop > contact_lost > oscillating > settled) and the largest magnitude of the
/// map's color metric over them (the worst seed; none when any row has no value).
struct MapCell {
  int cls = -1;  // analysis::Outcome as int, -1: no row
  std::optional<double> shade;
  std::vector<std::size_t> rows;  // results rows in the cell
  std::size_t worst = 0;          // the row whose colour metric (or class) is the worst
};
struct MapData {
  int columns = 0, rows = 0;   // x values, y values
  std::vector<MapCell> cells;  // [row * columns + col]
  [[nodiscard]] const MapCell& at(int col, int row) const {
    return cells[static_cast<std::size_t>(row * columns + col)];
  }
};
MapData mapData(const Spec& spec, const Results& results);

/// sweep.json's text: the spec's path and text, the base scenario's path and the point count.
std::string sweepJson(const Spec& spec);

/// A sweep folder opened again (the desktop app): DIR/results.csv and DIR/sweep.json.
struct SweepDir {
  std::string dir;
  Spec spec;  // scenario_path from sweep.json
  Results results;
  MapData map;
};
/// `path`: results.csv or its folder. False with `err` (one line).
std::optional<SweepDir> openSweep(const std::string& path, ConfigError& err);
/// The scenario of results row `row`: the base with that row's axis values and seed (the same
/// overrides the sweep ran it with). nullopt with `err` when the base scenario no longer parses.
std::optional<Scenario> scenarioOfRow(const SweepDir& s, std::size_t row,
                                      const std::string& asset_dir, ScenarioError& err);
/// The scenario of a map cell (col, row): its worst row's.
std::optional<Scenario> scenarioOfCell(const SweepDir& s, int col, int row,
                                       const std::string& asset_dir, ScenarioError& err);

/// One CSV line split into cells (RFC 4180 quotes).
std::vector<std::string> splitCsv(const std::string& line);
/// `s` as a CSV cell (quoted when it holds a comma, a quote or a line break).
std::string csvCell(const std::string& s);

}  // namespace forcelab::app::sweep
