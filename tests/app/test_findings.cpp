// The paper's experimental findings (Volpe & Khosla, sections 6 and 7) as scenario tests: the real
// forcelab program, real Bullet, the real control stack. Each test writes a scenario, runs it
// headless and reads log.csv / summary.json. The plant: effective mass m ~ 10 kg at the tool along
// z, table stiffness k (1e4 N/m unless said), default Kv_z = 200 N s/m, 300 Hz control, sensor
// noise 0.1 N. Tolerances are argued next to each check from that plant.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <string>

#include "common/run_forcelab.hpp"

namespace ft = forcelab::testing;

namespace {

std::string input(const std::string& entries) { return "input:\n" + entries; }
ft::ScenarioRun run(const std::string& body) {
  ft::TempDir dir("forcelab-finding");
  ft::ScenarioRun r = ft::runScenario(dir, ft::scenarioText(body));
  EXPECT_TRUE(r.result.status == 0 || r.result.status == 3) << r.result.err;
  EXPECT_GT(r.log.rows, 0u) << r.result.err;
  return r;
}

}  // namespace

// ---- a. integral control tracks force steps; proportional control's error and overshoot -------

// Paper sec. 7: integral control "provided zero steady-state error" and, by its lag, does not react
// faster than the environment, so it keeps contact. Approach at 0.05 m/s (deflection 0.25: on
// contact the same deflection is 5 N), then 15 N and 10 N steps.
// Tolerance 2% of the reference, on the mean of TrueForc over the last 0.5 s of each 1.2 s step:
// the slow closed-loop pole is ~Kfi = 6 /s (time constant 0.17 s; (Kv/k) f'' + f' = Kfi e), so
// 0.7 s after a step the transient is e^-4 ~ 2% of the step and still shrinking; the force's
// noise-driven wander (std 0.1-0.15 N, correlation time ~0.17 s) averages to ~0.05 N over 0.5 s.
// Seen: 0.1-0.8% over four seeds. A proportional law, or a sensor bias, would fail it.
TEST(Findings, IntegralTracksForceStepsWithoutLosingContact) {
  const auto r = run("duration: 4.9\ncontroller: {type: integral}\n" +
                     input(ft::stickZ(0, 0.25) + ft::stickZ(2.5, 0.75) + ft::stickZ(3.7, 0.5)));
  const double t_contact = ft::firstTime(r.log, "contact");
  ASSERT_GT(t_contact, 0.9);
  ASSERT_LT(t_contact, 1.1);  // 5 cm at 0.05 m/s
  struct Step {
    double t0, t1, ref;
  };
  for (const Step s : {Step{2.0, 2.5, 5}, Step{3.2, 3.7, 15}, Step{4.4, 4.9, 10}}) {
    const double ref = ft::mean(ft::window(r.log, "RefForc[2]", s.t0, s.t1));
    EXPECT_NEAR(ref, s.ref, 1e-9);
    const double f = ft::mean(ft::window(r.log, "TrueForc[2]", s.t0, s.t1));
    std::printf("[integral steps] ref %.1f N: TrueForc mean %.3f N (%.2f%%)\n", s.ref, f,
                100 * (f - s.ref) / s.ref);
    EXPECT_NEAR(f, s.ref, 0.02 * s.ref);
  }
  // Never off the surface after the first touch (the simulator's own contact signal).
  EXPECT_EQ(ft::contactLossesAfter(r.log, t_contact), 0);
  EXPECT_EQ(ft::losses(r), 0);
  EXPECT_EQ(r.summary.value("mode_switches", -1), 1);
  EXPECT_FALSE(ft::safetyStopped(r));
}

// Paper sec. 7: proportional control "had a large steady state error which cannot be eliminated";
// with less accurate actuators (torque_scale s < 1) the error grows. Statics at rest:
// f_z = (s (1 + Kfp) f_c + r_z) / (1 + s Kfp) with r = -(1 - s) J^-T g, the gravity torque the
// actuators fail to deliver, seen at the tool (test_press_findings checks the number). Here only
// the ordering and a clear growth: |e| at s = 0.85 and 0.75 above 1 N and growing by > 1 N per step
// (seen 0.09, 14.6, 28.0 N: the gravity deficit dominates), while s = 1 stays within 0.3 N (3%:
// the only error left is the sensor's weight compensation, ~0.05 N, and the noise wander), and no
// run ends in a safety stop. (At s = 0.7 the light wrist's gravity deficit tilts the tool by
// 0.7 rad, to within a few degrees of the wrist singularity, and the singularity stop ends the
// run at 0.86 s: what the log shows after it is the stop's hold, not eq. 1.)
TEST(Findings, ProportionalErrorGrowsAsActuatorsGetLessAccurate) {
  double err[3];
  const double scales[3] = {1.0, 0.85, 0.75};
  for (int i = 0; i < 3; ++i) {
    char b[64];
    std::snprintf(b, sizeof b, "actuator: {torque_scale: %g}\n", scales[i]);
    const auto r =
        run("duration: 2.5\n" + std::string(b) +
            "controller: {type: proportional, gains: {Kfp: 0.5}}\n" + input(ft::stickZ(0, 0.5)));
    const double f = ft::mean(ft::window(r.log, "TrueForc[2]", 2.0, 2.5));
    err[i] = std::abs(10.0 - f);
    std::printf("[proportional] torque_scale %.2f: TrueForc %.3f N, |error| %.3f N\n", scales[i], f,
                err[i]);
    EXPECT_FALSE(ft::safetyStopped(r)) << "torque_scale " << scales[i];
  }
  EXPECT_LT(err[0], 0.3);
  EXPECT_GT(err[1], 1.0);
  EXPECT_GT(err[1], err[0] + 1.0);
  EXPECT_GT(err[2], err[1] + 1.0);
}

// Paper sec. 7: "for increasing gains the overshoot and oscillations increase markedly". The
// contact mode is m s^2 + Kv s + k (1 + Kfp): damping ratio Kv / (2 sqrt(m k (1 + Kfp))) = 0.26,
// 0.18, 0.13 for Kfp 0.5, 2, 5, so the step overshoot of a pure second-order loop would be 43, 56,
// 66% (the 30 Hz reader and 150 Hz interpolator round the step's corner and lower all three).
// Checked: overshoot of TrueForc after a 5 -> 15 N step grows with every gain: by at least 5
// percentage points from 0.5 to 2 and 2 from 2 to 5, where the rounded step compresses the upper
// end (seen 36, 51, 56%; the 0.1 N noise moves a 10 N step's peak by ~1 point), and the RMS
// ringing 0.1-0.6 s after the step grows with Kfp from 0.5 to 5 (seen 0.81, 0.93, 1.18 N).
TEST(Findings, ProportionalOvershootAndOscillationGrowWithKfp) {
  const double gains[3] = {0.5, 2, 5};
  double os[3], ring[3];
  for (int i = 0; i < 3; ++i) {
    char b[96];
    std::snprintf(b, sizeof b, "controller: {type: proportional, gains: {Kfp: %g}}\n", gains[i]);
    const auto r = run("duration: 3.0\n" + std::string(b) +
                       input(ft::stickZ(0, 0.25) + ft::stickZ(2.0, 0.75)));
    const double pre = ft::mean(ft::window(r.log, "TrueForc[2]", 1.6, 2.0));
    const double ss = ft::mean(ft::window(r.log, "TrueForc[2]", 2.6, 3.0));
    const double peak = ft::maxOf(ft::window(r.log, "TrueForc[2]", 2.0, 2.6));
    os[i] = 100 * (peak - ss) / (ss - pre);
    double s2 = 0;
    const auto w = ft::window(r.log, "TrueForc[2]", 2.1, 2.6);
    for (double v : w) s2 += (v - ss) * (v - ss);
    ring[i] = std::sqrt(s2 / static_cast<double>(w.size()));
    std::printf(
        "[proportional] Kfp %.1f: overshoot %.1f%%, ringing RMS %.3f N, contact losses %d\n",
        gains[i], os[i], ring[i], ft::losses(r));
    EXPECT_NEAR(ss, 15, 0.5);  // s = 1: P settles on the reference
  }
  EXPECT_GT(os[1], os[0] + 5);
  EXPECT_GT(os[2], os[1] + 2);
  EXPECT_GT(ring[2], ring[0] * 1.2);
}

// ---- b. derivative gain with a noisy sensor ---------------------------------------------------

namespace {
struct Steady {
  double stddev, mean;
  int losses;
  bool stop;
};
// TrueForc in steady contact at 10 N, 1.5-3 s (contact at 0.51 s; the impact transient is over by
// 1 s for every stable law here).
Steady steady(const std::string& controller, const std::string& extra = "", int seed = 1) {
  const auto r = run("duration: 3.0\nseed: " + std::to_string(seed) + "\n" + extra +
                     "controller: " + controller + "\n" + input(ft::stickZ(0, 0.5)));
  const auto w = ft::window(r.log, "TrueForc[2]", 1.5, 3.0);
  return {ft::stddev(w), ft::mean(w), ft::losses(r), ft::safetyStopped(r)};
}
}  // namespace

// Paper sec. 6.3 / Fig. 11: with Kfp 0.5, Kfd 0.01, a = 10 (eq. 5) "the results are not much
// better than for proportional gain alone". Compared: the std dev of the true contact force in
// steady contact, 1.5-3 s, relative to P's on the same seed, for filtered PD (eq. 5, the paper's
// gains) and unfiltered PD (eq. 4, Kfd 0.01). The finding is "derivative gain does not improve on
// P", so the criterion is that: over six seeds, the mean ratio is not below 1 by more than twice
// its standard error (each ratio is of two 1.5 s records of a noise-driven ~0.1 N fluctuation,
// about 10% spread). And the check must have the power to see an improvement: the standard error
// must be under 0.04, so a 10% improvement (mean ratio 0.9) would fail it.
TEST(Findings, DerivativeGainDoesNotImproveOnProportional) {
  constexpr int kSeeds = 6;
  double rf[kSeeds], ru[kSeeds];
  for (int seed = 1; seed <= kSeeds; ++seed) {
    const double p = steady("{type: proportional, gains: {Kfp: 0.5}}", "", seed).stddev;
    rf[seed - 1] =
        steady("{type: pd_filtered, gains: {Kfp: 0.5, Kfd: 0.01, a: 10}}", "", seed).stddev / p;
    ru[seed - 1] = steady("{type: pd, gains: {Kfp: 0.5, Kfd: 0.01}}", "", seed).stddev / p;
  }
  auto stats = [](const double* r, double& m, double& se) {
    m = 0;
    for (int i = 0; i < kSeeds; ++i) m += r[i] / kSeeds;
    double v = 0;
    for (int i = 0; i < kSeeds; ++i) v += (r[i] - m) * (r[i] - m) / (kSeeds - 1);
    se = std::sqrt(v / kSeeds);
  };
  double mf, sef, mu, seu;
  stats(rf, mf, sef);
  stats(ru, mu, seu);
  std::printf(
      "[noise] TrueForc std relative to P over %d seeds: pd_filtered %.3f +- %.3f, pd %.3f +- "
      "%.3f (mean +- standard error)\n",
      kSeeds, mf, sef, mu, seu);
  EXPECT_GE(mf + 2 * sef, 1.0);
  EXPECT_GE(mu + 2 * seu, 1.0);
  EXPECT_LT(sef, 0.04);
  EXPECT_LT(seu, 0.04);
}

// Paper sec. 6.3: "Even with lowpass filtering, the system was unstable for appreciable derivative
// gain values". Unfiltered (eq. 4): the noise derivative ~0.1 N * sqrt(2) * 300 Hz = 42 N/s times
// Kfd = 0.05 is 2 N of command noise every cycle, and the one-cycle derivative's phase lead turns
// into lag at the sampling limit: the contact must go unstable, seen as a force std dev many times
// P's (seen 1.7 N against 0.19 N; required > 5x: a stable contact's std dev is the noise's), a
// mean force more than 2 N off the 10 N reference (seen 6.1 N: the loop no longer tracks), or a
// lost contact / safety stop. Filtered (eq. 5,
// a = 10 rad/s) with Kfd = 1 s: the derivative of a signal lagging by ~1/a turns into a
// proportional gain 100x Kfp (paper Fig. 9): the force std dev must at least double (seen 4.8x,
// with a contact loss) or contact be lost.
TEST(Findings, EnoughDerivativeGainDestabilisesTheContact) {
  const Steady p = steady("{type: proportional, gains: {Kfp: 0.5}}");
  const Steady pd = steady("{type: pd, gains: {Kfp: 0.5, Kfd: 0.05}}");
  const Steady pdf = steady("{type: pd_filtered, gains: {Kfp: 0.5, Kfd: 1.0}}");
  std::printf(
      "[derivative] P std %.3f N; pd Kfd 0.05 std %.3f N mean %.2f losses %d; pd_filtered "
      "Kfd 1 std %.3f N losses %d\n",
      p.stddev, pd.stddev, pd.mean, pd.losses, pdf.stddev, pdf.losses);
  EXPECT_TRUE(pd.stddev > 5 * p.stddev || std::abs(pd.mean - 10) > 2 || pd.losses > 0 || pd.stop);
  EXPECT_NEAR(p.mean, 10, 0.3);
  EXPECT_TRUE(pdf.stddev > 2 * p.stddev || pdf.losses > 0 || pdf.stop);
  EXPECT_EQ(p.losses, 0);
}

// Paper sec. 6.2/6.3, Fig. 9: lowering the filter pole adds lag: Filter_Forc trails MezForc. For a
// first-order a/(s+a) and a ramp input the output trails by exactly 1/a once e^-at has decayed.
// The force is ramped 5 -> 15 N over 2 s (40 scripted steps of 0.25 N through the 30 Hz reader
// and 150 Hz interpolator, so the reference is a ramp to within 0.25 N) under integral control,
// which does not use the filter, so both pole settings see the same force. The delay that best
// maps MezForc onto Filter_Forc (least squares = cross-correlation peak) over the last 1.2 s of
// the ramp must be 1/a within 20% + one control cycle: the ramp's curvature (integral control
// follows a ramp after a ~1/Kfi transient) and the 0.1 N noise on a 5 N/s slope (0.02 s per
// sample, averaged over 360 samples) bias the fit by a few ms.
TEST(Findings, LowerFilterPoleMakesFilterForcTrailMezForc) {
  std::string in = ft::stickZ(0, 0.25);
  for (int k = 1; k <= 40; ++k) in += ft::stickZ(2.0 + 0.05 * k, 0.25 + 0.0125 * k);
  for (const double a : {10.0, 2.5}) {
    char b[64];
    std::snprintf(b, sizeof b, "filters: {force_cutoff: %g}\n", a);
    const auto r =
        run("duration: 4.05\n" + std::string(b) + "controller: {type: integral}\n" + input(in));
    const double d =
        ft::delayBetween(r.log, "MezForc[2]", "Filter_Forc[2]", 2.85, 4.05, 0.8, 0.001);
    std::printf(
        "[filter lag] a = %.1f rad/s: Filter_Forc trails MezForc by %.1f ms (1/a = %.1f "
        "ms)\n",
        a, 1e3 * d, 1e3 / a);
    EXPECT_NEAR(d, 1.0 / a, 0.2 / a + 1.0 / 300);
  }
}

// ---- c. the velocity-averaging window ---------------------------------------------------------

// Paper sec. 6.1, eq. 27: v = (p(t) - p(t - nT)) / nT is the mean velocity over the last n cycles,
// i.e. the true velocity delayed by n T / 2 (exactly, for a velocity that is linear over nT). The
// tool is driven back and forth along x in free space (square-wave stick, 0.3 s half-period), and
// MezXVel[0] (J times the eq. 27 joint velocities) is compared with the central difference of
// MezP[0] (zero delay); the delay is the least-squares shift (cross-correlation peak), 0.2 ms grid.
// The same n on all six joints, so every joint's share of the tool velocity is delayed alike (with
// n only on joints 1-3 the fit follows the wrist's faster share and reads the wrist's window).
// Soft Cartesian PD gains (Kp 600 N/m, Kv 8 N s/m, wrist 5 / 0.1): with the default Kv = 60-200
// N s/m mapped through J^T onto the light wrist, n >= 4 on the wrist is unstable in free space
// (tool-speed or force safety stop), the instability this finding is about, so it is kept out of
// the lag measurement. Checked for n = 2 and 12: |delay - n T / 2| <= 10% of n T / 2 + T / 2 (the
// velocity is not linear over 40 ms windows, which shortens the fitted delay a little: seen 3.5
// and 19.0 ms against 3.3 and 20.0), and the delay grows by at least 80% of the 5 T predicted.
TEST(Findings, LongerVelocityWindowLagsVelocityByHalfTheWindow) {
  const double T = 1.0 / 300;
  std::string in;
  for (int k = 0; k < 8; ++k) {
    char b[96];
    std::snprintf(b, sizeof b, "  - {t: %g, axes: [%g, 0, 0, 0, 0, 0]}\n", 0.3 * k,
                  k % 2 ? -0.25 : 0.25);
    in += b;
  }
  double delay[2];
  const int ns[2] = {2, 12};
  for (int i = 0; i < 2; ++i) {
    char b[96];
    std::snprintf(b, sizeof b, "filters: {velocity_window: %d}\n", ns[i]);
    ft::TempDir dir("forcelab-finding");
    auto r = ft::runScenario(
        dir, ft::scenarioText("duration: 2.4\n" + std::string(b) +
                              "controller: {type: cartesian_pd, gains: {Kp: [600, 600, 600, 5, 5, "
                              "5], Kv: [8, 8, 8, 0.1, 0.1, 0.1]}}\n" +
                              input(in)));
    ASSERT_EQ(r.result.status, 0) << r.result.err;
    // Central difference of the logged position: the zero-delay velocity reference.
    auto& p = r.log.col["MezP[0]"];
    std::vector<double> v(p.size(), 0.0);
    for (size_t k = 1; k + 1 < p.size(); ++k) v[k] = (p[k + 1] - p[k - 1]) / (2 * T);
    r.log.col["dMezP"] = v;
    delay[i] = ft::delayBetween(r.log, "dMezP", "MezXVel[0]", 0.3, 2.3, 0.06, 0.0002);
    std::printf("[velocity window] n = %d: MezXVel lags d/dt MezP by %.2f ms (n T / 2 = %.2f ms)\n",
                ns[i], 1e3 * delay[i], 1e3 * ns[i] * T / 2);
    const double expect = ns[i] * T / 2;
    EXPECT_NEAR(delay[i], expect, 0.1 * expect + T / 2);
  }
  EXPECT_GT(delay[1] - delay[0], 0.8 * 5 * T);
}

// Paper sec. 6.1: in contact the natural frequency is set by the environment's stiffness; as the
// window's delay nT/2 approaches a quarter period the damping term acts as a stiffness and the
// system is driven toward instability. Stiff table 1e5 N/m, proportional control (Kfp 0.5, Kv 200):
// contact mode sqrt(k (1 + Kfp) / m) ~ 120 rad/s, period ~50 ms. n = 3 on joints 1-3: delay 5 ms,
// 36 degrees, damping mostly intact. n = 15: 25 ms, half a period: the damping is reversed.
// Gentle approach (0.04 m/s) so the impact itself is mild. Checked in the last 0.8 s of steady
// contact: the long window's force oscillation (std dev) at least 3x the short one's, or it loses
// contact / trips a safety stop where the short one does not.
TEST(Findings, LongVelocityWindowDestabilisesStiffContact) {
  auto go = [](int n) {
    char b[160];
    std::snprintf(b, sizeof b,
                  "surface: {stiffness: 1.0e5}\nteleop: {max_speed: 0.4, max_force: 100}\n"
                  "filters: {velocity_window: [%d, %d, %d, 3, 3, 3]}\n",
                  n, n, n);
    return run("duration: 3.0\n" + std::string(b) +
               "controller: {type: proportional, gains: {Kfp: 0.5}}\n" + input(ft::stickZ(0, 0.1)));
  };
  const auto s = go(3);
  const auto l = go(15);
  const auto ws = ft::window(s.log, "TrueForc[2]", 2.2, 3.0);
  const auto wl = ft::window(l.log, "TrueForc[2]", 2.2, 3.0);
  const double t_s = ft::firstTime(s.log, "contact");
  const double t_l = ft::firstTime(l.log, "contact");
  const int late_s = ft::contactLossesAfter(s.log, 2.0);
  const int late_l = ft::contactLossesAfter(l.log, 2.0);
  std::printf(
      "[stiff contact] n = 3: std %.3f N mean %.2f, late losses %d, stop %d; n = 15: std "
      "%.3f N mean %.2f, late losses %d, stop %d (contact at %.2f / %.2f s)\n",
      ft::stddev(ws), ft::mean(ws), late_s, ft::safetyStopped(s), ft::stddev(wl), ft::mean(wl),
      late_l, ft::safetyStopped(l), t_s, t_l);
  EXPECT_FALSE(ft::safetyStopped(s));
  EXPECT_EQ(late_s, 0);
  EXPECT_NEAR(ft::mean(ws), 10, 1.0);
  EXPECT_TRUE(ft::safetyStopped(l) || late_l > 0 || ft::stddev(wl) > 3 * ft::stddev(ws));
}

// ---- d. second-order impedance without dynamics = proportional force control ------------------

// Paper sec. 7 (and [33]): proportional force control is equivalent to second-order impedance
// control. At rest eq. 22 gives F = Lambda M^-1 (K dx - f_m) + f_m, and the arm at rest delivers
// F = f_m, so Lambda M^-1 (K dx - f_m) = 0: f_m = K (x_c - x_m), whatever M. That is eq. 1 with
// f_c = K dx and Kfp = Lambda/M - 1 (F = (1 + Kfp) f_c - Kfp f_m): the impedance law is a
// proportional force law whose reference is set by the position offset. The stick drives x_c 1 cm
// past the surface and stops (0.1 m/s for 0.6 s; the gap is 5 cm); checked: TrueForc_z = K (RefP_z
// - MezP_z) within 3% + 0.1 N (the position offset is ~1 cm read from 16-bit resolvers, ~0.1 mm;
// the surface friction and noise wander add ~0.1 N); and the proportional law given f_c = that
// force reaches it within the same.
TEST(Findings, ImpedanceSteadyStateIsProportionalForceControl) {
  const auto list = ft::runForcelab("--list-controllers");
  for (const char* type : {"impedance_ss", "impedance"}) {
    if (list.out.find(std::string("\n") + type + " ") == std::string::npos) {
      GTEST_SKIP() << type << " is not registered yet (forcelab --list-controllers)";
    }
  }
  for (const char* type : {"impedance_ss", "impedance"}) {
    const auto r = run("duration: 3.0\ncontroller: {type: " + std::string(type) +
                       ", gains: {K: [1000, 1000, 1000, 10, 10, 10]}}\n" +
                       input(ft::stickZ(0, 0.5) + ft::stickZ(0.6, 0)));
    const double fm = ft::mean(ft::window(r.log, "TrueForc[2]", 2.5, 3.0));
    const double dx = ft::mean(ft::window(r.log, "RefP[2]", 2.5, 3.0)) -
                      ft::mean(ft::window(r.log, "MezP[2]", 2.5, 3.0));
    std::printf("[impedance] %s: TrueForc %.3f N, K dx = %.3f N (dx %.2f mm), losses %d\n", type,
                fm, 1000 * dx, 1e3 * dx, ft::losses(r));
    EXPECT_GT(fm, 2.0);  // actually pressing
    EXPECT_NEAR(fm, 1000 * dx, 0.03 * fm + 0.1);
    if (std::string(type) == "impedance_ss") {
      // Proportional control commanded that force settles there too (s = 1).
      char b[128];
      std::snprintf(b, sizeof b, "teleop: {max_force: %.4f}\n", fm / 0.5);
      const auto p =
          run("duration: 3.0\n" + std::string(b) +
              "controller: {type: proportional, gains: {Kfp: 0.5}}\n" + input(ft::stickZ(0, 0.5)));
      const double fp = ft::mean(ft::window(p.log, "TrueForc[2]", 2.5, 3.0));
      EXPECT_NEAR(fp, fm, 0.03 * fm + 0.1);
    }
  }
}

// ---- e. impact: proportional and integral bounce, impact control sticks ------------------------

// Paper sec. 6.5: at impact the measured force overshoots at once, so positive-gain proportional
// and integral laws first drive the tool away from the surface and it bounces; negative-gain
// proportional control through the impact, then integral control, sticks. Setup: 3e4 N/m at
// 0.1 m/s (passive first peak v sqrt(k m) ~ 55 N, five times the 10 N reference). The contact
// column (the simulator's own) decides: P and I must lose contact at least once after the first
// touch; impact control never, and then it settles on the reference within 3% (the 10 N step's
// residual after 1.5 s of integral control, plus the 0.2 N wander of a stiffer contact). Three
// seeds: the bounce must not be a noise accident. (At 1e5 N/m impact control bounces too: the
// next test.)
TEST(Findings, ImpactControlSticksWhereProportionalAndIntegralBounce) {
  for (int seed = 1; seed <= 3; ++seed) {
    auto go = [seed](const std::string& type) {
      return run("duration: 2.0\nseed: " + std::to_string(seed) +
                 "\nsurface: {stiffness: 3.0e4}\ncontroller: {type: " + type + "}\n" +
                 input(ft::stickZ(0, 0.5)));
    };
    const auto p = go("proportional");
    const auto i = go("integral");
    const auto m = go("impact");
    const double fm = ft::mean(ft::window(m.log, "TrueForc[2]", 1.5, 2.0));
    std::printf(
        "[impact] seed %d: contact losses P %d, I %d, impact %d; impact settles at %.3f N; "
        "max force P %.1f I %.1f impact %.1f N\n",
        seed, ft::contactLossesAfter(p.log, 0), ft::contactLossesAfter(i.log, 0),
        ft::contactLossesAfter(m.log, 0), fm, p.summary.value("max_force", 0.0),
        i.summary.value("max_force", 0.0), m.summary.value("max_force", 0.0));
    EXPECT_GE(ft::contactLossesAfter(p.log, 0), 1);
    EXPECT_GE(ft::contactLossesAfter(i.log, 0), 1);
    EXPECT_EQ(ft::contactLossesAfter(m.log, 0), 0);
    EXPECT_EQ(losses(m), 0);
    EXPECT_NEAR(fm, 10, 0.3);
    EXPECT_FALSE(ft::safetyStopped(m));
  }
}

// The finding's limit, as the README states it: on a 1e5 N/m table at the same 0.1 m/s (passive
// first peak v sqrt(k m) ~ 100 N, ten times the reference) impact control loses contact too: the
// first bounce is passive, and its negative-gain phase (t_impact) cannot hold a tool that the
// stiffer table throws back harder. What still holds: it bounces fewer times than P and I on
// every seed, and then settles on the reference (within 3%, as above). The check pins the limit:
// if impact control ever stops bouncing here, this fails and the README's row must change.
TEST(Findings, ImpactControlOnAStifferTableBouncesTooButLeast) {
  for (int seed = 1; seed <= 3; ++seed) {
    auto go = [seed](const std::string& type) {
      return run("duration: 2.0\nseed: " + std::to_string(seed) +
                 "\nsurface: {stiffness: 1.0e5}\ncontroller: {type: " + type + "}\n" +
                 input(ft::stickZ(0, 0.5)));
    };
    const int lp = ft::contactLossesAfter(go("proportional").log, 0);
    const int li = ft::contactLossesAfter(go("integral").log, 0);
    const auto m = go("impact");
    const int lm = ft::contactLossesAfter(m.log, 0);
    const double fm = ft::mean(ft::window(m.log, "TrueForc[2]", 1.5, 2.0));
    std::printf(
        "[impact 1e5] seed %d: contact losses P %d, I %d, impact %d; impact settles at "
        "%.3f N\n",
        seed, lp, li, lm, fm);
    EXPECT_GE(lm, 1) << seed;
    EXPECT_LT(lm, li) << seed;
    EXPECT_LT(lm, lp) << seed;
    EXPECT_NEAR(fm, 10, 0.3) << seed;
    EXPECT_FALSE(ft::safetyStopped(m)) << seed;
  }
}

// ---- f. a faster control rate shrinks the impact overshoot --------------------------------------

// Paper sec. 6.5: at impact the force rises at k v (here 1e5 N/m * 0.1 m/s = 1e4 N/s: 33 N per
// 300 Hz cycle), so a 300 Hz loop learns of the impact only when it is mostly over. The first
// peak is passive, about v sqrt(k m) (the arm cannot stop itself: the paper's other point), and
// the same at every rate. What the sampling decides is the controller's answer to it: with a high
// proportional gain, Kfp = 5, the contact loop's quarter period is about 6 ms, two 300 Hz cycles,
// so a 300 Hz loop reacts a cycle or two late, overshoots its correction and drives the arm back
// into the surface harder than the first touch; a 3 kHz or 10 kHz loop reacts within the rise.
// The loop's sampling is control, sensor and interpolator (the hybrid switch) together, raised
// from 300/416/150 Hz; physics 3 kHz -> 15 kHz / 20 kHz. The impact overshoot is the largest
// TrueForc over the whole transient (0.4 s from the first touch, bounces included). Measured
// 145 N at 300 Hz, 83 N at 3 kHz, 76 N at 10 kHz (ratios 0.57, 0.52; 170 / 85 / 78 N before the
// free-axis law's damping limit): both faster rates must stay below 0.7 x the 300 Hz value (a
// margin of about 0.13 over what was seen, on a bounce-to-bounce variation of a few N between
// seeds).
TEST(Findings, FasterControlRateShrinksImpactOvershoot) {
  struct Rate {
    const char* rates;
    double peak = 0;
  };
  Rate rs[3] = {{"{control: 300, sensor: 416, interpolator: 150, physics: 3000}"},
                {"{control: 3000, sensor: 3000, interpolator: 3000, physics: 15000}"},
                {"{control: 10000, sensor: 10000, interpolator: 10000, physics: 20000}"}};
  for (Rate& r : rs) {
    const auto o =
        run("duration: 1.0\nsurface: {stiffness: 1.0e5}\nrates: " + std::string(r.rates) +
            "\nsafety: {max_force: 2000}\ncontroller: {type: proportional, gains: "
            "{Kfp: 5}}\n" +
            input(ft::stickZ(0, 0.5)));
    const double t0 = ft::firstTime(o.log, "contact");
    ASSERT_GT(t0, 0) << r.rates;
    r.peak = ft::maxOf(ft::window(o.log, "TrueForc[2]", t0, t0 + 0.4));
    std::printf("[rate] %s: touch at %.4f s, impact transient peak %.1f N\n", r.rates, t0, r.peak);
  }
  EXPECT_LT(rs[1].peak, 0.7 * rs[0].peak);
  EXPECT_LT(rs[2].peak, 0.7 * rs[0].peak);
}
