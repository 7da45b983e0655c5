// The desktop app: an open-ended live session, in the shape of MuJoCo's Simulate. The simulation
// runs on the periodic real-time thread (LiveSession); the window, its ImGui panels and the gamepad
// run on the main thread (SDL wants its events there), one frame a loop, in named phases:
//
//   pollInput()  the window's events, the scripted pad, the gamepad -> deflections for the control
//                thread's 30 Hz reader, buttons -> commands
//   sync()       the newest LiveFrame, telemetry and markers -> the UI's model (the UI draws a
//   copy) render()     one frame of the panels -> commands (the scripted GUI driver's one seam is
//   here) apply()      every command of the frame, in order: actions to the arm through the
//   session's
//                queue (applied between two cycles), the desktop's own requests by its handlers
//   feedback()   rumble
//
// Nothing the UI does makes the control thread wait, and the log's export reads the ring while the
// arm keeps running. However the window goes (its close button, a window manager destroying it,
// the display's connection lost, SIGINT or SIGTERM), close() stops the session and writes
// --record-session and --out.
#pragma once

#include "app/config/scenario.hpp"
#include "app/front/options.hpp"

namespace forcelab::app {

/// Opens the desktop app on the scenario; returns the exit status when the window closes (a
/// build without the UI says so and returns 1).
int runDesktop(const Scenario& sc, const Options& o);

}  // namespace forcelab::app

#ifdef FORCELAB_HAVE_UI

#include <chrono>
#include <memory>
#include <optional>
#include <string>

#include "app/analysis/log_reader.hpp"
#include "app/analysis/metrics.hpp"
#include "app/front/background_job.hpp"
#include "app/front/expect_live.hpp"
#include "app/front/headless.hpp"
#include "app/front/scripted_gui.hpp"
#include "app/front/timing_window.hpp"
#include "app/input/gamepad.hpp"
#include "app/input/reader.hpp"
#include "app/output/run_outputs.hpp"
#include "app/runtime/live_session.hpp"
#include "app/sweep/results.hpp"
#include "ui/commands.hpp"
#include "ui/window.hpp"

namespace forcelab::app {

class DesktopApp {
 public:
  explicit DesktopApp(const Options& o);
  ~DesktopApp();
  DesktopApp(const DesktopApp&) = delete;
  DesktopApp& operator=(const DesktopApp&) = delete;

  /// open(), the loop until the window closes (or a stop signal), close(): the exit status.
  int run(const Scenario& first);

 private:
  using Clock = std::chrono::steady_clock;
  /// One loaded scenario: the session and the UI's view of it.
  struct Session {
    std::unique_ptr<LiveSession> live;
    const Simulation* sim = nullptr;  // owned by the session; read-only parts (arm, scenario)
    ui::Scene scene;
  };
  static constexpr int kRunning = -1;

  // ---- phases ----
  /// Checks --out, reads --reference and --sweep-results, opens the window and the input device,
  /// starts the first session. kRunning, or the exit status of a start that failed.
  int open(const Scenario& first);
  void initModel();
  /// A fresh session on `sc` (the first, a reset, a load, a replay, a sweep's point).
  bool load(Scenario sc, bool play_script, Session& out, std::string& err);
  void pollInput();
  void padCommands(const InputSample& in);
  void sync();
  void syncTelemetry();
  void syncStatus(const InputSample& in);
  void syncMetrics();
  void render();
  void apply();
  void feedback();
  /// Stops the session and writes the outputs asked for: the exit status.
  int close();
  /// close()'s work; `window` false: the display is gone (nothing of the window is used).
  int finish(bool window);
  /// The display's connection ended (Xlib's IO error): close() without the window, and end.
  [[noreturn]] void closeAfterDisplayLost();
  bool writeScreenshot();
  /// What summary.json's "session" holds: the window's own figures. (Branch `stop` adds the
  /// session's duration and wall time here.)
  SessionSummary sessionSummary() const;

  // ---- commands ----
  void handle(act::Action& a);
  void handle(ui::desk::Request& r);
  void on(const ui::desk::Pause& r);
  void on(const ui::desk::Step& r);
  void on(const ui::desk::Reset& r);
  void on(const ui::desk::PlayScript& r);
  void on(const ui::desk::Record& r);
  void on(const ui::desk::LoadScenario& r);
  void on(const ui::desk::ExportLog& r);
  void on(const ui::desk::SaveSession& r);
  void on(const ui::desk::LoadReference& r);
  void on(const ui::desk::PreviousReference& r);
  void on(const ui::desk::ClearReference& r);
  void on(const ui::desk::ReplayWith& r);
  void on(const ui::desk::OpenSweep& r);
  void on(const ui::desk::LoadSweepCell& r);
  void on(const ui::desk::Rumble& r);
  void on(const ui::desk::ResetView& r);
  /// A switch to strategy `type` (an index in control::strategies()), built here and handed
  /// over; the running strategy again is no switch.
  void switchTo(int type);
  /// Ends the session (it becomes the previous run, `what`) and starts one on `next`. False (with
  /// the message) when the new one cannot start: the old one stays, stopped.
  bool replaceSession(const Scenario& next, bool play_script, const std::string& what);
  void setReference(ui::ReferenceRun r, analysis::RunMetrics rm);
  void keepPrevious(const std::string& what);
  void showSweep(const sweep::SweepDir& sd);
  /// Where an export or a saved session named `name` goes (absolute).
  std::string outputPath(const std::string& name) const;

  const Options& o_;
  ui::Window win_;
  std::unique_ptr<InputDevice> dev_;
  VirtualPad* pad_ = nullptr;
  ScriptedGui driver_;
  LiveInput input_;
  Session run_;
  ui::UiModel model_;
  LiveFrame frame_;
  ui::UiRequests pending_;  // this frame's commands (the pad's, then the panels'), in order
  std::string message_;
  std::string prefs_path_;
  ui::LayoutPrefs prefs_loaded_;
  TimingWindow timing_;
  BackgroundJob<std::string> exporter_;
  // The comparison: a reference run and its metrics, the run before the last reset, load or
  // replay, and the live run's metrics, measured once a second on the job's thread.
  std::optional<analysis::RunSignals> first_reference_;
  std::optional<ui::ReferenceRun> previous_;
  std::optional<analysis::RunMetrics> previous_metrics_, reference_metrics_;
  BackgroundJob<analysis::RunMetrics> metrics_job_;
  LiveExpectations live_expect_;  // the Expectations panel, judged on a job thread
  std::optional<sweep::SweepDir> sweep_dir_;
  bool rumble_on_ = true;
  double rumble_sent_ = -1;
  int window_w_ = 0, window_h_ = 0, display_w_ = 0, display_h_ = 0;  // as last seen
  Clock::time_point t_start_, last_frame_, last_rumble_, last_stats_, last_metrics_;
};

}  // namespace forcelab::app

#endif
