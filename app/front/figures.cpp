#include "app/front/figures.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <functional>
#include <limits>

#include "control/model/paper_signals.hpp"

#ifdef FORCELAB_HAVE_UI
#include "ui/charts.hpp"
#include "ui/offscreen.hpp"
#endif

namespace forcelab::app {

#ifndef FORCELAB_HAVE_UI

bool renderComparePng(const std::vector<CompareRun>&, std::vector<std::uint8_t>&,
                      std::string& err) {
  err = "built without the UI (FORCELAB_BUILD_UI=OFF): no PNG";
  return false;
}
bool renderMapPng(const sweep::Spec&, const sweep::Results&, std::vector<std::uint8_t>&,
                  std::string& err) {
  err = "built without the UI (FORCELAB_BUILD_UI=OFF): no PNG";
  return false;
}

#else

namespace {

std::string num(const std::optional<double>& v, const char* unit = "") {
  if (!v) return "-";
  char buf[48];
  std::snprintf(buf, sizeof buf, "%.3g%s", *v, unit);
  return buf;
}

/// Renders `build` into a w x h frame through OSMesa and encodes it as PNG.
bool renderPng(int w, int h, const std::function<void()>& build, std::vector<std::uint8_t>& png,
               std::string& err) {
  ui::OffscreenRenderer off;
  if (!off.init(w, h, err)) return false;
  if (!off.renderUi(build, err)) return false;
  png = ui::encodePng(off.pixels(), off.width(), off.height());
  if (png.empty()) {
    err = "PNG encoding failed";
    return false;
  }
  return true;
}

}  // namespace

bool renderComparePng(const std::vector<CompareRun>& runs, std::vector<std::uint8_t>& png,
                      std::string& err) {
  ui::CompareFigure fig;
  fig.title = "forcelab compare:";
  for (std::size_t r = 0; r < runs.size(); ++r)
    fig.title += std::string(r ? ", " : " ") + static_cast<char>('A' + r % 26) + " " + runs[r].name;
  fig.columns = {"run",           "axis",           "peak_force N",
                 "overshoot %",   "settle_time s",  "steady_error N",
                 "ringing_rms N", "contact_losses", "first_contact s",
                 "safety_stop"};
  // One plot per task axis that some run force-controlled (z when none did), with every run's
  // forces on it: a run that did not control the axis still pressed on it (impedance control has
  // no force axis, and its force is what the comparison is about).
  std::array<bool, 6> shown{};
  for (const auto& run : runs)
    for (const auto& a : run.metrics->axes) shown[static_cast<std::size_t>(a.axis)] = true;
  if (std::none_of(shown.begin(), shown.end(), [](bool b) { return b; })) shown[2] = true;
  for (int axis = 0; axis < 6; ++axis) {
    const auto a = static_cast<std::size_t>(axis);
    if (!shown[a]) continue;
    ui::ComparePlot plot;
    plot.title =
        std::string(control::kTaskAxisNames[a]) + (axis < 3 ? " force (N)" : " torque (N m)");
    for (std::size_t r = 0; r < runs.size(); ++r) {
      const analysis::RunSignals& s = *runs[r].signals;
      plot.traces.push_back(ui::CompareTrace{std::string(1, static_cast<char>('A' + r % 26)),
                                             ui::runColor(static_cast<int>(r)), s.t, s.ref[a],
                                             s.mez[a], s.tru[a]});
    }
    fig.plots.push_back(std::move(plot));
  }
  for (std::size_t r = 0; r < runs.size(); ++r) {
    const analysis::RunMetrics& m = *runs[r].metrics;
    const std::string label = std::string(1, static_cast<char>('A' + r % 26)) + ": " + runs[r].name;
    const std::string stop = m.safety_stop ? *m.safety_stop : "-";
    if (m.axes.empty()) {
      fig.rows.push_back({label, "-", "-", "-", "-", "-", "-", std::to_string(m.contact_losses),
                          num(m.first_contact), stop});
      fig.row_colors.push_back(ui::runColor(static_cast<int>(r)));
    }
    for (const auto& a : m.axes) {
      fig.rows.push_back({label, control::kTaskAxisNames[static_cast<std::size_t>(a.axis)],
                          num(a.peak_force), num(a.overshoot), num(a.settle_time),
                          num(a.steady_error), num(a.ringing_rms), std::to_string(a.contact_losses),
                          num(a.first_contact), stop});
      fig.row_colors.push_back(ui::runColor(static_cast<int>(r)));
    }
  }
  const int h = 760 + 22 * static_cast<int>(fig.rows.size());
  return renderPng(
      1280, h, [&] { ui::drawCompare(fig); }, png, err);
}

namespace {

ImU32 classColor(analysis::Outcome o) {
  switch (o) {
    case analysis::Outcome::kSettled:
      return IM_COL32(60, 180, 90, 255);
    case analysis::Outcome::kOscillating:
      return IM_COL32(240, 160, 40, 255);
    case analysis::Outcome::kContactLost:
      return IM_COL32(80, 120, 235, 255);
    case analysis::Outcome::kSafetyStop:
      return IM_COL32(220, 50, 50, 255);
    case analysis::Outcome::kFailedExpectation:
      return IM_COL32(170, 60, 200, 255);
    case analysis::Outcome::kInvalid:
      return IM_COL32(130, 130, 130, 255);
  }
  return IM_COL32(130, 130, 130, 255);
}

const char* unitOf(const std::string& metric) {
  const std::string m =
      metric.substr(metric.find('.') == std::string::npos ? 0 : metric.find('.') + 1);
  if (m == "overshoot") return " (%)";
  if (m == "settle_time" || m == "first_contact") return " (s)";
  if (m == "contact_losses") return "";
  return " (N)";
}

/// Values spaced geometrically (a log axis): generated with scale log, or a list of positive values
/// whose ratios vary less than their differences.
bool geometric(const sweep::Axis& a) {
  if (a.log) return true;
  if (a.numbers.size() < 3) return false;
  for (double v : a.numbers)
    if (!(v > 0)) return false;
  auto spread = [&](bool log) {
    double lo = HUGE_VAL, hi = -HUGE_VAL;
    for (std::size_t i = 1; i < a.numbers.size(); ++i) {
      const double d =
          log ? std::log(a.numbers[i] / a.numbers[i - 1]) : a.numbers[i] - a.numbers[i - 1];
      lo = std::min(lo, d);
      hi = std::max(hi, d);
    }
    return lo > 0 ? hi / lo : HUGE_VAL;
  };
  return spread(true) < spread(false);
}

}  // namespace

ui::MapFigure mapFigureOf(const sweep::Spec& spec, const sweep::Results& results,
                          const sweep::MapData& map) {
  (void)results;
  ui::MapFigure f;
  const sweep::Axis& ax = spec.axes[static_cast<std::size_t>(spec.map.x_axis)];
  const sweep::Axis& ay = spec.axes[static_cast<std::size_t>(spec.map.y_axis)];
  const std::string file = std::filesystem::path(spec.file).filename().string();
  const std::size_t per_cell = spec.points() / static_cast<std::size_t>(map.columns * map.rows);
  f.title = "forcelab sweep " + file + ": outcome per cell (worst of " + std::to_string(per_cell) +
            (per_cell == 1 ? " run" : " runs") + "), shaded by |" + spec.map.color +
            "| (darker: larger)";
  f.x_label = spec.map.x;
  f.y_label = spec.map.y;
  f.shade_label = "|" + spec.map.color + "|" + unitOf(spec.map.color);
  f.x_ticks = ax.values;
  f.y_ticks = ay.values;
  f.x_values = ax.numbers;
  f.y_values = ay.numbers;
  f.x_log = geometric(ax);
  f.y_log = geometric(ay);
  // The legend: every class, failed_expectation only when the sweep classifies by expectations;
  // a cell's class is its legend index.
  std::array<int, analysis::kOutcomeCount> legend{};
  for (analysis::Outcome o : analysis::kOutcomes) {
    legend[static_cast<std::size_t>(o)] = static_cast<int>(f.classes.size());
    if (o == analysis::Outcome::kFailedExpectation && !spec.by_expectations) continue;
    f.classes.emplace_back(std::string(analysis::outcomeName(o)), classColor(o));
  }
  for (const auto& cell : map.cells) {
    f.cls.push_back(cell.cls < 0 ? -1 : legend[static_cast<std::size_t>(cell.cls)]);
    f.shade.push_back(cell.shade ? *cell.shade : std::numeric_limits<double>::quiet_NaN());
  }
  if (spec.map.line)
    f.line =
        ui::MapFigure::Line{spec.map.line->slope, spec.map.line->intercept, spec.map.line->label};
  return f;
}

bool renderMapPng(const sweep::Spec& spec, const sweep::Results& results,
                  std::vector<std::uint8_t>& png, std::string& err) {
  const sweep::MapData map = sweep::mapData(spec, results);
  const ui::MapFigure fig = mapFigureOf(spec, results, map);
  return renderPng(
      1280, 860, [&] { ui::drawMapWindow(fig); }, png, err);
}

#endif

}  // namespace forcelab::app
