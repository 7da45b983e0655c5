#include "app/front/expect_live.hpp"

#include <cmath>
#include <cstdio>

#include "app/analysis/expect_eval.hpp"
#include "control/stack/commands.hpp"

namespace forcelab::app {

void LiveExpectations::reset(const Scenario& sc) {
  job_.wait();
  job_.take();
  ex_ = sc.expect;
  cycles_ = static_cast<long>(std::floor(sc.duration * sc.rates.control + 1e-9)) + 1;
  base_row_ = 0;
  base_t_ = 0;
  script_hint_ = -1;
  prev_playing_ = false;
  ended_ = false;
  results_.clear();
  panel_ = ui::ExpectPanelModel{};
  for (const Expectation& e : ex_) panel_.rows.push_back({e.line, e.text, 0, "", ""});
  char buf[96];
  std::snprintf(buf, sizeof buf, "judged from the session's start over its first %g s",
                sc.duration);
  panel_.note = buf;
  last_ = std::chrono::steady_clock::now() - std::chrono::seconds(1);
}

void LiveExpectations::update(const RunLog& log, double t_now, bool script_playing) {
  if (script_playing && !prev_playing_) script_hint_ = t_now;
  prev_playing_ = script_playing;
  if (auto j = job_.take()) {
    if (j->rebased) {
      base_row_ = j->base_row;
      base_t_ = j->base_t;
      ended_ = false;
      char buf[96];
      std::snprintf(buf, sizeof buf, "judged from the script played at t = %.2f s", base_t_);
      panel_.note = buf;
    }
    // A finished verdict stays until a script starts again (the session goes on after it).
    if (!ended_ || j->rebased) {
      results_ = std::move(j->results);
      ended_ = j->ended;
      for (std::size_t i = 0; i < results_.size() && i < panel_.rows.size(); ++i) {
        const ExpectResult& r = results_[i];
        panel_.rows[i].state = r.state == ExpectState::kPass   ? 1
                               : r.state == ExpectState::kFail ? 2
                                                               : 0;
        panel_.rows[i].measured = r.measured_text;
        panel_.rows[i].why = r.why;
      }
      panel_.ended = ended_;
      panel_.verdict = ended_ ? analysis::expectSummary(results_) : std::string();
    }
  }
  if (ex_.empty() || job_.busy()) return;
  const auto now = std::chrono::steady_clock::now();
  if (now - last_ < std::chrono::milliseconds(500)) return;
  if (ended_ && script_hint_ < 0) return;  // the verdict is final until a script starts again
  last_ = now;
  const double hint = script_hint_;
  script_hint_ = -1;
  const std::vector<Expectation>* ex = &ex_;
  const std::uint64_t base_row = base_row_;
  const double base_t = base_t_;
  const long cycles = cycles_;
  job_.start([&log, ex, base_row, base_t, cycles, hint] {
    Judged j;
    j.base_row = base_row;
    j.base_t = base_t;
    if (hint >= 0) {
      // The script's first row: the newest `script` event at or after a little before the frame
      // that saw it playing (a bounded walk back over the rows since).
      LogRow r;
      for (std::uint64_t i = log.written(); i > log.first(); --i) {
        if (!log.read(i - 1, r)) break;
        if (r.t < hint - 1.0) break;
        if (r.event == static_cast<std::uint8_t>(control::act::Event::kScript)) {
          j.base_row = i - 1;
          j.base_t = r.t;
          j.rebased = true;
          break;
        }
      }
    }
    const auto last = j.base_row + static_cast<std::uint64_t>(cycles);
    const analysis::RunSignals s = analysis::signalsBetween(
        log, j.base_row, last, analysis::expectNeedsAllSignals(*ex), j.base_t);
    j.ended = log.written() >= last;
    j.results = analysis::evaluateExpectations(*ex, s, analysis::computeMetrics(s), j.ended);
    return j;
  });
}

}  // namespace forcelab::app
