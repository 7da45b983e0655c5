// A faster loop is never worse (issue 20): the controller's rate-dependent settings keep their
// meaning in seconds at any control rate. The interpolator process (and the hybrid switch and its
// release ticks, which run in it) ticks at rates.interpolator whatever the control rate; the
// resolver watchdog waits the same time; eq. 27's velocity is the same signal from a window of
// the same length.
#include <gtest/gtest.h>

#include <cmath>

#include "control/stack/control_stack.hpp"
#include "strategy_fixture.hpp"

namespace forcelab::testing {
namespace {

using control::SafetyReason;

/// Interpolator ticks in one second of cycles at `rate` (no strategy: the stack's own clocks).
std::uint64_t ticksInOneSecond(double rate) {
  const ArmModel model = control::buildModel(ddArmDescription());
  control::StackConfig cfg;
  cfg.control_rate = rate;
  cfg.safety.torque_limit = model.torque_limit;  // configure refuses a missing limit
  control::ControlStack stack;
  EXPECT_EQ(stack.configure(&model, cfg), "");
  stack.start(0, ddArmQ0(), nullptr);
  const std::uint64_t t0 = stack.state().interp_tick;
  control::ResolverSample js;
  js.q = ddArmQ0();
  const long cycles = static_cast<long>(rate);
  for (long k = 0; k < cycles; ++k) {
    ++js.seq;
    stack.cycle(static_cast<double>(k) / rate, js);
  }
  return stack.state().interp_tick - t0;
}

TEST(Rates, TheInterpolatorProcessTicksAt150HzAtAnyControlRate) {
  // One second: 150 ticks (the cycles at t = 0, 1/150, ... 149/150), whether a tick is every 2nd
  // cycle (300 Hz) or every 133rd to 134th (20 kHz).
  for (double rate : {300.0, 1000.0, 3000.0, 20000.0})
    EXPECT_EQ(ticksInOneSecond(rate), 150u) << rate;
}

TEST(Rates, TheResolverWatchdogWaitsTheSameTimeAtAnyControlRate) {
  // 6.7 ms (two cycles at 300 Hz) of frozen readings pass; the next stale cycle stops the arm.
  const ArmModel model = control::buildModel(ddArmDescription());
  for (double rate : {300.0, 1000.0, 20000.0}) {
    control::SafetyFilter f;
    control::SafetyLimits lim;
    lim.torque_limit = VecJ::Constant(6, 1000);
    ASSERT_EQ(f.configure(&model, lim, 1.0 / rate), "");
    const VecJ g = VecJ::Zero(6);
    f.reset(g);
    control::SafetyInput in{VecJ::Zero(6), VecJ::Zero(6), Vec6::Zero(), Vec6::Zero()};
    VecJ tau = g;
    f.apply(in, g, tau);  // primes the watchdogs
    // The stale cycles that fit in the timeout (the watchdog looks once a cycle).
    const long allowed = static_cast<long>(std::floor(lim.resolver_timeout_s * rate + 1e-9));
    for (long k = 1; k <= allowed; ++k) {
      in.sensor_sets += 1;  // the force sensor keeps delivering
      ASSERT_EQ(f.apply(in, g, tau), SafetyReason::kNone) << rate << " Hz, stale cycle " << k;
    }
    in.sensor_sets += 1;
    EXPECT_EQ(f.apply(in, g, tau), SafetyReason::kResolverWatchdog) << rate;
    EXPECT_NEAR(static_cast<double>(allowed) / rate, 2.0 / 300, 1.0 / rate) << rate;
  }
}

TEST(Rates, Eq27GivesTheSameVelocityFromAWindowOfTheSameLength) {
  // A joint turning at 1 rad/s: the n-cycle difference over 16.7 ms reads 1 rad/s at 300 Hz
  // (n = 5) and at 20 kHz (n = 333), and a 2000-cycle window (0.1 s at 20 kHz) fits the ring.
  for (const auto& [rate, n] :
       {std::pair{300.0, 5}, std::pair{20000.0, 333}, std::pair{20000.0, 2000}}) {
    control::VelocityAverager v;
    std::array<int, control::kMaxJoints> w{};
    w.fill(n);
    v.configure(w, 1, 1.0 / rate);
    VecJ q = VecJ::Zero(1);
    v.reset(q);
    VecJ qd;
    for (int k = 1; k <= n + 10; ++k) {
      q[0] = k / rate;
      qd = v.update(q);
    }
    EXPECT_NEAR(qd[0], 1.0, 1e-9) << rate << " Hz, n " << n;
    EXPECT_EQ(v.window()[0], n);
  }
}

}  // namespace
}  // namespace forcelab::testing
