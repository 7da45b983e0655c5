// The desktop app's live expectations: the loaded scenario's expect: block judged twice a second
// on a copy of the session's log ring, on a job thread of its own (never the control thread,
// which only appends rows). What is judged is the run from the session's start, or from the
// first row of the input script when it is played later (its times then count from there), over
// the scenario's duration; once that much has run (a replay, a played script, the session's
// first `duration` seconds), the verdict is final and the panel says whether the run met them.
#pragma once

#include <chrono>
#include <cstdint>
#include <vector>

#include "app/config/scenario.hpp"
#include "app/front/background_job.hpp"
#include "app/runtime/run_log.hpp"
#include "ui/expect_panel.hpp"

namespace forcelab::app {

class LiveExpectations {
 public:
  /// A new session (the first load, a reset, a load, a replay, a sweep point).
  void reset(const Scenario& sc);
  /// UI thread, every frame: takes a finished judgement and starts the next at most twice a
  /// second. `t_now`, `script_playing`: the newest frame's (a script started later re-bases the
  /// judgement on its first row).
  void update(const RunLog& log, double t_now, bool script_playing);
  /// Waits for a running judgement (before the session's log goes away).
  void wait() { job_.wait(); }
  [[nodiscard]] const ui::ExpectPanelModel& panel() const { return panel_; }
  [[nodiscard]] const std::vector<ExpectResult>& results() const { return results_; }

 private:
  struct Judged {
    std::vector<ExpectResult> results;
    std::uint64_t base_row = 0;
    double base_t = 0;
    bool rebased = false, ended = false;
  };
  std::vector<Expectation> ex_;
  long cycles_ = 0;  // rows of a run of the scenario's duration
  std::uint64_t base_row_ = 0;
  double base_t_ = 0;
  double script_hint_ = -1;  // t of a frame that saw a script start (-1: none pending)
  bool prev_playing_ = false;
  bool ended_ = false;
  BackgroundJob<Judged> job_;
  std::chrono::steady_clock::time_point last_{};
  std::vector<ExpectResult> results_;
  ui::ExpectPanelModel panel_;
};

}  // namespace forcelab::app
