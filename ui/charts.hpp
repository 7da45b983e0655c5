// Figures of runs, drawn with ImGui like the app's panels: the comparison of several runs' forces
// over one time axis with their metrics table (forcelab compare -> compare.png), and a sweep's
// stability map (forcelab sweep -> map.png; the desktop app can draw the same map in a window and
// learn which cell was clicked). Plain data in, nothing of app/ or physics/.
#pragma once

#include <imgui.h>

#include <cstdint>
#include <optional>
#include <span>
#include <string>
#include <utility>
#include <vector>

namespace forcelab::ui {

/// Colour of run i in every figure: a palette of eight well-separated hues, then hues spaced by
/// the golden angle at alternating saturation and brightness, so no two of the first 64 runs
/// share a colour.
ImU32 runColor(int i);
/// The run's MezForc (its colour, darker) and RefForc (its colour, lighter) lines.
ImU32 mezColor(ImU32 run);
ImU32 refColor(ImU32 run);

/// One run's signals on one force axis.
struct CompareTrace {
  std::string label;  // legend name, short ("A")
  ImU32 color = IM_COL32_WHITE;
  std::span<const double> t;
  std::span<const float> ref, mez, tru;  // RefForc, MezForc, TrueForc
};
/// One plot: every run's traces on one axis, over one time axis.
struct ComparePlot {
  std::string title;  // e.g. "z force (N)"
  std::vector<CompareTrace> traces;
};
struct CompareFigure {
  std::string title;
  std::vector<ComparePlot> plots;
  std::vector<std::string> columns;            // metrics table: header
  std::vector<std::vector<std::string>> rows;  // one row per run and axis
  std::vector<ImU32> row_colors;               // the first cell of each row in its run's colour
  int table_blocks = 1;  // the table's rows in this many groups of columns, side by side
};
/// The figure over the whole display (one ImGui window without decoration).
void drawCompare(const CompareFigure& f);

/// A sweep's stability map: one cell per (x, y) value pair, coloured by class and shaded by a
/// metric's magnitude (darker: larger, up to shadeScale).
struct MapFigure {
  std::string title, x_label, y_label, shade_label;
  std::vector<std::string> x_ticks, y_ticks;  // one label per column / row (the values as written)
  std::vector<double> x_values, y_values;     // their numbers (for the boundary line)
  bool x_log = false, y_log = false;          // values spaced geometrically
  std::vector<int> cls;                       // [row * columns + col]: class index, -1 no run
  std::vector<double> shade;                  // [row * columns + col]: magnitude; NaN: none
  std::vector<std::pair<std::string, ImU32>> classes;  // legend: names and colours
  struct Line {
    double slope = 0, intercept = 0;  // y = slope x + intercept, in axis values
    std::string label;
  };
  std::optional<Line> line;
  [[nodiscard]] int columns() const { return static_cast<int>(x_ticks.size()); }
  [[nodiscard]] int rows() const { return static_cast<int>(y_ticks.size()); }
};
/// Colour of a cell of class colour `base` shaded by `fraction` of the shade scale (0: full
/// colour, 1: darkest); NaN: the darkest.
ImU32 shadedCell(ImU32 base, double fraction);
/// The magnitude that shades a cell darkest: the 90th percentile of the map's magnitudes (larger
/// ones are clamped to it), so a few runaway runs do not wash out the rest of the map.
inline constexpr double kShadePercentile = 0.9;
double shadeScale(std::span<const double> shade);
/// The colour of the boundary line.
inline constexpr ImU32 kBoundaryColor = IM_COL32(255, 255, 255, 255);

struct MapHit {
  bool hovered = false, clicked = false;
  int col = -1, row = -1;  // the cell under the mouse (row 0: the first y value, at the bottom)
  ImVec2 cells_min{0, 0}, cells_max{0, 0};  // pixel rectangle of the cells
};
/// Draws the map into the current window in a region of `size` (negative: fill), with labelled
/// axes, ticks, the legend, the colour bar and the boundary line; reports the cell under the mouse.
MapHit drawMap(const char* id, const MapFigure& f, ImVec2 size);
/// The map over the whole display (for map.png).
MapHit drawMapWindow(const MapFigure& f);

/// Where value v falls on a categorical axis of `values` (in cells: 0 is the first cell's centre),
/// linear between neighbours, or in log where `log` (extrapolated past the ends).
double cellPosition(std::span<const double> values, bool log, double v);
/// The inverse of cellPosition.
double cellValue(std::span<const double> values, bool log, double pos);

}  // namespace forcelab::ui
