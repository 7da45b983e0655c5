// Multi-series scrolling plot drawn with ImDrawList (core ImGui 1.86 has only single-series
// PlotLines): axes with tick labels, a legend above the data (never over it), coloured series, a
// reference run dashed under the live lines, event markers whose labels never overlap, time
// window, pause, hover read-out.
#pragma once

#include <imgui.h>

#include <array>
#include <span>
#include <vector>

namespace forcelab::ui {

/// One series: `count` samples, oldest first, with non-decreasing time. Values come through an
/// accessor so that ring buffers need no copy.
struct PlotSeries {
  const char* name = "";
  ImU32 color = IM_COL32_WHITE;
  int count = 0;
  const void* user = nullptr;
  double (*time)(const void* user, int i) = nullptr;
  double (*value)(const void* user, int i) = nullptr;
  bool visible = true;
  bool step = false;  // draw as a step trace (a signal that holds its value: SHybrid)
  /// A reference run's line: dashed, does not move the time axis (a longer reference does not
  /// push the live run off the plot), one "reference" entry in the legend for all of them.
  bool ghost = false;
};

/// Something that happened at a time (a strategy switch, a gain change, a re-zero, a safety
/// stop): a labelled vertical line across the plot.
struct PlotMarker {
  double t = 0;
  const char* label = "";
  ImU32 color = IM_COL32_WHITE;
};

/// The user's settings of one plot; kept by the caller across frames.
struct PlotState {
  double window_s = 5.0;  // s of time shown
  bool paused = false;    // freezes the time axis at paused_end
  double paused_end = 0.0;
  bool auto_y = true;
  double y_min = -1.0, y_max = 1.0;
  // Read-out of the last frame (for tests and the caller): hovered time, or NaN-free false.
  bool hovered = false;
  double hover_t = 0.0;
};

/// A rectangle in ImGui display coordinates.
struct PlotRect {
  ImVec2 min{0, 0}, max{0, 0};
};

/// Result of one draw (pixel rectangle of the data area, time range shown).
struct PlotFrame {
  ImVec2 min{0, 0}, max{0, 0};
  double t0 = 0, t1 = 0, y0 = 0, y1 = 0;
  int points_drawn = 0;
  PlotRect legend;               // where the legend was drawn (above the data area)
  std::vector<PlotRect> labels;  // the marker labels drawn (none overlaps another)
  int labels_hidden = 0;         // labels with no room left (their lines are drawn)
};

/// "Nice" tick step (1, 2 or 5 times a power of ten) giving at most about `max_ticks` ticks.
double niceStep(double range, int max_ticks);

/// The most ticks an axis gets, whatever its data.
inline constexpr int kMaxTicks = 64;

/// An axis's ticks over [lo, hi]: the multiples k * step of niceStep(hi - lo, max_ticks) inside
/// it, each computed as a product (adding steps stops advancing once the step is lost to rounding:
/// at 1e17, adding 0.5 adds nothing), at most kMaxTicks, and a value equal to the previous one (a
/// step below the numbers' resolution) only once. None for a range that is not finite.
struct Ticks {
  double step = 1;
  int count = 0;
  std::array<double, kMaxTicks> value{};
};
Ticks axisTicks(double lo, double hi, int max_ticks);

/// Makes [lo, hi] a range a plot can map to pixels: finite, within +-1e300 (so hi - lo is
/// finite), and wider than the numbers' resolution there (a single value, or a window of 5 s at
/// t = 1e17 where doubles are 16 apart, widens around its middle).
void fitRange(double& lo, double& hi);

/// How far (pixels) a point the plot leaves out may lie from the line drawn in its place. Lines are
/// 1.5 px wide and anti-aliased: a quarter pixel moves an edge pixel's coverage by at most a
/// quarter, a change of a few levels in its blend, never a pixel more or less of the line.
inline constexpr float kPolylineTolerance = 0.25f;

/// Drops the points of a polyline that lie within `tol` pixels of the line drawn in their place
/// (Zhao and Saalfeld's sleeve, one pass): each segment kept leaves its first point in a direction
/// inside every dropped point's tolerance cone and ends no nearer than any of them, so every
/// dropped point is within `tol` of the segment that replaces it and a peak is never cut. The
/// first and last points are kept. On a plot the min/max columns of a steady or slowly changing
/// signal collapse into a few long segments: fewer triangles for the rasteriser to set up.
void simplifyPolyline(ImVector<ImVec2>& pts, float tol);

/// Draws the plot in a child region of `size` (negative: fill available space), with a small
/// toolbar (window, pause, auto-y) when `toolbar` is true.
PlotFrame scrollPlot(const char* id, std::span<const PlotSeries> series, PlotState& state,
                     ImVec2 size, const char* y_label, bool toolbar = true,
                     std::span<const PlotMarker> markers = {}, bool marker_labels = true);

}  // namespace forcelab::ui
