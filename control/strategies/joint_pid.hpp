// Joint-space PID position control (paper section 4.1, eq. 23), with optional gravity
// compensation (the paper's pdg(), eq. 23 + 9):
//
//   tau = Ktheta (q_c - q) + Komega (qd_c - qd) + Ki int(q_c - q) dt + gravcomp g(q)
//
// Gains are per joint. q_c, qd_c come from the control stack, which resolves the commanded tool
// velocity into joint rates (qd_c = J^-1 xd_c) and integrates them while a joint-space law runs.
// Bumpless: reset() sets the integral so that the first update commands the previous cycle's
// torque (tau_last) wherever Ki > 0. The integral's torque is clamped to the model's torque limit
// (anti-windup), so pushing against a surface cannot wind it beyond what the motors deliver.
#pragma once

#include "control/strategies/strategy.hpp"

namespace forcelab::control {

struct JointPidGains {
  VecJ Ktheta, Komega, Ki, gravcomp;
};

class JointPid final : public Tuned<JointPid, JointPidGains, JointSpaceStrategy> {
 public:
  static constexpr std::string_view kType = "joint_pid", kEquation = "23",
                                    kTitle = "Joint-space PID position control",
                                    kLaw =
                                        "tau = Ktheta (q_c - q) + Komega (qd_c - qd) + Ki "
                                        "int(q_c - q) dt + gravcomp g";
  // Defaults for any arm, from its own joint inertias: per unit of I_j = 1/(D^-1)_jj, each joint's
  // effective inertia at the start pose (GainScale::kJointInertia; the simulation fills them in
  // at load): Ktheta = w^2 I_j and Komega = 1.2 w I_j for w = 25 rad/s, an integral time
  // Ktheta/Ki = 0.2 s (Routh: stable while Ki < Komega Ktheta / I). Sized on I_j rather than on
  // the mass matrix's diagonal D_jj, the joint loops stay stable on coupled modes too (the Panda's
  // joints 1 and 3 counter-rotating: 0.02 kg m^2 against D_11 = 1.07); the sampled loop's
  // Komega T / inertia is 0.1 at 300 Hz on every joint of every arm.
  static constexpr std::array<GainField<Gains>, 4> kGains = {{
      jointGain<Gains>({.name = "Ktheta",
                        .unit = "N m/rad",
                        .def = all(625),
                        .min = 0,
                        .max = 1e6,
                        .doc = "joint stiffness (default 625/s^2 x I_j)",
                        .scale = GainScale::kJointInertia},
                       &Gains::Ktheta),
      jointGain<Gains>({.name = "Komega",
                        .unit = "N m s/rad",
                        .def = all(30),
                        .min = 0,
                        .max = 1e5,
                        .doc = "joint damping (default 30/s x I_j)",
                        .scale = GainScale::kJointInertia},
                       &Gains::Komega),
      jointGain<Gains>({.name = "Ki",
                        .unit = "N m/(rad s)",
                        .def = all(3125),
                        .min = 0,
                        .max = 1e7,
                        .doc = "joint integral gain (0: the paper's pd()); its torque is clamped "
                               "to the joint's torque limit (default 3125/s^3 x I_j)",
                        .scale = GainScale::kJointInertia},
                       &Gains::Ki),
      jointGain<Gains>({.name = "gravcomp",
                        .def = all(1),
                        .min = 0,
                        .max = 1,
                        .doc = "gravity compensation (1: the paper's pdg(), 0: none; values "
                               "between scale it)"},
                       &Gains::gravcomp),
  }};
  static constexpr std::array<std::string_view, 2> kInternals = {"int_tau_j2", "err_j2"};
  static constexpr std::string_view kPaperRoutine = "pid()";  // Figure 3
  static constexpr double kPaperUs = 35;

  void configure(const ParamValues& p, const ArmModel& model) override;
  void reset(const CycleState& s, ArmData& d) noexcept override;
  /// Where Ki > 0 the integral takes the load on in reset(); elsewhere the spring Ktheta carries
  /// what gravcomp g does not: Ktheta dq = tau_load + (1 - gravcomp) g.
  void restOffset(const CycleState& s, ArmData& d, const VecJ& tau_load, Vec6& dx,
                  VecJ& dq) const noexcept override;
  void update(const CycleState& s, ArmData& d, VecJ& tau) noexcept override;
  void internals(InternalValues& out) const noexcept override {
    out[0] = int_tau_;
    out[1] = err_;
  }

 private:
  void gainsChanged(const Gains& old) noexcept override;
  void clampIntegral(const ArmModel& m) noexcept;
  VecJ integ_;  // rad s
  double int_tau_ = 0, err_ = 0;
};

}  // namespace forcelab::control
