// Every explicit force law (paper eq. 1-6) and impact control against its closed form on a fixed
// state: the start pose, z force controlled, f_c = 10 N, f_m = 8 N, tool moving into the table at
// 5 mm/s, every free axis on its command (the free-axis law then contributes nothing). The law's
// task force is read back through the square Jacobian, f = Jt^-T (tau - g); the only error is
// rounding through Jt (1e-9 of forces of ~10 N).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <random>
#include <string>

#include "control/stack/hybrid_switch.hpp"
#include "strategy_fixture.hpp"

namespace forcelab::testing {
namespace {

constexpr double kFc = 10, kFm = 8, kXd = 0.005, kE = kFc - kFm;
constexpr double kTol = 1e-9;

struct LawBench : StrategyBench {
  LawBench() {
    VecJ qd = Jt().inverse() * (Vec6() << 0, 0, kXd, 0, 0, 0).finished();
    setJoints(ddArmQ0(), qd);
    holdCommands();
    s.xd_c[2] = 0;  // force axis: no velocity command
    s.sig.ref_forc.setZero();
    s.sig.ref_forc[2] = kFc;
    s.sig.mez_forc.setZero();
    s.sig.mez_forc[2] = kFm;
    s.sig.filter_forc = s.sig.mez_forc;
    s.sig.shybrid.set(2, control::AxisMode::kForce);
    s.tau_last = gravityTorque();  // the previous law held no force
  }
  /// The task force the law commands this cycle (one update), and the clock advanced.
  Vec6 force(control::Strategy& st) {
    const VecJ tau = update(st);
    s.tau_last = tau;
    s.t += s.dt;
    return control::taskWrenchFor(d, tau - gravityTorque());
  }
  double kv() const { return 200; }  // default Kv on z
};

template <class Edit>
std::unique_ptr<control::Strategy> make(LawBench& b, const char* type, Edit edit) {
  return b.make(type,
                [&](const control::StrategyInfo& info, control::ParamValues& p) { edit(info, p); });
}

TEST(ExplicitLaws, Eq1Proportional) {
  LawBench b;
  auto st = make(b, "proportional", [](const auto& i, auto& p) { setParam(i, p, "Kfp", 0.7); });
  st->reset(b.s, b.d);
  const Vec6 f = b.force(*st);
  EXPECT_NEAR(f[2], kFc + 0.7 * kE - b.kv() * kXd, kTol);  // 10 + 1.4 - 1 = 10.4 N
  for (int i : {0, 1, 3, 4, 5}) EXPECT_NEAR(f[i], 0, kTol) << i;
}

TEST(ExplicitLaws, Eq2IntegralWithFeedforward) {
  // f = Kff f_c + Kfi int(f_c - f_m) dt - Kv xdot: the integral starts so the law holds the force
  // the previous torque held (here 0 N), then grows by e dt a cycle.
  LawBench b;
  auto st = make(b, "integral", [](const auto& i, auto& p) {
    setParam(i, p, "Kfi", 5.0);
    setParam(i, p, "Kff", 0.4);
  });
  st->reset(b.s, b.d);
  const double integ0 = (0 - 0.4 * kFc + b.kv() * kXd) / 5.0;
  for (int k = 1; k <= 30; ++k) {
    const Vec6 f = b.force(*st);
    const double integ = integ0 + k * kE * b.s.dt;
    EXPECT_NEAR(f[2], 0.4 * kFc + 5.0 * integ - b.kv() * kXd, kTol) << k;
    control::InternalValues iv{};
    st->internals(iv);
    EXPECT_NEAR(iv[0], integ, kTol) << k;
  }
}

TEST(ExplicitLaws, Eq3ProportionalIntegral) {
  LawBench b;
  auto st = make(b, "pi", [](const auto& i, auto& p) {
    setParam(i, p, "Kfp", 0.3);
    setParam(i, p, "Kfi", 4.0);
    setParam(i, p, "Kff", 0.6);
  });
  st->reset(b.s, b.d);
  const double integ0 = (0 - 0.6 * kFc - 0.3 * kE + b.kv() * kXd) / 4.0;
  for (int k = 1; k <= 30; ++k) {
    const Vec6 f = b.force(*st);
    EXPECT_NEAR(f[2], 0.6 * kFc + 0.3 * kE + 4.0 * (integ0 + k * kE * b.s.dt) - b.kv() * kXd, kTol)
        << k;
  }
}

TEST(ExplicitLaws, Eq4ProportionalDerivativeOnTheRawForce) {
  // f = f_c + Kfp e + Kfd de/dt - Kv xdot, de/dt the one-cycle difference of e = f_c - f_m.
  LawBench b;
  auto st = make(b, "pd", [](const auto& i, auto& p) {
    setParam(i, p, "Kfp", 0.5);
    setParam(i, p, "Kfd", 0.02);
  });
  st->reset(b.s, b.d);
  Vec6 f = b.force(*st);
  EXPECT_NEAR(f[2], kFc + 0.5 * kE - b.kv() * kXd, kTol);  // de = 0 on the first cycle
  b.s.sig.mez_forc[2] = 8.3;                               // e falls by 0.3 N in one cycle
  f = b.force(*st);
  EXPECT_NEAR(f[2], kFc + 0.5 * 1.7 + 0.02 * (-0.3 * 300) - b.kv() * kXd, kTol);
}

TEST(ExplicitLaws, Eq5FilteredProportionalDerivative) {
  // F = F_c + (Kfp + Kfd s)(F_c - a/(s+a) F_m) - Kv s X: on the stack's Filter_Forc and Fdot (the
  // filtered force and its derivative), with the reference's own derivative differenced.
  LawBench b;
  auto st = make(b, "pd_filtered", [](const auto& i, auto& p) {
    setParam(i, p, "Kfp", 0.5);
    setParam(i, p, "Kfd", 0.01);
    setParam(i, p, "a", 2.5);
  });
  EXPECT_DOUBLE_EQ(st->forceFilterPole(), 2.5);  // the stack's filter follows the law's a
  st->reset(b.s, b.d);
  b.s.sig.filter_forc[2] = 7.5;
  b.s.sig.fdot[2] = 12.0;
  Vec6 f = b.force(*st);
  EXPECT_NEAR(f[2], kFc + 0.5 * (kFc - 7.5) + 0.01 * (0 - 12.0) - b.kv() * kXd, kTol);
  b.s.sig.ref_forc[2] = 10.6;  // the reference steps up 0.6 N: d/dt f_c = 180 N/s this cycle
  f = b.force(*st);
  EXPECT_NEAR(f[2], 10.6 + 0.5 * (10.6 - 7.5) + 0.01 * (180.0 - 12.0) - b.kv() * kXd, kTol);
}

TEST(ExplicitLaws, Eq6SecondOrderLowPass) {
  // F = Kfp / (s (s + a)) e - Kv s X: u'' = -a u' + Kfp e, started at the held force (0 N) plus
  // the damping, u' = 0. With e held, u'_k = (Kfp e / a)(1 - r^k), r = e^(-a T) (exact), and
  // u_k = u_0 + T sum_{i=1..k} u'_i = u_0 + T (Kfp e / a)(k - r (1 - r^k) / (1 - r)).
  LawBench b;
  const double Kfp = 60, a = 7.0, T = b.s.dt;
  auto st = make(b, "lowpass2", [&](const auto& i, auto& p) {
    setParam(i, p, "Kfp", Kfp);
    setParam(i, p, "a", a);
  });
  st->reset(b.s, b.d);
  const double u0 = 0 + b.kv() * kXd, r = std::exp(-a * T);
  for (int k = 1; k <= 300; ++k) {
    const Vec6 f = b.force(*st);
    const double u = u0 + T * (Kfp * kE / a) * (k - r * (1 - std::pow(r, k)) / (1 - r));
    EXPECT_NEAR(f[2], u - b.kv() * kXd, 1e-8) << k;
  }
}

TEST(ExplicitLaws, Eq6StaysBoundedForEveryPoleInRange) {
  // a up to 1e5 rad/s is accepted; the law's own discretisation must not diverge (an explicit
  // Euler step would from a T > 2). With e held, u' tends to Kfp e / a from below and u grows
  // linearly: bounded by T Kfp e / a a cycle.
  for (double a : {600.0, 1e3, 1e5}) {
    LawBench b;
    auto st = make(b, "lowpass2", [&](const auto& i, auto& p) { setParam(i, p, "a", a); });
    st->reset(b.s, b.d);
    double prev = b.force(*st)[2];
    for (int k = 0; k < 100; ++k) {
      const double f = b.force(*st)[2];
      EXPECT_LE(std::abs(f - prev), b.s.dt * 60 * kE / a * (1 + 1e-9) + 1e-12) << a;
      prev = f;
    }
  }
}

TEST(ExplicitLaws, ImpactPhasesNegativeGainThenBlendThenIntegral) {
  // From the entry into force control: negative-gain proportional f_p = f_c + Kfp e - Kv xdot for
  // t_impact; then a linear blend over t_transition from f_p to integral control, whose integral
  // starts where f_p was (bumpless); then integral control alone. Entry here: z switches from
  // position to force at t = 0.5 s.
  LawBench b;
  const double t_imp = 0.1, t_tr = 0.05, Kfp = -0.5, Kfi = 6, Kff = 1;
  auto st = make(b, "impact", [&](const auto& i, auto& p) {
    setParam(i, p, "Kfp", Kfp);
    setParam(i, p, "Kfi", Kfi);
    setParam(i, p, "Kff", Kff);
    setParam(i, p, "t_impact", t_imp);
    setParam(i, p, "t_transition", t_tr);
  });
  b.s.sig.shybrid = control::HybridMask{};  // position mode first
  b.s.t = 0.45;
  st->reset(b.s, b.d);
  for (int k = 0; k < 15; ++k) b.force(*st);  // 50 ms in position mode
  b.s.sig.shybrid.set(2, control::AxisMode::kForce);
  const double t0 = b.s.t;
  const double f_p = kFc + Kfp * kE - b.kv() * kXd;  // 8.0 N: pushes into the surface
  double t_blend = -1, t_integral = -1, integ = 0;
  bool started = false;
  int prev_phase = 0;
  for (int k = 0; k < 90; ++k) {
    const double since = b.s.t - t0;
    const Vec6 f = b.force(*st);
    control::InternalValues iv{};
    st->internals(iv);
    const int phase = static_cast<int>(iv[0]);
    if (phase == 1 && prev_phase == 0) t_blend = since;
    if (phase == 2 && prev_phase == 1) t_integral = since;
    prev_phase = phase;
    if (since < t_imp) {  // the law's own test
      ASSERT_EQ(phase, 0) << since;
      EXPECT_NEAR(f[2], f_p, kTol) << since;
      continue;
    }
    // The integral: started at the first cycle past t_impact from f_p, plus e dt a cycle.
    integ = started ? integ + kE * b.s.dt : (f_p - Kff * kFc + b.kv() * kXd) / Kfi + kE * b.s.dt;
    started = true;
    const double f_i = Kff * kFc + Kfi * integ - b.kv() * kXd;
    const double w = std::min((since - t_imp) / t_tr, 1.0);
    EXPECT_NEAR(f[2], (1 - w) * f_p + w * f_i, 1e-8) << since;
    EXPECT_EQ(phase, w < 1 ? 1 : 2) << since;
  }
  // Switch times within one cycle of t_impact and t_impact + t_transition.
  EXPECT_NEAR(t_blend, t_imp, b.s.dt + 1e-9);
  EXPECT_NEAR(t_integral, t_imp + t_tr, b.s.dt + 1e-9);
}

TEST(ExplicitLaws, EntryIntoForceControlIsTorqueContinuous) {
  // Position -> force on z while the free-axis law pushes (the stick held as a velocity command
  // into the surface: Kv xdot_c = 200 N s/m x 0.075 m/s = 15 N): the integral starts so that the
  // law commands the free-axis law's last force on z, then moves by one cycle of integral.
  // A start from zero or from f_c would step the actuators by several N.
  LawBench b;
  auto st = b.make("integral");
  b.s.sig.shybrid = control::HybridMask{};
  b.s.xd_c[2] = 0.08;
  b.s.sig.ref_forc[2] = 0;
  st->reset(b.s, b.d);
  const Vec6 f_pos = b.force(*st);
  EXPECT_NEAR(f_pos[2], 200 * (0.08 - kXd), 1e-6);  // the push: 15 N
  b.s.sig.shybrid.set(2, control::AxisMode::kForce);
  b.s.xd_c[2] = 0;
  b.s.sig.ref_forc[2] = 1.6;
  const Vec6 f = b.force(*st);
  EXPECT_NEAR(f[2], f_pos[2] + 6.0 * (1.6 - kFm) * b.s.dt, 1e-6);
}

// ---- the hybrid switch (paper sec. 6.4) -----------------------------------------------------

Vec6 fz(double f) {
  Vec6 v = Vec6::Zero();
  v[2] = f;
  return v;
}

TEST(HybridSwitch, EntersAboveToForceOnOneTick) {
  control::HybridSwitch h;
  ASSERT_EQ(h.configure({{false, false, true, false, false, false}, 2.0, 1.0, true}), "");
  EXPECT_EQ(h.update(fz(1.99)), 0u);
  EXPECT_EQ(h.update(fz(2.0)), 0u);  // strictly above
  EXPECT_FALSE(h.mode().force(2));
  EXPECT_EQ(h.update(fz(2.01)), 1u << 2);
  EXPECT_TRUE(h.mode().force(2));
  EXPECT_EQ(h.update(fz(5)), 0u);  // already in force: no new entry
}

// Issue 18's free-air entry: the sensor reads the tool's own m a (0.57 kg at 4.2 m/s^2: 2.4 N)
// with no contact. Discounted, it makes no entry; the same reading with the tool decelerating (a
// contact stopping it: m a < 0) enters on that tick, as does a reading the inertia explains only
// in part. The discount never raises the value compared: a tool accelerating out of the surface
// (m a < 0 with no contact, 1.9 N read) does not enter.
TEST(HybridSwitch, TheToolsOwnInertiaMakesNoEntry) {
  control::HybridSwitch h;
  ASSERT_EQ(h.configure({{false, false, true, false, false, false}, 2.0, 1.0, true}), "");
  EXPECT_EQ(h.update(fz(2.4), fz(2.4)), 0u);
  EXPECT_EQ(h.update(fz(2.6), fz(2.1)), 0u);  // 0.5 N left: below 2 N
  EXPECT_EQ(h.update(fz(1.9), fz(-3.0)), 0u);
  EXPECT_FALSE(h.mode().force(2));
  EXPECT_EQ(h.update(fz(4.5), fz(2.1)), 1u << 2);  // 2.4 N beyond the inertia: contact
  h.reset();
  EXPECT_EQ(h.update(fz(2.1), fz(-3.0)), 1u << 2);  // decelerating: enters on the raw force
}

// The start-up settle: after settle(2) the next two ticks make no entry, whatever the force; the
// third enters. A reset ends it (a running arm never waits).
TEST(HybridSwitch, StartUpSettleDelaysOnlyTheFirstTicks) {
  control::HybridSwitch h;
  ASSERT_EQ(h.configure({{false, false, true, false, false, false}, 2.0, 1.0, true}), "");
  h.settle(control::HybridSwitch::kStartSettleTicks);
  EXPECT_EQ(h.update(fz(5)), 0u);
  EXPECT_EQ(h.update(fz(5)), 0u);
  EXPECT_EQ(h.update(fz(5)), 1u << 2);
  h.settle(2);
  h.reset();
  EXPECT_EQ(h.update(fz(5)), 1u << 2);
}

TEST(HybridSwitch, ReleasesOnlyAfterConsecutiveTicksBelowFromForce) {
  control::HybridSwitch h;
  ASSERT_EQ(h.configure({{false, false, true, false, false, false}, 2.0, 1.0, true, 3}), "");
  h.update(fz(3));
  // Two ticks below, one back above: the count starts again.
  h.update(fz(0.9));
  h.update(fz(0.9));
  h.update(fz(1.0));  // not below (strictly)
  h.update(fz(0.9));
  h.update(fz(0.9));
  EXPECT_TRUE(h.mode().force(2));
  h.update(fz(0.9));  // third in a row
  EXPECT_FALSE(h.mode().force(2));
  // In the band (1 N .. 2 N) nothing changes either way.
  for (int k = 0; k < 10; ++k) h.update(fz(1.5));
  EXPECT_FALSE(h.mode().force(2));
  // release_ticks 1: the paper's single-sample rule.
  ASSERT_EQ(h.configure({{false, false, true, false, false, false}, 2.0, 1.0, true, 1}), "");
  h.update(fz(3));
  h.update(fz(0.99));
  EXPECT_FALSE(h.mode().force(2));
}

TEST(HybridSwitch, UnidirectionalNeverReleasesAndDisallowedAxesNeverSwitch) {
  control::HybridSwitch h;
  ASSERT_EQ(h.configure({{true, false, true, false, false, false}, 2.0, 1.0, false}), "");
  Vec6 f = Vec6::Constant(5.0);
  h.update(f);
  EXPECT_TRUE(h.mode().force(0));
  EXPECT_TRUE(h.mode().force(2));
  for (int i : {1, 3, 4, 5}) EXPECT_FALSE(h.mode().force(i)) << i;
  for (int k = 0; k < 100; ++k) h.update(Vec6::Constant(-5.0));  // contact lost
  EXPECT_TRUE(h.mode().force(0));
  EXPECT_TRUE(h.mode().force(2));
  h.setBidirectional(true);
  for (int k = 0; k < 3; ++k) h.update(Vec6::Zero());
  EXPECT_FALSE(h.mode().force(2));
  // New thresholds take effect on the next tick.
  h.setThresholds(6.0, 4.0);
  h.update(Vec6::Constant(5.0));
  EXPECT_FALSE(h.mode().force(2));
  h.update(Vec6::Constant(6.5));
  EXPECT_TRUE(h.mode().force(2));
}

TEST(HybridSwitch, NoiseCannotReleaseASteadyLightPress) {
  // A 1.6 N press measured with 0.175 N noise (the spread seen in the 0.15 N scenario), one hour
  // of 150 Hz ticks: the single-sample rule releases (P(f < 1 N) = 3e-4 a tick: about 160 times),
  // three consecutive ticks never do ((3e-4)^3 a tick: 1.5e-5 expected in the hour).
  std::mt19937_64 rng(12);
  std::normal_distribution<double> noise(0.0, 0.175);
  for (int ticks : {1, 3}) {
    control::HybridSwitch h;
    ASSERT_EQ(h.configure({{false, false, true, false, false, false}, 2.0, 1.0, true, ticks}), "");
    h.update(fz(3));
    int releases = 0;
    for (int k = 0; k < 150 * 3600; ++k) {
      const bool was = h.mode().force(2);
      h.update(fz(1.6 + noise(rng)));
      if (was && !h.mode().force(2)) {
        ++releases;
        h.update(fz(3));  // back into force control
      }
    }
    std::printf("[hybrid switch] release_ticks %d: %d releases in an hour of a 1.6 N press\n",
                ticks, releases);
    if (ticks == 1) {
      EXPECT_GT(releases, 50);
    } else {
      EXPECT_EQ(releases, 0);
    }
  }
}

}  // namespace
}  // namespace forcelab::testing
