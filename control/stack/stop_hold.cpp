#include "control/stack/stop_hold.hpp"

#include <algorithm>
#include <cmath>

#include "control/model/task_math.hpp"
#include "control/stack/safety_filter.hpp"

namespace forcelab::control {

StopReaction stopReaction(SafetyReason r) noexcept {
  switch (r) {
    case SafetyReason::kResolverWatchdog:
      return StopReaction::kHoldBlind;
    case SafetyReason::kForceLimit:
    case SafetyReason::kSpeedLimit:
    case SafetyReason::kTurnLimit:
    case SafetyReason::kJointSpeed:
      return StopReaction::kBrakeUnload;
    case SafetyReason::kNone:
    case SafetyReason::kNonFinite:
    case SafetyReason::kSingularity:
    case SafetyReason::kWatchdog:
    case SafetyReason::kOperator:
    case SafetyReason::kSensorWatchdog:
      break;
  }
  return StopReaction::kHold;
}

void StopHold::configure(const ArmModel& model, double dt, const HoldConfig& c) {
  cfg_ = c;
  dt_ = dt;
  nj_ = model.nj;
  for (VecJ* v : {&kp_, &kd_, &tau0_, &g0_, &q_set_}) v->setZero(nj_);
  ls_ = CycleState{};
  ls_.model = &model;
  for (VecJ* v : {&ls_.q, &ls_.qd, &ls_.q_c, &ls_.qd_c, &ls_.qdd_c, &ls_.tau_last}) v->setZero(nj_);
  setInertia(VecJ::Ones(nj_));
}

void StopHold::setInertia(const VecJ& joint_inertia) {
  kp_ = joint_inertia * (cfg_.omega * cfg_.omega);
  kd_ = joint_inertia * (2 * cfg_.omega);
  if (ls_.model != nullptr) {
    const StrategyInfo* info = findStrategy("integral");
    std::string err;  // the law's own defaults are in its ranges; a refusal leaves no unload
    if (info != nullptr)
      law_ = makeStrategy(*info, defaultParams(*info, nj_, &joint_inertia), *ls_.model, err);
  }
}

void StopHold::enter(SafetyReason reason, const CycleState& s, ArmData& d,
                     bool sensor_fresh) noexcept {
  reaction_ = stopReaction(reason);
  phase_ = reaction_ == StopReaction::kBrakeUnload ? Phase::kBrake : Phase::kJoint;
  tau0_ = s.tau_last;
  g0_ = d.g;
  q_set_ = s.q;
  t_ = 0;
  axis_ = -1;
  f0_ = f_target_ = 0;
  force_on_ = false;
  below_ = 0;
  if (reaction_ != StopReaction::kBrakeUnload || !sensor_fresh) return;
  const Vec3 f = s.sig.mez_forc.head<3>();
  if (!f.allFinite()) return;
  int a = -1;
  for (int i = 0; i < 3; ++i)
    if (((d.axes >> i) & 1u) != 0 && (a < 0 || std::abs(f[i]) > std::abs(f[a]))) a = i;
  if (!law_ || a < 0 || !(std::abs(f[a]) > cfg_.unload_force)) return;
  axis_ = a;
  sign_ = f[a] > 0 ? 1.0 : -1.0;
  f0_ = f_target_ = std::abs(f[a]);
}

void StopHold::jointHold(const CycleState& s, const ArmData& d, VecJ& tau) const noexcept {
  tau = tau0_ + (d.g - g0_);
  for (int j = 0; j < nj_; ++j) {
    const double qd = std::isfinite(s.qd[j]) ? s.qd[j] : 0.0;
    tau[j] += kp_[j] * (q_set_[j] - s.q[j]) - kd_[j] * qd;
  }
}

void StopHold::startUnload(const CycleState& s, ArmData& d) noexcept {
  phase_ = Phase::kUnload;
  force_on_ = true;
  below_ = 0;
  ls_ = s;
  ls_.sig.shybrid = HybridMask{};
  ls_.sig.shybrid.set(axis_, AxisMode::kForce);
  ls_.sig.ref_forc.setZero();
  ls_.sig.ref_forc[axis_] = sign_ * f0_;
  ls_.xd_c.setZero();
  ls_.xdd_c.setZero();
  ls_.contact_event = false;
  // The free axes start where their PD carries their share of the hold's load (bumpless).
  Vec6 dx = Vec6::Zero();
  VecJ dq = VecJ::Zero(nj_);
  law_->restOffset(ls_, d, s.tau_last - d.g, dx, dq);
  if (!dx.allFinite()) dx.setZero();
  ls_.pose_c.translation() = s.pose.translation() + dx.head<3>();
  ls_.pose_c.linear() = expRotation(dx.tail<3>()) * s.pose.linear();
  law_->reset(ls_, d);
}

void StopHold::update(const CycleState& s, ArmData& d, bool sensor_fresh, VecJ& tau) noexcept {
  t_ += dt_;
  if (reaction_ == StopReaction::kHoldBlind) {
    tau = tau0_;  // nothing to close a loop on
    return;
  }
  if (phase_ == Phase::kBrake) {
    const double t_brake = cfg_.brake_periods / cfg_.omega;
    if (t_ < t_brake) {
      q_set_ = s.q;  // no stiffness yet: the joint damping brings the arm to rest on its path
      jointHold(s, d, tau);
      return;
    }
    if (axis_ >= 0 && law_) {
      startUnload(s, d);
    } else {
      phase_ = Phase::kJoint;  // at rest: hold the pose from here
    }
  }
  if (phase_ == Phase::kJoint) {
    jointHold(s, d, tau);
    return;
  }
  // The unload: integral force control on the axis, Cartesian PD on the others.
  const double x = std::max(t_ - cfg_.brake_periods / cfg_.omega, 0.0) / cfg_.unload_tau;
  f_target_ = cfg_.unload_force + (f0_ - cfg_.unload_force) * (1 + x) * std::exp(-x);
  const Iso3 pose_c = ls_.pose_c;
  const HybridMask mode = ls_.sig.shybrid;
  ls_ = s;  // the present measurements, with the hold's own commands
  ls_.pose_c = pose_c;
  ls_.sig.shybrid = mode;
  ls_.sig.ref_forc.setZero();
  ls_.xd_c.setZero();
  ls_.xdd_c.setZero();
  ls_.contact_event = false;
  if (force_on_) {
    if (sensor_fresh && sign_ * s.sig.mez_forc[axis_] < 0.5 * cfg_.unload_force) {
      ++below_;
    } else {
      below_ = 0;
    }
    if (below_ >= 3) {
      force_on_ = false;  // no contact to unload: hold the tool where it is
      ls_.sig.shybrid = HybridMask{};
    }
    ls_.pose_c.translation()[axis_] = s.pose.translation()[axis_];
    if (force_on_) ls_.sig.ref_forc[axis_] = sign_ * f_target_;
  }
  law_->update(ls_, d, tau);
}

}  // namespace forcelab::control
