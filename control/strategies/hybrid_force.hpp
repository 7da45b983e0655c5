// The hybrid position/force framework shared by every explicit force law (paper sections 2.1, 4.2,
// 6.4), as a template over the law: on the task axes the switch has made force controlled, the
// law's force; on the free axes first-order impedance (Cartesian PD, eq. 25, with its rotational
// gains about the tool's axes and its damping within the sampling limit: free_axis.hpp); joint
// torques through the Jacobian transpose plus gravity compensation; on a seven-joint arm the
// null-space posture task (posture.hpp, kinematic projector) holds the elbow where the law
// started.
//
// Bumpless: a law starts from the task force the previous torque held, at a switch between laws
// (reset) and where an axis enters force control (position -> force): the free-axis law's last
// force on that axis, so the actuators see no step. (A start capped at the measured force was
// tried against issue 12's kick after a false release: it steps the joint torques by about
// 9.5 N m at the re-entry instead of 0.05-0.17 N m, and the arm, dropped from the free-axis law's
// Kv xdot_c push, rebounds off the surface and the switch chatters: 5-11 switches in the impact
// transient of tests/app/test_safety_teleop.cpp's HybridNoise press instead of 1-3, and with the
// single-sample release 14-18 releases in 10 s on two seeds of four. The kick's cause was the
// false release itself, which the hybrid switch no longer makes: hybrid.release_ticks.)
//
// A law is a small struct:
//   struct Gains : FreeAxisGains { ... };             its gains (Kv and Kp come with the base)
//   static constexpr std::array<GainField<Gains>, N> kGains;   the table (ends with kvGain, kpGain;
//                                                    the framework appends the posture gains)
//   static constexpr std::string_view kType, kEquation, kTitle, kLaw;
//   static constexpr std::array<std::string_view, K> kInternals;  names of internals(), K <= 4
//   void start(int axis, const CycleState&, const Gains&, double f_now)   entering force control:
//        set the law's state so that it commands f_now now (bumpless: f_now is the force the
//        previous torque held on that axis)
//   double force(int axis, const CycleState&, const Gains&)     the force (or torque) it applies
// and optionally  void gainsChanged(const Gains& old, const Gains& now),
//                 void internals(InternalValues&) const,  double filterPole(const Gains&) const.
#pragma once

#include <array>
#include <string_view>

#include "control/model/task_math.hpp"
#include "control/strategies/free_axis.hpp"
#include "control/strategies/posture.hpp"
#include "control/strategies/strategy.hpp"

namespace forcelab::control {

/// Gains every hybrid law shares: active damping on the force axes, the free axes' PD, and the
/// null-space posture gains (seven-joint arms).
struct FreeAxisGains {
  Vec6 Kv = Vec6::Zero(), Kp = Vec6::Zero();
  VecJ Kn, Dn;
};

inline constexpr ParamSpec kKvSpec{
    .name = "Kv",
    .unit = "N s/m",
    .rot_unit = "N m s/rad",
    .def = axes6(60, 60, 200, 1, 1, 0.1),
    .min = 0,
    .max = 5000,
    .doc =
        "active damping on force axes and velocity gain on free axes (eq. 1-6, 25); paper used "
        "10 N s/m on the real arm. Rotational defaults are small because the wrist is light "
        "(joint 6: 0.001 kg m^2): Kv T / I must stay well below 2 at 300 Hz"};
// Kp about the tool's x and y holds the tool upright while it presses: with its tip held on the
// surface (friction), the tool can only turn about the tip, and the arm's push through the wrist
// centre L = 0.2 m above it tips it over once F L exceeds the stiffness the actuators deliver,
// s Kp (a column buckling: F_cr = s Kp / L). At 30 N m/rad a 35 % actuator error (s = 0.65) put
// F_cr at 97 N, under the 106-134 N strike of the arm sagging onto a 2e4 N/m table (the sag
// alone, with no free-air switch, struck at 106 N), and the tool rocked to 0.7 rad until the
// joint speed limit stopped it (issue 18). 60 N m/rad keeps F_cr above the 150 N force limit
// down to s = 0.5. It is also the translational stiffness seen through the tool's lever
// (1500 N/m x 0.2^2 m^2), so neither end of the tool is the soft one.
inline constexpr ParamSpec kKpSpec{
    .name = "Kp",
    .unit = "N/m",
    .rot_unit = "N m/rad",
    .def = axes6(1500, 1500, 1500, 60, 60, 3),
    .min = 0,
    .max = 1e5,
    .doc = "position stiffness on free (position-controlled) axes (eq. 25)"};
inline constexpr ParamSpec kKffSpec{
    .name = "Kff",
    .def = all(1.0),
    .min = 0,
    .max = 2,
    .doc = "feedforward of the reference force (1: the paper's 'with feedforward', 0: pure law)"};

template <class G>
constexpr GainField<G> kvGain() {
  return taskGain<G>(kKvSpec, &G::Kv);
}
template <class G>
constexpr GainField<G> kpGain() {
  return taskGain<G>(kKpSpec, &G::Kp);
}

template <class Law>
class HybridForce final : public Tuned<HybridForce<Law>, typename Law::Gains, HybridStrategy> {
  using Base = Tuned<HybridForce<Law>, typename Law::Gains, HybridStrategy>;

 public:
  using Gains = typename Law::Gains;
  static constexpr auto kGains =
      concat(Law::kGains, std::array<GainField<Gains>, 2>{{knGain<Gains>(), dnGain<Gains>()}});
  static constexpr const auto& kInternals = Law::kInternals;
  static constexpr std::string_view kType = Law::kType, kEquation = Law::kEquation,
                                    kTitle = Law::kTitle, kLaw = Law::kLaw;
  /// The paper's Figure 3: xfg(), hybrid force control with sgtoft and gravcomp, 578 us.
  static constexpr std::string_view kPaperRoutine = "xfg()";
  static constexpr double kPaperUs = 578;

  void reset(const CycleState& s, ArmData& d) noexcept override {
    posture_.reset(s);
    limit_.invalidate();
    prev_ = s.sig.shybrid;
    f_prev_ = taskWrenchFor(d, s.tau_last - d.g);  // the wrench the previous torque held
    for (int i = 0; i < kAxes; ++i)
      if (s.sig.shybrid.force(i)) law_.start(i, s, this->g_, f_prev_[i]);
  }

  void update(const CycleState& s, ArmData& d, VecJ& tau) noexcept override {
    const Gains& g = this->g_;
    // eq. 25 on the free axes (free_axis.hpp), the law on the force axes.
    const auto free = static_cast<std::uint8_t>(~s.sig.shybrid.bits & d.axes & kAllAxes);
    Vec6 f = freeAxisLaw(g.Kp, g.Kv, s, d, free, limit_, f_limit_);
    for (int i = 0; i < kAxes; ++i) {
      if (s.sig.shybrid.force(i)) {
        if (!prev_.force(i)) law_.start(i, s, g, f_prev_[i]);
        f[i] = law_.force(i, s, g);
      }
    }
    prev_ = s.sig.shybrid;
    f_prev_ = f;
    tau = jointTorquesFor(d, Vec6(f + f_limit_)) + d.g;
    if (hasNullSpace(*s.model)) addPostureTorque(d, postureTerm(s, posture_.q_n, g.Kn, g.Dn), tau);
  }

  /// Free axes: eq. 25's spring Kp carries the load; force axes: the law's start() takes on the
  /// force the previous torque held (reset).
  void restOffset(const CycleState& s, ArmData& d, const VecJ& tau_load, Vec6& dx,
                  VecJ& dq) const noexcept override {
    const unsigned free = ~static_cast<unsigned>(s.sig.shybrid.bits) & d.axes & kAllAxes;
    dx = springOffset(taskWrenchFor(d, tau_load), this->g_.Kp, free);
    dq.setZero();
  }

  void internals(InternalValues& out) const noexcept override {
    if constexpr (requires(const Law& l) { l.internals(out); }) law_.internals(out);
  }
  double forceFilterPole() const noexcept override {
    if constexpr (requires(const Law& l, const Gains& g) { l.filterPole(g); })
      return law_.filterPole(this->g_);
    return 0;
  }
  const Law& law() const noexcept { return law_; }

 private:
  void gainsChanged(const Gains& old) noexcept override {
    if constexpr (requires(Law & l) { l.gainsChanged(old, this->g_); })
      law_.gainsChanged(old, this->g_);
  }
  Law law_{};
  Posture posture_;
  HybridMask prev_;
  Vec6 f_prev_ = Vec6::Zero();  // the task force of the previous cycle
  FreeAxisLimit limit_;
  Vec6 f_limit_ = Vec6::Zero();  // the damping limit's wrench (free_axis.hpp)
};

}  // namespace forcelab::control
