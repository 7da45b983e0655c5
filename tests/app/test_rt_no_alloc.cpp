// What runs in the control thread every cycle must not touch the heap: the periodic thread's own
// loop (sleep, timing histograms, overrun accounting), the lock-free exchange, and the scripted
// reader -> interpolator path. Counted by interposing glibc's malloc/calloc/realloc for the calling
// thread (forwarding to __libc_malloc & co.; the rest of the program is unaffected), as in
// tests/control/test_model_no_alloc.cpp (tests/common/alloc_counter.hpp, included once per test
// program). Skipped under sanitizers, which own malloc.
#include <gtest/gtest.h>

#include <atomic>
#include <cmath>
#include <cstddef>

#include "app/runtime/exchange.hpp"
#include "app/runtime/rt.hpp"
#include "app/runtime/simulation.hpp"

#define FORCELAB_DEFINE_MALLOC_HOOKS
#include "common/alloc_counter.hpp"

using namespace forcelab::app;

// Cycles 1..199 of a 2 kHz thread allocate nothing (cycle 0 is excluded: it is where the thread
// turns counting on). The work itself pushes into a queue, publishes a snapshot and telemetry, so
// the exchange's producer side is covered on the real-time thread.
TEST(RtNoAlloc, PeriodicLoopAndExchangeNeverAllocate) {
#if !FORCELAB_COUNT_MALLOC
  GTEST_SKIP() << "allocation counting needs glibc without sanitizers";
#else
  SpscQueue<double, 256> q;
  TripleBuffer<std::array<double, 32> > tb;
  TelemetryRing<double, 64> ring;  // fills up after 64 cycles: the drop path is covered too
  std::atomic<long> counted{-1};
  PeriodicConfig cfg;
  cfg.rate_hz = 2000;
  cfg.lock_memory = false;
  cfg.quiet = true;
  cfg.watchdog_overruns = 1;  // any VM hiccup runs the watchdog path as well
  PeriodicThread th(cfg);
  std::string err;
  ASSERT_TRUE(th.start(
      [&](const CycleInfo& c) {
        if (c.index == 1) {
          g_allocations = 0;
          g_counting = true;
        }
        q.try_push(static_cast<double>(c.index));
        tb.writeBuffer()[0] = static_cast<double>(c.index);
        tb.publish();
        ring.push(static_cast<double>(c.index));
        if (c.index == 199) {
          g_counting = false;
          counted.store(g_allocations);
          return false;
        }
        return true;
      },
      [](std::uint64_t) {}, err))
      << err;
  th.join();
  EXPECT_EQ(counted.load(), 0);
  EXPECT_EQ(th.stats().cycles.load(), 200u);
  EXPECT_GT(ring.dropped(), 0u);
  // Consumer side, on this thread.
  double v = 0;
  g_allocations = 0;
  g_counting = true;
  while (q.try_pop(v)) {
  }
  tb.update();
  while (ring.try_pop(v)) {
  }
  g_counting = false;
  EXPECT_EQ(g_allocations, 0);
#endif
}

// The path the desktop app runs: the UI thread publishes the device's deflections into a
// LiveInput, the control thread's cycle samples it with the 30 Hz reader and ramps it with the
// 150 Hz interpolator. The controller's half of every cycle (reader, interpolator, sensing, law,
// safety filter, log row) allocates nothing, with the deflections changing between cycles.
TEST(RtNoAlloc, LiveSessionInputPathNeverAllocates) {
#if !FORCELAB_COUNT_MALLOC
  GTEST_SKIP() << "allocation counting needs glibc without sanitizers";
#else
  ScenarioError se;
  auto sc = parseScenarioText("controller: {type: integral}\n",
                              std::string(FORCELAB_ASSET_DIR) + "/scenarios/live.yaml",
                              FORCELAB_ASSET_DIR, se);
  ASSERT_TRUE(sc) << se.str();
  std::string err;
  Simulation::Options so;
  so.mode = RunMode::kSession;
  so.record_inputs = 4096;
  auto sim_made = Simulation::create(*sc, so);
  err = sim_made ? std::string() : sim_made.error();
  std::unique_ptr<Simulation> sim = sim_made ? std::move(*sim_made) : nullptr;
  ASSERT_TRUE(sim) << err;
  LiveInput live;
  sim->setLiveInput(&live);
  long allocs = 0;
  double z_cmd = 0;
  for (int k = 0; k < 900; ++k) {  // 3 s at 300 Hz: into contact and pressing
    forcelab::control::Vec6 d = forcelab::control::Vec6::Zero();
    d[2] = 0.3 + 0.2 * std::sin(k * 0.05);
    live.publish(d, true);
    g_allocations = 0;
    g_counting = true;
    sim->controlStep();
    g_counting = false;
    allocs += g_allocations;
    sim->plantStep();
    z_cmd = sim->lastReaderSample().axes[2];
  }
  EXPECT_EQ(allocs, 0);
  EXPECT_GT(z_cmd, 0.0);
  EXPECT_GT(sim->record()->inputs.size(), 50u);  // the changing samples were recorded
  EXPECT_GT(sim->stats().max_force, 1.0);        // it reached the table
#endif
}

// The seven-joint arm's paths (the null-space posture task, the dynamically consistent inverse
// with its mass matrix and Cartesian inertia, seven-joint sensing and safety) allocate nothing
// either: every strategy's controller half on the Panda, from the approach into contact.
TEST(RtNoAlloc, SevenJointControlCycleNeverAllocatesForAnyStrategy) {
#if !FORCELAB_COUNT_MALLOC
  GTEST_SKIP() << "allocation counting needs glibc without sanitizers";
#else
  for (const auto& info : forcelab::control::strategies()) {
    ScenarioError se;
    const std::string yaml =
        "duration: 1.2\narm: {model: assets/arms/panda.urdf, q0: [0.0, -0.4888, 0.0, -2.4342, "
        "0.0, 1.9454, 0.7854]}\nsurface: {position: [0.4, 0, 0.3]}\ncontroller: {type: " +
        std::string(info.type) + "}\ninput:\n  - {t: 0, axes: [0, 0, 0.5, 0, 0, 0]}\n";
    auto sc = parseScenarioText(yaml, std::string(FORCELAB_ASSET_DIR) + "/scenarios/p.yaml",
                                FORCELAB_ASSET_DIR, se);
    ASSERT_TRUE(sc) << se.str();
    std::string err;
    auto sim_made = Simulation::create(*sc);
    err = sim_made ? std::string() : sim_made.error();
    std::unique_ptr<Simulation> sim = sim_made ? std::move(*sim_made) : nullptr;
    ASSERT_TRUE(sim) << err;
    long allocs = 0;
    while (!sim->finished()) {
      g_allocations = 0;
      g_counting = true;
      sim->controlStep();
      g_counting = false;
      allocs += g_allocations;
      sim->plantStep();
    }
    EXPECT_EQ(allocs, 0) << info.type;
  }
#endif
}
