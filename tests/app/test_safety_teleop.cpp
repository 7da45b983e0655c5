// Issue 12's control-side findings through the real program and real Bullet: the safety filter's
// watchdogs and limits, turning the tool over the workspace, the hybrid switch under noise and its
// bumpless re-entry, and eq. 5/6's live pole a.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include "common/run_forcelab.hpp"

namespace ft = forcelab::testing;

namespace {

ft::ScenarioRun run(const std::string& body, const std::string& tag = "forcelab-safety") {
  ft::TempDir dir(tag);
  return ft::runScenario(dir, ft::scenarioText(body));
}
std::string safetyStop(const ft::ScenarioRun& r) {
  if (!r.summary.contains("safety_stop") || r.summary["safety_stop"].is_null()) return "";
  return r.summary["safety_stop"].get<std::string>();
}
/// Time of the first log row with a safety stop (-1: none).
double stopTime(const ft::ScenarioRun& r) {
  for (std::size_t i = 0; i < r.log.safety.size(); ++i)
    if (!r.log.safety[i].empty()) return r.log["t"][i];
  return -1;
}
double maxIn(const ft::ScenarioRun& r, const std::string& col, double t0, double t1) {
  return ft::maxOf(ft::window(r.log, col, t0, t1));
}
/// Largest norm of the tool's angular velocity (MezXVel rx, ry, rz) with t in [t0, t1).
double maxTurnRate(const ft::ScenarioRun& r, double t0, double t1) {
  const auto& t = r.log["t"];
  double m = 0;
  for (std::size_t i = 0; i < t.size(); ++i) {
    if (t[i] < t0 || t[i] >= t1) continue;
    const double w =
        std::hypot(r.log["MezXVel[3]"][i], r.log["MezXVel[4]"][i], r.log["MezXVel[5]"][i]);
    m = std::max(m, w);
  }
  return m;
}

const char* kPress = "input:\n  - {t: 0, axes: [0, 0, 0.5, 0, 0, 0]}\n";  // 0.1 m/s, then 10 N

}  // namespace

// ---- the safety filter's watchdogs --------------------------------------------------------

// The sensor fails mid-press (integral control holding 10 N since about 1 s): no accepted set for
// 5 sensor periods (12 ms at 416 Hz) is a stop with its own reason. The stop must come within the
// timeout plus one 300 Hz cycle of the fault (the watchdog counts from the last set it saw, which
// is at most the fault's instant), the run exits 3, and the true force never runs away: the hold
// (gravity compensation and a joint PD on the pose of the stop) no longer presses, so the force
// only relaxes from the 10 N of the press (bound 12 N: the press, its 0.2 N wander and margin).
TEST(Watchdog, SensorFaultMidPressStopsWithItsOwnReason) {
  const auto r = run("duration: 3.0\ncontroller: {type: integral}\n" + std::string(kPress) +
                     "events:\n  - {t: 2.0, sensor_fault: true}\n");
  ASSERT_EQ(r.result.status, 3) << r.result.err;
  EXPECT_EQ(safetyStop(r), "force sensor watchdog");
  const double ts = stopTime(r);
  std::printf(
      "[watchdog] sensor fault at 2.000 s: stop at %.4f s; true force max %.2f N before, "
      "%.2f N after\n",
      ts, maxIn(r, "TrueForc[2]", 1.5, 2.0), maxIn(r, "TrueForc[2]", 2.0, 3.0));
  EXPECT_GT(ts, 2.0);
  EXPECT_LE(ts - 2.0, 5.0 / 416 + 1.0 / 300 + 1e-6);
  EXPECT_LT(maxIn(r, "TrueForc[2]", 2.0, 3.0), 12.0);
}

// Frozen resolvers (their sequence number stops): the third 300 Hz cycle without a new sample
// stops the arm (resolver_timeout_s: two cycles at 300 Hz), named as such.
TEST(Watchdog, FrozenResolversStopTheArm) {
  const auto r = run("duration: 3.0\ncontroller: {type: integral}\n" + std::string(kPress) +
                     "events:\n  - {t: 2.0, resolver_fault: true}\n");
  ASSERT_EQ(r.result.status, 3) << r.result.err;
  EXPECT_EQ(safetyStop(r), "resolver watchdog");
  const double ts = stopTime(r);
  EXPECT_GT(ts, 2.0);
  EXPECT_LE(ts - 2.0, 3.0 / 300 + 1e-6);
  EXPECT_LT(maxIn(r, "TrueForc[2]", 2.0, 3.0), 12.0);
}

// A healthy run never trips them (the drop pattern, power-up, contact): the default scenario and a
// sensor keeping every set.
TEST(Watchdog, QuietOnAHealthyRun) {
  for (const char* sensor : {"sensor: {drop: 4}\n", "sensor: {drop: 0}\n", "sensor: {drop: 2}\n"}) {
    const auto r = run("duration: 2.0\ncontroller: {type: integral}\n" + std::string(sensor) +
                       std::string(kPress));
    EXPECT_EQ(r.result.status, 0) << sensor << r.result.err;
    EXPECT_EQ(safetyStop(r), "") << sensor;
  }
}

// drop: 1 would ignore every set: the controller would press blind (issue 12: 210 N, exit 0).
TEST(Watchdog, DropOneIsInvalidInput) {
  ft::TempDir dir("forcelab-safety");
  const auto r = ft::runScenario(dir, ft::scenarioText("sensor: {drop: 1}\n"));
  EXPECT_EQ(r.result.status, 2);
  EXPECT_NE(r.result.err.find("sensor.drop"), std::string::npos) << r.result.err;
  EXPECT_NE(r.result.err.find("allowed 0"), std::string::npos) << r.result.err;
  EXPECT_EQ(std::count(r.result.err.begin(), r.result.err.end(), '\n'), 1) << r.result.err;
  EXPECT_FALSE(std::filesystem::exists(dir.file("out/log.csv")));
}

// ---- the limits say what tripped -----------------------------------------------------------

TEST(SafetyLimits, EachReasonNamesWhatTripped) {
  struct Case {
    std::string body, reason;
  };
  const Case cases[] = {
      // The measured force (a press asked for 40 N against a 30 N limit).
      {"safety: {max_force: 30}\nteleop: {max_force: 80}\n" + std::string(kPress),
       "measured force limit"},
      // The tool speed (0.2 m/s commanded, 0.1 m/s allowed).
      {"safety: {max_speed: 0.1}\ninput:\n  - {t: 0, axes: [1, 0, 0, 0, 0, 0]}\n",
       "tool speed limit"},
      // The tool's angular speed (0.5 rad/s commanded, 0.3 rad/s allowed).
      {"safety: {max_turn: 0.3}\ninput:\n  - {t: 0, axes: [0, 0, 0, 0, 0, 1]}\n",
       "tool angular speed limit"},
      // A joint's speed (joint 6 turns at about 0.5 rad/s for that command; 0.3 allowed).
      {"safety: {joint_speed: [6, 6, 6, 6, 6, 0.3]}\ninput:\n  - {t: 0, axes: [0, 0, 0, 0, 0, "
       "1]}\n",
       "joint speed limit"},
  };
  for (const Case& c : cases) {
    const auto r = run("duration: 2.0\ncontroller: {type: integral}\n" + c.body);
    EXPECT_EQ(r.result.status, 3) << c.reason << ": " << r.result.err;
    EXPECT_EQ(safetyStop(r), c.reason);
  }
}

// ---- turning the tool ------------------------------------------------------------------------

// Issue 12's report: from the default pose, integral control and defaults, the right stick turns
// the tool at 0.3 rad/s, +rx for 1 s, +ry for 1 s, then back (-ry, -rx). It diverged at 2.5 s
// (80 rad/s, stopped by the force limit in free space). Now: no stop, the turn rate never exceeds
// twice the command (the tracking overshoot of the rotational PD, measured 0.45 for 0.3), and the
// tool comes back to its start orientation within 0.05 rad (the PD's lag at the end of each
// segment, 0.3 rad/s over Kp/Kv, recovered while the stick rests).
TEST(Teleop, TurningTheToolAsInTheReportStaysStable) {
  const auto r =
      run("duration: 5.0\ncontroller: {type: integral}\nteleop: {max_turn: 0.3}\ninput:\n"
          "  - {t: 0, axes: [0, 0, 0, 1, 0, 0]}\n  - {t: 1, axes: [0, 0, 0, 0, 1, 0]}\n"
          "  - {t: 2, axes: [0, 0, 0, 0, -1, 0]}\n  - {t: 3, axes: [0, 0, 0, -1, 0, 0]}\n"
          "  - {t: 4, axes: [0, 0, 0, 0, 0, 0]}\n");
  ASSERT_EQ(r.result.status, 0) << r.result.err;
  EXPECT_EQ(safetyStop(r), "");
  const double w = maxTurnRate(r, 0, 5);
  const double back = std::hypot(ft::at(r.log, "MezP[3]", 5.0), ft::at(r.log, "MezP[4]", 5.0),
                                 ft::at(r.log, "MezP[5]", 5.0));
  std::printf("[turn] peak turn rate %.3f rad/s for 0.3; back within %.4f rad\n", w, back);
  EXPECT_LT(w, 0.6);
  EXPECT_LT(back, 0.05);
}

// The workspace, through the real program: start poses that sample the arm's reach and the tool's
// tilt (0 to about 66 degrees from the table's normal, turned about the forearm), and from each a
// full-deflection turn (0.5 rad/s for 0.8 s: 0.4 rad) about each of rx, ry, rz in both senses,
// then rest. Every run must finish without a safety stop, never turn faster than twice the
// command, and turn by the commanded 0.4 rad within 10% (the PD's lag and the approach to rest).
// The poses keep every turn away from the wrist singularity (q5 = 0, where the safety filter
// stops the arm by design: +ry from the default pose reaches it after 0.53 rad, q5 falling
// faster than the tool turns). tests/control/test_free_axis.cpp checks the linearised loop at
// 5 850 poses; this checks the nonlinear arm, the sensor and the interpolator on top.
TEST(Teleop, TurnCommandsOverTheWorkspace) {
  struct Pose {
    const char* name;
    const char* q0;
  };
  const Pose poses[] = {
      {"default", "[0.0, -0.3688, 1.1910, 0.0, 0.7486, 0.0]"},
      {"tool tilted 34 deg", "[0.0, -0.3688, 1.1910, 0.0, 1.35, 0.0]"},
      {"tool tilted 66 deg", "[0.0, -0.3688, 1.1910, 0.0, 1.9, 0.0]"},
      {"forearm turned", "[0.2, -0.3688, 1.1910, 1.2, 0.9, -0.8]"},
      {"base turned", "[0.4, -0.3688, 1.1910, 0.0, 0.7486, 0.0]"},
      {"tilted 70 deg, turned", "[-0.3, -0.5, 1.45, -1.0, 1.9, 0.5]"},
  };
  int runs = 0;
  for (const Pose& p : poses) {
    for (int axis = 3; axis < 6; ++axis) {
      for (int sign : {1, -1}) {
        double v[6] = {0, 0, 0, 0, 0, 0};
        v[axis] = sign;
        char buf[64];
        std::snprintf(buf, sizeof buf, "[%g, %g, %g, %g, %g, %g]", v[0], v[1], v[2], v[3], v[4],
                      v[5]);
        const std::string axes = buf;
        ft::TempDir dir("forcelab-turn");
        const std::string sc = "arm: {model: " + ft::assetDir() + "/arms/ddarm2.urdf, q0: " + p.q0 +
                               "}\nduration: 2.0\ncontroller: {type: integral}\ninput:\n  - {t: 0, "
                               "axes: " +
                               axes + "}\n  - {t: 0.8, axes: [0, 0, 0, 0, 0, 0]}\n";
        const auto r = ft::runScenario(dir, sc);
        ++runs;
        ASSERT_EQ(r.result.status, 0) << p.name << " " << axes << ": " << r.result.err;
        EXPECT_EQ(safetyStop(r), "") << p.name << " " << axes;
        const double w = maxTurnRate(r, 0, 2);
        const double turned =
            std::hypot(ft::at(r.log, "MezP[3]", 2.0), ft::at(r.log, "MezP[4]", 2.0),
                       ft::at(r.log, "MezP[5]", 2.0));
        EXPECT_LT(w, 1.0) << p.name << " " << axes;
        EXPECT_NEAR(turned, 0.4, 0.04) << p.name << " " << axes;
        std::printf("[turn sweep] %-22s %s: peak %.3f rad/s, turned %.3f rad\n", p.name,
                    axes.c_str(), w, turned);
      }
    }
  }
  EXPECT_EQ(runs, 36);
}

// The wrist singularity the sweep keeps away from: +ry at full deflection (0.5 rad/s) from the
// default pose drives q5 to 0 after about 0.53 rad of turn, where the task Jacobian loses rank and
// the safety filter stops the arm, named as such. The stop must come near 0.53 / 0.5 = 1.06 s
// (window 0.9-1.3 s: the PD's lag behind the command, and the rcond threshold 1e-8 being crossed
// within a few cycles of q5 = 0 at 0.5 rad/s), and until then the turn stays as tame as in the
// sweep (below twice the command).
TEST(Teleop, TurningIntoTheWristSingularityStops) {
  const auto r =
      run("duration: 2.0\ncontroller: {type: integral}\ninput:\n  - {t: 0, axes: [0, 0, "
          "0, 0, 1, 0]}\n");
  ASSERT_EQ(r.result.status, 3) << r.result.err;
  EXPECT_EQ(safetyStop(r), "singular Jacobian");
  const double ts = stopTime(r);
  const double w = maxTurnRate(r, 0, ts);
  std::printf("[turn] +ry into the wrist singularity: stop at %.3f s, peak turn rate %.3f rad/s\n",
              ts, w);
  EXPECT_GT(ts, 0.9);
  EXPECT_LT(ts, 1.3);
  EXPECT_LT(w, 1.0);
}

// ---- the hybrid switch under noise ----------------------------------------------------------

/// SHybrid[2] changes with t >= t0 (releases_only: only force -> position).
int switchesAfter(const ft::ScenarioRun& r, double t0, bool releases_only = false) {
  const auto& t = r.log["t"];
  const auto& m = r.log["SHybrid[2]"];
  int n = 0;
  for (std::size_t i = 1; i < m.size(); ++i)
    if (t[i] >= t0 && m[i] != m[i - 1] && (!releases_only || m[i] < 0.5)) ++n;
  return n;
}

// Issue 12: a steady 1.6 N press (integral control, the trigger held at 0.1 with max_force 16 and
// max_speed 0.8) under 0.15 N noise released to position control three times in 12 s, each
// release kicking the true force to 16-19 N. With the release decided on three consecutive 150 Hz
// ticks below 1 N, four seeds show no switch at all once the impact transient is over (2 s), and
// the true force stays within 1.6 +- 1 N (its noise-driven wander is 0.09 N std). The same seeds
// with the paper's single-sample rule (release_ticks: 1) switch more often over the run (14
// switches on the four seeds against 10; issue 20's faster limit moved its releases from after
// 2 s to the end of the transient, seed 2's kicking the force to 13 N at 2 s): the test tells the
// two apart.
TEST(HybridNoise, ASteadyLightPressIsNeverReleased) {
  int single_sample_switches = 0, three_tick_switches = 0;
  for (int seed = 1; seed <= 4; ++seed) {
    for (const char* rule : {"", "release_ticks: 1, "}) {
      const auto r =
          run("duration: 12.0\nseed: " + std::to_string(seed) +
              "\ncontroller: {type: integral}\nteleop: {max_force: 16, max_speed: "
              "0.8}\nsensor: {noise: 0.15}\nhybrid: {" +
              rule + "force_axes: [z]}\ninput:\n  - {t: 0, axes: [0, 0, 0.1, 0, 0, 0]}\n");
      ASSERT_EQ(r.result.status, 0) << r.result.err;
      const int switches = switchesAfter(r, 2.0);
      const int releases = switchesAfter(r, 2.0, true);
      const double hi = maxIn(r, "TrueForc[2]", 2.0, 12.0);
      const auto w = ft::window(r.log, "TrueForc[2]", 2.0, 12.0);
      const double lo = *std::min_element(w.begin(), w.end());
      std::printf(
          "[hybrid noise] seed %d %s: %d switches after 2 s (%d releases; %d in all), true "
          "force %.2f..%.2f N after 2 s\n",
          seed, *rule ? "single-sample" : "3 ticks", switches, releases,
          r.summary.value("mode_switches", -1), lo, hi);
      if (*rule) {
        single_sample_switches += r.summary.value("mode_switches", 0);
      } else {
        three_tick_switches += r.summary.value("mode_switches", 0);
        EXPECT_EQ(switches, 0) << seed;
        EXPECT_LT(hi, 2.6) << seed;
        EXPECT_GT(lo, 0.6) << seed;
      }
    }
  }
  EXPECT_GT(single_sample_switches, three_tick_switches);
}

// A release and re-entry, under the same noise: the operator lets the trigger go (t = 3 s: the
// reference falls to 0 N, the force below 1 N, z back to position control, holding the pose) and
// presses again (t = 3.5 s: 0.08 m/s into the table, so the free-axis law pushes until the force
// passes 2 N). The re-entry is bumpless for the actuators: in the cycle z enters force control the
// joint torques move by no more than 1 N m (one cycle of the integral, Kfi e T, about 0.3 N at the
// tool; a start from zero or from f_c would step them by about 15 N m, the free-axis law's push of
// 15 N through the arm's ~1 m lever), and the press settles back on 1.6 N.
TEST(HybridNoise, ReentryIsTorqueContinuous) {
  for (int seed = 1; seed <= 2; ++seed) {
    const auto r = run("duration: 6.0\nseed: " + std::to_string(seed) +
                       "\ncontroller: {type: integral}\nteleop: {max_force: 16, max_speed: 0.8}\n"
                       "sensor: {noise: 0.15}\ninput:\n  - {t: 0, axes: [0, 0, 0.1, 0, 0, 0]}\n"
                       "  - {t: 3.0, axes: [0, 0, 0, 0, 0, 0]}\n  - {t: 3.5, axes: [0, 0, 0.1, "
                       "0, 0, 0]}\n");
    ASSERT_EQ(r.result.status, 0) << r.result.err;
    const auto& t = r.log["t"];
    const auto& m = r.log["SHybrid[2]"];
    std::size_t k = 0;
    for (std::size_t i = 1; i < m.size(); ++i)
      if (t[i] >= 3.5 && m[i] > 0.5 && m[i - 1] < 0.5) {
        k = i;
        break;
      }
    ASSERT_GT(k, 0u) << seed << ": no re-entry";
    double step = 0;
    for (int j = 0; j < 6; ++j) {
      const std::string c = "Tau[" + std::to_string(j) + "]";
      step += std::pow(r.log[c][k] - r.log[c][k - 1], 2);
    }
    step = std::sqrt(step);
    const double end = ft::mean(ft::window(r.log, "TrueForc[2]", 5.5, 6.0));
    std::printf("[re-entry] seed %d: re-entry at %.3f s, torque step %.3f N m, %.2f N at the end\n",
                seed, t[k], step, end);
    EXPECT_LT(step, 1.0) << seed;
    EXPECT_NEAR(end, 1.6, 0.2) << seed;
  }
}

// ---- eq. 5 / 6: the pole a, a live gain ------------------------------------------------------

// pd_filtered takes `gains: {a: 2.5}` and an event changes it to 20 rad/s at t = 2 s. The stack's
// Filter_Forc follows the law's pole: every row obeys the filter's recurrence
// y_k = y_{k-1} + (1 - e^(-a T)) (MezForc_k - y_{k-1}) with a = 2.5 before the event and 20 after.
// Tolerance: the log's single precision (7 digits of forces of ~10 N: 2e-5 N, over two values).
TEST(FilterPole, ALiveGainOfPdFiltered) {
  const auto r = run("duration: 3.0\ncontroller: {type: pd_filtered, gains: {a: 2.5}}\n" +
                     std::string(kPress) + "events:\n  - {t: 2.0, gains: {a: 20}}\n");
  ASSERT_EQ(r.result.status, 0) << r.result.err;
  const auto& t = r.log["t"];
  const auto& u = r.log["MezForc[2]"];
  const auto& y = r.log["Filter_Forc[2]"];
  double worst = 0;
  for (std::size_t k = 1; k < t.size(); ++k) {
    const double a = t[k] < 2.0 - 1e-9 ? 2.5 : 20.0;
    const double alpha = 1 - std::exp(-a / 300.0);
    worst = std::max(worst, std::abs(y[k] - (y[k - 1] + alpha * (u[k] - y[k - 1]))));
  }
  EXPECT_LT(worst, 5e-5);
}

// lowpass2 takes a as a gain too, and an event changes it live: the run is the same as without
// the event up to t = 2 s, and differs after it.
TEST(FilterPole, ALiveGainOfLowpass2) {
  const std::string base =
      "duration: 3.0\ncontroller: {type: lowpass2, gains: {a: 2.5}}\n" + std::string(kPress);
  const auto plain = run(base);
  const auto changed = run(base + "events:\n  - {t: 2.0, gains: {a: 20}}\n");
  ASSERT_EQ(plain.result.status, 0) << plain.result.err;
  ASSERT_EQ(changed.result.status, 0) << changed.result.err;
  ASSERT_EQ(plain.log.rows, changed.log.rows);
  double before = 0, after = 0;
  for (std::size_t k = 0; k < plain.log.rows; ++k) {
    const double d = std::abs(plain.log["Tau[2]"][k] - changed.log["Tau[2]"][k]);
    (plain.log["t"][k] < 2.0 - 1e-9 ? before : after) += d;
  }
  EXPECT_EQ(before, 0.0);
  EXPECT_GT(after, 0.1);
}

// The shipped lowpass2 scenario with the filter pole's new default (filters.force_cutoff = 10
// rad/s, was 15) settles: its own expect: block says so (forcelab test assets).
