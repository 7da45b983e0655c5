// Second-order impedance control with full dynamics compensation (paper section 3.2, eq. 20/21,
// Hogan 1985): the arm is linearised by computed torque (eq. 13-15) and made to follow the target
// impedance M xdd = C dxdot + K dx - f_m (eq. 10 with f = -f_m, eq. 16).
//
//   xdd_u = M^-1 (C (xd_c - xd) + K (x_c - x) - f_m)          (16)
//   u     = J^-1 (xdd_u - Jdot qdot)                          (15)
//   tau   = D u + h + g + J^T f_m                              (13, 14)  = eq. 20
//
// Everything is in the task frame: J^-1 is the cycle's task-frame inverse (damped least squares
// near a singularity, so u stays finite); Jdot qdot comes from the model in the world frame and is
// rotated into the task frame. On a seven-joint arm J^-1 is the dynamically consistent inverse
// J# = D^-1 J^T Lambda, and the null-space posture acceleration is added in its null space
// (posture.hpp): u = J# (xdd_u - Jdot qdot) + (I - J# J) u_0.
#pragma once

#include "control/strategies/posture.hpp"
#include "control/strategies/strategy.hpp"

namespace forcelab::control {

struct ImpedanceGains {
  Vec6 M = Vec6::Ones(), C = Vec6::Zero(), K = Vec6::Zero();
  VecJ Kn, Dn;
};

// Target impedance shared by eq. 20/21 and eq. 22. M about the arm's own Cartesian mass at the tool
// (10-13 kg along x, y, z at the start pose), so the force feedback (Lambda M^-1 - 1) f_m stays a
// small proportional gain; K and C give a free-space natural frequency sqrt(K/M) = 10 rad/s at
// damping ratio 1, and in contact with the 1e4 N/m table sqrt((K + k_e)/M) = 33 rad/s at 0.33.
inline constexpr ParamSpec kImpedanceMSpec{
    .name = "M",
    .unit = "kg",
    .rot_unit = "kg m^2",
    .def = linRot(10, 0.1),
    .min = 1e-3,
    .max = 1e4,
    .doc =
        "target inertia (eq. 10); below the arm's Cartesian inertia it raises the "
        "force-feedback gain Lambda/M - 1"};

class ImpedanceFull final : public Tuned<ImpedanceFull, ImpedanceGains> {
 public:
  static constexpr std::string_view kType = "impedance", kEquation = "20/21",
                                    kTitle =
                                        "Second-order impedance control with dynamics "
                                        "compensation",
                                    kLaw =
                                        "tau = D J^-1 (M^-1 (C dxdot + K dx - f_m) - Jdot "
                                        "qdot) + h + g + J^T f_m";
  static constexpr std::array<GainField<Gains>, 5> kGains = {{
      taskGain<Gains>(kImpedanceMSpec, &Gains::M),
      taskGain<Gains>({.name = "C",
                       .unit = "N s/m",
                       .rot_unit = "N m s/rad",
                       .def = linRot(200, 2),
                       .min = 0,
                       .max = 1e5,
                       .doc = "target damping on dxdot = xdot_c - xdot_m (eq. 10, 12)"},
                      &Gains::C),
      taskGain<Gains>({.name = "K",
                       .unit = "N/m",
                       .rot_unit = "N m/rad",
                       .def = linRot(1000, 10),
                       .min = 0,
                       .max = 1e6,
                       .doc = "target stiffness on dx = x_c - x_m (eq. 10, 11); pressing d past "
                              "the surface gives f = K k_e/(K + k_e) d"},
                      &Gains::K),
      knAccelGain<Gains>(),
      dnAccelGain<Gains>(),
  }};
  static constexpr std::array<std::string_view, 2> kInternals = {"xdd_u_z", "rcond"};
  static constexpr std::string_view kPaperRoutine = "impct()";  // Figure 3
  static constexpr double kPaperUs = 1200;

  /// Stateless law (but for the posture target of a seven-joint arm): the first update is what
  /// eq. 20 demands.
  void reset(const CycleState& s, ArmData&) noexcept override { posture_.reset(s); }
  /// At rest, with the environment answering the press (f_m = f), eq. 16's K dx = f.
  void restOffset(const CycleState&, ArmData& d, const VecJ& tau_load, Vec6& dx,
                  VecJ& dq) const noexcept override {
    dx = springOffset(taskWrenchFor(d, tau_load), g_.K, d.axes);
    dq.setZero();
  }
  void update(const CycleState& s, ArmData& d, VecJ& tau) noexcept override;
  void internals(InternalValues& out) const noexcept override {
    out[0] = xdd_z_;
    out[1] = rcond_;
  }

 private:
  Posture posture_;
  double xdd_z_ = 0, rcond_ = 0;
};

}  // namespace forcelab::control
