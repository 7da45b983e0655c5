// First-order impedance, Cartesian PD (paper eq. 25) on every axis:
//   tau = J^T (Kv (xdot_c - xdot_m) + Kp (x_c - x_m)) + g
// Force axes are ignored (f_m = 0 in eq. 22 gives this law). The same free-axis law as the hybrid
// framework's (free_axis.hpp: rotational gains about the tool's axes, damping within the sampling
// limit). On a seven-joint arm the null-space posture task (posture.hpp, kinematic projector) is
// added.
#pragma once

#include "control/strategies/hybrid_force.hpp"

namespace forcelab::control {

struct CartesianPdGains {
  Vec6 Kp = Vec6::Zero(), Kv = Vec6::Zero();
  VecJ Kn, Dn;
};

class CartesianPd final : public Tuned<CartesianPd, CartesianPdGains> {
 public:
  static constexpr std::string_view kType = "cartesian_pd", kEquation = "25",
                                    kTitle = "First-order impedance (Cartesian PD)",
                                    kLaw = "tau = J^T (Kv (xdot_c - xdot_m) + Kp (x_c - x_m)) + g";
  static constexpr std::array<GainField<Gains>, 4> kGains = {{
      taskGain<Gains>(kKpSpec, &Gains::Kp),
      taskGain<Gains>(kKvSpec, &Gains::Kv),
      knGain<Gains>(),
      dnGain<Gains>(),
  }};
  static constexpr std::array<std::string_view, 0> kInternals{};
  static constexpr std::string_view kPaperRoutine = "xg()";  // Figure 3
  static constexpr double kPaperUs = 382;

  void reset(const CycleState& s, ArmData&) noexcept override {
    posture_.reset(s);
    limit_.invalidate();
  }
  void update(const CycleState& s, ArmData& d, VecJ& tau) noexcept override {
    const Vec6 f = freeAxisLaw(g_.Kp, g_.Kv, s, d, d.axes, limit_, f_limit_);
    tau = jointTorquesFor(d, Vec6(f + f_limit_)) + d.g;
    if (hasNullSpace(*s.model))
      addPostureTorque(d, postureTerm(s, posture_.q_n, g_.Kn, g_.Dn), tau);
  }

 private:
  FreeAxisLimit limit_;
  Vec6 f_limit_ = Vec6::Zero();
  Posture posture_;
};

}  // namespace forcelab::control
