// The Expectations panel of the desktop app: the loaded scenario's expect: block, each entry
// pending, passed or failed with the value measured, judged live on a copy of the session's log
// (app/front/expect_live.hpp), and the verdict once the run (a replay, a played script, or the
// session's first `duration` seconds) has ended. Plain data in, nothing out.
#pragma once

#include <string>
#include <vector>

namespace forcelab::ui {

struct ExpectRow {
  int line = 0;      // in the scenario file
  std::string text;  // "mean TrueForc z over the last 0.5 s = 10 +- 0.2 N"
  int state = 0;     // 0 pending, 1 pass, 2 fail
  std::string measured, why;
};

struct ExpectPanelModel {
  std::vector<ExpectRow> rows;
  std::string note;     // what is judged: "the session from t = 0" / "the script played at ..."
  std::string verdict;  // once the run has ended: "3/3 expectations met" or the first failure
  bool ended = false;
};

/// Draws the panel's contents (inside the caller's window and header).
void expectPanel(const ExpectPanelModel& m);

}  // namespace forcelab::ui
