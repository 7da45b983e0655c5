// The hold at a safety stop (control/stack/stop_hold.hpp) on the DD Arm II model: each reason's
// reaction, entered from the load the arm had, the joint PD sized on each joint's inertia, the
// brake before a speed stop's hold, and the unload's choice of axis. The hold in the whole program,
// on real Bullet with both arms and every strategy family, is tests/app/test_stop_hold.cpp.
#include <gtest/gtest.h>

#include <Eigen/LU>

#include "common/ddarm_fixture.hpp"
#include "control/model/arm_model.hpp"
#include "control/stack/safety_filter.hpp"
#include "control/stack/stop_hold.hpp"

namespace forcelab::control {
namespace {

struct HoldTest : ::testing::Test {
  ArmModel m = buildModel(testing::ddArmDescription());
  ArmData d = makeData(m);
  CycleState s;
  StopHold h;
  HoldConfig cfg;
  void SetUp() override {
    h.configure(m, 1.0 / 300, cfg);
    s.model = &m;
    s.dt = 1.0 / 300;
    at(testing::ddArmQ0(), Vec6::Zero());
    s.tau_last = d.g;
    massMatrix(m, d);
    h.setInertia(effectiveJointInertia(d));
  }
  /// The cycle's state and kinematics at q, moving at qd.
  void at(const VecJ& q, const VecJ& qd) {
    s.q = q;
    s.qd = qd;
    fkj(m, d, q);
    factorTaskJacobian(d, Mat3::Identity(), kAllAxes);
    gravity(m, d, q);
    s.pose = d.tool_pose;
  }
};

// kp = w^2 I_j, kd = 2 w I_j (w = omega, I_j = 1/(D^-1)_jj): critically damped on every joint, so
// the sampled loop's kd T / I_j = 2 w T is the same small number (0.13 at 300 Hz, 20 rad/s) on
// the heavy shoulder and on the 0.001 kg m^2 wrist; fixed gains tuned on the shoulder would be far
// past the limit of 2 on the wrist.
TEST_F(HoldTest, TheHoldIsSizedOnEachJointsInertia) {
  const VecJ I = effectiveJointInertia(d);
  const double w = cfg.omega;
  const Eigen::MatrixXd Minv = Eigen::MatrixXd(d.M).inverse();
  for (int j = 0; j < 6; ++j) {
    EXPECT_NEAR(I[j], 1.0 / Minv(j, j), 1e-9 * I[j]) << j;
    EXPECT_LE(I[j], d.M(j, j) * (1 + 1e-12)) << j;  // never more than the diagonal
    EXPECT_NEAR(h.kp()[j], w * w * I[j], 1e-9 * I[j]) << j;
    EXPECT_NEAR(h.kd()[j] / I[j] / 300.0, 2 * w / 300.0, 1e-12) << j;
  }
  EXPECT_GT(h.kp()[0] / h.kp()[5], 1000.0);  // the shoulder against 0.00093 kg m^2
}

// Each reason's reaction: a resolver stop holds the load alone (its readings are stale), force
// and speed limits brake, unload and hold, the others hold the pose and the load.
TEST_F(HoldTest, EachReasonHasItsReaction) {
  EXPECT_EQ(stopReaction(SafetyReason::kResolverWatchdog), StopReaction::kHoldBlind);
  for (SafetyReason r : {SafetyReason::kForceLimit, SafetyReason::kSpeedLimit,
                         SafetyReason::kTurnLimit, SafetyReason::kJointSpeed})
    EXPECT_EQ(stopReaction(r), StopReaction::kBrakeUnload) << safetyReasonName(r);
  for (SafetyReason r :
       {SafetyReason::kOperator, SafetyReason::kWatchdog, SafetyReason::kSensorWatchdog,
        SafetyReason::kNonFinite, SafetyReason::kSingularity})
    EXPECT_EQ(stopReaction(r), StopReaction::kHold) << safetyReasonName(r);
}

// Every hold starts from the load: the torque sent last (here gravity and a 2.5 N m press on
// joint 2), not gravity alone. The pose hold then pushes back on a sagging, moving joint with its
// PD, and gravity's change as the arm moves is added to the load.
TEST_F(HoldTest, AStopHoldsThePoseAndTheLoad) {
  s.tau_last[1] += 2.5;
  const VecJ load = s.tau_last, g0 = d.g;
  h.enter(SafetyReason::kOperator, s, d, true);
  VecJ tau;
  h.update(s, d, true, tau);
  EXPECT_LT((tau - load).norm(), 1e-12) << (tau - load).transpose();  // bumpless
  VecJ q = s.q, qd = VecJ::Zero(6);
  q[1] += 0.01;
  qd[1] = 0.1;
  at(q, qd);
  h.update(s, d, true, tau);
  const double pd = tau[1] - load[1] - (d.g[1] - g0[1]);
  EXPECT_LT(pd, 0.0);  // restoring, towards the pose at the stop
  EXPECT_NEAR(pd, -(h.kp()[1] * 0.01 + h.kd()[1] * 0.1), 1e-9);
}

// The blind hold (resolver watchdog): frozen readings 0.05 rad away from anything, moving: the
// load alone, with no PD and no gravity correction on angles that are stale.
TEST_F(HoldTest, TheResolverStopHoldsTheLoadAlone) {
  s.tau_last[2] += 1.0;
  const VecJ load = s.tau_last;
  h.enter(SafetyReason::kResolverWatchdog, s, d, true);
  VecJ q = s.q, qd = VecJ::Zero(6);
  q[2] += 0.05;
  qd[2] = 1;
  at(q, qd);
  VecJ tau;
  h.update(s, d, true, tau);
  EXPECT_EQ(tau, load);
}

// A speed stop brakes before it holds: for brake_periods / w the PD has no stiffness (a joint
// moving at 0.5 rad/s is damped, not pulled back to where the limit tripped), then the pose where
// it came to rest is latched and held.
TEST_F(HoldTest, ASpeedStopBrakesThenHoldsWhereTheArmCameToRest) {
  const VecJ q0 = s.q;
  VecJ qd = VecJ::Zero(6);
  qd[0] = 0.5;
  at(q0, qd);
  h.enter(SafetyReason::kSpeedLimit, s, d, true);
  EXPECT_TRUE(h.braking());
  EXPECT_EQ(h.unloadAxis(), -1);  // no force to unload
  const int brake_cycles = static_cast<int>(cfg.brake_periods / cfg.omega * 300);
  VecJ tau;
  for (int k = 1; k < brake_cycles; ++k) {
    VecJ q = q0;
    q[0] += 0.5 * k / 300.0;  // still moving
    at(q, qd);
    h.update(s, d, true, tau);
    ASSERT_TRUE(h.braking()) << k;
    // Joint 1's axis is vertical (no gravity torque): the load and the damping alone.
    EXPECT_NEAR(tau[0] - s.tau_last[0], -h.kd()[0] * 0.5, 1e-9) << k;
  }
  VecJ q = q0;
  q[0] += 0.1;
  at(q, VecJ::Zero(6));
  for (int k = 0; k < 3; ++k) h.update(s, d, true, tau);
  EXPECT_FALSE(h.braking());
  EXPECT_NEAR(h.setPoint()[0], q0[0] + 0.1, 1e-12);
}

// The unload's axis is the task axis (x, y, z) that carried most of the measured force at the
// stop, when that force exceeds unload_force and the sensor is fresh; a dead sensor, a light
// force or a stop that is not a force or speed stop unloads nothing.
TEST_F(HoldTest, TheUnloadTakesTheAxisOfTheForce) {
  s.sig.mez_forc << 3, -40, 150, 0.1, 0.2, 0;
  h.enter(SafetyReason::kForceLimit, s, d, true);
  EXPECT_EQ(h.unloadAxis(), 2);
  EXPECT_DOUBLE_EQ(h.unloadTarget(), 150);
  s.sig.mez_forc << -60, 5, 1, 0, 0, 0;
  h.enter(SafetyReason::kSpeedLimit, s, d, true);
  EXPECT_EQ(h.unloadAxis(), 0);
  h.enter(SafetyReason::kSpeedLimit, s, d, false);
  EXPECT_EQ(h.unloadAxis(), -1);
  s.sig.mez_forc << 0, 0, 0.5 * cfg.unload_force, 0, 0, 0;
  h.enter(SafetyReason::kForceLimit, s, d, true);
  EXPECT_EQ(h.unloadAxis(), -1);
  s.sig.mez_forc << 0, 0, 150, 0, 0, 0;
  h.enter(SafetyReason::kOperator, s, d, true);
  EXPECT_EQ(h.unloadAxis(), -1);
}

}  // namespace
}  // namespace forcelab::control
