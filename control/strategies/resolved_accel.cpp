#include "control/strategies/resolved_accel.hpp"

#include <Eigen/Cholesky>
#include <algorithm>
#include <cmath>

#include "control/model/task_math.hpp"

namespace forcelab::control {

Vec3 ResolvedAccel::repulsion(const Vec3& p, double* rho_out) const noexcept {
  const Vec3 d = p - g_.obstacle.head<3>();
  const double dist = d.norm();
  const double rho_true = dist - g_.obstacle[3];
  if (rho_out != nullptr) *rho_out = rho_true;
  if (!(g_.eta > 0) || !(g_.rho0 > 0) || !(rho_true < g_.rho0)) return Vec3::Zero();
  const Vec3 grad = dist > 1e-9 ? Vec3(d / dist) : Vec3(0, 0, -1);
  const double rho = std::max(rho_true, kMinRho);
  const double F = g_.eta * (1.0 / rho - 1.0 / g_.rho0) / (rho * rho);  // N
  Vec3 a = (F * grad).cwiseQuotient(g_.M.head<3>());
  const double n = a.norm();
  if (n > kMaxRepulsion) a *= kMaxRepulsion / n;
  return a;
}

void ResolvedAccel::restOffset(const CycleState& s, ArmData& d, const VecJ& tau_load, Vec6& dx,
                               VecJ& dq) const noexcept {
  massMatrix(*s.model, d);
  const VecJ qdd = Eigen::LLT<MatJ>(d.M).solve(tau_load);
  dx = springOffset(Vec6(d.Jt * qdd), g_.Kp, d.axes);
  dq.setZero();
}

void ResolvedAccel::update(const CycleState& s, ArmData& d, VecJ& tau) noexcept {
  const ArmModel& m = *s.model;
  jdotQdot(m, d, s.qd);
  double rho = 0;
  const Vec3 a_rep = repulsion(s.pose.translation(), &rho);
  Vec6 xdd_u = s.xdd_c + g_.Kv.cwiseProduct(s.xd_c - s.sig.mez_xvel) +
               g_.Kp.cwiseProduct(poseError(s.pose_c, s.pose));  // eq. 26
  xdd_u.head<3>() += a_rep;
  Vec6 jdqd;
  jdqd.head<3>() = s.R * d.jdot_qdot.head<3>();
  jdqd.tail<3>() = s.R * d.jdot_qdot.tail<3>();
  VecJ u;  // eq. 15
  if (hasNullSpace(m)) {
    massMatrix(m, d);
    u = solveTaskAccel(d, xdd_u - jdqd, postureTerm(s, posture_.q_n, g_.Kn, g_.Dn));
  } else {
    u = solveTaskTwist(d, xdd_u - jdqd);
  }
  rnea(m, d, s.qd, u, true);  // eq. 13
  tau = d.tau;
  if (!tau.allFinite()) tau = d.g;
  rho_ = rho;
  a_rep_ = a_rep.norm();
}

}  // namespace forcelab::control
