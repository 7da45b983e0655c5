// The desktop app's live session, below the window: open-ended (it runs past the scenario's
// duration), the scenario's input script only when asked, a safety stop held until the operator
// clears it, "record", the log ring exported while the control thread appends to it, and typed
// requests that never allocate on the control thread and never reach another law by position.
// The Realtime.* tests here also run under ThreadSanitizer in CI.
#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <filesystem>
#include <numbers>
#include <thread>

#include "app/config/scenario.hpp"
#include "app/input/reader.hpp"
#include "app/output/log_csv.hpp"
#include "app/output/session_writer.hpp"
#include "app/runtime/live_session.hpp"
#include "app/runtime/simulation.hpp"
#include "common/alloc_counter.hpp"
#include "common/run_forcelab.hpp"

namespace ft = forcelab::testing;
using namespace forcelab;

namespace {

std::unique_ptr<app::Simulation> session(const std::string& body, double memory_mb = 0) {
  app::ScenarioError err;
  auto sc = app::parseScenarioText(ft::scenarioText(body), ft::assetDir() + "/scenarios/t.yaml",
                                   ft::assetDir(), err);
  EXPECT_TRUE(sc) << err.str();
  if (!sc) return nullptr;
  if (memory_mb > 0) sc->log.memory_mb = memory_mb;
  app::Simulation::Options so;
  so.mode = app::RunMode::kSession;
  so.record_inputs = 1 << 14;
  std::string e;
  auto sim_made = app::Simulation::create(*sc, so);
  e = sim_made ? std::string() : sim_made.error();
  std::unique_ptr<app::Simulation> sim = sim_made ? std::move(*sim_made) : nullptr;
  EXPECT_TRUE(sim) << e;
  return sim;
}

void runFor(app::Simulation& sim, double seconds) {
  const long n = std::lround(seconds * sim.scenario().rates.control);
  for (long k = 0; k < n; ++k) sim.cycle();
}

control::Vec6 down(double z) {
  control::Vec6 d = control::Vec6::Zero();
  d[2] = z;
  return d;
}

}  // namespace

TEST(Session, RunsPastTheScenarioDurationOnTheLiveInput) {
  // default-like scenario: duration 1 s, a script pressing down. The session is open-ended and
  // ignores the script unless asked: with the live input at rest the tool stays in the air.
  auto sim = session("duration: 1.0\ninput:\n  - {t: 0, axes: [0, 0, 0.5, 0, 0, 0]}\n");
  ASSERT_TRUE(sim);
  app::LiveInput live;
  sim->setLiveInput(&live);
  runFor(*sim, 3.0);
  EXPECT_FALSE(sim->finished());
  EXPECT_NEAR(sim->time(), 3.0, 1e-9);
  EXPECT_EQ(sim->stats().max_force, 0.0);  // never touched the table: the script did not play
  // The live input drives: 0.5 down reaches the table 5 cm below within 1.5 s.
  live.publish(down(0.5), true);
  runFor(*sim, 2.0);
  EXPECT_GT(sim->stats().max_force, 2.0);
  EXPECT_TRUE(sim->world().truth().contact);
}

TEST(Session, PlayScriptIgnoresTheGamepadUntilTheScriptEnds) {
  // The script pulls up (-z) for its 1 s; the gamepad pushes down all along. While the script
  // plays the reader takes the script's samples; after it, the gamepad's.
  auto sim = session("duration: 1.0\ninput:\n  - {t: 0, axes: [0, 0, -0.3, 0, 0, 0]}\n");
  ASSERT_TRUE(sim);
  app::LiveInput live;
  sim->setLiveInput(&live);
  live.publish(down(0.4), true);
  runFor(*sim, 0.5);
  EXPECT_NEAR(sim->lastReaderSample().axes[2], 0.4, 1e-12);
  sim->playScript();
  EXPECT_TRUE(sim->scriptPlaying());
  runFor(*sim, 0.5);
  EXPECT_NEAR(sim->lastReaderSample().axes[2], -0.3, 1e-12);
  runFor(*sim, 0.6);  // the script's 1 s is over: the gamepad again
  EXPECT_FALSE(sim->scriptPlaying());
  EXPECT_NEAR(sim->lastReaderSample().axes[2], 0.4, 1e-12);
}

TEST(Session, ClearStopHandsTheHoldBackBumplessly) {
  auto sim = session("");
  ASSERT_TRUE(sim);
  app::LiveInput live;
  sim->setLiveInput(&live);
  live.publish(down(0.5), true);
  runFor(*sim, 1.5);  // pressing on the table
  app::act::Action stop = app::act::SafetyStop{control::SafetyReason::kOperator};
  ASSERT_TRUE(sim->apply(stop));
  runFor(*sim, 0.5);
  EXPECT_TRUE(sim->stack().safety().stopped());
  // The operator lets go of the stick before clearing (else the first cycle after the clear
  // rightly carries the stick's command: 0.1 m/s down through Kv, 20 N).
  live.publish(down(0.0), true);
  runFor(*sim, 0.2);
  const control::VecJ held = sim->stack().result().tau;
  const control::Vec6 x_held = sim->stack().signals().mez_p;
  app::act::Action clear = app::act::ClearStop{};
  ASSERT_TRUE(sim->apply(clear));
  sim->cycle();
  EXPECT_FALSE(sim->stack().safety().stopped());
  // The first torque after the clear: the strategy starts from the present pose and the hold's
  // torque (bumpless). The torque-rate limit alone would allow 20000 N m/s / 300 Hz = 67 N m per
  // joint; the hand-over moves under 5 N m (the 2 N m scale of the wrist's gravity torque).
  const double jump = (sim->stack().result().tau - held).cwiseAbs().maxCoeff();

  EXPECT_LT(jump, 5.0) << (sim->stack().result().tau - held).transpose();
  // ... and the arm does not leap to the command it had before the stop.
  runFor(*sim, 0.2);
  EXPECT_LT((sim->stack().signals().mez_p.head<3>() - x_held.head<3>()).norm(), 0.01);
}

TEST(Session, RecordStopsAndStartsKeepingRows) {
  auto sim = session("");
  ASSERT_TRUE(sim);
  app::LiveInput live;
  sim->setLiveInput(&live);
  runFor(*sim, 0.5);
  const auto n0 = sim->log().written();
  EXPECT_EQ(n0, 150u);
  sim->setRecording(false);
  runFor(*sim, 0.5);
  EXPECT_EQ(sim->log().written(), n0);
  sim->setRecording(true);
  runFor(*sim, 0.5);
  EXPECT_EQ(sim->log().written(), n0 + 150u);
}

TEST(Session, TheLogRingKeepsTheNewestRows) {
  // 1 MiB of ring: 1 MiB / RunLog::kRowBytes rows; 30 s of 300 Hz is more than that.
  auto sim = session("", 1.0);
  ASSERT_TRUE(sim);
  const std::size_t cap = (1u << 20) / app::RunLog::kRowBytes;
  ASSERT_EQ(sim->log().capacity(), cap);
  runFor(*sim, 30.0);
  EXPECT_EQ(sim->log().size(), cap);
  ft::TempDir d;
  std::string err;
  app::CsvResult res;
  ASSERT_TRUE(app::writeLogCsv(sim->log(), sim->joints(), d.file("log.csv"), err, false, &res))
      << err;
  EXPECT_EQ(res.rows, cap);
  EXPECT_EQ(res.lost, 0u);
  const auto log = ft::readLog(d.file("log.csv"));
  ASSERT_EQ(log.rows, cap);
  // The newest rows: the last one is the last cycle, and they are consecutive cycles.
  EXPECT_NEAR(log["t"].back(), sim->time() - 1.0 / 300, 1e-9);
  EXPECT_NEAR(log["t"].back() - log["t"].front(), (cap - 1) / 300.0, 1e-6);
}

TEST(Session, AStaleGainRequestNeverReachesAnotherLaw) {
  auto sim = session("controller: {type: integral}\n");
  ASSERT_TRUE(sim);
  app::LiveSession ls(std::move(sim));
  app::LiveFrame f;
  ls.latest(f);
  const auto* integral = control::findStrategy("integral");
  const auto* pi = control::findStrategy("pi");
  // The UI makes a gain request for the integral law it shows...
  control::ParamValues p = f.gains;
  p.v[0].setConstant(9.0);  // Kfi
  // ... but a switch to pi lands first.
  ASSERT_TRUE(ls.requestSwitch(*pi, ls.sim().paramsFor(*pi, {})));
  ASSERT_TRUE(ls.requestGains(f, p));
  std::string err;
  ASSERT_TRUE(ls.start(false, err, true)) << err;  // the control thread runs the queued requests
  std::this_thread::sleep_for(std::chrono::milliseconds(100));
  ls.stop();
  ls.latest(f);
  EXPECT_EQ(f.strategy, control::strategyIndex("pi"));
  EXPECT_EQ(f.rejected, 1u);
  // pi's first gain is Kfp (0.3): the integral law's Kfi never landed on it by position.
  EXPECT_DOUBLE_EQ(ls.sim().stack().params().v[0][0], 0.3);
  (void)integral;
}

TEST(Session, ApplyingAnyRequestAllocatesNothing) {
#if !FORCELAB_COUNT_MALLOC
  GTEST_SKIP() << "allocation counting needs glibc without sanitizers";
#else
  auto sim = session("controller: {type: integral}\n");
  ASSERT_TRUE(sim);
  app::LiveInput live;
  sim->setLiveInput(&live);
  live.publish(down(0.5), true);
  app::LiveSession ls(std::move(sim));
  app::Simulation& s = ls.sim();
  runFor(s, 1.0);
  // Every request kind, and a switch to each of the 13 strategies (each built here, outside the
  // counted region, as the UI thread builds it).
  long total = 0;
  int n = 0;
  auto applyCounted = [&](app::Request r) {
    total += ft::countAllocations([&] { ls.apply(r); });
    ++n;
    s.cycle();
  };
  for (const auto& info : control::strategies()) {
    app::act::Switch sw;
    sw.type = control::strategyIndex(info.type);
    sw.params = s.paramsFor(info, {});
    std::string err;
    sw.strategy = s.makeStrategy(info, sw.params, err).release();
    ASSERT_NE(sw.strategy, nullptr) << err;
    applyCounted(app::Request{app::act::Action{sw}});
    ls.collectRetired();  // on the UI side: frees the strategy the switch retired
    app::act::Gains g;
    g.type = s.strategyType();
    g.instance = s.strategyInstance();
    g.params = s.stack().params();
    applyCounted(app::Request{app::act::Action{g}});
    applyCounted(app::Request{app::act::Action{g}});  // a stale one: rejected
  }
  ASSERT_EQ(s.strategyType(), control::strategyIndex("impact"));
  applyCounted(app::Request{app::act::Action{app::act::Bidirectional{false}}});
  applyCounted(app::Request{app::act::Action{app::act::Thresholds{3.0, 1.5}}});
  applyCounted(app::Request{app::act::Action{app::act::ZeroSensor{}}});
  applyCounted(app::Request{app::act::Action{app::act::SafetyStop{}}});
  applyCounted(app::Request{app::act::Action{app::act::ClearStop{}}});
  applyCounted(app::Request{app::req::Pause{true}});
  applyCounted(app::Request{app::req::Pause{false}});
  applyCounted(app::Request{app::req::Step{}});
  applyCounted(app::Request{app::req::PlayScript{}});
  applyCounted(app::Request{app::req::Recording{false}});
  applyCounted(app::Request{app::req::Recording{true}});
  EXPECT_EQ(n, 13 * 3 + 11);
  EXPECT_EQ(total, 0);
  app::LiveFrame f;
  app::fillFrame(f, s);
  EXPECT_EQ(f.strategy, control::strategyIndex("impact"));
#endif
}

TEST(Realtime, ExportWhileTheArmRuns) {
  // The control thread runs at 300 Hz; another thread writes the ring to CSV meanwhile. The
  // export holds whole, consecutive rows, and the control thread kept cycling.
  auto sim = session("");
  ASSERT_TRUE(sim);
  app::LiveInput live;
  sim->setLiveInput(&live);
  live.publish(down(0.5), true);
  app::LiveSession ls(std::move(sim));
  std::string err;
  ASSERT_TRUE(ls.start(false, err, true)) << err;
  std::this_thread::sleep_for(std::chrono::milliseconds(1500));
  ft::TempDir d;
  app::LiveFrame before, after;
  ls.latest(before);
  app::CsvResult res;
  std::string e;
  const bool ok = app::writeLogCsv(ls.sim().log(), 6, d.file("export.csv"), e, true, &res);
  std::this_thread::sleep_for(std::chrono::milliseconds(300));
  ls.latest(after);
  ls.stop();
  ASSERT_TRUE(ok) << e;
  EXPECT_GT(after.cycles, before.cycles + 50);  // 0.3 s at 300 Hz: about 90 more cycles
  EXPECT_EQ(res.lost, 0u);
  const auto log = ft::readLog(d.file("export.csv"));
  ASSERT_GE(log.rows, static_cast<size_t>(before.cycles));
  for (size_t i = 1; i < log.rows; ++i)
    ASSERT_NEAR(log["t"][i] - log["t"][i - 1], 1.0 / 300, 1e-9) << i;
  EXPECT_NEAR(log["t"].front(), 0.0, 1e-12);
}

// Issue 21 item 9: a session of more than about 1,060 changed samples was written and then refused
// on replay (scenarios were capped at 64 KiB). The writer and the reader now share one bound
// (kMaxScenarioBytes, kMaxScenarioNodes, and the parse's own bound on nodes), sized for the
// desktop app's whole record: 256 Ki changed reader samples (kRecordInputs in front/desktop.cpp).
// Here a record filled to that capacity, a sample every cycle (joystick = control = physics =
// 300 Hz, the cheapest cycle; 874 s of session), two axes moving a little in free space so every
// number has all its digits: written, read back and replayed, the replay's log.csv is the
// session's byte for byte.
TEST(LongSession, AFullRecordOf256KiSamplesIsWrittenReadAndReplayedByteForByte) {
  constexpr std::size_t kSamples = std::size_t{1} << 18;
  app::ScenarioError err;
  auto sc = app::parseScenarioText(
      ft::scenarioText("rates: {control: 300, joystick: 300, interpolator: 300, physics: 300}\n"),
      ft::assetDir() + "/scenarios/long.yaml", ft::assetDir(), err);
  ASSERT_TRUE(sc) << err.str();
  app::Simulation::Options so;
  so.mode = app::RunMode::kSession;
  so.record_inputs = kSamples;
  std::string e;
  auto sim_made = app::Simulation::create(*sc, so);
  e = sim_made ? std::string() : sim_made.error();
  std::unique_ptr<app::Simulation> sim = sim_made ? std::move(*sim_made) : nullptr;
  ASSERT_TRUE(sim) << e;
  ASSERT_GE(sim->log().capacity(), kSamples);  // the ring keeps the whole session
  app::LiveInput live;
  sim->setLiveInput(&live);
  for (std::size_t k = 0; k < kSamples; ++k) {
    control::Vec6 d = control::Vec6::Zero();
    d[0] = 0.02 * std::sin(2 * std::numbers::pi * static_cast<double>(k) / 3000.0);
    d[2] = 0.02 * std::sin(2 * std::numbers::pi * static_cast<double>(k) / 2000.0 + 1.0);
    live.publish(d, true);
    sim->cycle();
  }
  const app::SessionRecord* rec = sim->record();
  ASSERT_NE(rec, nullptr);
  EXPECT_EQ(rec->inputs.size(), kSamples);
  EXPECT_EQ(rec->inputs_lost, 0u);
  EXPECT_EQ(sim->stats().max_force, 0.0);  // free space all along

  ft::TempDir d;
  std::string werr;
  ASSERT_TRUE(app::writeSessionScenario(*sim, d.file("session.yaml"), werr)) << werr;
  const auto replay = app::parseScenario(d.file("session.yaml"), ft::assetDir(), err);
  ASSERT_TRUE(replay) << err.str();
  EXPECT_EQ(replay->input.size(), kSamples);
  RecordProperty("session_bytes",
                 std::to_string(std::filesystem::file_size(d.file("session.yaml"))));
  auto run_made = app::Simulation::create(*replay);
  e = run_made ? std::string() : run_made.error();
  std::unique_ptr<app::Simulation> run = run_made ? std::move(*run_made) : nullptr;
  ASSERT_TRUE(run) << e;
  while (!run->finished()) run->cycle();
  ASSERT_TRUE(app::writeLogCsv(sim->log(), sim->joints(), d.file("session.csv"), werr)) << werr;
  ASSERT_TRUE(app::writeLogCsv(run->log(), run->joints(), d.file("replay.csv"), werr)) << werr;
  const std::string a = ft::readText(d.file("session.csv"));
  EXPECT_GT(a.size(), kSamples * 100);
  EXPECT_TRUE(a == ft::readText(d.file("replay.csv"))) << "the replay differs from the session";
}
