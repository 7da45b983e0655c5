// The paper's findings on the seven-joint Panda (a representative subset of test_findings.cpp and
// test_press_findings.cpp): integral control's zero steady-state error, proportional control's
// steady-state error and eq. 1's prediction of it, the hybrid switch's single change of mode under
// noise, and impact control against proportional and integral control on a stiff surface. The real
// program, real Bullet; the Panda starts 5 cm above a 1e4 N/m table (assets/scenarios/panda/). Its
// effective mass at the tool along z is about 4.7 kg (the DD Arm II's: about 10 kg); tolerances
// are argued next to each check.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <string>

#include "common/arms.hpp"
#include "common/run_forcelab.hpp"
#include "control/model/arm_model.hpp"
#include "control/model/task_math.hpp"
#include "physics/world.hpp"

namespace ft = forcelab::testing;
using namespace forcelab;

namespace {

const std::string kArm =
    "arm: {model: " + ft::assetDir() +
    "/arms/panda.urdf, q0: [0.0, -0.4888, 0.0, -2.4342, 0.0, 1.9454, 0.7854]}\n";
const std::string kSurface = "position: [0.4, 0, 0.3], size: [0.5, 0.6, 0.05]";

ft::ScenarioRun run(const std::string& body, const std::string& surface_extra = "") {
  ft::TempDir dir("forcelab-panda-finding");
  const ft::ScenarioRun r =
      ft::runScenario(dir, kArm + "surface: {" + kSurface + surface_extra + "}\n" + body);
  EXPECT_TRUE(r.result.status == 0 || r.result.status == 3) << r.result.err;
  EXPECT_GT(r.log.rows, 0u) << r.result.err;
  return r;
}

}  // namespace

// Sec. 7: integral control tracks force with zero steady-state error. Steps 5 / 15 / 10 N as on
// the DD Arm II; the same 2% tolerance on the mean true force over the last 0.5 s of each 1.2 s
// step (the slow pole ~ Kfi = 6/s leaves e^-4 of the step 0.7 s after it; noise averages to
// ~0.05 N). Seen within 0.3%. No contact loss after the first touch, one switch.
TEST(PandaFindings, IntegralTracksForceStepsWithZeroError) {
  const auto r = run("duration: 4.9\ncontroller: {type: integral}\ninput:\n" + ft::stickZ(0, 0.25) +
                     ft::stickZ(2.5, 0.75) + ft::stickZ(3.7, 0.5));
  const double t_contact = ft::firstTime(r.log, "contact");
  ASSERT_GT(t_contact, 0.9);
  ASSERT_LT(t_contact, 1.1);  // 5 cm at 0.05 m/s
  struct Step {
    double t0, t1, ref;
  };
  for (const Step s : {Step{2.0, 2.5, 5}, Step{3.2, 3.7, 15}, Step{4.4, 4.9, 10}}) {
    const double f = ft::mean(ft::window(r.log, "TrueForc[2]", s.t0, s.t1));
    std::printf("[panda integral steps] ref %.1f N: TrueForc %.3f N (%.2f%%)\n", s.ref, f,
                100 * (f - s.ref) / s.ref);
    EXPECT_NEAR(f, s.ref, 0.02 * s.ref);
  }
  EXPECT_EQ(ft::contactLossesAfter(r.log, t_contact), 0);
  EXPECT_EQ(r.summary.value("mode_switches", -1), 1);
  EXPECT_FALSE(ft::safetyStopped(r));
}

// Sec. 7 / Fig. 14 and eq. 1: with actuators that deliver s times the commanded torque,
// proportional control keeps a steady-state error. On a redundant arm the statics split: the
// posture torque lies in the null space (no task force), and the task rows see
//   f_m = s F - (1 - s) w,  w = (J J^T)^-1 J g(q)   (the gravity deficit as a task wrench),
// so f_m,z = (s (1 + Kfp) f_c + r_z) / (1 + s Kfp) with r = -(1 - s) w, as on the DD Arm II. J and
// g from the model at the final pose (inverse kinematics from the logged MezP, minimum-norm steps
// from q0, which keep q0's null-space coordinate, where the posture task holds it). Tolerance
// 0.4 N as in test_press_findings (MezForc's weight-compensation residue, the noise, the resolver).
// And the error grows with the inaccuracy (s = 1, 0.85, 0.75: seen 0.01, 3.6, 6.2 N; required
// s = 1 within 0.3 N, then growth by more than 1 N a step), while integral control at s = 0.75
// stays within 0.2 N of 10 N. No run ends in a safety stop.
TEST(PandaFindings, ProportionalErrorMatchesEquation1AndGrowsWithActuatorInaccuracy) {
  const double Kfp = 0.5, fc = 10.0;
  double err[3];
  const double scales[3] = {1.0, 0.85, 0.75};
  for (int i = 0; i < 3; ++i) {
    const double s = scales[i];
    char b[64];
    std::snprintf(b, sizeof b, "actuator: {torque_scale: %g}\n", s);
    const auto r =
        run("duration: 2.5\n" + std::string(b) +
            "controller: {type: proportional, gains: {Kfp: 0.5}}\ninput:\n" + ft::stickZ(0, 0.5));
    EXPECT_FALSE(ft::safetyStopped(r)) << s;
    const double f = ft::mean(ft::window(r.log, "TrueForc[2]", 2.0, 2.5));
    err[i] = std::abs(fc - f);
    if (s != 0.85) {
      std::printf("[panda proportional] torque_scale %.2f: TrueForc %.3f N\n", s, f);
      continue;
    }
    // Eq. 1's prediction at the final pose.
    const control::ArmModel m = control::buildModel(ft::shippedArm("panda"));
    control::ArmData d = control::makeData(m);
    physics::SurfaceSpec spec;
    spec.position = control::Vec3(0.4, 0, 0.3);
    const control::Iso3 world_task = physics::taskFrame(spec);
    control::Vec6 x;
    for (int k = 0; k < 6; ++k)
      x[k] = ft::mean(ft::window(r.log, "MezP[" + std::to_string(k) + "]", 2.0, 2.5));
    control::Iso3 task_tool = control::Iso3::Identity();
    task_tool.translation() = x.head<3>();
    task_tool.linear() = control::expRotation(x.tail<3>());
    const control::Iso3 target = world_task * task_tool;
    control::VecJ q = ft::pandaQ0();
    for (int it = 0; it < 50; ++it) {
      control::fkjij(m, d, q, control::Mat3::Identity());
      const control::Vec6 e = control::poseError(target, d.tool_pose);
      q += control::solveTaskTwist(d, e);
      if (e.norm() < 1e-10) break;
    }
    control::gravity(m, d, q);
    control::factorTaskJacobian(d, world_task.linear().transpose());
    const control::Vec6 w = control::taskWrenchFor(d, d.g);
    const double r_z = -(1 - s) * w[2];
    const double predicted = (s * (1 + Kfp) * fc + r_z) / (1 + s * Kfp);
    std::printf(
        "[panda proportional] torque_scale %.2f: TrueForc %.3f N, eq. 1 predicts %.3f N (r_z "
        "%.3f N)\n",
        s, f, predicted, r_z);
    EXPECT_NEAR(f, predicted, 0.4);
  }
  EXPECT_LT(err[0], 0.3);
  EXPECT_GT(err[1], err[0] + 1.0);
  EXPECT_GT(err[2], err[1] + 1.0);
  const auto i =
      run("duration: 2.5\nactuator: {torque_scale: 0.75}\ncontroller: {type: "
          "integral}\ninput:\n" +
          ft::stickZ(0, 0.5));
  EXPECT_NEAR(ft::mean(ft::window(i.log, "TrueForc[2]", 2.0, 2.5)), fc, 0.2);
}

// Sec. 6.4: 2 N to force control, 1 N back, so 0.1 N noise cannot chatter the switch. Gentle
// approach (0.05 m/s), 5 N reference, 3 s, two seeds: one switch in summary.json, one 0 -> 1
// transition of SHybrid[2], no contact loss.
TEST(PandaFindings, HybridSwitchChangesModeOnceUnderNoise) {
  for (int seed = 1; seed <= 2; ++seed) {
    const auto r =
        run("duration: 3.0\nseed: " + std::to_string(seed) +
            "\nsensor: {noise: 0.1}\ncontroller: {type: integral}\ninput:\n" + ft::stickZ(0, 0.25));
    EXPECT_EQ(r.summary.value("mode_switches", -1), 1);
    const auto& sh = r.log["SHybrid[2]"];
    int transitions = 0;
    for (size_t k = 1; k < sh.size(); ++k) transitions += sh[k] != sh[k - 1];
    EXPECT_EQ(transitions, 1);
    EXPECT_EQ(sh.front(), 0);
    EXPECT_EQ(sh.back(), 1);
    EXPECT_EQ(ft::losses(r), 0);
  }
}

// Sec. 6.5, Fig. 15: on impact proportional and integral control bounce, impact control does not.
// The Panda is lighter than the DD Arm II (4.7 kg at the tool along z against about 10 kg), so the
// default active damping Kv_z = 200 N s/m is twice as strong per kilogram and damps the bounce
// away for every law (seen: no loss for integral at 3e4 N/m); the comparison is run with
// Kv_z = 60 N s/m, the DD Arm's damping per kilogram (Kv/m ~ 13-20/s), on 3e4 N/m at 0.1 m/s.
// Impact control's negative gain must match that plant: Kfp = -1 (the paper's -0.5 was for its
// own; on the Panda -0.5 bounces once, -2 drives the tool into the force limit). Three seeds, the
// simulator's contact column: proportional and integral lose contact at least once, impact
// control never, and then settles on 10 N within 0.5 N by 2.5-3 s (integral control inherits a
// 0.2-0.4 N transient from the negative-gain phase, seen at 1.5-2 s; 9.99 N at 2.5-3 s). Its
// first peak is higher (87 N against 41 N): it pushes on through the impact instead of backing off.
TEST(PandaFindings, ImpactControlSticksWhereProportionalAndIntegralBounce) {
  const std::string kv = "Kv: [60, 60, 60, 1, 1, 0.1]";
  for (int seed = 1; seed <= 3; ++seed) {
    auto go = [&](const std::string& controller) {
      return run("duration: 3.0\nseed: " + std::to_string(seed) + "\ncontroller: " + controller +
                     "\ninput:\n" + ft::stickZ(0, 0.5),
                 ", stiffness: 3.0e4");
    };
    const auto p = go("{type: proportional, gains: {" + kv + "}}");
    const auto i = go("{type: integral, gains: {" + kv + "}}");
    const auto m = go("{type: impact, gains: {Kfp: -1, " + kv + "}}");
    const double fm = ft::mean(ft::window(m.log, "TrueForc[2]", 2.5, 3.0));
    std::printf(
        "[panda impact] seed %d: contact losses P %d, I %d, impact %d; impact settles at %.3f N; "
        "max force P %.1f I %.1f impact %.1f N\n",
        seed, ft::contactLossesAfter(p.log, 0), ft::contactLossesAfter(i.log, 0),
        ft::contactLossesAfter(m.log, 0), fm, p.summary.value("max_force", 0.0),
        i.summary.value("max_force", 0.0), m.summary.value("max_force", 0.0));
    EXPECT_GE(ft::contactLossesAfter(p.log, 0), 1);
    EXPECT_GE(ft::contactLossesAfter(i.log, 0), 1);
    EXPECT_EQ(ft::contactLossesAfter(m.log, 0), 0);
    EXPECT_NEAR(fm, 10, 0.5);
    EXPECT_FALSE(ft::safetyStopped(m));
  }
}
