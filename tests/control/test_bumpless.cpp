// Switching strategy, or a gain, while running is bumpless (issues 3 and 12): the new law starts
// from the present state, so its first torque differs from the old law's last torque by no more
// than the new law itself demands. A realistic state from the model: the start pose pressed into
// the table (force mode on z for the hybrid laws).
#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "control/strategies/strategy.hpp"
#include "strategy_fixture.hpp"

namespace forcelab::testing {
namespace {

StrategyBench pressing() {
  StrategyBench b;
  b.s.sig.mez_forc.setZero();
  b.s.sig.mez_forc[2] = 10.0;  // N, tool on the table
  b.s.sig.filter_forc = b.s.sig.mez_forc;
  b.s.sig.ref_forc = b.s.sig.mez_forc;
  b.s.sig.shybrid.set(2, control::AxisMode::kForce);
  b.s.tau_last = b.gravityTorque() + b.Jt().transpose() * b.s.sig.ref_forc;  // pressing with 10 N
  return b;
}

// Runs A for 150 cycles (0.5 s) on the steady pressing state, then B.reset() with tau_last = A's
// last torque, and returns |tau_B(first) - tau_A(last)|.
double jump(const char* a, const char* b_type, StrategyBench& b, VecJ* tau_a_out = nullptr) {
  auto A = b.make(a);
  A->reset(b.s, b.d);
  VecJ tau_a = b.s.tau_last;
  for (int k = 0; k < 150; ++k) {
    A->update(b.s, b.d, tau_a);
    b.s.tau_last = tau_a;
    b.s.t += b.s.dt;
  }
  auto B = b.make(b_type);
  B->reset(b.s, b.d);
  VecJ tau_b = b.s.tau_last;
  B->update(b.s, b.d, tau_b);
  if (tau_a_out) *tau_a_out = tau_a;
  return (tau_b - tau_a).norm();
}

// A state where a naive start shows: a force error (f_m = 8 N against f_c = 10 N), the tool moving
// into the table at 5 mm/s (the Kv term is not zero) and Kff = 0.5 where a law has it, so the
// force a law must start from is neither f_c, nor Kff f_c, nor zero.
StrategyBench erring() {
  StrategyBench b = pressing();
  const VecJ qd = b.Jt().inverse() * (Vec6() << 0, 0, 0.005, 0, 0, 0).finished();
  b.setJoints(b.s.q, qd);
  b.holdCommands();
  b.s.xd_c[2] = 0;
  b.s.sig.mez_forc[2] = 8.0;
  b.s.sig.filter_forc[2] = 8.0;
  return b;
}
void halfFeedforward(const control::StrategyInfo& info, control::ParamValues& p) {
  setParam(info, p, "Kff", 0.5);
}

TEST(Bumpless, BetweenHybridForceLaws) {
  // A runs 0.5 s on the erring state, then B takes over. The stateful laws (integral, pi,
  // lowpass2) must start from the force A's last torque held, f_held = Jt^-T (tau_A - g): their
  // first force is f_held plus one cycle of their own dynamics. The stateless ones (proportional,
  // pd, pd_filtered, impact's first phase) command their law at once. So the first force of B is,
  // on z (Kv 200, e = 2 N, xdot = 5 mm/s, T = 1/300 s, defaults otherwise):
  //   integral, pi:  f_held + Kfi e T
  //   lowpass2:      f_held + T (Kfp e / a)(1 - e^(-a T))
  //   proportional:  f_c + Kfp e - Kv xdot;  impact: the same with its Kfp = -0.5
  //   pd:            f_c + Kfp e - Kv xdot (no derivative yet); pd_filtered: f_c + Kfp (f_c -
  //                  Filter_Forc) - Kfd Fdot - Kv xdot, Fdot = 0 here
  // and zero on every other axis. A naive start (integral at zero: Kff f_c - Kv xdot = 4 N instead
  // of f_held) misses by several N. Tolerance 1e-6 N: rounding through Jt.
  const double e = 2.0, xd = 0.005, Kv = 200, T = 1.0 / 300, fc = 10;
  const char* laws[] = {"proportional", "integral", "pi",    "pd",
                        "pd_filtered",  "lowpass2", "impact"};
  for (const char* a : laws) {
    for (const char* c : laws) {
      StrategyBench b = erring();
      auto A = b.make(a, halfFeedforward);
      A->reset(b.s, b.d);
      VecJ tau_a = b.s.tau_last;
      for (int k = 0; k < 150; ++k) {
        A->update(b.s, b.d, tau_a);
        b.s.tau_last = tau_a;
        b.s.t += b.s.dt;
      }
      const Vec6 f_held = control::taskWrenchFor(b.d, tau_a - b.gravityTorque());
      auto B = b.make(c, halfFeedforward);
      B->reset(b.s, b.d);
      VecJ tau_b = b.s.tau_last;
      B->update(b.s, b.d, tau_b);
      const Vec6 f_b = control::taskWrenchFor(b.d, tau_b - b.gravityTorque());
      const std::string t = c;
      const control::StrategyInfo& info = *control::findStrategy(c);
      auto gain = [&](const char* name) {  // z's value (a scalar gain's only one)
        const control::GainValue v =
            control::defaultParams(info, 6)
                .v[static_cast<std::size_t>(control::paramIndex(info, name))];
        return v.size() > 2 ? v[2] : v[0];
      };
      double want = 0;
      if (t == "integral" || t == "pi") {
        want = f_held[2] + gain("Kfi") * e * T;
      } else if (t == "lowpass2") {
        const double al = gain("a");
        want = f_held[2] + T * (gain("Kfp") * e / al) * (1 - std::exp(-al * T));
      } else {
        // proportional, pd, impact; pd_filtered too (Filter_Forc = f_m, Fdot = 0 here)
        want = fc + gain("Kfp") * e - Kv * xd;
      }
      EXPECT_NEAR(f_b[2], want, 1e-6) << a << " -> " << c;
      for (int i : {0, 1, 3, 4, 5}) EXPECT_NEAR(f_b[i], 0, 1e-6) << a << " -> " << c << " " << i;
    }
  }
}

TEST(Bumpless, GainChangesKeepTheIntegralsContribution) {
  // A live gain change (setParams) of a running law: the integral keeps its contribution
  // Kfi int(e) (rescaled to the new gain), so the next force differs from the last only by one
  // cycle of the new law's dynamics: + Kfi_new e T for integral, pi and impact's integral phase;
  // for lowpass2 (Kfp and a changed) u is continuous and moves by T u' with u' from the new
  // gains. A naive change (the integral kept as it was) jumps by (Kfi_new - Kfi_old) int(e).
  const double e = 2.0, T = 1.0 / 300;
  for (const char* type : {"integral", "pi", "impact", "lowpass2"}) {
    StrategyBench b = erring();
    const control::StrategyInfo& info = *control::findStrategy(type);
    control::ParamValues p = control::defaultParams(info, 6);
    halfFeedforward(info, p);
    std::string err;
    auto st = control::makeStrategy(info, p, b.model, err);
    ASSERT_TRUE(st) << err;
    st->reset(b.s, b.d);
    VecJ tau = b.s.tau_last;
    for (int k = 0; k < 120; ++k) {  // 0.4 s: impact is past t_impact + t_transition (0.3 s)
      st->update(b.s, b.d, tau);
      b.s.tau_last = tau;
      b.s.t += b.s.dt;
    }
    const Vec6 f_before = control::taskWrenchFor(b.d, tau - b.gravityTorque());
    double du_new = 0;
    if (std::string(type) == "lowpass2") {
      control::InternalValues iv{};
      st->internals(iv);
      setParam(info, p, "Kfp", 150.0);
      setParam(info, p, "a", 4.0);
      // u' before the change, from the last two outputs' difference: u_k - u_{k-1} = T u'_k.
      VecJ tau2 = tau;
      st->update(b.s, b.d, tau2);  // one more cycle with the old gains
      const Vec6 f2 = control::taskWrenchFor(b.d, tau2 - b.gravityTorque());
      const double du_old = (f2[2] - f_before[2]) / T;
      du_new = du_old * std::exp(-4.0 * T) + (150.0 * e / 4.0) * (1 - std::exp(-4.0 * T));
      st->setParams(p);
      VecJ tau3 = tau2;
      st->update(b.s, b.d, tau3);
      const Vec6 f3 = control::taskWrenchFor(b.d, tau3 - b.gravityTorque());
      EXPECT_NEAR(f3[2], f2[2] + T * du_new, 1e-6) << type;
      continue;
    }
    setParam(info, p, "Kfi", 15.0);
    st->setParams(p);
    VecJ tau_after = tau;
    st->update(b.s, b.d, tau_after);
    const Vec6 f_after = control::taskWrenchFor(b.d, tau_after - b.gravityTorque());
    EXPECT_NEAR(f_after[2], f_before[2] + 15.0 * e * T, 1e-6) << type;
  }
}

TEST(Bumpless, AGainSetToZeroAndBackDoesNotBringAStaleIntegralBack) {
  // The rescale rule: where the new gain is zero the integral restarts from zero.
  StrategyBench b = erring();
  const control::StrategyInfo& info = *control::findStrategy("integral");
  control::ParamValues p = control::defaultParams(info, 6);
  std::string err;
  auto st = control::makeStrategy(info, p, b.model, err);
  ASSERT_TRUE(st) << err;
  st->reset(b.s, b.d);
  VecJ tau = b.s.tau_last;
  for (int k = 0; k < 60; ++k) st->update(b.s, b.d, tau);
  setParam(info, p, "Kfi", 0.0);
  st->setParams(p);
  control::InternalValues iv{};
  st->internals(iv);
  EXPECT_EQ(iv[0], 0.0);
}

TEST(Bumpless, FromAnyLawToImpedanceAndCartesianPd) {
  // impedance, impedance_ss and cartesian_pd are stateless: their first torque is their law at
  // the present state, so the jump must equal exactly |tau_law(state) - tau_A| -- no extra from
  // starting. Their own demand at this state (zero pose and velocity error, f_m = 10 N) is:
  //   cartesian_pd:  J^T 0 + g              (the contact force is not fed back)
  //   impedance_ss:  J^T [(1 - Lambda/M) f_m] + g   (default Lambda = M on x, y, model on z)
  //   impedance:     D J^-1 M^-1(-f_m) + g + J^T f_m   (f_m accelerates the target mass)
  // A hybrid law holding 10 N commands g + J^T f_c, so the jump to cartesian_pd is |J^T f_c|
  // (the 10 N press is let go) and to impedance_ss |J^T (Lambda/M f_m)|; compare against these.
  for (const auto& info : control::strategies()) {
    for (const char* c : {"impedance", "impedance_ss", "cartesian_pd"}) {
      StrategyBench b = pressing();
      VecJ tau_a;
      const double j = jump(std::string(info.type).c_str(), c, b, &tau_a);
      // The new law evaluated on its own, from a fresh object reset on the same state.
      auto fresh = b.make(c);
      fresh->reset(b.s, b.d);
      VecJ own = b.s.tau_last;
      fresh->update(b.s, b.d, own);
      EXPECT_NEAR(j, (own - tau_a).norm(), 1e-9 * (1 + own.norm())) << info.type << " -> " << c;
    }
  }
  // And the size of cartesian_pd's own demand from a hybrid law holding 10 N: exactly J^T f_c.
  StrategyBench b = pressing();
  VecJ tau_a;
  const double j = jump("integral", "cartesian_pd", b, &tau_a);
  EXPECT_NEAR(j, (b.Jt().transpose() * b.s.sig.ref_forc).norm(), 1e-6);
}

TEST(Bumpless, IntoJointPidHoldsThePress) {
  // joint_pid starts its integral at the previous torque: from integral control pressing with
  // 10 N, its first torque is the same (the integral holds J^T f_c), to rounding.
  StrategyBench b = pressing();
  EXPECT_LT(jump("integral", "joint_pid", b), 1e-6);
}

}  // namespace
}  // namespace forcelab::testing
