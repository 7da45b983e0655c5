// Second-order impedance control with the steady-state approximation (paper section 3.3, eq. 22):
// velocities in the dynamics are taken as zero and the Cartesian inertia Lambda as constant, so
// neither the inverse Jacobian nor the inverse dynamics is needed:
//
//   tau = J^T Lambda M^-1 [(C dxdot + K dx) - f_m] + J^T f_m + g        (22)
//
// Lambda is a constant diagonal (the paper: "Lambda M^-1, Lambda M^-1 C and Lambda M^-1 K are
// chosen, usually as diagonal gain matrices"). Per axis, the parameter `Lambda` gives it in kg
// (kg m^2 on rotations); 0 (the default on z) takes that axis's diagonal of the model's Cartesian
// inertia at the pose where the strategy was reset (clamped to [1e-6, 1e4]), held constant
// afterwards. With Lambda = M this is Cartesian PD (eq. 25) with no force feedback; with
// Lambda > M the contact force enters as proportional force control with Kfp = Lambda/M - 1, the
// equivalence the paper cites [33]. On a seven-joint arm the null-space posture task is added
// through the kinematic projector (posture.hpp): the law has no dynamics to be consistent with.
#pragma once

#include "control/strategies/impedance.hpp"
#include "control/strategies/posture.hpp"

namespace forcelab::control {

struct ImpedanceSsGains {
  Vec6 M = Vec6::Ones(), C = Vec6::Zero(), K = Vec6::Zero(), Lambda = Vec6::Zero();
  VecJ Kn, Dn;
};

class ImpedanceSteadyState final : public Tuned<ImpedanceSteadyState, ImpedanceSsGains> {
 public:
  static constexpr std::string_view kType = "impedance_ss", kEquation = "22",
                                    kTitle =
                                        "Second-order impedance control, steady-state "
                                        "approximation",
                                    kLaw =
                                        "tau = J^T Lambda M^-1 ((C dxdot + K dx) - f_m) + J^T "
                                        "f_m + g";
  // Defaults: Cartesian PD gains known stable on this arm (cartesian_pd's), and Lambda = M on x, y
  // and the rotations, so those axes have no force feedback: there the tool's own inertial force,
  // measured through the light wrist and fed back (1 - Lambda/M) f_m with the sensor's delay,
  // shakes joints 4-6 already at Lambda/M = 1.12 (measured). On z, 0 takes the model's Lambda_zz
  // (12.6 kg at the start pose): Kfp = Lambda/M - 1 = 0.26 on the contact force.
  static constexpr std::array<GainField<Gains>, 6> kGains = {{
      taskGain<Gains>({.name = "M",
                       .unit = "kg",
                       .rot_unit = "kg m^2",
                       .def = linRot(10, 0.1),
                       .min = 1e-3,
                       .max = 1e4,
                       .doc = "target inertia (eq. 10)"},
                      &Gains::M),
      // Rotations: J^T gains see the light wrist (joints 4-6: 0.013, 0.020, 0.00093 kg m^2), so
      // they must be small. Measured: 40 / 2 (cartesian_pd's) diverge within 50 ms once a
      // rotation error appears (a stick roll, or a switch from joint_pid); 10 / 0.5 on rx, ry and
      // 1 / 0.05 on rz track a 0.5 rad/s roll command.
      taskGain<Gains>({.name = "C",
                       .unit = "N s/m",
                       .rot_unit = "N m s/rad",
                       .def = axes6(60, 60, 200, 0.5, 0.5, 0.05),
                       .min = 0,
                       .max = 1e5,
                       .doc = "target damping; the torque gain is Lambda M^-1 C"},
                      &Gains::C),
      taskGain<Gains>({.name = "K",
                       .unit = "N/m",
                       .rot_unit = "N m/rad",
                       .def = axes6(1500, 1500, 1500, 10, 10, 1),
                       .min = 0,
                       .max = 1e6,
                       .doc = "target stiffness; the torque gain is Lambda M^-1 K"},
                      &Gains::K),
      taskGain<Gains>({.name = "Lambda",
                       .unit = "kg",
                       .rot_unit = "kg m^2",
                       .def = axes6(10, 10, 0, 0.1, 0.1, 0.1),
                       .min = 0,
                       .max = 1e4,
                       .doc = "constant diagonal Cartesian inertia; 0: the model's Cartesian "
                              "inertia diagonal at the pose where the strategy starts; Lambda/M - "
                              "1 is the force-feedback gain"},
                      &Gains::Lambda),
      knGain<Gains>(),
      dnGain<Gains>(),
  }};
  static constexpr std::array<std::string_view, 1> kInternals = {"f_z"};
  static constexpr std::string_view kPaperRoutine = "imp()";  // Figure 3
  static constexpr double kPaperUs = 550;

  /// Samples the model's Lambda at the present pose for the axes with Lambda = 0. Otherwise
  /// stateless: the first update is what eq. 22 demands.
  void reset(const CycleState& s, ArmData& d) noexcept override;
  /// At rest, with the environment answering the press (f_m = f), K dx = f.
  void restOffset(const CycleState&, ArmData& d, const VecJ& tau_load, Vec6& dx,
                  VecJ& dq) const noexcept override {
    dx = springOffset(taskWrenchFor(d, tau_load), g_.K, d.axes);
    dq.setZero();
  }
  void update(const CycleState& s, ArmData& d, VecJ& tau) noexcept override;
  void internals(InternalValues& out) const noexcept override { out[0] = f_z_; }
  /// The diagonal Lambda in use (task frame).
  const Vec6& lambda() const noexcept { return lambda_; }

 private:
  void gainsChanged(const Gains&) noexcept override { combine(); }
  void combine() noexcept;
  // Until the first reset (which always comes before the first update) the automatic entries hold
  // a plausible value for the DD Arm II at its start pose.
  Vec6 lambda_auto_ = (Vec6() << 12, 12, 12, 0.4, 0.4, 0.001).finished();
  Vec6 lambda_ = Vec6::Ones();
  Posture posture_;
  double f_z_ = 0;
};

}  // namespace forcelab::control
