// The paper's findings on the default press, through the real program and real Bullet: integral
// control beats an actuator error, proportional control keeps exactly the error eq. 1 predicts
// for it, and the hybrid switch changes mode once on contact under 0.1 N noise.
#include <gtest/gtest.h>

#include <cstdio>
#include <string>

#include "common/eq1.hpp"
#include "common/run_forcelab.hpp"

namespace ft = forcelab::testing;

namespace {

const char* kPress = "input:\n  - {t: 0, axes: [0, 0, 0.5, 0, 0, 0]}\n";  // 0.1 m/s, then 10 N

ft::ScenarioRun run(const std::string& body) {
  ft::TempDir dir("forcelab-slice");
  ft::ScenarioRun r = ft::runScenario(dir, ft::scenarioText(body));
  EXPECT_EQ(r.result.status, 0) << r.result.err;
  return r;
}

}  // namespace

// Paper sec. 7: integral control "compensated for inaccuracies in the actuator torques, and
// provided zero steady state error". With torque_scale 0.85 the arm also sags onto the table (the
// missing 15% of gravity compensation, ~23 N at the tool): the integrator must absorb that too.
// Tolerance 2% of 10 N on the mean of TrueForc (the simulator's own contact force) over 4-6 s:
// contact at ~0.33 s, the slow pole ~s Kfi = 5 /s has decayed by e^-18 by then; the noise-driven
// wander (~0.15 N std, correlation ~0.2 s) averages to ~0.03 N over 2 s. The force the controller
// sees, MezForc, must be on the reference within 0.5% (0.05 N: the same wander): that separates
// the control law's zero steady-state error from any sensing offset between MezForc and TrueForc.
// (The window was 3-4 s: there the 1 s means still swing by 0.05-0.13 N as the tilted tool
// settles after the impact, 9.87 N over 2-3 s and 10.054 N over 3-4 s with rx/ry Kp 60, 9.89 and
// 9.961 with 30; from 4 s to 8 s every 1 s mean is within 0.012 N of 10 N with either.)
TEST(PressFindings, IntegralReachesReferenceDespiteTorqueScale) {
  const auto r =
      run("duration: 6.0\nactuator: {torque_scale: 0.85}\ncontroller: {type: integral}\n" +
          std::string(kPress));
  const double f = ft::mean(ft::window(r.log, "TrueForc[2]", 4.0, 6.0));
  const double m = ft::mean(ft::window(r.log, "MezForc[2]", 4.0, 6.0));
  std::printf("[slice] integral, torque_scale 0.85: TrueForc %.3f N, MezForc %.3f N (ref 10)\n", f,
              m);
  EXPECT_NEAR(m, 10.0, 0.05);
  EXPECT_NEAR(f, 10.0, 0.2);
  EXPECT_EQ(r.summary.value("contact_losses", -1), 0);
}

// Eq. 1 with an actuator that delivers s times the commanded torque (common/eq1.hpp). Tolerance
// 0.4 N (1.6% of ~25 N): the law uses MezForc, which differs from TrueForc by the
// weight-compensation and bias residue (~0.2 N, entering times s Kfp / (1 + s Kfp) = 0.3), the
// residual motion and noise wander (~0.1 N), and the pose from 16-bit resolvers (1e-4 rad,
// changing g by far less). A law without feedforward or without the s factor misses by several N.
TEST(PressFindings, ProportionalErrorMatchesEquation1) {
  const double s = 0.85, Kfp = 0.5, fc = 10.0;
  const auto r =
      run("duration: 3.0\nactuator: {torque_scale: 0.85}\n"
          "controller: {type: proportional, gains: {Kfp: 0.5}}\n" +
          std::string(kPress));
  ASSERT_GT(r.log.rows, 100u);
  EXPECT_NEAR(ft::mean(ft::window(r.log, "RefForc[2]", 2.5, 3.0)), fc, 1e-9);
  const double f = ft::mean(ft::window(r.log, "TrueForc[2]", 2.5, 3.0));

  const ft::Eq1 eq1 = ft::eq1Prediction(r.log, 2.5, 3.0, s, Kfp, fc);
  const double predicted = eq1.predicted, r_z = eq1.r_z;
  std::printf(
      "[slice] proportional Kfp 0.5, torque_scale 0.85: TrueForc %.3f N, MezForc %.3f N, "
      "eq. 1 predicts %.3f N (r_z %.3f N)\n",
      f, ft::mean(ft::window(r.log, "MezForc[2]", 2.5, 3.0)), predicted, r_z);
  EXPECT_NEAR(f, predicted, 0.4);
  EXPECT_GT(std::abs(f - fc), 1.0);  // a real steady-state error, not noise
  EXPECT_EQ(r.summary.value("contact_losses", -1), 0);
}

// Paper sec. 6.4: 2 N to force control, 1 N back, so 0.1 N noise cannot chatter the switch.
// Gentle approach (0.05 m/s: first force peak v sqrt(k m) ~ 16 N, no rebound below 1 N), 5 N
// reference, 3 s: exactly one switch in summary.json and one 0 -> 1 transition of SHybrid[2].
TEST(PressFindings, HybridSwitchChangesModeOnceUnderNoise) {
  for (int seed = 1; seed <= 2; ++seed) {
    const auto r = run("duration: 3.0\nseed: " + std::to_string(seed) +
                       "\nsensor: {noise: 0.1}\ncontroller: {type: integral}\n"
                       "input:\n  - {t: 0, axes: [0, 0, 0.25, 0, 0, 0]}\n");
    EXPECT_EQ(r.summary.value("mode_switches", -1), 1);
    const auto& sh = r.log["SHybrid[2]"];
    int transitions = 0;
    for (size_t i = 1; i < sh.size(); ++i) transitions += sh[i] != sh[i - 1];
    EXPECT_EQ(transitions, 1);
    EXPECT_EQ(sh.front(), 0);
    EXPECT_EQ(sh.back(), 1);
    EXPECT_EQ(r.summary.value("contact_losses", -1), 0);
  }
}
