// The safety filter after every strategy: what reaches the motors is finite and within the
// torque and torque-rate limits; a non-finite command, too much measured force, joint speed, tool
// speed or tool angular speed, a singular Jacobian, or a sensor or resolver that stops delivering
// is a stop, named for what tripped, that holds the arm on gravity compensation and a joint PD.
#include <gtest/gtest.h>

#include <Eigen/LU>
#include <cmath>
#include <iterator>
#include <limits>
#include <string>
#include <utility>

#include "common/ddarm_fixture.hpp"
#include "control/model/arm_model.hpp"
#include "control/stack/safety_filter.hpp"

namespace forcelab::control {
namespace {

struct SafetyTest : ::testing::Test {
  ArmModel m = buildModel(testing::ddArmDescription());
  Vec6 q = testing::ddArmQ0();
  SafetyLimits lim;
  SafetyFilter f;
  ArmData d = makeData(m);
  VecJ g;
  void SetUp() override {
    lim.torque_limit = m.torque_limit;
    f.configure(&m, lim, 1.0 / 300);
    gravity(m, d, q);
    g = d.g;
    f.reset(g);
  }
  // Fresh sensor and resolver data every call (the watchdogs see the counters advance).
  std::uint64_t tick = 0;
  SafetyInput calm() {
    ++tick;
    return {q, VecJ::Zero(6), Vec6::Zero(), Vec6::Zero(), false, tick, tick, true};
  }
};

TEST_F(SafetyTest, PassesAnOrdinaryCommandUnchanged) {
  VecJ tau = g + Vec6::Constant(0.5);
  const VecJ want = tau;
  EXPECT_EQ(f.apply(calm(), g, tau), SafetyReason::kNone);
  EXPECT_EQ(tau, want);
}

TEST_F(SafetyTest, NaNNeverReachesTheMotorsAndStopsHoldingTheArm) {
  VecJ tau = g;
  tau[2] = std::numeric_limits<double>::quiet_NaN();
  EXPECT_EQ(f.apply(calm(), g, tau), SafetyReason::kNonFinite);
  ASSERT_TRUE(tau.allFinite());
  // Holding at the stop pose: gravity compensation (no pose error, no velocity) = g.
  EXPECT_LT((tau - g).norm(), 1e-9);
  // Stays stopped, and an infinite command later changes nothing.
  VecJ inf = VecJ::Constant(6, std::numeric_limits<double>::infinity());
  EXPECT_EQ(f.apply(calm(), g, inf), SafetyReason::kNonFinite);
  EXPECT_TRUE(inf.allFinite());
}

TEST_F(SafetyTest, ClampsToTheTorqueLimitsAndTheRateLimit) {
  // A step far beyond the limits: the rate limit lets through torque_rate * dt per cycle, the
  // torque limit caps the magnitude (the paper's to320s check).
  VecJ big = VecJ::Constant(6, 1e6);
  VecJ tau = big;
  f.apply(calm(), g, tau);
  const double step = lim.torque_rate / 300.0;
  for (int j = 0; j < 6; ++j) {
    EXPECT_LE(tau[j], std::min(g[j] + step, lim.torque_limit[j]) + 1e-9) << j;
  }
  for (int k = 0; k < 300; ++k) {
    tau = big;
    f.apply(calm(), g, tau);
  }
  for (int j = 0; j < 6; ++j) EXPECT_DOUBLE_EQ(tau[j], lim.torque_limit[j]) << j;
  EXPECT_FALSE(f.stopped());  // saturation is not a stop
}

TEST_F(SafetyTest, ContactForceSpeedAndSingularityTripAStop) {
  {
    SafetyInput in = calm();
    in.f_m[2] = lim.max_force + 1;
    VecJ tau = g;
    EXPECT_EQ(f.apply(in, g, tau), SafetyReason::kForceLimit);
  }
  SetUp();
  {
    SafetyInput in = calm();
    in.xd[0] = lim.max_speed + 0.1;
    VecJ tau = g;
    EXPECT_EQ(f.apply(in, g, tau), SafetyReason::kSpeedLimit);
  }
  SetUp();
  {
    SafetyInput in = calm();
    in.singular = true;
    VecJ tau = g;
    EXPECT_EQ(f.apply(in, g, tau), SafetyReason::kSingularity);
  }
}

TEST_F(SafetyTest, ReasonNamesSayWhatTrippedAndStayStable) {
  // User-facing (summary.json's safety_stop, the log's safety column, the GUI): a change here is a
  // change of the program's interface, so the whole table is pinned.
  const std::pair<SafetyReason, const char*> names[] = {
      {SafetyReason::kNone, "none"},
      {SafetyReason::kNonFinite, "non-finite torque command"},
      {SafetyReason::kForceLimit, "measured force limit"},
      {SafetyReason::kSpeedLimit, "tool speed limit"},
      {SafetyReason::kSingularity, "singular Jacobian"},
      {SafetyReason::kWatchdog, "control-cycle overrun watchdog"},
      {SafetyReason::kOperator, "operator stop"},
      {SafetyReason::kJointSpeed, "joint speed limit"},
      {SafetyReason::kTurnLimit, "tool angular speed limit"},
      {SafetyReason::kSensorWatchdog, "force sensor watchdog"},
      {SafetyReason::kResolverWatchdog, "resolver watchdog"},
  };
  static_assert(std::size(names) == kSafetyReasons);
  for (const auto& [r, name] : names) EXPECT_EQ(safetyReasonName(r), name);
  // The force check reads the sensor: it must not claim a contact it cannot see.
  EXPECT_EQ(std::string(safetyReasonName(SafetyReason::kForceLimit)).find("contact"),
            std::string::npos);
}

TEST_F(SafetyTest, JointSpeedTripsAtTheUrdfLimitPerJoint) {
  // Defaults from the model (URDF velocity: 6 rad/s for every DD Arm II joint).
  ASSERT_EQ(f.limits().joint_speed.size(), 6);
  for (int j = 0; j < 6; ++j) EXPECT_DOUBLE_EQ(f.limits().joint_speed[j], m.velocity_limit[j]);
  for (int j = 0; j < 6; ++j) {
    SetUp();
    SafetyInput in = calm();
    in.qd[j] = -0.99 * m.velocity_limit[j];
    VecJ tau = g;
    EXPECT_EQ(f.apply(in, g, tau), SafetyReason::kNone) << j;
    in = calm();
    in.qd[j] = -1.01 * m.velocity_limit[j];
    EXPECT_EQ(f.apply(in, g, tau), SafetyReason::kJointSpeed) << j;
  }
  // 0 = not watched.
  lim.joint_speed = VecJ::Zero(6);
  f.configure(&m, lim, 1.0 / 300);
  f.reset(g);
  SafetyInput in = calm();
  in.qd[5] = 100;
  VecJ tau = g;
  EXPECT_EQ(f.apply(in, g, tau), SafetyReason::kNone);
}

TEST_F(SafetyTest, ToolAngularSpeedTripsOnTheNormOfTheTurnRate) {
  SafetyInput in = calm();
  // 0.6 of the limit on each of three axes: the norm (1.04x) trips, no single axis would.
  in.xd.tail<3>().setConstant(0.6 * lim.max_turn);
  VecJ tau = g;
  EXPECT_EQ(f.apply(in, g, tau), SafetyReason::kTurnLimit);
  SetUp();
  in = calm();
  in.xd.tail<3>().setConstant(0.57 * lim.max_turn);  // norm 0.987x
  EXPECT_EQ(f.apply(in, g, tau), SafetyReason::kNone);
  lim.max_turn = 0;  // not watched
  f.configure(&m, lim, 1.0 / 300);
  f.reset(g);
  in = calm();
  in.xd[5] = 1e3;
  EXPECT_EQ(f.apply(in, g, tau), SafetyReason::kNone);
}

TEST_F(SafetyTest, SensorWatchdogTripsAfterTheDocumentedNumberOfSensorPeriods) {
  // 416 Hz sensor, 300 Hz cycle, timeout 5 sensor periods = 12.0 ms: with no accepted set the
  // stop comes at the first cycle whose age exceeds it, 4 cycles (13.3 ms) after the last set,
  // and not at 3 (10.0 ms).
  ASSERT_DOUBLE_EQ(lim.sensor_rate, 416);
  ASSERT_DOUBLE_EQ(lim.sensor_timeout_periods, 5);
  VecJ tau = g;
  SafetyInput in = calm();
  EXPECT_EQ(f.apply(in, g, tau), SafetyReason::kNone);
  for (int k = 1; k <= 3; ++k) {
    in.resolver_seq += 1;  // resolvers fine, sensor silent
    EXPECT_EQ(f.apply(in, g, tau), SafetyReason::kNone) << k;
  }
  in.resolver_seq += 1;
  EXPECT_EQ(f.apply(in, g, tau), SafetyReason::kSensorWatchdog);
  EXPECT_NEAR(f.sensorAge(), 4.0 / 300, 1e-12);
  // It holds the arm, and outranks the force check (a stale reading is no reading).
  SetUp();
  in = calm();
  f.apply(in, g, tau);
  for (int k = 0; k < 4; ++k) {
    in.resolver_seq += 1;
    if (k == 3) in.f_m[2] = 2 * lim.max_force;  // in the same cycle as the timeout
    tau = g + VecJ::Constant(6, 1.0);
    f.apply(in, g, tau);
  }
  EXPECT_EQ(f.reason(), SafetyReason::kSensorWatchdog);
  EXPECT_LT((tau - g).norm(), 6 * lim.torque_rate / 300);  // on the way to the hold (= g here)
}

TEST_F(SafetyTest, SensorWatchdogNeverTripsOnTheDropPattern) {
  // The real arrival pattern: sets at 416 Hz (phase 0.37), one of every 4 ignored, seen by a
  // 300 Hz cycle. The longest gap between accepted sets is 2 periods (4.8 ms), at most 2 cycles
  // without a new set: 60 s of it must never trip.
  std::uint64_t received = 0, accepted = 0, next = 0;
  VecJ tau = g;
  for (int k = 0; k < 18000; ++k) {
    const double t = k / 300.0;
    while ((static_cast<double>(next) + 0.37) / 416.0 <= t) {
      ++next;
      if (++received % 4 != 0) ++accepted;
    }
    SafetyInput in = calm();
    in.sensor_sets = accepted;
    ASSERT_EQ(f.apply(in, g, tau), SafetyReason::kNone) << "cycle " << k;
  }
}

TEST_F(SafetyTest, ResolverWatchdogTripsOnAFrozenOrNonFiniteReading) {
  VecJ tau = g;
  SafetyInput in = calm();
  f.apply(in, g, tau);
  // Two stale cycles pass (resolver_timeout_s: two cycles at 300 Hz), the third stops the arm.
  for (int k = 1; k <= 2; ++k) {
    in.sensor_sets += 1;
    EXPECT_EQ(f.apply(in, g, tau), SafetyReason::kNone) << k;
  }
  in.sensor_sets += 1;
  EXPECT_EQ(f.apply(in, g, tau), SafetyReason::kResolverWatchdog);
  // A non-finite reading stops at once, and the hold stays finite.
  SetUp();
  in = calm();
  in.resolver_finite = false;
  tau = g;
  EXPECT_EQ(f.apply(in, g, tau), SafetyReason::kResolverWatchdog);
  EXPECT_TRUE(tau.allFinite());
}

TEST_F(SafetyTest, ClearingAStopKeepsTheWatchdogCounting) {
  VecJ tau = g;
  SafetyInput in = calm();
  f.apply(in, g, tau);
  for (int k = 0; k < 4; ++k) {
    in.resolver_seq += 1;
    f.apply(in, g, tau);
  }
  ASSERT_EQ(f.reason(), SafetyReason::kSensorWatchdog);
  f.clear();
  in.resolver_seq += 1;
  EXPECT_EQ(f.apply(in, g, tau), SafetyReason::kSensorWatchdog);  // still silent: stops again
}

TEST_F(SafetyTest, AStopHoldsThePoseAgainstDrift) {
  VecJ tau = g;
  f.trip(SafetyReason::kOperator, q);
  // The arm has sagged by 0.01 rad on joint 2 and moves: the hold pushes back and damps.
  SafetyInput in = calm();
  in.q[1] += 0.01;
  in.qd[1] = 0.1;
  gravity(m, d, in.q);
  f.apply(in, d.g, tau);
  EXPECT_LT(tau[1] - d.g[1], 0.0);  // restoring, towards q_hold
  EXPECT_NEAR(tau[1] - d.g[1], -(f.holdKp()[1] * 0.01 + f.holdKd()[1] * 0.1),
              1e-6 + lim.torque_rate / 300.0);
}

TEST_F(SafetyTest, TheHoldIsSizedOnEachJointsInertia) {
  // kp = w^2 I_j, kd = 2 w I_j (w = hold_omega, I_j = 1/(D^-1)_jj): critically damped on every
  // joint, so the sampled loop's kd T / I_j = 2 w T is the same small number (0.13 at 300 Hz,
  // 20 rad/s) on the heavy shoulder and on the 0.001 kg m^2 wrist; fixed gains tuned on the
  // shoulder would be far past the limit of 2 on the wrist.
  massMatrix(m, d, q);
  const VecJ I = effectiveJointInertia(d);
  f.setHoldInertia(I);
  const double w = lim.hold_omega;
  const Eigen::MatrixXd Minv = Eigen::MatrixXd(d.M).inverse();
  for (int j = 0; j < 6; ++j) {
    EXPECT_NEAR(I[j], 1.0 / Minv(j, j), 1e-9 * I[j]) << j;
    EXPECT_LE(I[j], d.M(j, j) * (1 + 1e-12)) << j;  // never more than the diagonal
    EXPECT_NEAR(f.holdKp()[j], w * w * I[j], 1e-9 * I[j]) << j;
    EXPECT_NEAR(f.holdKd()[j] / I[j] / 300.0, 2 * w / 300.0, 1e-12) << j;
  }
  EXPECT_GT(f.holdKp()[0] / f.holdKp()[5], 1000.0);  // the shoulder against 0.00093 kg m^2
}

// No silent fallback: a torque limit of the wrong size (it once became 100 N m on every joint), a
// joint speed list of the wrong size, a limit that is not a positive finite number are refused in
// configure with one line naming it, and the filter keeps what it had.
TEST_F(SafetyTest, ALimitThatDoesNotFitTheArmIsRefusedInConfigure) {
  struct Case {
    const char* what;
    void (*edit)(SafetyLimits&);
  };
  const Case cases[] = {
      {"safety torque limit: found 5 values; allowed 6 (one per joint)",
       [](SafetyLimits& l) { l.torque_limit = VecJ::Constant(5, 100); }},
      {"safety torque limit: found 0 values; allowed 6 (one per joint)",
       [](SafetyLimits& l) { l.torque_limit = VecJ(); }},
      {"safety torque limit of joint 3: found 0.000000; allowed a finite number > 0.000000",
       [](SafetyLimits& l) { l.torque_limit[2] = 0; }},
      {"safety joint speed limit: found 3 values; allowed 6 (one per joint)",
       [](SafetyLimits& l) { l.joint_speed = VecJ::Constant(3, 1.0); }},
      {"safety max_force: found nan; allowed a finite number > 0",
       [](SafetyLimits& l) { l.max_force = std::nan(""); }},
      {"safety max_turn: found -1.000000; allowed a finite number >= 0",
       [](SafetyLimits& l) { l.max_turn = -1; }},
      {"resolver timeout: found 0.000000; allowed a finite number > 0",
       [](SafetyLimits& l) { l.resolver_timeout_s = 0; }},
  };
  for (const Case& c : cases) {
    SafetyLimits bad = lim;
    c.edit(bad);
    EXPECT_EQ(f.configure(&m, bad, 1.0 / 300), c.what);
    EXPECT_EQ(f.limits().torque_limit, m.torque_limit) << c.what;  // unchanged
  }
  EXPECT_EQ(f.configure(&m, lim, 1.0 / 300), "");
  // Empty joint speeds are the documented default: the URDF's velocity limits.
  EXPECT_EQ(f.limits().joint_speed, m.velocity_limit);
}

}  // namespace
}  // namespace forcelab::control
