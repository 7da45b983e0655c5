// The free-axis law (free_axis.hpp) is stable over the whole workspace: the sampled closed loop of
// the arm in free space, linearised at a pose, has every eigenvalue inside the unit circle.
//
// The model: the plant D(q) qdd = tau (gravity compensated exactly, model = plant), torques held
// over a 300 Hz cycle and integrated in 10 semi-implicit steps (the simulator's 3 kHz), velocities
// by eq. 27's windows [5, 5, 5, 3, 3, 3], and the law's own stiffness P and damping D' measured
// from the real strategy (integral control, every axis free, default gains) by probing its torque
// with joint offsets and joint velocities. Checked against the simulator once (issue 12's turn):
// at the pose where the old law diverged (t = 2.05 s) the model gives an eigenvalue of 1.043 per
// cycle, and the logged wrist oscillation grew by 4.0% per cycle; the model crosses 1 at
// t = 1.55 s, where the log's oscillation starts to grow.
#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>

#include "control/strategies/free_axis.hpp"
#include "strategy_fixture.hpp"

namespace forcelab::testing {
namespace {

using control::MatJ;
using Dyn = Eigen::MatrixXd;

constexpr double kT = 1.0 / 300;
const std::array<int, 6> kWindows = {5, 5, 5, 3, 3, 3};

/// Spectral radius of the sampled loop tau_k = -P q_k - D v27_k on the plant D(q) qdd = tau.
double loopRadius(const MatJ& M, const MatJ& P, const MatJ& D) {
  const int N = static_cast<int>(M.rows());
  int H = 0;
  for (int n : kWindows) H = std::max(H, n);
  const int dim = N * (2 + H);  // q_k, v_k, q_{k-1} .. q_{k-H}
  Dyn K = Dyn::Zero(N, dim);    // tau_k as a function of the state
  K.block(0, 0, N, N) -= P;
  for (int j = 0; j < N; ++j) {
    const double w = 1.0 / (kWindows[static_cast<std::size_t>(j)] * kT);
    K.block(0, j, N, 1) -= D.col(j) * w;
    K.block(0, N * (1 + kWindows[static_cast<std::size_t>(j)]) + j, N, 1) += D.col(j) * w;
  }
  const Dyn Minv = Dyn(M).inverse();
  Dyn Q = Dyn::Zero(N, dim), V = Dyn::Zero(N, dim);
  Q.block(0, 0, N, N).setIdentity();
  V.block(0, N, N, N).setIdentity();
  const int S = 10;
  for (int s = 0; s < S; ++s) {
    V += (kT / S) * Minv * K;
    Q += (kT / S) * V;
  }
  Dyn A = Dyn::Zero(dim, dim);
  A.block(0, 0, N, dim) = Q;
  A.block(N, 0, N, dim) = V;
  A.block(2 * N, 0, N, N).setIdentity();
  for (int l = 2; l <= H; ++l) A.block(N * (1 + l), N * l, N, N).setIdentity();
  return Eigen::EigenSolver<Dyn>(A, false).eigenvalues().cwiseAbs().maxCoeff();
}

struct Probe {
  StrategyBench b;
  std::unique_ptr<control::Strategy> law = b.make("integral");
  Probe() {
    // As the control stack sets it (half the bound of the longest window, n = 5).
    b.s.mode_damping_limit = 0.5 * control::sampledDampingBound(5) / kT;
    b.s.dt = kT;
  }
  /// Torque minus gravity at (q, qd) with the commands held at q0 (every axis free).
  VecJ torque(const VecJ& q0, const VecJ& q, const VecJ& qd) {
    b.setJoints(q0, VecJ::Zero(6));
    b.holdCommands();
    b.s.xd_c.setZero();
    const Iso3 pose_c = b.s.pose;
    b.setJoints(q, qd);
    b.s.pose_c = pose_c;
    b.s.sig.shybrid = control::HybridMask{};
    b.s.tau_last = b.gravityTorque();
    VecJ tau = b.update(*law);
    return tau - b.gravityTorque();
  }
  /// The law's joint stiffness and damping at q0 (central differences; the law is linear in qd).
  void measure(const VecJ& q0, MatJ& P, MatJ& D) {
    P.resize(6, 6);
    D.resize(6, 6);
    const double h = 1e-6, v = 1e-3;
    for (int j = 0; j < 6; ++j) {
      VecJ dq = VecJ::Zero(6);
      dq[j] = h;
      P.col(j) =
          -(torque(q0, q0 + dq, VecJ::Zero(6)) - torque(q0, q0 - dq, VecJ::Zero(6))) / (2 * h);
      VecJ w = VecJ::Zero(6);
      w[j] = v;
      D.col(j) = -torque(q0, q0, w) / v;
    }
    P = 0.5 * (P + P.transpose()).eval();
    control::massMatrix(b.model, b.d, q0);
  }
};

TEST(FreeAxis, SampledDampingBoundMatchesTheRecurrence) {
  // v[k+1] = v[k] - (g / n) sum_{i<n} v[k-i]: the largest g with a decaying impulse response,
  // found by bisection; the formula must be below it and within 2.5% of it (n >= 3; 2 exactly for
  // n <= 2).
  auto decays = [](double g, int n) {
    std::vector<double> v(static_cast<std::size_t>(n), 0.0);
    v.back() = 1.0;
    double last = 1.0;
    for (int k = 0; k < 40000; ++k) {
      double sum = 0;
      for (int i = 0; i < n; ++i) sum += v[v.size() - 1 - static_cast<std::size_t>(i)];
      last = v.back() - g / n * sum;
      v.erase(v.begin());
      v.push_back(last);
    }
    return std::abs(last) < 1.0;
  };
  for (int n = 1; n <= 30; ++n) {
    double lo = 0, hi = 4;
    for (int it = 0; it < 30; ++it) ((decays(0.5 * (lo + hi), n)) ? lo : hi) = 0.5 * (lo + hi);
    const double f = control::sampledDampingBound(n);
    EXPECT_LE(f, lo + 1e-6) << n;
    EXPECT_GE(f, 0.975 * lo) << n;
  }
}

TEST(FreeAxis, RotationalGainsActAboutTheToolAxes) {
  // With the tool turned, a rotation error about the tool's approach axis is resisted by the rz
  // gain alone, and one about a tool axis across it by the rx/ry gain.
  control::Vec6 k;
  k << 1, 2, 3, 30, 30, 3;
  const Mat3 R = control::expRotation(Vec3(0.4, -0.7, 0.2));
  const control::Mat6 G = control::freeAxisGain(k, R, control::kAllAxes);
  EXPECT_NEAR((G.bottomRightCorner<3, 3>() * R.col(2) - 3.0 * R.col(2)).norm(), 0, 1e-12);
  EXPECT_NEAR((G.bottomRightCorner<3, 3>() * R.col(0) - 30.0 * R.col(0)).norm(), 0, 1e-12);
  const Mat3 lin = G.topLeftCorner<3, 3>();
  EXPECT_TRUE(lin.isApprox(Mat3(k.head<3>().asDiagonal())));
  // Axes outside the free set neither act nor are acted on.
  const control::Mat6 Gz = control::freeAxisGain(k, R, control::kAllAxes & ~(1u << 2 | 1u << 5));
  EXPECT_TRUE(Gz.row(2).isZero() && Gz.col(2).isZero() && Gz.row(5).isZero() && Gz.col(5).isZero());
  // At the start pose (tool along task z) with equal rx, ry gains it is the task-frame diagonal.
  const Mat3 Rz = control::expRotation(Vec3(0, 0, 1.1));
  EXPECT_LT(
      (control::freeAxisGain(k, Rz, control::kAllAxes) - control::Mat6(k.asDiagonal())).norm(),
      1e-12);
}

TEST(FreeAxis, DampingLimitLeavesSlowModesAloneAndCapsFastOnes) {
  Probe p;
  const VecJ q0 = ddArmQ0();
  MatJ P, D;
  // Without the limit: D is exactly Jt^T Kv Jt (the textbook law).
  p.b.s.mode_damping_limit = 0;
  p.measure(q0, P, D);
  p.b.setJoints(q0, VecJ::Zero(6));
  control::Vec6 kv;
  kv << 60, 60, 200, 1, 1, 0.1;  // the defaults
  const MatJ D0 = p.b.Jt().transpose() * kv.asDiagonal() * p.b.Jt();
  EXPECT_LT((D - D0).norm(), 1e-6 * D0.norm());
  // With the limit: the generalised eigenvalues of (D', M) are those of (D0, M) capped at the
  // limit, and the eigenvectors are kept.
  p.b.s.mode_damping_limit = 0.5 * control::sampledDampingBound(5) / kT;
  p.measure(q0, P, D);
  const Eigen::GeneralizedSelfAdjointEigenSolver<Dyn> e0(Dyn(D0), Dyn(p.b.d.M)),
      e1(Dyn(D), Dyn(p.b.d.M));
  for (int i = 0; i < 6; ++i)
    EXPECT_NEAR(e1.eigenvalues()[i], std::min(e0.eigenvalues()[i], p.b.s.mode_damping_limit),
                1e-6 * p.b.s.mode_damping_limit)
        << i;
  EXPECT_GT(e0.eigenvalues().maxCoeff(), p.b.s.mode_damping_limit);  // the limit acts here
}

// The pose of issue 12's divergence (integral control, defaults, turned +rx 1 s then +ry 1 s at
// 0.3 rad/s from the default pose: the simulator's joints at t = 2.05 s).
VecJ turnedPose() {
  VecJ q(6);
  q << -0.065, -0.411, 1.363, 0.776, 0.436, -0.728;
  return q;
}

TEST(FreeAxis, TheOldLawIsUnstableWhereTheTurnDiverged) {
  // The task-frame law without the limit (Jt^T diag(K) Jt), as it was: unstable at the turned
  // pose, stable at the start pose. This is the defect the rules fix; the test would fail if the
  // model could not see it.
  Probe p;
  control::Vec6 kp, kv;
  kp << 1500, 1500, 1500, 30, 30, 3;
  kv << 60, 60, 200, 1, 1, 0.1;
  auto old = [&](const VecJ& q) {
    p.b.setJoints(q, VecJ::Zero(6));
    const MatJ J = p.b.Jt();
    control::massMatrix(p.b.model, p.b.d, q);
    return loopRadius(p.b.d.M, J.transpose() * kp.asDiagonal() * J,
                      J.transpose() * kv.asDiagonal() * J);
  };
  const double r_turned = old(turnedPose()), r_start = old(ddArmQ0());
  std::printf("[free axis] old law: radius %.4f at the start pose, %.4f turned\n", r_start,
              r_turned);
  EXPECT_LT(r_start, 1.0);
  EXPECT_GT(r_turned, 1.03);  // 1.043 (the simulator's oscillation grew 4.0% per cycle)
  // The law as it is now: stable at both.
  MatJ P, D;
  for (const VecJ& q : {VecJ(ddArmQ0()), turnedPose()}) {
    p.measure(q, P, D);
    EXPECT_LT(loopRadius(p.b.d.M, P, D), 1.0);
  }
}

TEST(FreeAxis, TheLimitHeldBetween150HzTicksFollowsTheExactOneOverATurn) {
  // The damping limit's modal analysis runs on the interpolator process's ticks (every second
  // cycle at 300 Hz) and the cycles between apply the held reduction. Over a 1 s turn of the
  // wrist at the teleop's 0.5 rad/s (joints 4 and 5, from the pose of issue 12's divergence),
  // every axis free so the limit acts, the held limit's wrench stays within 2.5% of the one
  // analysed every cycle. The error is first order in the pose's motion within a tick: 3.3 mrad,
  // against a reduction that changes by about 5 per radian there (the light wrist seen through
  // the tool's 0.2 m lever), 1.7% measured. It cannot cost stability: the limit is half the
  // sampled loop's bound (free_axis.hpp), so a mode held a few per cent above it keeps a margin
  // of almost two.
  StrategyBench b;
  b.s.dt = kT;
  b.s.mode_damping_limit = 0.5 * control::sampledDampingBound(5) / kT;
  control::Vec6 kp, kv;
  kp << 1500, 1500, 1500, 30, 30, 3;
  kv << 60, 60, 200, 1, 1, 0.1;
  control::FreeAxisLimit exact, held;
  VecJ qd = VecJ::Zero(6);
  qd[3] = 0.5;
  qd[4] = 0.5;
  double worst = 0, largest = 0;
  int active = 0;
  for (int k = 0; k < 300; ++k) {
    const VecJ q = turnedPose() + qd * (k * kT);
    b.setJoints(q, qd);
    b.holdCommands();
    b.s.xd_c.setZero();  // the turn commanded to stop: the velocity error is the whole twist
    control::Vec6 f_exact, f_held;
    b.s.interp_tick = 0;  // analysed every call
    control::freeAxisLaw(kp, kv, b.s, b.d, control::kAllAxes, exact, f_exact);
    b.s.interp_tick = 1 + static_cast<std::uint64_t>(k / 2);  // a tick every second cycle
    control::freeAxisLaw(kp, kv, b.s, b.d, control::kAllAxes, held, f_held);
    if (f_exact.norm() > 0) ++active;
    largest = std::max(largest, f_exact.norm());
    worst = std::max(worst, (f_held - f_exact).norm() / std::max(f_exact.norm(), 1e-12));
  }
  std::printf(
      "[free axis] held limit over a turn: %d of 300 cycles limited, largest %.3f, worst "
      "relative difference %.2e\n",
      active, largest, worst);
  EXPECT_EQ(active, 300);  // the limit acts all along the turn: the check is not vacuous
  EXPECT_LT(worst, 0.025);
}

TEST(FreeAxis, StableOverTheWorkspace) {
  // Every pose of a grid over the arm's reach (shoulder and elbow) and the wrist's whole range
  // (joints 4 and 6 turn the tool about the forearm and its own axis, joint 5 tilts it: tool
  // tilts from 0 to 180 degrees from the table's normal). At a wrist singularity (q5 = 0) one
  // rotation is not controlled at all (radius 1: neutral, not growing; 1 to rounding), hence
  // 1 + 1e-6.
  Probe p;
  MatJ P, D;
  double worst = 0;
  VecJ worst_q = VecJ::Zero(6);
  int poses = 0;
  for (double q2 : {-0.8, -0.37, 0.3})
    for (double q3 : {0.6, 1.19, 2.2})
      for (double q4 = -3.0; q4 < 3.1; q4 += 0.5)
        for (double q5 = -3.0; q5 < 3.1; q5 += 0.25)
          for (double q6 : {0.0, 1.2}) {
            VecJ q(6);
            q << 0.3, q2, q3, q4, q5, q6;
            p.measure(q, P, D);
            const double r = loopRadius(p.b.d.M, P, D);
            ++poses;
            if (r > worst) {
              worst = r;
              worst_q = q;
            }
          }
  std::printf("[free axis] %d poses: largest eigenvalue %.6f (q2 %.2f q3 %.2f q4 %.2f q5 %.2f)\n",
              poses, worst, worst_q[1], worst_q[2], worst_q[3], worst_q[4]);
  EXPECT_LE(worst, 1.0 + 1e-6);
}

}  // namespace
}  // namespace forcelab::testing
