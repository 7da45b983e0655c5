// The controller's model on every arm, against first principles, one test per property run over
// the arms (TEST_P): the six-joint DD Arm II (the fixture description), the shipped seven-joint
// Panda and the awkward seven-joint arm (products of inertia, rotated inertial frames, oblique
// axes, a heavy fixed link between joints, side branches, rotated sensor and tool frames), the
// last two through the real URDF loader. The redundant arms' own checks (the dynamically
// consistent inverse's null space and both null-space projectors) run on the seven-joint arms.
// test_arm_model.cpp holds the DD Arm II's own (its tool merge, start pose, square Jacobian's
// inverse and wrist singularity).
//
// Central differences: truncation error ~ h^2/6 |f'''| and rounding ~ eps |f| / h. With
// |f''|, |f'''| of order 1..10 for a 1.2 m arm and h = 1e-5, truncation ~ 2e-10 and rounding
// ~ 1e-11 (kinematics) / 1e-9 (dynamics, |tau| ~ 100 N m): 1e-7 relative tolerances leave a
// margin of 100 while any wrong sign, axis or lever arm shows up at the 1e-2 level.
#include <gtest/gtest.h>

#include <Eigen/Cholesky>
#include <Eigen/Dense>
#include <cmath>
#include <numbers>
#include <random>

#include "common/arms.hpp"
#include "common/ddarm_fixture.hpp"
#include "control/model/arm_model.hpp"
#include "control/strategies/posture.hpp"

namespace forcelab::control {
namespace {

constexpr double kH = 1e-5;
using MatX = Eigen::MatrixXd;
using VecX = Eigen::VectorXd;

/// The arm named by the parameter: "dd_arm2" (the fixture description), "awkward", or a shipped
/// URDF's name.
ArmDescription armNamed(const std::string& name) {
  if (name == "dd_arm2") return testing::ddArmDescription();
  if (name == "awkward") return testing::awkwardArm();
  return testing::shippedArm(name);
}

struct ArmModelOf : ::testing::TestWithParam<const char*> {
  ArmModel m;
  ArmData d;
  std::mt19937 rng{4242};

  void SetUp() override {
    m = buildModel(armNamed(GetParam()));
    ASSERT_GE(m.nj, 6);
    d = makeData(m);
  }
  VecJ randomQ(double scale = 2.5) {
    std::uniform_real_distribution<double> u(-scale, scale);
    VecJ q(m.nj);
    for (int i = 0; i < m.nj; ++i) q[i] = u(rng);
    return q;
  }
  Iso3 toolPose(const VecJ& q) {
    ArmData t = makeData(m);
    forwardKinematics(m, t, q);
    return t.tool_pose;
  }
  MatX jacobian(const VecJ& q) {
    ArmData t = makeData(m);
    fkj(m, t, q);
    return t.J;
  }
  MatX massAt(const VecJ& q) {
    ArmData t = makeData(m);
    massMatrix(m, t, q);
    return t.M;
  }
  double potential(const VecJ& q) {
    ArmData t = makeData(m);
    forwardKinematics(m, t, q);
    double V = 0;
    for (int i = 0; i < m.nj; ++i)
      V -= m.link[i].mass * m.gravity.dot(t.link_pose[i] * m.link[i].com);
    return V;
  }
  /// A configuration with sigma_min(J) > 0.05 (away from singularities), task frame = world.
  VecJ regularQ() {
    for (;;) {
      const VecJ q = randomQ();
      fkjij(m, d, q, Mat3::Identity());
      if (Eigen::JacobiSVD<MatX>(MatX(d.J)).singularValues()[5] > 0.05) return q;
    }
  }
};

/// The redundant arms (more joints than task axes): their null space.
struct RedundantArm : ArmModelOf {
  void SetUp() override {
    ArmModelOf::SetUp();
    ASSERT_GT(m.nj, 6);
  }
};

TEST_P(ArmModelOf, JacobianMatchesFiniteDifferencesOfForwardKinematics) {
  for (int trial = 0; trial < 5; ++trial) {
    const VecJ q = randomQ();
    const MatX J = jacobian(q);
    MatX Jfd(6, m.nj);
    for (int i = 0; i < m.nj; ++i) {
      VecJ dq = VecJ::Zero(m.nj);
      dq[i] = kH;
      const Iso3 Tp = toolPose(q + dq), Tm = toolPose(q - dq);
      Jfd.block<3, 1>(0, i) = (Tp.translation() - Tm.translation()) / (2 * kH);
      const Eigen::AngleAxisd aa(Mat3(Tp.linear() * Tm.linear().transpose()));
      Jfd.block<3, 1>(3, i) = aa.axis() * aa.angle() / (2 * kH);
    }
    EXPECT_LT((J - Jfd).cwiseAbs().maxCoeff(), 1e-7) << "q = " << q.transpose();
  }
}

TEST_P(ArmModelOf, GravityIsGradientOfPotentialEnergyAndTheStaticNewtonEuler) {
  for (int trial = 0; trial < 5; ++trial) {
    const VecJ q = randomQ();
    gravity(m, d, q);
    VecJ gfd(m.nj);
    for (int i = 0; i < m.nj; ++i) {
      VecJ dq = VecJ::Zero(m.nj);
      dq[i] = kH;
      gfd[i] = (potential(q + dq) - potential(q - dq)) / (2 * kH);
    }
    EXPECT_LT((d.g - gfd).cwiseAbs().maxCoeff(), 1e-6) << "q = " << q.transpose();
    rnea(m, d, q, VecJ::Zero(m.nj), VecJ::Zero(m.nj), true);
    EXPECT_LT((d.tau - d.g).cwiseAbs().maxCoeff(), 1e-10);
  }
  // Without gravity there is nothing to hold.
  ArmModel m0 = m;
  m0.gravity.setZero();
  gravity(m0, d, randomQ());
  EXPECT_EQ(d.g.cwiseAbs().maxCoeff(), 0.0);
}

TEST_P(ArmModelOf, MassMatrixIsSymmetricPositiveDefiniteAndMatchesRnea) {
  for (int trial = 0; trial < 5; ++trial) {
    const VecJ q = randomQ();
    massMatrix(m, d, q);
    const MatX M = d.M;
    EXPECT_LT((M - M.transpose()).cwiseAbs().maxCoeff(), 1e-12);
    EXPECT_EQ(Eigen::LLT<MatX>(M).info(), Eigen::Success);
    EXPECT_GT(Eigen::SelfAdjointEigenSolver<MatX>(M).eigenvalues().minCoeff(), 0.0);
    // CRBA and RNEA are different recursions of the same physics: agreement to rounding
    // (|M qdd| ~ 10 N m, 1e-10 absolute is ~1e5 eps).
    std::uniform_real_distribution<double> u(-5, 5);
    for (int k = 0; k < 3; ++k) {
      VecJ qdd(m.nj);
      for (int i = 0; i < m.nj; ++i) qdd[i] = u(rng);
      rnea(m, d, q, VecJ::Zero(m.nj), qdd, false);
      EXPECT_LT((VecX(d.tau) - M * VecX(qdd)).cwiseAbs().maxCoeff(), 1e-10);
    }
  }
}

TEST_P(ArmModelOf, CoriolisTermsArePassiveAndJdotQdotIsTheJacobiansDerivative) {
  std::uniform_real_distribution<double> u(-2, 2);
  for (int trial = 0; trial < 5; ++trial) {
    const VecJ q = randomQ();
    VecJ qd(m.nj);
    for (int i = 0; i < m.nj; ++i) qd[i] = u(rng);
    rnea(m, d, q, qd, VecJ::Zero(m.nj), false);
    const MatX Mdot = (massAt(q + kH * qd) - massAt(q - kH * qd)) / (2 * kH);
    EXPECT_NEAR(qd.dot(d.tau), 0.5 * VecX(qd).dot(Mdot * VecX(qd)), 1e-6);
    EXPECT_GT(d.tau.norm(), 1e-3);
    jdotQdot(m, d, q, qd);
    const MatX Jdot = (jacobian(q + kH * qd) - jacobian(q - kH * qd)) / (2 * kH);
    EXPECT_LT((VecX(d.jdot_qdot) - Jdot * VecX(qd)).cwiseAbs().maxCoeff(), 1e-7);
  }
}

TEST_P(RedundantArm, CartesianInertiaAndTheDynamicallyConsistentInverse) {
  std::uniform_real_distribution<double> u(-3, 3);
  for (int trial = 0; trial < 5; ++trial) {
    regularQ();
    ASSERT_FALSE(d.singular);
    massMatrix(m, d);
    cartesianInertia(d);
    const MatX J = d.Jt, M = d.M;
    const MatX Minv = M.inverse();
    const MatX L = (J * Minv * J.transpose()).inverse();
    // cond(J) < 40 here, cond(M) up to ~1e3: relative agreement to 1e-8 at worst.
    EXPECT_LT((MatX(d.Lambda) - L).norm() / L.norm(), 1e-8);
    Vec6 v;
    VecJ u0(m.nj);
    for (int i = 0; i < 6; ++i) v[i] = u(rng);
    for (int i = 0; i < m.nj; ++i) u0[i] = u(rng);
    const VecJ a0 = solveTaskAccel(d, v, VecJ::Zero(m.nj));
    const VecJ a = solveTaskAccel(d, v, u0);
    // The task gets exactly v, whatever u0 (|v| ~ 5: 1e-9 absolute).
    EXPECT_LT((J * VecX(a) - VecX(v)).cwiseAbs().maxCoeff(), 1e-9);
    EXPECT_LT((J * VecX(a0) - VecX(v)).cwiseAbs().maxCoeff(), 1e-9);
    // J# = M^-1 J^T Lambda: the minimum-kinetic-energy solution (no solution of J u = v has less
    // u^T M u), and u0's part N u0 produces no task force: J#^T M N u0 = Lambda J N u0 = 0.
    const MatX Jsharp = Minv * J.transpose() * L;
    EXPECT_LT((VecX(a0) - Jsharp * VecX(v)).cwiseAbs().maxCoeff(), 1e-8);
    const VecX pinv = J.transpose() * (J * J.transpose()).ldlt().solve(VecX(v));
    EXPECT_LE(VecX(a0).dot(M * VecX(a0)), pinv.dot(M * pinv) * (1 + 1e-12));
    const VecX Nu0 = VecX(a) - VecX(a0);
    EXPECT_GT(Nu0.norm(), 1e-3);  // the null space is not empty: 7 joints, 6 axes
    EXPECT_LT((Jsharp.transpose() * M * Nu0).norm(), 1e-9 * (1 + (M * Nu0).norm()));
    EXPECT_LT((J * Nu0).norm(), 1e-9);
  }
}

TEST_P(RedundantArm, KinematicProjectorLeavesNoStaticTaskWrench) {
  // tau += (I - J^T (J J^T)^-1 J) tau_0: at rest no contact wrench can balance the added torque,
  // so the pressed force is what the law commands (the projection's statics, posture.hpp).
  std::uniform_real_distribution<double> u(-10, 10);
  for (int trial = 0; trial < 5; ++trial) {
    regularQ();
    VecJ tau0(m.nj);
    for (int i = 0; i < m.nj; ++i) tau0[i] = u(rng);
    VecJ tau = VecJ::Zero(m.nj);
    addPostureTorque(d, tau0, tau);
    EXPECT_LT(taskWrenchFor(d, tau).norm(), 1e-9 * tau0.norm());
    EXPECT_GT(tau.norm(), 1e-3 * tau0.norm());  // something is left: the null space
    // Idempotent: projecting again changes nothing.
    VecJ again = VecJ::Zero(m.nj);
    addPostureTorque(d, tau, again);
    EXPECT_LT((again - tau).norm(), 1e-9 * tau0.norm());
  }
}

TEST_P(ArmModelOf, EffectiveJointInertiaIsTheInverseOfTheInverseDiagonal) {
  for (int trial = 0; trial < 3; ++trial) {
    massMatrix(m, d, randomQ());
    const VecJ I = effectiveJointInertia(d);
    const MatX Minv = MatX(d.M).inverse();
    for (int j = 0; j < m.nj; ++j) {
      EXPECT_NEAR(I[j], 1.0 / Minv(j, j), 1e-9 * I[j]);
      EXPECT_LE(I[j], d.M(j, j) * (1 + 1e-12));
      EXPECT_GT(I[j], 0.0);
    }
    // The Jacobi bound: K D^-1 for K = diag(I) has eigenvalues at most the joint count.
    const VecX s = VecX(I).cwiseSqrt();
    const MatX S = s.asDiagonal() * Minv * s.asDiagonal();
    EXPECT_LE(Eigen::SelfAdjointEigenSolver<MatX>(S).eigenvalues().maxCoeff(), m.nj * (1 + 1e-9));
  }
}

const auto kName = [](const auto& p) { return std::string(p.param); };
INSTANTIATE_TEST_SUITE_P(EveryArm, ArmModelOf, ::testing::Values("dd_arm2", "panda", "awkward"),
                         kName);
INSTANTIATE_TEST_SUITE_P(SevenJoints, RedundantArm, ::testing::Values("panda", "awkward"), kName);

TEST(PandaModel, StartPosePutsTheToolOverTheTablePointingDown) {
  const ArmModel m = buildModel(testing::shippedArm("panda"));
  ArmData d = makeData(m);
  forwardKinematics(m, d, testing::pandaQ0());
  // q0 rounded to 1e-4 rad: within 1 mm and 1 mrad of (0.4, 0, 0.35), approach straight down.
  EXPECT_LT((d.tool_pose.translation() - Vec3(0.4, 0, 0.35)).norm(), 1e-3);
  EXPECT_LT(std::acos(std::min(1.0, d.tool_pose.linear().col(2).dot(-Vec3::UnitZ()))), 1e-3);
  // The sensor frame is the flange's, 30 mm out and turned -45 degrees about the flange axis; the
  // tool point 0.1 m beyond it.
  EXPECT_NEAR((d.sensor_pose.translation() - d.tool_pose.translation()).norm(), 0.1, 1e-12);
  EXPECT_NEAR(m.tool_mass, 0.25, 1e-12);
  // The loader's merge: link 7 carries its 0.735522 kg, the 0.15 kg sensor body, and (in the
  // model) the 0.25 kg end effector.
  EXPECT_NEAR(m.link[6].mass, 0.735522 + 0.15 + 0.25, 1e-12);
}

}  // namespace
}  // namespace forcelab::control
