// A live session's summary.json gives the session's own figures (issue 18: the desktop's --out
// summary gave the scenario's 4 s duration for sessions of 15-29 s, and wall_s 0 and
// realtime_factor 0 while the panel showed 1.00). The session runs on its real-time thread at the
// scenario's 300 Hz, is paused for a while, and is stopped; summary.json's duration is its
// simulated length, wall_s its wall time, paused_s the pause, realtime_factor the one from the
// other two. (The desktop app's --out under Xvfb: tests/ui/test_desktop_summary.cpp.)
#include <gtest/gtest.h>

#include <chrono>
#include <nlohmann/json.hpp>
#include <thread>

#include "app/config/scenario.hpp"
#include "app/input/reader.hpp"
#include "app/output/run_outputs.hpp"
#include "app/runtime/live_session.hpp"
#include "common/run_forcelab.hpp"

namespace ft = forcelab::testing;
using namespace forcelab;

TEST(Realtime, SessionSummaryGivesTheSessionsOwnFigures) {
  app::ScenarioError err;
  auto sc = app::parseScenarioText(ft::scenarioText("duration: 1.0\n"),
                                   ft::assetDir() + "/scenarios/t.yaml", ft::assetDir(), err);
  ASSERT_TRUE(sc) << err.str();
  app::Simulation::Options so;
  so.mode = app::RunMode::kSession;
  std::string e;
  auto sim_made = app::Simulation::create(*sc, so);
  e = sim_made ? std::string() : sim_made.error();
  std::unique_ptr<app::Simulation> sim = sim_made ? std::move(*sim_made) : nullptr;
  ASSERT_TRUE(sim) << e;
  app::LiveInput live;
  sim->setLiveInput(&live);
  live.publish(control::Vec6::Zero(), true);
  app::LiveSession ls(std::move(sim));
  using Clock = std::chrono::steady_clock;
  const auto w0 = Clock::now();
  ASSERT_TRUE(ls.start(false, e, true)) << e;
  std::this_thread::sleep_for(std::chrono::milliseconds(1200));
  ASSERT_TRUE(ls.post(app::Request{app::req::Pause{true}}));
  std::this_thread::sleep_for(std::chrono::milliseconds(600));
  ASSERT_TRUE(ls.post(app::Request{app::req::Pause{false}}));
  std::this_thread::sleep_for(std::chrono::milliseconds(1200));
  ls.stop();
  const double w_test = std::chrono::duration<double>(Clock::now() - w0).count();
  const auto j = nlohmann::json::parse(app::summaryJson(ls.sim()));
  const double rate = ls.sim().scenario().rates.control;
  const double duration = j["duration"].get<double>(), wall = j["wall_s"].get<double>();
  const double paused = j["paused_s"].get<double>(), rtf = j["realtime_factor"].get<double>();
  std::printf(
      "[session summary] %ld cycles: duration %.3f s, wall_s %.3f s (the test measured %.3f s), "
      "paused_s %.3f s, realtime_factor %.3f\n",
      j["cycles"].get<long>(), duration, wall, w_test, paused, rtf);
  // The session's own length: its cycles at its rate, well past the scenario's 1 s.
  EXPECT_DOUBLE_EQ(duration, j["cycles"].get<double>() / rate);
  EXPECT_GT(duration, 1.5);
  // Its wall time: from the thread's start to its stop, inside what the test measured around
  // them and at least the sleeps' 3 s.
  EXPECT_GE(wall, 3.0);
  EXPECT_LE(wall, w_test);
  // The pause: the 0.6 s between the two requests, give or take the control thread's period and
  // the scheduler (50 ms).
  EXPECT_NEAR(paused, 0.6, 0.05);
  // The factor is the simulated time over the wall time that ran, exactly; paced at 300 Hz it is
  // 1 but for the start-up and the machine's stalls (overruns; under ThreadSanitizer on a loaded
  // 2-core machine the cycle can fall behind: 0.5 bounds it).
  EXPECT_NEAR(rtf, duration / (wall - paused), 1e-9);
  EXPECT_GT(rtf, 0.5);
  EXPECT_LT(rtf, 1.05);
}
