// The paper's argument made measurable: a faster control loop controls contact at least as well.
// The shipped 10 N press (integral control, eq. 2; 0.1 m/s approach onto the 1e4 N/m table), on
// the DD Arm II (assets/scenarios/default.yaml) and on the Panda (assets/scenarios/panda/
// integral.yaml), at control rates from the paper's 300 Hz to 20 kHz, physics at max(3 kHz, rate)
// (the shipped scenarios' 3 kHz, and one step a cycle above it). Every rate-dependent setting is a
// time (eq. 27's window 16.7 ms, 10 ms on the wrist; the 150 Hz process; the watchdogs), so the
// rungs run the same controller, sampled faster.
//
// Before the settings were times (issue 20), eq. 27's 5-cycle window shrank to 0.5 ms at 10 kHz,
// the velocity became noise and the press got worse: 40.2 N peak, 5 contact losses and a final
// 15.6 N at 10 kHz; 69.7 N and 9 losses at 20 kHz.
//
// What each rung must show, and the tolerances:
// - the peak (largest TrueForc z: the impact) holds: at no faster rate more than 8% above the
//   paper's 300 Hz rung. The peak is one sample of the touch-down, mostly passive (v sqrt(k m)
//   with the approach speed at the instant of contact); measured, the faster rungs spread within
//   -2% / +1% of it on the DD Arm II and -0% / +5% on the Panda (24.2 to 25.3 N, whose physics
//   steps also change, at max(3 kHz, rate)). The defect this test guards against raised it by 11%
//   (10 kHz) to 93% (20 kHz).
// - no contact loss from 1 kHz up (at 300 Hz the paper's rate may bounce once; it does not
//   today);
// - the final force (mean TrueForc z over the last 0.5 s, the metrics' final window) within 0.3 N
//   of the 10 N reference: three times the sensor's 0.1 N noise, which integral control averages
//   down but cannot remove from the true force it servoes.
// The rungs print their figures (the README's table comes from scripts/figures.sh ladder, the
// same runs through the command line).
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>
#include <string>
#include <vector>

#include "app/analysis/metrics.hpp"
#include "app/config/scenario.hpp"
#include "app/runtime/simulation.hpp"
#include "common/run_forcelab.hpp"

namespace forcelab::testing {
namespace {

struct Rung {
  double rate = 0;
  double peak = 0, final_force = 0;
  int losses = 0;
  long switches = 0;
};

Rung runAt(const std::string& scenario, double rate) {
  app::ParseOptions po;
  po.overrides = {app::makeOverride("rates.control", app::yamlNumber(rate)),
                  app::makeOverride("rates.physics", app::yamlNumber(std::max(3000.0, rate)))};
  app::ScenarioError err;
  const auto sc = app::parseScenario(assetDir() + "/" + scenario, assetDir(), err, po);
  EXPECT_TRUE(sc.has_value()) << err.str();
  Rung r;
  r.rate = rate;
  if (!sc) return r;
  std::string e;
  auto sim_made = app::Simulation::create(*sc);
  e = sim_made ? std::string() : sim_made.error();
  std::unique_ptr<app::Simulation> sim = sim_made ? std::move(*sim_made) : nullptr;
  EXPECT_NE(sim, nullptr) << e;
  if (!sim) return r;
  while (!sim->finished()) sim->cycle();
  const auto m = app::analysis::computeMetrics(app::analysis::signalsOf(sim->log()));
  const auto* z = m.axis(2);
  EXPECT_NE(z, nullptr) << "no force-controlled z at " << rate << " Hz";
  EXPECT_FALSE(m.safety_stop.has_value()) << *m.safety_stop << " at " << rate << " Hz";
  if (z == nullptr) return r;
  r.peak = z->peak_force;
  r.final_force = z->final_force;
  r.losses = m.contact_losses;
  r.switches = sim->stats().mode_switches;
  return r;
}

void checkLadder(const char* name, const std::string& scenario) {
  std::vector<Rung> rungs;
  for (double rate : {300.0, 1000.0, 3000.0, 10000.0, 20000.0}) {
    rungs.push_back(runAt(scenario, rate));
    const Rung& r = rungs.back();
    std::printf(
        "[ladder] %s %6.0f Hz: peak %.2f N, final %.3f N, %d contact losses, %ld mode "
        "switches\n",
        name, r.rate, r.peak, r.final_force, r.losses, r.switches);
  }
  for (std::size_t k = 0; k < rungs.size(); ++k) {
    const Rung& r = rungs[k];
    EXPECT_NEAR(r.final_force, 10.0, 0.3) << name << " at " << r.rate << " Hz";
    if (r.rate >= 1000) {
      EXPECT_EQ(r.losses, 0) << name << " at " << r.rate << " Hz";
    }
    if (k > 0) {
      EXPECT_LE(r.peak, 1.08 * rungs[0].peak) << name << ": the peak at " << r.rate
                                              << " Hz against " << rungs[0].peak << " N at 300 Hz";
    }
  }
}

std::optional<app::Scenario> parse(const std::string& text, app::ScenarioError& err,
                                   const std::vector<std::string>& sets = {}) {
  app::ParseOptions po;
  for (const auto& s : sets) {
    const auto eq = s.find('=');
    po.overrides.push_back(app::makeOverride(s.substr(0, eq), s.substr(eq + 1)));
  }
  return app::parseScenarioText(text, assetDir() + "/scenarios/rates.yaml", assetDir(), err, po);
}

TEST(RateLadder, TimesBecomeCyclesOfTheControlRate) {
  app::ScenarioError err;
  // The defaults are times: eq. 27's 16.7 ms (10 ms on the wrist) and the overrun watchdog's
  // 33 ms are the paper's 5 / 3 and 10 cycles at 300 Hz, and as many cycles as that at 20 kHz.
  const auto at300 = parse("", err);
  ASSERT_TRUE(at300) << err.str();
  EXPECT_EQ(at300->filters.velocity_window, (std::array<int, 7>{5, 5, 5, 3, 3, 3, 3}));
  EXPECT_EQ(at300->safety.overrun_limit, 10);
  const auto fast = parse("rates: {control: 20000, physics: 20000}\n", err);
  ASSERT_TRUE(fast) << err.str();
  EXPECT_EQ(fast->filters.velocity_window, (std::array<int, 7>{333, 333, 333, 200, 200, 200, 200}));
  EXPECT_EQ(fast->safety.overrun_limit, 667);
  // A window given as a time, one number for every joint.
  const auto t = parse("rates: {control: 1000}\nfilters: {velocity_window_s: 0.02}\n", err);
  ASSERT_TRUE(t) << err.str();
  for (int j = 0; j < 6; ++j)
    EXPECT_EQ(t->filters.velocity_window[static_cast<std::size_t>(j)], 20);
  // A file that gives cycles keeps them at any rate (the contract's "n of eq. 27"), and so does
  // an overrun limit.
  const auto n = parse(
      "rates: {control: 20000, physics: 20000}\nfilters: {velocity_window: 5}\n"
      "safety: {overrun_limit: 4}\n",
      err);
  ASSERT_TRUE(n) << err.str();
  EXPECT_EQ(n->filters.velocity_window[0], 5);
  EXPECT_EQ(n->safety.overrun_limit, 4);
  EXPECT_TRUE(
      parse("", err, {"filters.velocity_window=50", "rates.control=10000", "rates.physics=10000"}));
  // Both at once is one clear error naming the second key.
  EXPECT_FALSE(parse("filters: {velocity_window: 5, velocity_window_s: 0.01}\n", err));
  EXPECT_EQ(err.key, "filters.velocity_window_s") << err.str();
  EXPECT_NE(err.str().find("allowed one of them"), std::string::npos) << err.str();
}

TEST(RateLadder, DdArmPressIsNoWorseAtAFasterLoop) {
  checkLadder("DD Arm II", "scenarios/default.yaml");
}

TEST(RateLadder, PandaPressIsNoWorseAtAFasterLoop) {
  checkLadder("Panda", "scenarios/panda/integral.yaml");
}

}  // namespace
}  // namespace forcelab::testing
