#include "control/stack/safety_filter.hpp"

#include <algorithm>
#include <cmath>

namespace forcelab::control {

std::string_view safetyReasonName(SafetyReason r) {
  switch (r) {
    case SafetyReason::kNone:
      return "none";
    case SafetyReason::kNonFinite:
      return "non-finite torque command";
    case SafetyReason::kForceLimit:
      return "measured force limit";
    case SafetyReason::kSpeedLimit:
      return "tool speed limit";
    case SafetyReason::kSingularity:
      return "singular Jacobian";
    case SafetyReason::kWatchdog:
      return "control-cycle overrun watchdog";
    case SafetyReason::kOperator:
      return "operator stop";
    case SafetyReason::kJointSpeed:
      return "joint speed limit";
    case SafetyReason::kTurnLimit:
      return "tool angular speed limit";
    case SafetyReason::kSensorWatchdog:
      return "force sensor watchdog";
    case SafetyReason::kResolverWatchdog:
      return "resolver watchdog";
  }
  return "unknown";
}

namespace {

/// "" when every value of `v` is finite and above `lo` (or at it, with `at_lo`).
std::string perJoint(const char* what, const VecJ& v, int n, double lo, bool at_lo) {
  if (v.size() != n)
    return std::string(what) + ": found " + std::to_string(v.size()) + " values; allowed " +
           std::to_string(n) + " (one per joint)";
  for (int j = 0; j < n; ++j)
    if (!std::isfinite(v[j]) || (at_lo ? v[j] < lo : v[j] <= lo))
      return std::string(what) + " of joint " + std::to_string(j + 1) + ": found " +
             std::to_string(v[j]) + "; allowed a finite number " + (at_lo ? ">= " : "> ") +
             std::to_string(lo);
  return {};
}

std::string positive(const char* what, double v, bool zero_ok = false) {
  if (std::isfinite(v) && (zero_ok ? v >= 0 : v > 0)) return {};
  return std::string(what) + ": found " + std::to_string(v) + "; allowed a finite number " +
         (zero_ok ? ">= 0" : "> 0");
}

}  // namespace

std::string SafetyFilter::configure(const ArmModel* model, const SafetyLimits& lim, double dt) {
  if (model == nullptr || model->nj < 1) return "safety filter: no arm model";
  const int n = model->nj;
  SafetyLimits l = lim;
  if (l.joint_speed.size() == 0) l.joint_speed = model->velocity_limit;
  for (const std::string& e :
       {perJoint("safety torque limit", l.torque_limit, n, 0, false),
        perJoint("safety joint speed limit", l.joint_speed, n, 0, true),
        positive("safety max_force", l.max_force), positive("safety max_speed", l.max_speed),
        positive("safety max_turn", l.max_turn, true),
        positive("safety torque_rate", l.torque_rate), positive("sensor rate", l.sensor_rate),
        positive("sensor timeout periods", l.sensor_timeout_periods),
        positive("hold omega", l.hold_omega), positive("resolver timeout", l.resolver_timeout_s),
        positive("control period", dt)})
    if (!e.empty()) return e;
  model_ = model;
  lim_ = l;
  dt_ = dt;
  last_.setZero(n);
  q_hold_.setZero(n);
  primed_ = false;
  setHoldInertia(VecJ::Ones(n));
  return {};
}

void SafetyFilter::trip(SafetyReason r, const VecJ& q) noexcept {
  if (reason_ != SafetyReason::kNone) return;
  reason_ = r;
  q_hold_ = q;
}

SafetyReason SafetyFilter::check(const SafetyInput& in, const VecJ& tau) noexcept {
  if (!tau.allFinite()) return SafetyReason::kNonFinite;
  if (!in.resolver_finite || resolver_stale_ * dt_ > lim_.resolver_timeout_s + 1e-9)
    return SafetyReason::kResolverWatchdog;
  if (sensor_age_ > lim_.sensor_timeout_periods / lim_.sensor_rate + 1e-9)
    return SafetyReason::kSensorWatchdog;
  if (in.f_m.head<3>().allFinite() && in.f_m.head<3>().norm() > lim_.max_force)
    return SafetyReason::kForceLimit;
  for (int j = 0; j < static_cast<int>(in.qd.size()) && j < lim_.joint_speed.size(); ++j)
    if (lim_.joint_speed[j] > 0 && std::abs(in.qd[j]) > lim_.joint_speed[j])
      return SafetyReason::kJointSpeed;
  if (in.xd.head<3>().norm() > lim_.max_speed) return SafetyReason::kSpeedLimit;
  if (lim_.max_turn > 0 && in.xd.tail<3>().norm() > lim_.max_turn) return SafetyReason::kTurnLimit;
  if (in.singular) return SafetyReason::kSingularity;
  return SafetyReason::kNone;
}

SafetyReason SafetyFilter::apply(const SafetyInput& in, const VecJ& g, VecJ& tau) noexcept {
  // Watchdogs: the counters must advance.
  if (!primed_) {
    primed_ = true;
    sensor_sets_ = in.sensor_sets;
    resolver_seq_ = in.resolver_seq;
    sensor_age_ = 0;
    resolver_stale_ = 0;
  } else {
    if (in.sensor_sets != sensor_sets_) {
      sensor_sets_ = in.sensor_sets;
      sensor_age_ = 0;
    } else {
      sensor_age_ += dt_;
    }
    if (in.resolver_seq != resolver_seq_) {
      resolver_seq_ = in.resolver_seq;
      resolver_stale_ = 0;
    } else if (resolver_stale_ < 1 << 30) {
      ++resolver_stale_;
    }
  }
  if (reason_ == SafetyReason::kNone) {
    const SafetyReason r = check(in, tau);
    if (r != SafetyReason::kNone) trip(r, in.q);
  }
  if (reason_ != SafetyReason::kNone) {
    // Hold: gravity compensation and a stiff joint PD on the pose at the stop.
    const int n = static_cast<int>(in.q.size());
    tau.resize(n);
    for (int j = 0; j < n; ++j) {
      const double qd = std::isfinite(in.qd[j]) ? in.qd[j] : 0.0;
      tau[j] = g[j] + hold_kp_[j] * (q_hold_[j] - in.q[j]) - hold_kd_[j] * qd;
    }
    if (!tau.allFinite()) tau.setZero();
  }
  // Torque rate limit, then torque limits (to320s).
  const double max_step = lim_.torque_rate * dt_;
  for (int j = 0; j < static_cast<int>(tau.size()); ++j) {
    const double t = std::clamp(tau[j], last_[j] - max_step, last_[j] + max_step);
    const double lim = lim_.torque_limit[j];
    tau[j] = std::clamp(t, -lim, lim);
  }
  last_ = tau;
  return reason_;
}

}  // namespace forcelab::control
