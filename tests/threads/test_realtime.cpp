// The real-time path: the periodic control thread running the simulation while another thread
// plays the UI (frames, telemetry, requests). These tests also run under ThreadSanitizer in CI.
// And the control cycle itself performs no heap allocation.
#include <gtest/gtest.h>
#include <signal.h>
#include <unistd.h>

#include <atomic>
#include <chrono>
#include <thread>

#include "app/config/scenario.hpp"
#include "app/runtime/live_session.hpp"
#include "app/runtime/simulation.hpp"
#include "common/alloc_counter.hpp"
#include "common/run_forcelab.hpp"

namespace ft = forcelab::testing;
using namespace forcelab;

namespace {

std::unique_ptr<app::Simulation> makeSim(const std::string& body) {
  app::ScenarioError err;
  auto sc = app::parseScenarioText(ft::scenarioText(body), ft::assetDir() + "/scenarios/t.yaml",
                                   ft::assetDir(), err);
  EXPECT_TRUE(sc) << err.str();
  if (!sc) return nullptr;
  std::string e;
  auto sim_made = app::Simulation::create(*sc);
  e = sim_made ? std::string() : sim_made.error();
  std::unique_ptr<app::Simulation> sim = sim_made ? std::move(*sim_made) : nullptr;
  EXPECT_TRUE(sim) << e;
  return sim;
}

const char* kPress =
    "duration: 1.2\ncontroller: {type: integral}\ninput:\n  - {t: 0, axes: [0, 0, 0.5, 0, 0, "
    "0]}\n";

TEST(Realtime, PacedRunLogsTheSameBytesAsTheFastRun) {
  // Same cycles on the simulated clock; only the pacing differs, so the log must not.
  ft::TempDir a, b;
  auto fast = ft::runScenario(a, ft::scenarioText(kPress));
  auto paced = ft::runScenario(b, ft::scenarioText(kPress), "--realtime");
  ASSERT_EQ(fast.result.status, 0) << fast.result.err;
  ASSERT_EQ(paced.result.status, 0) << paced.result.err;
  EXPECT_EQ(ft::readText(a.file("out/log.csv")), ft::readText(b.file("out/log.csv")));
  // Paced: 1.2 s of simulation takes at least 1.2 s of wall time (the fast run far less).
  EXPECT_GE(paced.summary["wall_s"].get<double>(), 1.15);
}

TEST(Realtime, SessionServesAUiThreadAndAppliesItsRequests) {
  auto sim = makeSim(
      "duration: 1.5\nrates: {control: 1000, physics: 3000}\ncontroller: {type: integral}\n"
      "input:\n  - {t: 0, axes: [0, 0, 0.5, 0, 0, 0]}\n");
  ASSERT_TRUE(sim);
  app::LiveSession session(std::move(sim));
  std::string err;
  ASSERT_TRUE(session.start(true, err, true)) << err;
  const auto* prop = control::findStrategy("proportional");
  ASSERT_NE(prop, nullptr);
  long frames = 0, samples = 0;
  double last_t = -1;
  bool monotonic = true, switched = false, bidir_sent = false;
  app::LiveFrame f;
  app::TelemetryPoint p;
  while (session.running()) {
    if (session.latest(f)) {
      ++frames;
      monotonic = monotonic && f.t >= last_t;
      last_t = f.t;
    }
    while (session.popTelemetry(p)) ++samples;
    if (!switched && f.t > 0.8) {
      switched = session.requestSwitch(*prop, session.sim().paramsFor(*prop, {}));
    }
    if (!bidir_sent && f.t > 1.0) {
      bidir_sent = session.post(app::Request{app::act::Action{app::act::Bidirectional{false}}});
    }
    session.collectRetired();
    std::this_thread::sleep_for(std::chrono::milliseconds(2));
  }
  session.join();
  session.collectRetired();
  EXPECT_TRUE(monotonic);
  EXPECT_GT(frames, 50);    // 1.5 s of a 2 ms UI loop: hundreds, unless the exchange stalls
  EXPECT_GT(samples, 500);  // 1500 cycles, the ring drops only when the reader is behind
  ASSERT_TRUE(switched);
  EXPECT_TRUE(bidir_sent);
  auto sim2 = session.releaseSim();
  const auto& log = sim2->log();
  ASSERT_EQ(log.size(), 1501u);
  // The switch landed between cycles, after the UI asked for it (t > 0.8 s) and took effect.
  const int integral = control::strategyIndex("integral");
  const int proportional = control::strategyIndex("proportional");
  app::LogRow first, last, r;
  ASSERT_TRUE(log.read(0, first));
  ASSERT_TRUE(log.read(log.written() - 1, last));
  EXPECT_EQ(first.controller, integral);
  EXPECT_EQ(last.controller, proportional);
  for (std::uint64_t i = 0; i < log.written(); ++i) {
    ASSERT_TRUE(log.read(i, r));
    if (r.t < 0.8) {
      EXPECT_EQ(r.controller, integral) << r.t;
    }
  }
  EXPECT_FALSE(sim2->stack().hybrid().bidirectional());
}

TEST(Realtime, SigintEndsTheRunCleanlyAndWritesWholeRows) {
  ft::TempDir d;
  const std::string sc = d.file("s.yaml");
  ft::writeText(sc,
                ft::scenarioText("duration: 30\ninput:\n  - {t: 0, axes: [0, 0, 0.5, 0, 0, 0]}\n"));
  // (Built by appending: GCC 12 warns falsely on "'" + std::string here, -Wrestrict.)
  std::string cmd = "'";
  cmd += ft::forcelabBin();
  cmd += "' --headless --realtime --scenario '";
  cmd += sc;
  cmd += "' --out '";
  cmd += d.file("out");
  // 2 s: start-up (loading, the power-up) took up to 0.7 s here with ctest -j2 on two cores, and
  // a signal before the run starts ends the program without a run (exit 1).
  cmd += "' >/dev/null 2>&1 & pid=$!; sleep 2; kill -INT $pid; wait $pid";
  const int rc = std::system(cmd.c_str());
  ASSERT_TRUE(WIFEXITED(rc));
  EXPECT_EQ(WEXITSTATUS(rc), 0);
  const auto log = ft::readLog(d.file("out/log.csv"));
  const auto s = ft::readSummary(d.file("out/summary.json"));
  ASSERT_FALSE(s.is_discarded());
  EXPECT_TRUE(s["interrupted"].get<bool>());
  // 1 to 2 s of a 30 s run, and every row logged is in the file, whole.
  EXPECT_GT(log.rows, 100u);
  EXPECT_LT(log.rows, 3000u);
  EXPECT_EQ(static_cast<long>(log.rows), s["cycles"].get<long>());
  EXPECT_EQ(log["t"].size(), log.rows);
  EXPECT_EQ(log["TrueForc[5]"].size(), log.rows);
}

TEST(Realtime, ControlCycleNeverAllocates) {
#if !FORCELAB_COUNT_MALLOC
  GTEST_SKIP() << "allocation counting needs glibc without sanitizers";
#else
  for (const auto& info : control::strategies()) {
    // A gain event at 1 s on the strategy's first parameter (its default: the law continues).
    const auto& p0 = info.params.front();
    char ev[160];
    std::snprintf(ev, sizeof ev, "events:\n  - {t: 1.0, gains: {%.*s: %.17g}}\n",
                  static_cast<int>(p0.name.size()), p0.name.data(), p0.def[0]);
    auto sim = makeSim(std::string("duration: 2\ncontroller: {type: ") + std::string(info.type) +
                       "}\ninput:\n  - {t: 0, axes: [0, 0, 0.5, 0, 0, 0]}\n" + ev);
    ASSERT_TRUE(sim) << info.type;
    sim->cycle();  // first cycle outside the count (nothing lazily built may remain after it)
    // Free motion, the impact, contact, an event: every branch of a press. The controller's
    // side of the cycle must never allocate. The plant (Bullet) grows its contact buffers while
    // the first contact is being established (the first 50 ms of touching) and keeps them
    // afterwards; outside that window the plant must not allocate either.
    double t_touch = -1;
    long controller = 0, onset = 0, plant = 0;
    while (!sim->finished()) {
      controller += ft::countAllocations([&] { sim->controlStep(); });
      const long n = ft::countAllocations([&] { sim->plantStep(); });
      if (t_touch < 0 && sim->world().truth().contact) t_touch = sim->time();
      ((t_touch >= 0 && sim->time() - t_touch < 0.05) ? onset : plant) += n;
    }
    EXPECT_GE(t_touch, 0) << info.type;
    EXPECT_EQ(controller, 0) << info.type;
    EXPECT_EQ(plant, 0) << info.type;
    // The once-only growth is small (a manifold array and solver pools): tens of blocks.
    EXPECT_LT(onset, 64) << info.type;
  }
#endif
}

}  // namespace
