// The paper's findings under actuator error, on issue 18's scenario: the default press on a
// 2e4 N/m table with a 12 N command (teleop.max_force 24 at half deflection), seed 11, 10 s, with
// actuators that deliver 80 % and 65 % of the commanded torque (actuator.torque_scale 0.8, 0.65).
// Proportional control (eq. 1, Kfp 0.5) presses and keeps the steady-state error eq. 1 predicts
// for the actuator error; integral control (eq. 2) compensates the error (zero steady state).
// The 0.65 run used to end in a joint speed (or singular Jacobian) stop: released onto the table by
// the actuators' gravity deficit, the tool struck it at 106-134 N and, held upright by only
// 0.65 x the free axes' 30 N m/rad (buckling load s Kp / L = 97 N at the 0.2 m lever), buckled
// and rocked to 0.7 rad into the stop (issue 18). The rx/ry Kp default is 60 N m/rad
// (hybrid_force.hpp); the singular-Jacobian stop's band (safety_filter.hpp, kSingularStopRcond)
// is wide enough that the stiffer wrist's +ry turn of Teleop.TurningIntoTheWristSingularityStops
// no longer steps over it. Through the real program and real Bullet.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include "common/eq1.hpp"
#include "common/run_forcelab.hpp"

namespace ft = forcelab::testing;

namespace {

std::string issue18Press(double torque_scale, const std::string& controller) {
  char b[96];
  std::snprintf(b, sizeof b, "actuator: {torque_scale: %g}\n", torque_scale);
  return std::string("duration: 10.0\nseed: 11\n") + b +
         "surface: {stiffness: 2.0e4}\nteleop: {max_force: 24}\ncontroller: " + controller +
         "\ninput:\n  - {t: 0, axes: [0, 0, 0.5, 0, 0, 0]}\n";
}

/// Largest |value| of a column over [t0, t1).
double maxAbs(const ft::Log& log, const std::string& col, double t0, double t1) {
  double m = 0;
  for (double v : ft::window(log, col, t0, t1)) m = std::max(m, std::abs(v));
  return m;
}

}  // namespace

// Proportional control keeps eq. 1's steady-state error at both actuator errors, with no stop and
// contact held over the last 5 s; the error grows as the actuators get less accurate. Tolerance
// on eq. 1: 1 N (2 % of the 38-49 N press; common/eq1.hpp's residues, 0.4 N at s = 0.85, grow with
// (1 - s) and with the tool's tilt, whose pose the prediction takes from the resolvers). The tool
// stays upright within 0.5 rad (it tilts by the gravity deficit's moment over s Kp, 0.2 rad at
// s = 0.65) and turns at under 3 rad/s (the rocking was 5 rad/s).
TEST(Findings, ProportionalKeepsEquation1ErrorUnderActuatorError) {
  double err[2];
  const double scales[2] = {0.8, 0.65};
  for (int i = 0; i < 2; ++i) {
    const double s = scales[i];
    ft::TempDir dir("forcelab-findings");
    const auto r = ft::runScenario(
        dir, ft::scenarioText(issue18Press(s, "{type: proportional, gains: {Kfp: 0.5}}")));
    ASSERT_EQ(r.result.status, 0) << "torque_scale " << s << ": " << r.result.err;
    EXPECT_TRUE(r.summary["safety_stop"].is_null()) << s;
    const double f = ft::mean(ft::window(r.log, "TrueForc[2]", 8.0, 10.0));
    const ft::Eq1 eq1 = ft::eq1Prediction(r.log, 8.0, 10.0, s, 0.5, 12.0);
    err[i] = f - 12.0;
    const auto c = ft::window(r.log, "contact", 5.0, 10.0);
    const double tilt = std::max(maxAbs(r.log, "MezP[3]", 0, 10), maxAbs(r.log, "MezP[4]", 0, 10));
    const double turn =
        std::max(maxAbs(r.log, "MezXVel[3]", 0, 10), maxAbs(r.log, "MezXVel[4]", 0, 10));
    std::printf(
        "[proportional] torque_scale %.2f on 2e4 N/m, 12 N: TrueForc %.2f N, eq. 1 predicts %.2f "
        "N (r_z %.2f N); largest tilt %.3f rad, turn rate %.2f rad/s, peak %.1f N\n",
        s, f, eq1.predicted, eq1.r_z, tilt, turn, r.summary["max_force"].get<double>());
    EXPECT_NEAR(f, eq1.predicted, 1.0) << s;
    EXPECT_EQ(std::count(c.begin(), c.end(), 0.0), 0) << s;
    EXPECT_LT(tilt, 0.5) << s;
    EXPECT_LT(turn, 3.0) << s;
    // No entry into force control before the tool touches (issue 18: at 0.65 the sag's inertial
    // 2.3-2.6 N on the sensor turned z to force control in free air at 0.007 s, 0.19 s before
    // contact; hybrid_switch.hpp): the first force-mode row comes at or after the first contact.
    const auto& t = r.log["t"];
    const auto& mode = r.log["SHybrid[2]"];
    const auto& touch = r.log["contact"];
    const auto first = [&](const std::vector<double>& v) {
      for (std::size_t k = 0; k < v.size(); ++k)
        if (v[k] > 0.5) return t[k];
      return 1e9;
    };
    std::printf("[proportional] torque_scale %.2f: first contact %.4f s, first force mode %.4f s\n",
                s, first(touch), first(mode));
    EXPECT_GE(first(mode), first(touch)) << s;
  }
  EXPECT_GT(err[0], 1.0);  // a real steady-state error, not noise
  EXPECT_GT(err[1], err[0] + 1.0);
}

// Integral control compensates the same actuator errors: zero steady-state error (within 0.3 N:
// the integral law's noise wander under 0.1 N sensor noise and its weight-compensation residue,
// 2.5 % of 12 N), no stop, contact held over the last 5 s.
TEST(Findings, IntegralCompensatesActuatorError) {
  for (double s : {0.8, 0.65}) {
    ft::TempDir dir("forcelab-findings");
    const auto r = ft::runScenario(dir, ft::scenarioText(issue18Press(s, "{type: integral}")));
    ASSERT_EQ(r.result.status, 0) << "torque_scale " << s << ": " << r.result.err;
    const double f = ft::mean(ft::window(r.log, "TrueForc[2]", 8.0, 10.0));
    const auto c = ft::window(r.log, "contact", 5.0, 10.0);
    std::printf("[integral] torque_scale %.2f on 2e4 N/m, 12 N: TrueForc %.2f N\n", s, f);
    EXPECT_NEAR(f, 12.0, 0.3) << s;
    EXPECT_EQ(std::count(c.begin(), c.end(), 0.0), 0) << s;
  }
}
