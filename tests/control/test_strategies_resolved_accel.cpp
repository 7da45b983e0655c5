// Resolved acceleration control (paper eq. 26 with 15 and 13) and its artificial repulsive force
// around an obstacle (section 4.3, Khatib 1986).
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "control/strategies/resolved_accel.hpp"
#include "control/strategies/strategy.hpp"
#include "strategy_fixture.hpp"

namespace forcelab::testing {
namespace {

using control::ParamValues;
using control::ResolvedAccel;
using control::StrategyInfo;

/// The obstacle gain: its centre and radius, the four values its gains table gives it.
VecJ obstacleAt(const Vec3& c, double r) {
  VecJ o(4);
  o.head<3>() = c;
  o[3] = r;
  return o;
}

TEST(ResolvedAccel, ZeroErrorsAwayFromTheObstacleCommandGravity) {
  StrategyBench b;
  auto st = b.make("resolved_accel");  // default obstacle 8 cm beyond its 5 cm influence
  st->reset(b.s, b.d);
  VecJ tau;
  st->update(b.s, b.d, tau);
  EXPECT_LT((tau - b.gravityTorque()).norm(), 1e-9);
}

TEST(ResolvedAccel, CommandedAccelerationIsEq26PlusTheRepulsion) {
  StrategyBench b;
  std::mt19937 rng(4);
  std::uniform_real_distribution<double> u(-1, 1);
  const Vec3 centre = b.s.pose.translation() + Vec3(0.03, 0.01, 0);
  auto st = b.make("resolved_accel", [&](const StrategyInfo& i, ParamValues& p) {
    setParam(i, p, "obstacle", obstacleAt(centre, 0.01));
  });
  Vec6 qd, dxd, dx;
  for (int i = 0; i < 6; ++i) {
    qd[i] = 0.5 * u(rng);
    dxd[i] = 0.1 * u(rng);
    dx[i] = 0.01 * u(rng);
  }
  b.setJoints(ddArmQ0(), qd);
  b.holdCommands();
  b.s.xd_c = b.s.sig.mez_xvel + dxd;
  b.s.pose_c.translation() += dx.head<3>();
  b.s.pose_c.linear() = control::expRotation(dx.tail<3>()) * b.s.pose.linear();
  b.s.xdd_c = (Vec6() << 0.5, -0.2, 0.1, 0, 0.3, 0).finished();
  st->reset(b.s, b.d);
  VecJ tau;
  st->update(b.s, b.d, tau);
  const Vec6 xdd = b.taskAcceleration(b.forwardDynamics(tau));
  const auto* ra = dynamic_cast<const ResolvedAccel*>(st.get());
  ASSERT_NE(ra, nullptr);
  double rho = 0;
  const Vec3 a_rep = ra->repulsion(b.s.pose.translation(), &rho);
  // Khatib's force by hand: rho = |p - c| - r, F = eta (1/rho - 1/rho0) / rho^2 along p - c, on
  // the default M = 10 kg, eta = 1.2e-4 N m^3, rho0 = 0.05 m.
  const Vec3 d = b.s.pose.translation() - centre;
  const double rh = d.norm() - 0.01;
  const double F = 1.2e-4 * (1 / rh - 1 / 0.05) / (rh * rh);
  EXPECT_NEAR(rho, rh, 1e-12);
  EXPECT_LT((a_rep - F / 10 * d.normalized()).norm(), 1e-9 * (1 + F));
  EXPECT_GT(a_rep.norm(), 0.1);  // this test point is inside the influence region
  Vec6 expect = b.s.xdd_c + 20 * dxd + 100 * control::poseError(b.s.pose_c, b.s.pose);
  expect.head<3>() += a_rep;
  EXPECT_LT((xdd - expect).norm(), 1e-7 * (1 + expect.norm()));
}

TEST(ResolvedAccel, RepulsionIsZeroOutsideFiniteEverywhereAndCapped) {
  StrategyBench b;
  auto st = b.make("resolved_accel", [&](const StrategyInfo& i, ParamValues& p) {
    setParam(i, p, "obstacle", obstacleAt(Vec3::Zero(), 0.02));
  });
  const auto* ra = dynamic_cast<const ResolvedAccel*>(st.get());
  ASSERT_NE(ra, nullptr);
  EXPECT_EQ(ra->repulsion(Vec3(0.0701, 0, 0)).norm(), 0.0);  // rho = 5.01 cm > rho0
  EXPECT_GT(ra->repulsion(Vec3(0.0699, 0, 0)).x(), 0.0);     // just inside: pushes away (+x)
  for (const Vec3& p : {Vec3(0, 0, 0), Vec3(0.02, 0, 0), Vec3(0, 0.005, 0)}) {
    const Vec3 a = ra->repulsion(p);
    EXPECT_TRUE(a.allFinite());
    EXPECT_LE(a.norm(), ResolvedAccel::kMaxRepulsion * (1 + 1e-12));
  }
  EXPECT_LT(ra->repulsion(Vec3::Zero()).z(), 0.0);  // at the centre: away from the surface (-z)
}

// The tool's commanded path runs straight through a sphere; the repulsion must keep it outside.
// Model plant, control at 300 Hz. Returns the smallest distance of the tool from the sphere's
// surface.
double passObstacle(double eta) {
  StrategyBench b;
  const Vec3 p0 = b.s.pose.translation();
  const double r = 0.02;
  // The path runs along task y (the arm has reach there); the sphere is 10 cm ahead and 1 cm off
  // the path, so the path cuts through it.
  const Vec3 centre = p0 + Vec3(0.01, 0.10, 0);
  auto st = b.make("resolved_accel", [&](const StrategyInfo& i, ParamValues& p) {
    setParam(i, p, "obstacle", obstacleAt(centre, r));
    setParam(i, p, "eta", eta);
  });
  st->reset(b.s, b.d);
  const Iso3 start = b.s.pose;
  double min_rho = 1e9;
  const double v = 0.1;  // m/s along task y, 2 s: 20 cm, well past the sphere
  for (int c = 0; c < 600; ++c) {
    const double t = c * b.s.dt;
    b.s.pose_c = start;
    b.s.pose_c.translation().y() += v * t;
    b.s.xd_c.setZero();
    b.s.xd_c[1] = v;
    VecJ tau;
    st->update(b.s, b.d, tau);
    for (int k = 0; k < 10; ++k) b.plantStep(tau, b.s.dt / 10);
    min_rho = std::min(min_rho, (b.s.pose.translation() - centre).norm() - r);
  }
  // It also gets back onto the path afterwards: within 5 mm of the command at the end.
  EXPECT_LT((b.s.pose.translation() - b.s.pose_c.translation()).norm(), 5e-3);
  return min_rho;
}

TEST(ResolvedAccel, ToolKeepsItsDistanceFromTheObstacle) {
  // Without the potential, the tool tracks the line, which passes 1 cm from the centre of a 2 cm
  // sphere: it goes 1 cm deep into it.
  EXPECT_LT(passObstacle(0.0), -0.009);
  // With the default eta the repulsion balances the tracking error Kp e (e a few cm, a few m/s^2)
  // at rho ~ 1-2 cm (see the eta spec); the tool must stay clear by at least 5 mm.
  EXPECT_GT(passObstacle(1.2e-4), 5e-3);
}

}  // namespace
}  // namespace forcelab::testing
