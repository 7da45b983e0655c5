// The ImGui panels, driven by plain data. The app fills a UiModel from its snapshot and telemetry
// each frame, calls drawPanels(), and applies the commands it returns (ui/commands.hpp): actions
// for the arm through its request queue, the desktop's own requests itself. Nothing here talks to
// the control thread.
#pragma once

#include <imgui.h>

#include <array>
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "control/model/types.hpp"
#include "control/strategies/params.hpp"
#include "ui/charts.hpp"
#include "ui/commands.hpp"
#include "ui/expect_panel.hpp"
#include "ui/plot.hpp"
#include "ui/snapshot.hpp"

namespace forcelab::control {
struct StrategyInfo;
}

namespace forcelab::ui {

/// One strategy of the registry, as the panels show it.
struct StrategyEntry {
  std::string type;      // contract name: proportional, integral, ...
  std::string equation;  // "1", "20/21", ...
  std::string title;
  std::string law;
  bool hybrid = false, joint_space = false;
  std::vector<control::ParamSpec> params;  // string_views point at the registry's static data
};

/// Copies every entry of control::strategies() (defined in ui/strategy_list.cpp, so that code
/// not calling it does not need the registry linked).
std::vector<StrategyEntry> strategyEntries();
StrategyEntry toEntry(const control::StrategyInfo& info);

/// One telemetry sample (the control cycle's signals, task frame, paper's names).
struct TelemetrySample {
  double t = 0;
  control::Vec6 ref_force = control::Vec6::Zero();     // RefForc
  control::Vec6 mez_force = control::Vec6::Zero();     // MezForc
  control::Vec6 filter_force = control::Vec6::Zero();  // Filter_Forc
  control::Vec6 fdot = control::Vec6::Zero();          // Fdot
  control::Vec6 mez_xvel = control::Vec6::Zero();      // MezXVel
  control::Vec6 mez_p = control::Vec6::Zero();         // MezP
  control::Vec6 true_force = control::Vec6::Zero();    // TrueForc (the simulator's)
  control::HybridMask mode;                            // SHybrid
  std::array<double, 4> internals{};                   // the running strategy's internals
  int strategy = 0;                                    // index in control::strategies()
};

/// Fixed-capacity history, oldest first; pushing onto a full ring drops the oldest sample.
class SampleRing {
 public:
  explicit SampleRing(int capacity = 16384)
      : buf_(static_cast<size_t>(capacity > 0 ? capacity : 1)) {}
  void push(const TelemetrySample& s) {
    buf_[(start_ + static_cast<size_t>(size_)) % buf_.size()] = s;
    if (static_cast<size_t>(size_) < buf_.size()) {
      ++size_;
    } else {
      start_ = (start_ + 1) % buf_.size();
    }
  }
  void clear() { start_ = 0, size_ = 0; }
  int size() const { return size_; }
  int capacity() const { return static_cast<int>(buf_.size()); }
  bool empty() const { return size_ == 0; }
  const TelemetrySample& operator[](int i) const {
    return buf_[(start_ + static_cast<size_t>(i)) % buf_.size()];
  }
  const TelemetrySample& back() const { return (*this)[size_ - 1]; }

 private:
  std::vector<TelemetrySample> buf_;
  size_t start_ = 0;
  int size_ = 0;
};

/// One row of the live Figure 3 table: a routine of the cycle over the sliding window.
struct TimingRow {
  std::string routine;  // "sgtoft", "fkjij", "law", "simulator steps", ...
  double mean_us = 0, p99_us = 0, max_us = 0;
  double mc3200_us = -1;  // the paper's Figure 3 time (MC3200), < 0 where it has none
};

/// One row of the Input panel's mapping table.
struct MappingLine {
  std::string what;    // task axis or action
  std::string source;  // stick, trigger, button(s) or keys
  double scale = 1;
};

struct InputStatus {
  bool connected = false;
  std::string source = "none";                      // "gamepad", "keyboard", "script", "none"
  std::string name;                                 // device name
  std::array<double, 6> raw{};                      // the pad's axes before dead zone and mapping
  std::array<double, control::kAxes> deflection{};  // after dead zone and mapping, [-1, 1]
  std::vector<MappingLine> axes, actions;           // the mapping, as tables (axes: one per term)
  bool rumble_available = false, rumble_enabled = true;
  double rumble = 0;  // present intensity, 0..1
};

struct RunStatus {
  bool paused = false;
  double t = 0, duration = 0;  // s of simulated time; the script's length
  bool script_playing = false;
  bool recording = true;
  std::uint64_t log_rows = 0;
  double log_seconds = 0, log_capacity_s = 0;  // what the log ring holds, and could hold
  bool exporting = false;
  bool safety_stop = false;
  std::string safety_reason;
  std::string scenario_path;
  std::string message;  // last status line from the app ("exported log.csv", errors)
};

/// A reference run drawn as ghost lines under the live ones (a loaded log.csv, the previous run,
/// a replay), column by column as a log holds it.
struct ReferenceRun {
  std::string name;  // file or "previous run"
  std::vector<double> t;
  std::array<std::vector<float>, 6> ref, mez, tru, filt, fdot, xvel, pos;  // per task axis
  std::vector<std::uint8_t> shybrid;
  [[nodiscard]] int size() const { return static_cast<int>(t.size()); }
};

/// One row of the metrics table: the live run's value beside the reference's.
struct MetricRow {
  std::string name, live, reference;
};

/// A labelled event for the plots' markers (switch, gain change, re-zero, safety stop).
struct EventMark {
  double t = 0;
  std::string label;
  ImU32 color = IM_COL32_WHITE;
};

/// Where an interactive widget was drawn in the last frame (ImGui display coordinates).
struct WidgetRect {
  std::string id;  // "strategy:pi", "button:pause", "button:zero sensor", "checkbox:record", ...
  ImVec2 min, max;
  std::string text;   // what a value field shows ("z 200"), else empty
  bool shown = true;  // its centre is on screen (false: scrolled out of the left column)
};

/// Text the last frame cut off: an item reaching past its window's or column's clip rectangle,
/// or a label wider than the frame it was drawn in (ui/widgets.hpp audits every text it draws).
struct ClippedText {
  std::string what;  // the text, or the widget's id
  ImVec2 min, max;   // the item's rectangle
  float over = 0;    // pixels cut
};

/// The window's layout, as the user set it with the splitters (kept between sessions by the app).
struct LayoutPrefs {
  float left_width = 0;        // px of the left column; 0: 28 % of the window (300-400 px)
  float plot_fraction = 0.6f;  // of the height right of the column: the plots, below the 3-D view
  static constexpr float kMinPlotFraction = 0.2f, kMaxPlotFraction = 0.9f;
  static constexpr float kMinLeftWidth = 240, kMaxLeftFraction = 0.5f;  // of the window's width
  bool operator==(const LayoutPrefs&) const = default;
};

/// A gain being edited: the field's value while the mouse drags it (or the keyboard types into
/// it), shown instead of the running value; one act::Gains is sent when the gesture ends.
struct GainEdit {
  int param = -1;  // index in the strategy's params; -1: none
  int axis = -1;   // the value dragged
  control::GainValue value;
  int hold_frames = 0;  // after the release: frames to keep showing `value` until it runs
};

/// Everything the panels show. Plain data; the UI-side state at the bottom persists across frames
/// (keep one UiModel alive and refresh the data fields).
struct UiModel {
  // strategy
  std::vector<StrategyEntry> strategies;
  std::string active;             // type of the running strategy
  int active_type = -1;           // its index in control::strategies()
  std::uint32_t instance = 0;     // which run of it (a gain change names it: act::Gains)
  control::ParamValues gains;     // its values, indexed like its params
  control::ParamValues defaults;  // its defaults on this arm (joint-inertia scaled ones filled in)
  int joints = 6;                 // of the arm: gains of bigger arms (ParamSpec::min_joints) hide
  // hybrid (SHybrid)
  control::HybridMask mode;
  std::array<bool, control::kAxes> force_axes{};  // axes configured for force control
  double to_force = 2.0, from_force = 1.0;        // N, switching thresholds
  bool bidirectional = true;
  std::array<double, 2> threshold_edit{2.0, 1.0};  // UI side: the fields while one is held
  int threshold_held = -1;                         // which (-1: none)
  control::Vec6 f_m = control::Vec6::Zero();       // current MezForc, task frame
  bool contact = false;
  // telemetry for plots
  SampleRing history;
  // markers across the plots
  std::vector<EventMark> marks;
  // a reference run (ghost lines) and the metrics of both
  std::optional<ReferenceRun> reference;
  std::vector<MetricRow> metrics;
  std::string metrics_note;   // what the live column covers
  std::string previous_name;  // the run kept from before the last reset/load/replay ("": none)
  std::string replay_choice;  // the strategy "replay" runs the session with ("": the active one)
  std::vector<std::string> internal_names;  // of the running strategy (the internals plot)
  // timing (the paper's Figure 3, live)
  std::vector<TimingRow> timing;
  double timing_window_s = 0;                                      // span of the sliding window
  double cycle_period_us = 0;                                      // nominal control period
  double cycle_mean_us = 0;                                        // mean time of one whole cycle
  double jitter_p50_us = 0, jitter_p99_us = 0, jitter_max_us = 0;  // start - deadline
  std::uint64_t cycles = 0, overruns = 0;
  double realtime_factor = 0;          // simulated s per wall s, over the window
  double ui_frame_ms = 0, ui_fps = 0;  // the UI's own frame time
  // input
  InputStatus input;
  // run
  RunStatus run;
  // the scenario's expectations, judged live (ui/expect_panel.hpp)
  ExpectPanelModel expect;

  // ---- UI-side state (owned by the panels) ----
  int plot_axis = 2;  // task axis shown in the plots (z: the force axis)
  PlotState force_plot, fdot_plot, motion_plot, mode_plot, internals_plot;
  float left_scroll = -1;  // set >= 0 to scroll the left column there on the next frame
  float left_scroll_now = 0, left_scroll_max = 0;  // the left column's scroll, last frame
  std::string scenario_edit;                       // text field of "load scenario"
  std::string output_dir;  // absolute: where a relative export or session name is written
  std::string export_edit = "export.csv";
  std::string session_edit = "session.yaml";
  std::string reference_edit;
  /// A sweep's stability map (results.csv opened in the Compare panel or by --sweep-results):
  /// drawn in its own window; a click on a cell loads that point's scenario.
  std::optional<MapFigure> sweep_map;
  std::string sweep_name;                // the sweep's folder
  std::vector<std::string> sweep_cells;  // [row * columns + col]: what a hover on the cell says
  std::string sweep_edit;
  bool sweep_window = true;  // the map's window is shown
  PlotFrame last_force_plot, last_fdot_plot, last_motion_plot, last_mode_plot,
      last_internals_plot;  // where drawn
  GainEdit gain_edit;
  LayoutPrefs layout;
  /// Visible interactive widgets of the last frame: lets tests and scripted GUI drivers (SDL
  /// mouse events under Xvfb) click through the real request path.
  std::vector<WidgetRect> widgets;
  /// Text the last frame cut off (none, at 1024x700 and up: tests/ui check it), and how many
  /// tooltips it showed.
  std::vector<ClippedText> clipped;
  int tooltips = 0;
};

/// Copies what a Snapshot knows into the model: active controller, SHybrid modes, MezForc,
/// contact, time and safety stop. (Gains, history, timing and input come from the app's own
/// state and telemetry.)
void updateFromSnapshot(UiModel& m, const Snapshot& snap);

/// Screen layout shared by the window and the offscreen path (pixels, top-left origin): the left
/// column, and right of it the 3-D view above the plots, with a splitter on each boundary.
struct FrameLayout {
  ImVec2 control_pos, control_size;  // left column: strategy, gains, hybrid, run, input, timing
  ImVec2 plot_pos, plot_size;        // bottom: the plots
  int view_x = 0, view_y = 0, view_w = 1, view_h = 1;  // the 3-D view
  float width = 1, height = 1;                         // the window
};
FrameLayout computeLayout(int width, int height, const LayoutPrefs& prefs = {});

/// The fixed panels' background (opaque): the current ImGui style's WindowBg at its alpha over the
/// frame's old clear colour, the colour they always showed (needs a current ImGui context). The
/// left column and the plots are drawn without a background of their own
/// (ImGuiWindowFlags_NoBackground): the frame's clear paints it. On Mesa's llvmpipe a blended,
/// textured quad over 60 % of the window was the frame's largest single fill.
ImVec4 panelBackground();

/// The running strategy's entry (m.active), or nullptr.
const StrategyEntry* activeEntry(const UiModel& m);

/// The widget of the last frame with that id whose centre was on screen, or nullptr.
const WidgetRect* findWidget(const UiModel& m, std::string_view id);
/// The widget of the last frame with that id, on screen or scrolled out (where it would be), or
/// nullptr.
const WidgetRect* findAnyWidget(const UiModel& m, std::string_view id);

/// Draws every panel and the splitters (between ImGui::NewFrame and ImGui::Render); appends to
/// `req`. A splitter dragged this frame changes model.layout (the next frame's layout).
void drawPanels(UiModel& model, const FrameLayout& layout, UiRequests& req);

// The individual panels (each inside the current ImGui window).
void strategyPanel(UiModel& m, UiRequests& req);
void gainsPanel(UiModel& m, UiRequests& req);
void hybridPanel(UiModel& m, UiRequests& req);
void runPanel(UiModel& m, UiRequests& req);
void inputPanel(UiModel& m, UiRequests& req);
void timingPanel(UiModel& m);
void comparePanel(UiModel& m, UiRequests& req);
/// The stability map's window (when a sweep is open): hover a cell for its runs, click to load.
void sweepWindow(UiModel& m, UiRequests& req);
void plotsPanel(UiModel& m);

/// Series colours of the plots (also used by tests to find them in pixels).
inline constexpr ImU32 kColRefForc = IM_COL32(80, 220, 100, 255);
inline constexpr ImU32 kColMezForc = IM_COL32(240, 70, 60, 255);
inline constexpr ImU32 kColFilterForc = IM_COL32(250, 200, 60, 255);
inline constexpr ImU32 kColFdot = IM_COL32(90, 160, 255, 255);
inline constexpr ImU32 kColMezXVel = IM_COL32(230, 120, 240, 255);
inline constexpr ImU32 kColMezP = IM_COL32(90, 230, 230, 255);
inline constexpr ImU32 kColTrueForc = IM_COL32(235, 235, 235, 255);
inline constexpr ImU32 kColSHybrid = IM_COL32(255, 150, 60, 255);
/// A reference run's lines: the live colours, dashed, a little transparent (at 200/255 over the
/// plots' background every series colour keeps a contrast ratio of at least 3:1, WCAG's figure
/// for graphics; tests/ui check it).
inline constexpr ImU32 kGhostAlpha = 200;
inline ImU32 ghostOf(ImU32 c) { return (c & 0x00FFFFFFu) | (kGhostAlpha << 24); }

}  // namespace forcelab::ui
