// The desktop app's --out summary.json against the session's own log (issue 18: it gave the
// scenario's 4 s duration for sessions of 15-29 s, and wall_s 0 and realtime_factor 0). The real
// app in a real X window (Xvfb in CI), a session of about 6 s on a 2 s scenario, closed by a quit
// event; the summary's figures are the session's.
#include <gtest/gtest.h>

#include <chrono>
#include <cstdlib>

#include "common/run_forcelab.hpp"

namespace ft = forcelab::testing;

TEST(AppWindow, TheSessionSummaryIsTheSessionsOwn) {
  if (std::getenv("DISPLAY") == nullptr) GTEST_SKIP() << "needs an X display (CI runs Xvfb)";
  ft::TempDir d;
  ft::writeText(d.file("pad.txt"), "0.5 axis righttrigger 0.3\n6.0 quit\n");
  ft::writeText(d.file("s.yaml"), ft::scenarioText("duration: 2\ncontroller: {type: integral}\n"));
  using Clock = std::chrono::steady_clock;
  const auto w0 = Clock::now();
  const auto r = ft::runForcelab("--scenario '" + d.file("s.yaml") + "' --virtual-gamepad '" +
                                 d.file("pad.txt") + "' --out '" + d.file("out") + "'");
  const double w_process = std::chrono::duration<double>(Clock::now() - w0).count();
  ASSERT_EQ(r.status, 0) << r.err;
  const auto log = ft::readLog(d.file("out/log.csv"));
  const auto s = ft::readSummary(d.file("out/summary.json"));
  ASSERT_FALSE(s.is_discarded());
  ASSERT_GT(log.rows, 300u);
  const double rate = s["control_rate"].get<double>();
  const double duration = s["duration"].get<double>(), wall = s["wall_s"].get<double>();
  const double rtf = s["realtime_factor"].get<double>();
  std::printf(
      "[desktop summary] %zu log rows, %ld cycles, last t %.3f s: duration %.3f s, wall_s %.3f s "
      "(process %.3f s), paused_s %.3f s, realtime_factor %.3f\n",
      log.rows, s["cycles"].get<long>(), log["t"].back(), duration, wall, w_process,
      s["paused_s"].get<double>(), rtf);
  // The ring holds the whole session: one row per cycle, and the duration is the log's length.
  EXPECT_EQ(static_cast<std::size_t>(s["cycles"].get<long>()), log.rows);
  EXPECT_EQ(s["log_rows"].get<std::size_t>(), log.rows);
  EXPECT_NEAR(duration, log["t"].back() + 1 / rate, 1e-9);
  EXPECT_GT(duration, 2 * 2.0);  // the session ran past the scenario's 2 s
  // The wall time the session ran: within the process's, and at least the simulated time (paced
  // at 300 Hz it cannot run ahead of real time by more than the start-up's catch-up).
  EXPECT_LE(wall, w_process);
  EXPECT_GE(wall, 0.95 * duration);
  EXPECT_EQ(s["paused_s"].get<double>(), 0.0);
  // realtime_factor from the two: the session's pace (1 on a healthy run; 0.8 bounds a loaded
  // CI machine's stalls).
  EXPECT_NEAR(rtf, duration / wall, 1e-9);
  EXPECT_GT(rtf, 0.8);
  EXPECT_LT(rtf, 1.05);
}
