// The DD Arm II's own model checks: the tool merged into link 6, the start pose, the square
// Jacobian's inverse and Cartesian inertia, and the wrist singularity. The checks every arm shares
// (finite differences of forward kinematics and of potential energy, the Newton-Euler /
// composite-body identity, passivity of the Coriolis terms) run over every arm in
// test_model_principles.cpp. Every tolerance is argued where it is used.
#include <gtest/gtest.h>

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>
#include <Eigen/LU>
#include <Eigen/SVD>
#include <cmath>
#include <cstdio>
#include <numbers>
#include <random>

#include "common/ddarm_fixture.hpp"
#include "control/model/arm_model.hpp"

namespace forcelab::control {
namespace {

class ArmModelTest : public ::testing::Test {
 protected:
  ArmModel m = buildModel(testing::ddArmDescription());
  ArmData d = makeData(m);
  std::mt19937 rng{12345};
  /// J^-1 as a matrix, column by column through the cycle's solve (task frame = world here).
  static Mat6 inverseOf(const ArmData& dd) {
    Mat6 inv;
    for (int k = 0; k < 6; ++k) inv.col(k) = solveTaskTwist(dd, Vec6::Unit(k));
    return inv;
  }

  Vec6 randomQ() {
    std::uniform_real_distribution<double> u(-std::numbers::pi, std::numbers::pi);
    Vec6 q;
    for (int i = 0; i < 6; ++i) q[i] = u(rng);
    return q;
  }
  /// A random configuration well away from singularities (sigma_min of J > 0.05).
  Vec6 regularQ() {
    for (;;) {
      const Vec6 q = randomQ();
      fkj(m, d, q);
      const Mat6 J = d.J;
      if (Eigen::JacobiSVD<Mat6>(J).singularValues()[5] > 0.05) return q;
    }
  }
};

TEST_F(ArmModelTest, BuildModelMergesToolIntoLinkSix) {
  const ArmDescription desc = testing::ddArmDescription();
  // Link 6 carries its own mass (1.0 kg + 0.3 kg sensor puck, merged by the fixture) plus the
  // 0.57 kg end effector; nothing else is changed.
  EXPECT_DOUBLE_EQ(m.link[5].mass, desc.joints[5].inertial.mass + 0.57);
  for (int i = 0; i < 5; ++i) EXPECT_DOUBLE_EQ(m.link[i].mass, desc.joints[i].inertial.mass);
  // Centre of mass of the union: tool com is 0.1 + 0.041 m along link 6 x (sensor z = link6 x).
  const double m6 = desc.joints[5].inertial.mass;
  const double cx = (m6 * desc.joints[5].inertial.com.x() + 0.57 * 0.141) / (m6 + 0.57);
  EXPECT_NEAR(m.link[5].com.x(), cx, 1e-12);
  EXPECT_DOUBLE_EQ(m.tool_mass, 0.57);
  EXPECT_TRUE(m.tool_com_sensor.isApprox(Vec3(0, 0, 0.041)));
  // Tool point: 0.1 m flange + 0.1 m end effector along link 6 x.
  EXPECT_TRUE(m.link6_to_tool.translation().isApprox(Vec3(0.2, 0, 0), 1e-12));
  for (int i = 0; i < 6; ++i) EXPECT_DOUBLE_EQ(m.torque_limit[i], desc.joints[i].effort);
  // Merged inertia stays symmetric positive definite.
  const Mat3 I = m.link[5].inertia;
  EXPECT_TRUE(I.isApprox(I.transpose(), 1e-12));
  EXPECT_GT(Eigen::SelfAdjointEigenSolver<Mat3>(I).eigenvalues().minCoeff(), 0.0);
}

TEST_F(ArmModelTest, StartPosePutsToolTipAboveTableHeadingDown) {
  forwardKinematics(m, d, testing::ddArmQ0());
  // q0 is rounded to 1e-4 rad per joint; with lever arms up to 1.2 m that moves the tip by at
  // most ~3 * 1e-4 * 1.2 = 4e-4 m and tilts it by at most ~3e-4 rad: 1e-3 m / 1e-3 rad bounds.
  EXPECT_NEAR((d.tool_pose.translation() - Vec3(0.9, 0, 0.35)).norm(), 0.0, 1e-3);
  const Vec3 approach = d.tool_pose.linear().col(2);
  EXPECT_LT(std::acos(std::min(1.0, approach.dot(-Vec3::UnitZ()))), 1e-3);
  // Sensor 0.1 m above the tip along the approach axis.
  EXPECT_NEAR(
      (d.sensor_pose.translation() - d.tool_pose.translation() - 0.1 * Vec3::UnitZ()).norm(), 0.0,
      1e-3);
}

TEST_F(ArmModelTest, InverseJacobianAndCartesianInertia) {
  for (int trial = 0; trial < 5; ++trial) {
    const Vec6 q = regularQ();
    fkjij(m, d, q, Mat3::Identity());
    EXPECT_FALSE(d.singular);
    const Mat6 J = d.J;
    EXPECT_LT((inverseOf(d) * J - Mat6::Identity()).cwiseAbs().maxCoeff(), 1e-10);
    massMatrix(m, d);
    cartesianInertia(d);
    const Mat6 M = d.M;
    const Mat6 L = (J * M.inverse() * J.transpose()).inverse();
    // cond(J) < 1e3 here (sigma_min > 0.05), cond(M) ~ 1e3: relative error ~ 1e-10 at most.
    EXPECT_LT((d.Lambda - L).norm() / L.norm(), 1e-8);
    // The singularity measure is the reciprocal condition number of J J^T: between the exact
    // (sigma_min / sigma_max)^2 and a factor of 6 below it (Eigen's 1-norm estimate).
    const Vec6 sv = Eigen::JacobiSVD<Mat6>(J).singularValues();
    const double exact = std::pow(sv[5] / sv[0], 2);
    EXPECT_LE(d.rcond, exact * 1.0001);
    EXPECT_GE(d.rcond, exact / 36);
  }
}

TEST_F(ArmModelTest, WristSingularityGivesFiniteDampedInverse) {
  Vec6 q = testing::ddArmQ0();
  q[4] = 0.0;  // axes 4 and 6 line up: rank 5
  fkjij(m, d, q, Mat3::Identity());
  EXPECT_TRUE(d.singular);
  EXPECT_LT(d.rcond, 1e-16);  // exactly rank deficient up to rounding
  const Mat6 inv = inverseOf(d);
  EXPECT_TRUE(inv.allFinite());
  // Damped least squares J^T (J J^T + lambda^2 I)^-1 bounds every gain by 1 / (2 lambda).
  const Mat6 J = d.J;
  const double lambda2 = kSingularRcond * std::max((J * J.transpose()).diagonal().maxCoeff(), 1.0);
  EXPECT_LE(Eigen::JacobiSVD<Mat6>(inv).singularValues()[0],
            1.0 / (2 * std::sqrt(lambda2)) * (1 + 1e-6));
  // The damped inverse still inverts the directions that remain: J Jinv J ~ J.
  EXPECT_LT((J * inv * J - J).cwiseAbs().maxCoeff(), 1e-3);
  massMatrix(m, d);
  cartesianInertia(d);
  EXPECT_TRUE(d.Lambda.allFinite());
  gravity(m, d);
  EXPECT_TRUE(d.g.allFinite());
  // Non-finite input never produces NaN output.
  d.J(2, 3) = std::nan("");
  factorTaskJacobian(d, Mat3::Identity());
  EXPECT_TRUE(d.singular);
  EXPECT_TRUE(inverseOf(d).allFinite());
}

TEST_F(ArmModelTest, SingularityMeasureFallsWithTheWristAngleAndTripsOnlyNearIt) {
  // Bending the wrist (q5) towards 0 aligns axes 4 and 6: sigma_min falls like |q5|, the measure
  // like q5^2 (a clear, monotone warning), and the threshold trips only within about 1e-3 rad.
  Vec6 q = testing::ddArmQ0();
  double prev = 2;
  double trip = -1;
  for (double q5 = 0.5; q5 > 1e-6; q5 *= 0.8) {
    q[4] = q5;
    fkjij(m, d, q, Mat3::Identity());
    EXPECT_LT(d.rcond, prev) << q5;
    prev = d.rcond;
    if (d.singular && trip < 0) trip = q5;
  }
  EXPECT_GT(trip, 1e-5);
  EXPECT_LT(trip, 3e-3);
  std::printf("wrist singularity: rcond trips below %g at |q5| = %.2e rad\n", kSingularRcond, trip);
}

}  // namespace
}  // namespace forcelab::control
