// The sensor and resolver watchdogs on the controller's side: the force-sensor port accepts only
// new, finite sets; the control stack keeps a non-finite joint reading out of its kinematics and
// stops the arm; a resolver or sensor that stops delivering stops it too.
#include <gtest/gtest.h>

#include <limits>

#include "control/sensing/force_sensor_port.hpp"
#include "control/stack/control_stack.hpp"
#include "strategy_fixture.hpp"

namespace forcelab::testing {
namespace {

using control::SafetyReason;
using control::StrainGaugeSet;

StrainGaugeSet set(std::uint64_t seq, double c = 100) {
  StrainGaugeSet s;
  s.seq = seq;
  s.t = static_cast<double>(seq) / 416;
  s.counts = control::GaugeVec::Constant(c);
  return s;
}

TEST(ForceSensorPort, AcceptsOnlyNewFiniteSetsAndDropsOneInN) {
  control::ForceSensorPort p;
  p.configure(4);
  for (std::uint64_t k = 0; k < 8; ++k) p.onSet(set(k));
  EXPECT_EQ(p.received(), 8u);
  EXPECT_EQ(p.accepted(), 6u);  // the 4th and 8th ignored
  // A repeated or older set is a frozen sensor, not data.
  p.onSet(set(7));
  p.onSet(set(3));
  EXPECT_EQ(p.accepted(), 6u);
  EXPECT_EQ(p.rejected(), 2u);
  // Non-finite counts never become the newest set.
  StrainGaugeSet bad = set(9);
  bad.counts[3] = std::numeric_limits<double>::quiet_NaN();
  p.onSet(bad);
  EXPECT_EQ(p.accepted(), 6u);
  EXPECT_TRUE(p.newest().counts.allFinite());
  p.configure(0);
  p.onSet(set(10));
  p.onSet(set(11));
  EXPECT_EQ(p.accepted(), 8u);
}

struct StackBench {
  control::ArmModel m = control::buildModel(ddArmDescription());
  control::ControlStack st;
  std::uint64_t seq = 0, rseq = 0;
  double t = 0;
  StackBench() {
    control::StackConfig cfg;
    cfg.world_to_task = defaultTaskFrame();
    cfg.safety.torque_limit = m.torque_limit;
    EXPECT_EQ(st.configure(&m, cfg), "");
    const control::StrategyInfo* info = control::findStrategy("integral");
    const control::ParamValues p = control::defaultParams(*info, 6);
    std::string err;
    auto law = control::makeStrategy(*info, p, m, err);
    EXPECT_TRUE(law) << err;
    st.swapStrategy(std::move(law), info, p);
    const StrainGaugeSet g0 = set(seq);
    st.sensor().onSet(g0);
    st.start(0, ddArmQ0(), &g0);
  }
  /// One cycle at 300 Hz with joints q (a new resolver sample unless `frozen`) and a new
  /// strain-gauge set unless `sensor_dead`.
  const control::CycleResult& cycle(const VecJ& q, bool frozen = false, bool sensor_dead = false) {
    t += 1.0 / 300;
    if (!sensor_dead) st.sensor().onSet(set(++seq));
    if (!frozen) ++rseq;
    return st.cycle(t, control::ResolverSample{rseq, q});
  }
};

TEST(ControlStackWatchdog, HealthyCyclesNeverStop) {
  StackBench b;
  for (int k = 0; k < 300; ++k) ASSERT_EQ(b.cycle(ddArmQ0()).safety, SafetyReason::kNone) << k;
}

TEST(ControlStackWatchdog, ANonFiniteJointReadingNeverReachesTheKinematics) {
  StackBench b;
  for (int k = 0; k < 30; ++k) b.cycle(ddArmQ0());
  VecJ q = ddArmQ0();
  q[2] = std::numeric_limits<double>::quiet_NaN();
  const control::CycleResult& r = b.cycle(q);
  EXPECT_EQ(r.safety, SafetyReason::kResolverWatchdog);
  EXPECT_TRUE(r.tau.allFinite());
  EXPECT_TRUE(b.st.state().q.allFinite());
  EXPECT_EQ(b.st.state().q, ddArmQ0());  // the last finite reading
  EXPECT_TRUE(b.st.signals().mez_p.allFinite());
}

TEST(ControlStackWatchdog, FrozenResolversAndASilentSensorStopTheArm) {
  {
    StackBench b;
    for (int k = 0; k < 10; ++k) b.cycle(ddArmQ0());
    EXPECT_EQ(b.cycle(ddArmQ0(), true).safety, SafetyReason::kNone);
    EXPECT_EQ(b.cycle(ddArmQ0(), true).safety, SafetyReason::kNone);
    EXPECT_EQ(b.cycle(ddArmQ0(), true).safety, SafetyReason::kResolverWatchdog);
  }
  {
    StackBench b;
    for (int k = 0; k < 10; ++k) b.cycle(ddArmQ0());
    SafetyReason r = SafetyReason::kNone;
    int cycles = 0;
    while (r == SafetyReason::kNone && cycles < 100) {
      r = b.cycle(ddArmQ0(), false, true).safety;
      ++cycles;
    }
    EXPECT_EQ(r, SafetyReason::kSensorWatchdog);
    EXPECT_EQ(cycles, 4);  // 4 / 300 s > 5 / 416 s > 3 / 300 s
  }
}

}  // namespace
}  // namespace forcelab::testing
