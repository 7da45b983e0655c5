#include "control/strategies/joint_pid.hpp"

#include <algorithm>

namespace forcelab::control {

void JointPid::configure(const ParamValues& p, const ArmModel& model) {
  integ_.setZero(model.nj);
  g_.Ki.setZero(model.nj);
  setParams(p);
}

void JointPid::gainsChanged(const Gains& old) noexcept {
  if (old.Ki.size() == g_.Ki.size()) rescaleIntegral(integ_, old.Ki, g_.Ki);
}

void JointPid::clampIntegral(const ArmModel& m) noexcept {
  for (int i = 0; i < m.nj; ++i) {
    const double lim = m.torque_limit[i];
    if (g_.Ki[i] > 0 && lim > 0) integ_[i] = std::clamp(integ_[i], -lim / g_.Ki[i], lim / g_.Ki[i]);
  }
}

void JointPid::reset(const CycleState& s, ArmData& d) noexcept {
  // The first update adds Ki (q_c - q) dt to the integral; start it so that the update's output
  // equals tau_last for the present errors.
  const VecJ e = s.q_c - s.q;
  const VecJ rest = s.tau_last - g_.Ktheta.cwiseProduct(e) - g_.Komega.cwiseProduct(s.qd_c - s.qd) -
                    g_.gravcomp.cwiseProduct(d.g);
  for (int i = 0; i < s.model->nj; ++i)
    integ_[i] = g_.Ki[i] > 0 ? rest[i] / g_.Ki[i] - e[i] * s.dt : 0.0;
  if (!integ_.allFinite()) integ_.setZero();
  clampIntegral(*s.model);
}

void JointPid::restOffset(const CycleState& s, ArmData& d, const VecJ& tau_load, Vec6& dx,
                          VecJ& dq) const noexcept {
  dx.setZero();
  const int n = s.model->nj;
  dq.setZero(n);
  for (int i = 0; i < n; ++i)
    if (!(g_.Ki[i] > 0) && g_.Ktheta[i] > 0)
      dq[i] = (tau_load[i] + (1 - g_.gravcomp[i]) * d.g[i]) / g_.Ktheta[i];
}

void JointPid::update(const CycleState& s, ArmData& d, VecJ& tau) noexcept {
  const VecJ e = s.q_c - s.q;
  integ_ += e * s.dt;
  clampIntegral(*s.model);
  tau = g_.Ktheta.cwiseProduct(e) + g_.Komega.cwiseProduct(s.qd_c - s.qd) +
        g_.Ki.cwiseProduct(integ_) + g_.gravcomp.cwiseProduct(d.g);
  if (!tau.allFinite()) {
    integ_.setZero();
    tau = d.g;
  }
  const int j = std::min(1, s.model->nj - 1);
  int_tau_ = g_.Ki[j] * integ_[j];
  err_ = e[j];
}

}  // namespace forcelab::control
