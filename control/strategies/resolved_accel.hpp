// Resolved acceleration control (paper section 4.3, eq. 26 with eq. 15 and 13; Luh, Walker and
// Paul 1980) with an artificial force from a repulsive potential around a spherical obstacle
// (Khatib 1986), the paper's reading of the feedforward acceleration:
//
//   xdd_u = xdd_c + M^-1 F_obs + Kv (xd_c - xd) + Kp (x_c - x)   (26, xdd_c += M^-1 F, eq. 16)
//   u     = J^-1 (xdd_u - Jdot qdot)                             (15)
//   tau   = D u + h + g                                           (13)
//
// The obstacle is a sphere of centre c = obstacle[0..2] (task frame, m) and radius r = obstacle[3]
// (m). With rho = |p - c| - r the distance of the tool point p from its surface, the potential
// U = eta/2 (1/rho - 1/rho0)^2 inside the influence distance rho0 gives the artificial force
//   F = -grad U = eta (1/rho - 1/rho0) (1/rho^2) grad(rho),  grad(rho) = (p - c)/|p - c|,
// zero for rho >= rho0. It acts on the mass M (kg per linear axis; about the arm's Cartesian mass
// at the tool makes it feel like a real force of that size). So that the cycle never divides by
// zero, rho is floored at 1 mm and the repulsive acceleration is capped at kMaxRepulsion; at the
// centre itself grad(rho) is taken as -z of the task frame (away from the surface). On a
// seven-joint arm J^-1 is the dynamically consistent inverse J# = D^-1 J^T Lambda with the
// null-space posture acceleration in its null space (posture.hpp).
#pragma once

#include "control/strategies/impedance.hpp"

namespace forcelab::control {

struct ResolvedAccelGains {
  Vec6 Kp = Vec6::Zero(), Kv = Vec6::Zero(), obstacle = Vec6::Zero(), M = Vec6::Ones();
  double rho0 = 0, eta = 0;
  VecJ Kn, Dn;
};

class ResolvedAccel final : public Tuned<ResolvedAccel, ResolvedAccelGains> {
 public:
  static constexpr double kMaxRepulsion = 50.0;  // m/s^2
  static constexpr double kMinRho = 1e-3;        // m
  static constexpr std::string_view kType = "resolved_accel", kEquation = "26",
                                    kTitle =
                                        "Resolved acceleration control with obstacle "
                                        "avoidance",
                                    kLaw =
                                        "tau = D J^-1 (xdd_c + M^-1 F_obs + Kv dxdot + Kp dx - "
                                        "Jdot qdot) + h + g, F_obs = eta (1/rho - 1/rho0) "
                                        "rho^-2 grad(rho)";
  static constexpr std::array<GainField<Gains>, 8> kGains = {{
      taskGain<Gains>({.name = "Kp",
                       .unit = "1/s^2",
                       .def = all(100),
                       .min = 0,
                       .max = 1e6,
                       .doc = "Cartesian error stiffness: natural frequency sqrt(Kp) = 10 rad/s"},
                      &Gains::Kp),
      taskGain<Gains>({.name = "Kv",
                       .unit = "1/s",
                       .def = all(20),
                       .min = 0,
                       .max = 1e4,
                       .doc = "Cartesian error damping: ratio Kv / (2 sqrt(Kp)) = 1"},
                      &Gains::Kv),
      vectorGain<Gains>({.name = "obstacle",
                         .unit = "m",
                         .def = {0, 0.1, -0.05, 0.02, 0, 0, 0},
                         .min = -10,
                         .max = 10,
                         .doc = "sphere obstacle: centre x y z in the task frame, then its radius; "
                                "default 10 cm along y of the start pose"},
                        4, &Gains::obstacle),
      scalarGain<Gains>({.name = "rho0",
                         .unit = "m",
                         .def = all(0.05),
                         .min = 0,
                         .max = 10,
                         .doc = "influence distance from the obstacle's surface"},
                        &Gains::rho0),
      scalarGain<Gains>({.name = "eta",
                         .unit = "N m^3",
                         .def = all(1.2e-4),
                         .min = 0,
                         .max = 1e3,
                         .doc = "repulsion gain (0: no obstacle); the default holds the tool 1.5 "
                                "cm off the surface against a 2.5 cm position error"},
                        &Gains::eta),
      taskGain<Gains>({.name = "M",
                       .unit = "kg",
                       .rot_unit = "kg m^2",
                       .def = linRot(10, 0.1),
                       .min = 1e-3,
                       .max = 1e4,
                       .doc = "mass the artificial force acts on, xdd_c += M^-1 F (eq. 16); "
                              "about the arm's Cartesian mass at the tool"},
                      &Gains::M),
      knAccelGain<Gains>(),
      dnAccelGain<Gains>(),
  }};
  static constexpr std::array<std::string_view, 2> kInternals = {"rho", "a_rep"};
  static constexpr std::string_view kPaperRoutine = "xfct()";  // Figure 3
  static constexpr double kPaperUs = 1261;

  void reset(const CycleState& s, ArmData&) noexcept override { posture_.reset(s); }
  /// At rest tau - g = D J^-1 Kp dx: dx = Kp^-1 Jt D^-1 tau_load.
  void restOffset(const CycleState& s, ArmData& d, const VecJ& tau_load, Vec6& dx,
                  VecJ& dq) const noexcept override;
  void update(const CycleState& s, ArmData& d, VecJ& tau) noexcept override;
  void internals(InternalValues& out) const noexcept override {
    out[0] = rho_;
    out[1] = a_rep_;
  }

  /// The repulsive acceleration M^-1 F at tool position p (task frame); also the distance rho.
  Vec3 repulsion(const Vec3& p, double* rho = nullptr) const noexcept;

 private:
  Posture posture_;
  double rho_ = 0, a_rep_ = 0;
};

}  // namespace forcelab::control
