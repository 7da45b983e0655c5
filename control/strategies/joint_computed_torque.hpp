// Joint-space computed torque (paper section 4.1, eq. 24 with eq. 13; Markiewicz / Paul):
//
//   u   = qdd_c + Komega (qd_c - qd) + Ktheta (q_c - q)        (24)
//   tau = D(q) u + h(q, qd) + g(q)                              (13, by recursive Newton-Euler)
//
// With an exact model the joint error e = q_c - q obeys e'' + Komega e' + Ktheta e = 0: each joint
// a decoupled second-order system of natural frequency sqrt(Ktheta) and damping ratio
// Komega / (2 sqrt(Ktheta)). Gains per joint, in 1/s^2 and 1/s: D(q) carries each arm's own
// inertia, so the same defaults (20 rad/s, critically damped: a tenth of what 300 Hz sampling and
// the eq. 27 velocity lag allow) hold on any arm whose model is right. No force term: the contact
// force is a disturbance. Stateless, so a switch to it commands exactly what eq. 24 demands.
#pragma once

#include "control/strategies/strategy.hpp"

namespace forcelab::control {

struct JointComputedTorqueGains {
  VecJ Ktheta, Komega;
};

class JointComputedTorque final
    : public Tuned<JointComputedTorque, JointComputedTorqueGains, JointSpaceStrategy> {
 public:
  static constexpr std::string_view kType = "joint_computed_torque", kEquation = "24",
                                    kTitle = "Joint-space computed torque",
                                    kLaw =
                                        "tau = D (qdd_c + Komega (qd_c - qd) + Ktheta (q_c - "
                                        "q)) + h + g";
  static constexpr std::array<GainField<Gains>, 2> kGains = {{
      jointGain<Gains>({.name = "Ktheta",
                        .unit = "1/s^2",
                        .def = all(400),
                        .min = 0,
                        .max = 1e6,
                        .doc = "joint error stiffness: natural frequency sqrt(Ktheta) = 20 rad/s"},
                       &Gains::Ktheta),
      jointGain<Gains>({.name = "Komega",
                        .unit = "1/s",
                        .def = all(40),
                        .min = 0,
                        .max = 1e4,
                        .doc = "joint error damping: ratio Komega / (2 sqrt(Ktheta)) = 1"},
                       &Gains::Komega),
  }};
  static constexpr std::array<std::string_view, 0> kInternals{};

  void reset(const CycleState&, ArmData&) noexcept override {}
  /// At rest tau - g = D Ktheta dq: dq = Ktheta^-1 D^-1 tau_load.
  void restOffset(const CycleState& s, ArmData& d, const VecJ& tau_load, Vec6& dx,
                  VecJ& dq) const noexcept override {
    massMatrix(*s.model, d);
    dq = springOffset(VecJ(Eigen::LLT<MatJ>(d.M).solve(tau_load)), g_.Ktheta);
    dx.setZero();
  }
  void update(const CycleState& s, ArmData& d, VecJ& tau) noexcept override {
    const VecJ u =
        s.qdd_c + g_.Komega.cwiseProduct(s.qd_c - s.qd) + g_.Ktheta.cwiseProduct(s.q_c - s.q);
    rnea(*s.model, d, s.qd, u, true);
    tau = d.tau;
    if (!tau.allFinite()) tau = d.g;
  }
};

}  // namespace forcelab::control
