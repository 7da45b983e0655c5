// Eq. 1's steady-state force under an actuator that delivers s times the commanded torque, for
// tests of the paper's proportional-control finding on the DD Arm II. At rest (xdot = 0) the arm
// delivers s (J^T F + g) and holds J^T f_m + g (f_m: the tool's force on the table, task frame),
// so f_m = s F - (1 - s) J^-T g. Row z, with F_z = f_c + Kfp (f_c - f_m,z):
//   f_m,z = (s (1 + Kfp) f_c + r_z) / (1 + s Kfp),  r = -(1 - s) J^-T g(q)
// (the free axes' position errors only change rows x..rz). J and g come from the control model of
// the same URDF at the run's final pose, found by inverse kinematics from the logged MezP (task
// frame of the default table: z_task = -Z world).
#pragma once

#include <gtest/gtest.h>

#include <string>

#include "app/config/urdf_loader.hpp"
#include "common/run_forcelab.hpp"
#include "control/model/arm_model.hpp"
#include "control/model/task_math.hpp"
#include "physics/world.hpp"

namespace forcelab::testing {

struct Eq1 {
  double predicted = 0;  // N, f_m,z
  double r_z = 0;        // N, the uncompensated gravity seen at the tool
};

/// Eq. 1's f_m,z for the DD Arm II at the mean pose of MezP over [t0, t1) in `log`.
inline Eq1 eq1Prediction(const Log& log, double t0, double t1, double s, double Kfp, double fc) {
  using control::Mat6;
  using control::Vec6;
  Eq1 out;
  std::string err;
  const auto desc = app::loadArm(assetDir() + "/arms/ddarm2.urdf", "ft_sensor", "tool_tip", err);
  EXPECT_TRUE(desc) << err;
  if (!desc) return out;
  const auto model = control::buildModel(*desc);
  control::ArmData d = control::makeData(model);
  const control::Iso3 world_task = physics::taskFrame(physics::SurfaceSpec{});
  Vec6 x;
  for (int i = 0; i < 6; ++i) x[i] = mean(window(log, "MezP[" + std::to_string(i) + "]", t0, t1));
  control::Iso3 task_tool = control::Iso3::Identity();
  task_tool.translation() = x.head<3>();
  task_tool.linear() = control::expRotation(x.tail<3>());
  const control::Iso3 target = world_task * task_tool;
  Vec6 q;
  q << 0.0, -0.3688, 1.1910, 0.0, 0.7486, 0.0;
  for (int it = 0; it < 50; ++it) {
    control::fkjij(model, d, q, control::Mat3::Identity());
    const Vec6 e = control::poseError(target, d.tool_pose);
    q += control::solveTaskTwist(d, e);
    if (e.norm() < 1e-10) break;
  }
  control::fkj(model, d, q);
  EXPECT_LT(control::poseError(target, d.tool_pose).norm(), 1e-8);
  control::gravity(model, d, q);
  Mat6 R6 = Mat6::Zero();
  R6.topLeftCorner<3, 3>() = world_task.linear().transpose();
  R6.bottomRightCorner<3, 3>() = world_task.linear().transpose();
  const Mat6 J = R6 * d.J;  // task-frame Jacobian of the tool point
  const Vec6 w = J.transpose().fullPivLu().solve(d.g);
  out.r_z = -(1 - s) * w[2];
  out.predicted = (s * (1 + Kfp) * fc + out.r_z) / (1 + s * Kfp);
  return out;
}

}  // namespace forcelab::testing
