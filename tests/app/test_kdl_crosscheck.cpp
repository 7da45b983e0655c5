// forcelab's arm model against an independent implementation: Orocos KDL (Debian's
// liborocos-kdl-dev), whose tree is built here from urdfdom's parse of the same file, without ROS
// and without forcelab's loader. KDL keeps every link as its own segment (fixed joints, side
// branches, a held finger joint at zero) and does its own Newton-Euler recursion and frame
// algebra, so agreement checks forcelab's whole path: the loader's merging of fixed links and
// side branches (control::merged, rotated inertias, parallel axes), the model's kinematics,
// Jacobian, inverse dynamics, gravity and mass matrix. Run on the shipped arms and on the awkward
// one (products of inertia, rotated inertial frames, oblique axes, a heavy fixed link between
// joints, rotated sensor and tool frames): the DD Arm II's axis-aligned inertias alone would let a
// transposed inertia rotation pass.
#include <gtest/gtest.h>

#include <fstream>
#include <kdl/jacobian.hpp>
#include <kdl/jntarray.hpp>
#include <kdl/treefksolverpos_recursive.hpp>
#include <kdl/treeidsolver_recursive_newton_euler.hpp>
#include <kdl/treejnttojacsolver.hpp>
#include <map>
#include <random>
#include <sstream>

#include "common/arms.hpp"
#include "common/kdl_tree.hpp"
#include "control/model/arm_model.hpp"

namespace forcelab {
namespace {

using control::Iso3;
using control::Vec3;
using control::VecJ;
using testing::Kdl;
using testing::kdlTree;

std::string readFile(const std::string& path) {
  std::ifstream f(path);
  std::stringstream ss;
  ss << f.rdbuf();
  return ss.str();
}

Iso3 iso(const KDL::Frame& F) {
  Iso3 T = Iso3::Identity();
  for (int r = 0; r < 3; ++r) {
    T.translation()[r] = F.p(r);
    for (int c = 0; c < 3; ++c) T.linear()(r, c) = F.M(r, c);
  }
  return T;
}

struct CrossCheck : ::testing::TestWithParam<const char*> {};

TEST_P(CrossCheck, KinematicsJacobianAndDynamicsAgreeWithKdl) {
  const std::string name = GetParam();
  const std::string xml =
      name == "awkward" ? testing::awkwardArmUrdf() : readFile(testing::armPath(name));
  const control::ArmDescription desc =
      name == "awkward" ? testing::awkwardArm() : testing::shippedArm(name);
  const control::ArmModel m = control::buildModel(desc);
  control::ArmData d = control::makeData(m);
  Kdl k = kdlTree(xml);
  ASSERT_TRUE(k.ok) << "KDL refused " << name;
  const int nq = static_cast<int>(k.tree.getNrOfJoints());
  ASSERT_GE(nq, m.nj);
  std::vector<int> col(static_cast<std::size_t>(m.nj));
  for (int i = 0; i < m.nj; ++i) {
    const auto it = k.qnr.find(desc.joints[static_cast<std::size_t>(i)].child_link);
    ASSERT_NE(it, k.qnr.end()) << desc.joints[static_cast<std::size_t>(i)].child_link;
    col[static_cast<std::size_t>(i)] = it->second;
  }
  KDL::TreeFkSolverPos_recursive fk(k.tree);
  KDL::TreeJntToJacSolver jac(k.tree);
  KDL::TreeIdSolver_RNE id(k.tree, KDL::Vector(0, 0, -9.81));
  KDL::TreeIdSolver_RNE id0(k.tree, KDL::Vector::Zero());
  const KDL::WrenchMap no_wrench;

  std::mt19937 rng(99);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  double worst_pose = 0, worst_jac = 0, worst_tau = 0, worst_M = 0, tau_scale = 0;
  for (int trial = 0; trial < 8; ++trial) {
    VecJ q(m.nj), qd(m.nj), qdd(m.nj);
    // Side-branch joints of the tree (a held finger) stay at zero, as forcelab holds them.
    KDL::JntArray kq(static_cast<unsigned>(nq)), kqd(static_cast<unsigned>(nq)),
        kqdd(static_cast<unsigned>(nq)), ktau(static_cast<unsigned>(nq));
    for (int i = 0; i < m.nj; ++i) {
      q[i] = 2.5 * u(rng);
      qd[i] = 2.0 * u(rng);
      qdd[i] = 4.0 * u(rng);
      const auto c = static_cast<unsigned>(col[static_cast<std::size_t>(i)]);
      kq(c) = q[i];
      kqd(c) = qd[i];
      kqdd(c) = qdd[i];
    }
    // Forward kinematics: every link frame, the sensor and the tool frames.
    control::fkj(m, d, q);
    KDL::Frame F;
    for (int i = 0; i < m.nj; ++i) {
      ASSERT_GE(fk.JntToCart(kq, F, desc.joints[static_cast<std::size_t>(i)].child_link), 0);
      worst_pose = std::max(worst_pose, (iso(F).matrix() - d.link_pose[i].matrix()).norm());
    }
    ASSERT_GE(fk.JntToCart(kq, F, desc.sensor_frame), 0);
    worst_pose = std::max(worst_pose, (iso(F).matrix() - d.sensor_pose.matrix()).norm());
    ASSERT_GE(fk.JntToCart(kq, F, desc.tool_frame), 0);
    worst_pose = std::max(worst_pose, (iso(F).matrix() - d.tool_pose.matrix()).norm());
    // The tool point's geometric Jacobian (KDL: reference point at the segment, base axes).
    KDL::Jacobian J(static_cast<unsigned>(nq));
    ASSERT_GE(jac.JntToJac(kq, J, desc.tool_frame), 0);
    for (int i = 0; i < m.nj; ++i)
      for (int r = 0; r < 6; ++r)
        worst_jac = std::max(worst_jac,
                             std::abs(J(static_cast<unsigned>(r),
                                        static_cast<unsigned>(col[static_cast<std::size_t>(i)])) -
                                      d.J(r, i)));
    // Inverse dynamics with gravity, Coriolis and inertia.
    control::rnea(m, d, q, qd, qdd, true);
    ASSERT_GE(id.CartToJnt(kq, kqd, kqdd, no_wrench, ktau), 0);
    for (int i = 0; i < m.nj; ++i) {
      const double t = ktau(static_cast<unsigned>(col[static_cast<std::size_t>(i)]));
      worst_tau = std::max(worst_tau, std::abs(t - d.tau[i]));
      tau_scale = std::max(tau_scale, std::abs(t));
    }
    // The mass matrix, column by column from KDL's recursion (no gravity, at rest).
    control::massMatrix(m, d, q);
    for (int c = 0; c < m.nj; ++c) {
      KDL::JntArray zero(static_cast<unsigned>(nq)), e(static_cast<unsigned>(nq));
      e(static_cast<unsigned>(col[static_cast<std::size_t>(c)])) = 1.0;
      ASSERT_GE(id0.CartToJnt(kq, zero, e, no_wrench, ktau), 0);
      for (int r = 0; r < m.nj; ++r)
        worst_M = std::max(
            worst_M,
            std::abs(ktau(static_cast<unsigned>(col[static_cast<std::size_t>(r)])) - d.M(r, c)));
    }
  }
  std::printf("[kdl] %s: worst |pose| %.2e, |J| %.2e, |tau| %.2e N m (of %.1f), |M| %.2e kg m^2\n",
              name.c_str(), worst_pose, worst_jac, worst_tau, tau_scale, worst_M);
  // Two exact computations of the same numbers in double precision, different recursions and
  // frame conventions: rounding is ~1e-15 relative per operation over a few hundred operations.
  // 1e-10 m (or rad) on poses and Jacobians of ~1 m, 1e-9 relative on torques of ~100 N m and
  // on the mass matrix leave that margin and catch any modelling difference (a lumped 0.1 g, a
  // transposed rotation, a wrong axis: 1e-4 and up).
  EXPECT_LT(worst_pose, 1e-10);
  EXPECT_LT(worst_jac, 1e-10);
  EXPECT_LT(worst_tau, 1e-9 * std::max(1.0, tau_scale));
  EXPECT_LT(worst_M, 1e-10);
}

INSTANTIATE_TEST_SUITE_P(Arms, CrossCheck, ::testing::Values("ddarm2", "panda", "awkward"),
                         [](const auto& p) { return std::string(p.param); });

}  // namespace
}  // namespace forcelab
