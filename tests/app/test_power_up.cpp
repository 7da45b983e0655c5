// A kept power-up (app::PowerUpCache, physics::World::saveState/restoreState) gives the same run
// as a power-up simulated afresh: the same log.csv, byte for byte. Each case runs a scenario three
// ways, with no cache (today's path), with an empty cache (it simulates and keeps), and with that
// cache again (it restores), and compares the three logs' bytes. The cases cover what the
// power-up's result depends on: the two arms, a table 2 mm under the tool (Bullet's manifold holds
// a contact point during the power-up), an inaccurate actuator with friction (the brakes settle
// off q0), 10 kHz physics, the sensor dropping sets (the controller's port rejects some of the
// replayed sets), and a run whose events switch strategies. A point that differs in anything the
// power-up depends on (seed, q0, physics rate, noise, the surface, the actuator) must power up
// afresh: the counters say which path each run took, and its log equals its own fresh run's.
// No tolerance anywhere: the claim is byte equality.
#include <gtest/gtest.h>

#include <string>
#include <utility>
#include <vector>

#include "app/config/overrides.hpp"
#include "app/config/scenario.hpp"
#include "app/output/log_csv.hpp"
#include "app/runtime/simulation.hpp"
#include "common/run_forcelab.hpp"

namespace forcelab::testing {
namespace {

using Overrides = std::vector<std::pair<std::string, std::string>>;

app::Scenario scenario(const std::string& file, const Overrides& set) {
  app::ParseOptions po;
  for (const auto& [k, v] : set) po.overrides.push_back(app::makeOverride(k, v));
  app::ScenarioError err;
  auto sc = app::parseScenario(assetDir() + "/" + file, assetDir(), err, po);
  EXPECT_TRUE(sc.has_value()) << err.str();
  return sc ? *sc : app::Scenario{};
}

/// The run's log.csv, as bytes.
std::string runLog(const app::Scenario& sc, app::PowerUpCache* cache) {
  app::Simulation::Options so;
  so.power_ups = cache;
  std::string err;
  auto sim_made = app::Simulation::create(sc, so);
  err = sim_made ? std::string() : sim_made.error();
  std::unique_ptr<app::Simulation> sim = sim_made ? std::move(*sim_made) : nullptr;
  EXPECT_NE(sim, nullptr) << err;
  if (!sim) return {};
  while (!sim->finished()) sim->cycle();
  TempDir dir("forcelab-powerup");
  const std::string path = dir.file("log.csv");
  EXPECT_TRUE(app::writeLogCsv(sim->log(), sim->joints(), path, err)) << err;
  return readText(path);
}

struct Case {
  const char* name;
  const char* file;
  Overrides set;
};

std::vector<Case> cases() {
  return {
      {"default press", "scenarios/default.yaml", {}},
      {"Panda press", "scenarios/panda/integral.yaml", {}},
      {"table 2 mm under the tool", "sweeps/press_near.yaml", {}},
      {"torque_scale 0.8 with friction",
       "sweeps/press_near.yaml",
       {{"actuator.torque_scale", "0.8"}, {"actuator.friction", "[2, 2, 1, 0.2, 0.2, 0.2]"}}},
      {"10 kHz physics", "scenarios/default.yaml", {{"rates.physics", "10000"}}},
      {"no drop, other noise", "scenarios/default.yaml", {{"sensor.drop", "0"}}},
      {"switching strategies", "scenarios/impact.yaml", {}},
  };
}

TEST(PowerUp, RestoredRunIsByteIdentical) {
  for (const Case& c : cases()) {
    SCOPED_TRACE(c.name);
    const app::Scenario sc = scenario(c.file, c.set);
    const std::string fresh = runLog(sc, nullptr);
    ASSERT_GT(fresh.size(), 1000u);
    app::PowerUpCache cache;
    const std::string kept = runLog(sc, &cache);
    EXPECT_EQ(cache.simulated() + cache.refused(), 1);
    const std::string restored = runLog(sc, &cache);
    EXPECT_EQ(kept, fresh) << "keeping the power-up changed the run";
    EXPECT_EQ(restored, fresh) << "the restored power-up gave another run";
    // Every shipped case is restorable (no contact carries force at the power-up's end).
    EXPECT_EQ(cache.restored(), 1);
    EXPECT_EQ(cache.refused(), 0);
  }
}

TEST(PowerUp, AnyDifferenceInThePlantPowersUpAfresh) {
  app::PowerUpCache cache;
  (void)runLog(scenario("sweeps/press_near.yaml", {}), &cache);
  ASSERT_EQ(cache.simulated(), 1);
  const std::vector<Overrides> differ = {
      {{"seed", "2"}},
      {{"arm.q0", "[0.0, -0.3688, 1.1910, 0.0, 0.7487, 0.0]"}},
      {{"rates.physics", "4000"}},
      {{"rates.sensor", "400"}},
      {{"sensor.noise", "0.11"}},
      {{"sensor.resolver_bits", "15"}},
      {{"surface.stiffness", "2.0e4"}},
      {{"surface.position", "[0.9, 0, 0.347]"}},
      {{"actuator.torque_scale", "0.99"}},
      {{"actuator.torque_limit", "[300, 300, 150, 40, 40, 39]"}},
  };
  long simulated = 1;
  for (const Overrides& o : differ) {
    SCOPED_TRACE(o.front().first + "=" + o.front().second);
    const app::Scenario sc = scenario("sweeps/press_near.yaml", o);
    const std::string fresh = runLog(sc, nullptr);
    EXPECT_EQ(runLog(sc, &cache), fresh);
    EXPECT_EQ(cache.restored(), 0) << "a different plant took a kept power-up";
    EXPECT_EQ(cache.simulated(), ++simulated);
  }
  // What the power-up does not depend on (the controller and its gains, the control rate, the
  // script) restores, and still gives its own fresh run's bytes.
  const std::vector<Overrides> same = {
      {{"controller.gains.Kfi", "5"}},
      {{"rates.control", "1000"}},
      {{"sensor.drop", "0"}},
      {{"duration", "2.0"}},
  };
  long restored = 0;
  for (const Overrides& o : same) {
    SCOPED_TRACE(o.front().first + "=" + o.front().second);
    const app::Scenario sc = scenario("sweeps/press_near.yaml", o);
    const std::string fresh = runLog(sc, nullptr);
    EXPECT_EQ(runLog(sc, &cache), fresh);
    EXPECT_EQ(cache.restored(), ++restored);
    EXPECT_EQ(cache.simulated(), simulated);
  }
}

}  // namespace
}  // namespace forcelab::testing
