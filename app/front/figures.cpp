#include "app/front/figures.hpp"

#include <algorithm>
#include <array>
#include <atomic>
#include <chrono>
#include <cmath>
#include <condition_variable>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <functional>
#include <limits>
#include <mutex>
#include <system_error>
#include <thread>
#include <vector>

#include "app/front/report.hpp"
#include "app/runtime/rt.hpp"
#include "control/model/paper_signals.hpp"

#ifdef FORCELAB_HAVE_UI
#include "ui/charts.hpp"
#include "ui/offscreen.hpp"
#endif

namespace forcelab::app {

namespace {

// compare.png: the plots take 760 px, each table row 22 px (ImGui's default font and padding).
constexpr int kComparePlotsPx = 760, kCompareRowPx = 22, kCompareBlockPx = 1280;
// A block of more rows than this is split sideways first: about 75 rows, a page of a table.
constexpr int kCompareReadablePx = 2400;

}  // namespace

std::optional<CompareLayout> compareLayout(std::size_t table_rows) {
  const int max_blocks = kMaxFigurePixels / kCompareBlockPx;
  const auto rows = static_cast<long long>(std::max<std::size_t>(table_rows, 1));
  for (const int limit : {kCompareReadablePx, kMaxFigurePixels}) {
    for (int b = 1; b <= max_blocks; ++b) {
      const long long per = (rows + b - 1) / b;
      const long long h = kComparePlotsPx + kCompareRowPx * per;
      if (h <= limit)
        return CompareLayout{b, kCompareBlockPx * b, static_cast<int>(h), static_cast<int>(per)};
    }
  }
  return std::nullopt;
}

std::size_t maxCompareRows() {
  return static_cast<std::size_t>(kMaxFigurePixels / kCompareBlockPx) *
         static_cast<std::size_t>((kMaxFigurePixels - kComparePlotsPx) / kCompareRowPx);
}

std::string runLabel(std::size_t i) {
  std::string s;
  for (std::size_t n = i + 1; n > 0; n = (n - 1) / 26)
    s.insert(s.begin(), static_cast<char>('A' + (n - 1) % 26));
  return s;
}

#ifndef FORCELAB_HAVE_UI

bool renderComparePng(const std::vector<CompareRun>&, std::vector<std::uint8_t>&, FigureError& err,
                      const std::string&) {
  err = {FigureError::kNoUi, "built without the UI (FORCELAB_BUILD_UI=OFF): no PNG"};
  return false;
}
bool renderMapPng(const sweep::Spec&, const sweep::Results&, std::vector<std::uint8_t>&,
                  FigureError& err, const std::string&) {
  err = {FigureError::kNoUi, "built without the UI (FORCELAB_BUILD_UI=OFF): no PNG"};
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
bool renderPngNow(int w, int h, const std::function<void()>& build, std::vector<std::uint8_t>& png,
                  FigureError& fe) {
  ui::OffscreenRenderer off;
  fe = {FigureError::kFailed, ""};
  if (!off.init(w, h, fe.message)) return false;
  if (!off.renderUi(build, fe.message)) return false;
  png = ui::encodePng(off.pixels(), off.width(), off.height());
  if (png.empty()) {
    fe.message = "PNG encoding failed";
    return false;
  }
  fe = {};
  return true;
}

/// llvmpipe, OSMesa's rasterizer, starts a thread per core at its first context and then waits
/// forever for one that could not start: under a process limit (ulimit -u, a container's or
/// Slurm's pid limit) a figure never finished. When that many threads and the drawing thread
/// cannot all be started now, it is told to rasterize on the drawing thread (LP_NUM_THREADS=0,
/// Mesa's own switch), unless the user chose a number. Checked once, before the first figure.
void fitRasterizerThreadsToTheLimit() {
  static std::once_flag once;
  std::call_once(once, [] {
    if (std::getenv("LP_NUM_THREADS") != nullptr) return;
    const unsigned want = std::max(1u, std::thread::hardware_concurrency()) + 1;
    std::mutex mu;
    std::condition_variable cv;
    bool go = false;
    std::vector<std::thread> probe;
    try {
      for (unsigned i = 0; i < want; ++i)
        probe.emplace_back([&] {
          std::unique_lock<std::mutex> lock(mu);
          cv.wait(lock, [&] { return go; });
        });
    } catch (const std::system_error&) {
    }
    const bool all = probe.size() == want;
    {
      std::lock_guard<std::mutex> lock(mu);
      go = true;
    }
    cv.notify_all();
    for (auto& t : probe) t.join();
    if (!all) ::setenv("LP_NUM_THREADS", "0", 0);
  });
}

/// renderPngNow on a thread of its own while this thread watches the stop flag. OSMesa's software
/// rasterizer and the PNG encoder take seconds on a large figure (400 runs: 7680 x 2234 px) and
/// cannot be interrupted, and nothing has been written yet: so SIGINT or SIGTERM ends the program
/// there and then, one line and exit 1, as the README promises within a second, instead of after
/// the drawing. Without a thread to spare (a process limit) it draws on this one.
bool renderPng(int w, int h, const std::function<void()>& build, std::vector<std::uint8_t>& png,
               FigureError& fe, const std::string& who, const char* file) {
  fitRasterizerThreadsToTheLimit();
  std::atomic<bool> done{false};
  bool ok = false;
  std::thread worker;
  try {
    worker = std::thread([&] {
      ok = renderPngNow(w, h, build, png, fe);
      done.store(true, std::memory_order_release);
    });
  } catch (const std::system_error&) {
    return renderPngNow(w, h, build, png, fe);
  }
  while (!done.load(std::memory_order_acquire)) {
    if (stop_signals::requested()) {
      sayAs(who, std::string("interrupted by ") + stop_signals::name(stop_signals::signal()) +
                     " while drawing " + file + "; nothing written");
      std::_Exit(1);  // the drawing thread is inside OSMesa: no destructor may run under it
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  worker.join();
  return ok;
}

}  // namespace

bool renderComparePng(const std::vector<CompareRun>& runs, std::vector<std::uint8_t>& png,
                      FigureError& err, const std::string& who) {
  std::size_t table_rows = 0;
  for (const auto& run : runs) table_rows += std::max<std::size_t>(1, run.metrics->axes.size());
  const std::optional<CompareLayout> layout = compareLayout(table_rows);
  if (!layout) {
    err = {FigureError::kTooLarge,
           "found " + std::to_string(runs.size()) + " runs, " + std::to_string(table_rows) +
               " rows of the metrics table; allowed at most " + std::to_string(maxCompareRows()) +
               " rows in compare.png (" + std::to_string(kMaxFigurePixels) +
               " px a side): compare fewer runs at a time"};
    return false;
  }
  ui::CompareFigure fig;
  fig.table_blocks = layout->blocks;
  fig.title = "forcelab compare:";
  if (runs.size() > 4) {
    fig.title += " " + std::to_string(runs.size()) + " runs (their names in the table)";
  } else {
    for (std::size_t r = 0; r < runs.size(); ++r)
      fig.title += std::string(r ? ", " : " ") + runLabel(r) + " " + runs[r].name;
  }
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
      plot.traces.push_back(ui::CompareTrace{runLabel(r), ui::runColor(static_cast<int>(r)), s.t,
                                             s.ref[a], s.mez[a], s.tru[a]});
    }
    fig.plots.push_back(std::move(plot));
  }
  for (std::size_t r = 0; r < runs.size(); ++r) {
    const analysis::RunMetrics& m = *runs[r].metrics;
    const std::string label = runLabel(r) + ": " + runs[r].name;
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
  return renderPng(
      layout->width, layout->height, [&] { ui::drawCompare(fig); }, png, err, who, "compare.png");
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
                  std::vector<std::uint8_t>& png, FigureError& err, const std::string& who) {
  const sweep::MapData map = sweep::mapData(spec, results);
  const ui::MapFigure fig = mapFigureOf(spec, results, map);
  return renderPng(
      1280, 860, [&] { ui::drawMapWindow(fig); }, png, err, who, "map.png");
}

#endif

}  // namespace forcelab::app
