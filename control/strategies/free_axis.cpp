#include "control/strategies/free_axis.hpp"

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>
#include <algorithm>

#include "control/model/task_math.hpp"

namespace forcelab::control {

double sampledDampingBound(int n) {
  // The recurrence v[k+1] = v[k] - (g / n) (v[k] + ... + v[k-n+1]) is stable for g < 2 at n <= 2;
  // beyond, n times its bound rises from 4.5 (n = 3) towards 4.94: (4.93 - 4 / n^2) / n follows
  // it from below within 2.5%.
  if (n <= 2) return 2.0;
  const double m = static_cast<double>(n);
  return (4.93 - 4.0 / (m * m)) / m;
}

Mat6 freeAxisGain(const Vec6& k, const Mat3& R, std::uint8_t free) {
  Mat6 G = Mat6::Zero();
  G.topLeftCorner<3, 3>() = k.head<3>().asDiagonal();
  G.bottomRightCorner<3, 3>() = R * k.tail<3>().asDiagonal() * R.transpose();
  for (int i = 0; i < kAxes; ++i) {
    if (((free >> i) & 1u) == 0) {
      G.row(i).setZero();
      G.col(i).setZero();
    }
  }
  return G;
}

namespace {

/// The modal analysis of the damping limit (free_axis.hpp) at the present pose into lim.Q.
void analyseLimit(const Vec6& Kv, const CycleState& s, ArmData& d, std::uint8_t free,
                  FreeAxisLimit& lim) noexcept {
  lim.Q.setZero();
  lim.active = false;
  massMatrix(*s.model, d);
  const Eigen::LLT<MatJ> llt(d.M);
  if (llt.info() != Eigen::Success) return;
  // Lambda^-1 = Jt D^-1 Jt^T = X^T X with X = L^-1 Jt^T.
  const Jac X = llt.matrixL().solve(d.Jt.transpose().eval()).transpose();
  Mat6 Li;
  Li.noalias() = X * X.transpose();
  for (int i = 0; i < kAxes; ++i) {
    if (((free >> i) & 1u) == 0) {
      Li.row(i).setZero();
      Li.col(i).setZero();
    }
  }
  // Into tool axes (B^T Li B), scaled by K^1/2 on both sides.
  const Mat3 R = s.pose.linear();
  Mat6 P;
  P.topLeftCorner<3, 3>() = Li.topLeftCorner<3, 3>();
  P.topRightCorner<3, 3>().noalias() = Li.topRightCorner<3, 3>() * R;
  P.bottomLeftCorner<3, 3>() = P.topRightCorner<3, 3>().transpose();
  P.bottomRightCorner<3, 3>().noalias() = R.transpose() * Li.bottomRightCorner<3, 3>() * R;
  const Vec6 k = Kv.cwiseMax(0.0).cwiseSqrt();
  P = k.asDiagonal() * P * k.asDiagonal();
  // Gershgorin: every eigenvalue of P is at most its largest row sum of magnitudes.
  if (!(P.cwiseAbs().rowwise().sum().maxCoeff() > s.mode_damping_limit)) return;
  const Eigen::SelfAdjointEigenSolver<Mat6> es(P);
  if (es.info() != Eigen::Success) return;
  Vec6 r;
  for (int i = 0; i < kAxes; ++i) {
    const double si = es.eigenvalues()[i];
    r[i] = si > s.mode_damping_limit ? (si - s.mode_damping_limit) / si : 0.0;
  }
  if (!(r.maxCoeff() > 0)) return;
  const Mat6 U = k.asDiagonal() * es.eigenvectors();
  lim.Q.noalias() = U * r.asDiagonal() * U.transpose();
  lim.active = lim.Q.allFinite();
  if (!lim.active) lim.Q.setZero();
}

}  // namespace

Vec6 freeAxisLaw(const Vec6& Kp, const Vec6& Kv, const CycleState& s, ArmData& d, std::uint8_t free,
                 FreeAxisLimit& lim, Vec6& f_limit) noexcept {
  const Mat3 R = s.pose.linear();
  const Mat6 Gp = freeAxisGain(Kp, R, free), Gv = freeAxisGain(Kv, R, free);
  const Vec6 e = poseError(s.pose_c, s.pose);
  Vec6 de = s.xd_c - s.sig.mez_xvel;
  const Vec6 f = Gp * e + Gv * de;
  f_limit.setZero();
  if (!(s.mode_damping_limit > 0) || s.model == nullptr) return f;
  if (s.interp_tick == 0 || !lim.valid || lim.tick != s.interp_tick || lim.free != free ||
      lim.kv != Kv || lim.limit != s.mode_damping_limit) {
    analyseLimit(Kv, s, d, free, lim);
    lim.valid = true;
    lim.tick = s.interp_tick;
    lim.free = free;
    lim.kv = Kv;
    lim.limit = s.mode_damping_limit;
  }
  if (!lim.active) return f;
  // -B Q B^T de on the free axes.
  for (int i = 0; i < kAxes; ++i)
    if (((free >> i) & 1u) == 0) de[i] = 0;
  Vec6 t;
  t.head<3>() = de.head<3>();
  t.tail<3>().noalias() = R.transpose() * de.tail<3>();
  const Vec6 w = lim.Q * t;
  f_limit.head<3>() = -w.head<3>();
  f_limit.tail<3>().noalias() = -(R * w.tail<3>());
  for (int i = 0; i < kAxes; ++i)
    if (((free >> i) & 1u) == 0) f_limit[i] = 0;
  if (!f_limit.allFinite()) f_limit.setZero();
  return f;
}

}  // namespace forcelab::control
