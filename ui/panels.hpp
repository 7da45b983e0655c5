// The ImGui panels, driven by plain data. The app fills a UiModel from its snapshot and telemetry
// each frame, calls drawPanels(), and applies the returned UiRequests through its request queue.
// Nothing here talks to the control thread.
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
  std::vector<MappingLine> axes, actions;           // the mapping, as tables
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
};

/// Everything the panels show. Plain data; the UI-side state at the bottom persists across frames
/// (keep one UiModel alive and refresh the data fields).
struct UiModel {
  // strategy
  std::vector<StrategyEntry> strategies;
  std::string active;             // type of the running strategy
  control::ParamValues gains;     // its values, indexed like its params
  control::ParamValues defaults;  // its defaults on this arm (joint-inertia scaled ones filled in)
  int joints = 6;                 // of the arm: gains of bigger arms (ParamSpec::min_joints) hide
  // hybrid (SHybrid)
  control::HybridMask mode;
  std::array<bool, control::kAxes> force_axes{};  // axes configured for force control
  double to_force = 2.0, from_force = 1.0;        // N, switching thresholds
  bool bidirectional = true;
  control::Vec6 f_m = control::Vec6::Zero();  // current MezForc, task frame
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
  std::string replay_source;  // what "replay" replays (the session so far, or the file's script)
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

  // ---- UI-side state (owned by the panels) ----
  int plot_axis = 2;  // task axis shown in the plots (z: the force axis)
  PlotState force_plot, fdot_plot, motion_plot, mode_plot, internals_plot;
  float left_scroll = -1;  // set >= 0 to scroll the left column there on the next frame
  float left_scroll_now = 0, left_scroll_max = 0;  // the left column's scroll, last frame
  std::string scenario_edit;                       // text field of "load scenario"
  std::string export_edit = "log.csv";
  std::string session_edit = "session.yaml";
  std::string reference_edit;
  /// A sweep's stability map (results.csv opened in the Compare panel or by --sweep-results):
  /// drawn in its own window; a click on a cell loads that point's scenario.
  std::optional<MapFigure> sweep_map;
  std::string sweep_name;                // the sweep's folder
  std::vector<std::string> sweep_cells;  // [row * columns + col]: what a hover on the cell says
  std::string sweep_edit;
  bool sweep_window = true;  // the map's window is shown
  PlotFrame last_force_plot, last_fdot_plot, last_motion_plot, last_mode_plot;  // where drawn
  /// Visible interactive widgets of the last frame: lets tests and scripted GUI drivers (SDL
  /// mouse events under Xvfb) click through the real request path.
  std::vector<WidgetRect> widgets;
};

struct GainChange {
  std::string name;          // parameter name (paper's symbol)
  control::GainValue value;  // per axis, joint or one; already inside the spec's [min, max]
};

/// What the user asked for during one frame. The app applies these through its request queue.
struct UiRequests {
  std::optional<std::string> switch_strategy;  // type name
  std::vector<GainChange> gains;               // live edits of the active strategy
  std::optional<bool> set_bidirectional;
  std::optional<std::array<double, 2>> set_thresholds;  // {to_force, from_force}, N
  bool zero_sensor = false;
  std::optional<bool> set_paused;  // true pause, false resume
  bool single_step = false;
  bool reset = false;
  std::optional<bool> set_recording;
  std::optional<std::string> load_scenario;   // path
  std::optional<std::string> export_log;      // CSV path
  bool reset_view = false;                    // handled by the renderer's owner
  bool play_script = false;                   // the scenario's input script, from now
  bool clear_stop = false;                    // end a safety stop (bumpless)
  std::optional<bool> set_rumble;             // rumble on / off
  std::optional<std::string> save_session;    // write the session as a scenario (path)
  std::optional<std::string> load_reference;  // a log.csv as the reference run
  bool previous_reference = false;            // the previous run (before the last reset/load)
  bool clear_reference = false;
  std::optional<std::string> replay_with;             // replay the session with this strategy
  std::optional<std::string> open_sweep;              // a sweep's results.csv (or its folder)
  std::optional<std::array<int, 2>> load_sweep_cell;  // {col, row} of the map: load its point

  bool any() const {
    return switch_strategy || !gains.empty() || set_bidirectional || set_thresholds ||
           zero_sensor || set_paused || single_step || reset || set_recording || load_scenario ||
           export_log || reset_view || play_script || clear_stop || set_rumble || save_session ||
           load_reference || previous_reference || clear_reference || replay_with || open_sweep ||
           load_sweep_cell;
  }
  void clear() { *this = UiRequests{}; }
};

/// Copies what a Snapshot knows into the model: active controller, SHybrid modes, MezForc,
/// contact, time and safety stop. (Gains, history, timing and input come from the app's own
/// state and telemetry.)
void updateFromSnapshot(UiModel& m, const Snapshot& snap);

/// Screen layout shared by the window and the offscreen path (pixels, top-left origin).
struct FrameLayout {
  ImVec2 control_pos, control_size;  // left column: strategy, gains, hybrid, run, input, timing
  ImVec2 plot_pos, plot_size;        // bottom: the plots
  int view_x = 0, view_y = 0, view_w = 1, view_h = 1;  // the 3-D view
};
FrameLayout computeLayout(int width, int height);

/// The widget of the last frame with that id, or nullptr.
const WidgetRect* findWidget(const UiModel& m, std::string_view id);

/// Draws every panel (between ImGui::NewFrame and ImGui::Render); appends to `req`.
void drawPanels(UiModel& model, const FrameLayout& layout, UiRequests& req);

// The individual panels (each inside the current ImGui window).
void strategyPanel(UiModel& m, UiRequests& req);
void gainsPanel(UiModel& m, UiRequests& req);
void hybridPanel(UiModel& m, UiRequests& req);
void runPanel(UiModel& m, UiRequests& req);
void inputPanel(UiModel& m, UiRequests& req);
void timingPanel(const UiModel& m);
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
