// Helpers for the strategy tests: a CycleState and the cycle's ArmData filled from the controller's
// model exactly as the control stack fills them (task frame at the table, +z into the surface),
// and the model itself as a rigid plant for closed-loop checks of a control law's defining
// property (no contact, no sensor, exact velocities: the law's algebra, not the simulator, is
// under test there).
#pragma once

#include <Eigen/Cholesky>
#include <memory>
#include <numbers>
#include <string_view>

#include "common/ddarm_fixture.hpp"
#include "control/model/arm_model.hpp"
#include "control/model/task_math.hpp"
#include "control/strategies/strategy.hpp"

namespace forcelab::testing {

using control::ArmData;
using control::ArmModel;
using control::CycleState;
using control::Iso3;
using control::Mat3;
using control::Mat6;
using control::Vec3;
using control::Vec6;
using control::VecJ;

/// World -> task frame like physics::taskFrame for the default table: origin on the table top
/// under the start pose, z pointing down into it (a half turn about x).
inline Iso3 defaultTaskFrame() {
  Iso3 T = Iso3::Identity();
  T.translation() = Vec3(0.9, 0, 0.3);
  T.linear() = Eigen::AngleAxisd(std::numbers::pi, Vec3::UnitX()).toRotationMatrix();
  return T;
}

struct StrategyBench {
  ArmModel model = control::buildModel(ddArmDescription());
  Iso3 world_to_task = defaultTaskFrame();
  ArmData d = control::makeData(model);
  CycleState s;

  StrategyBench() {
    s.model = &model;
    s.dt = 1.0 / 300;
    s.R = world_to_task.linear().transpose();
    s.tau_last = VecJ::Zero(6);
    s.qdd_c = VecJ::Zero(6);
    setJoints(ddArmQ0(), Vec6::Zero());
    holdCommands();
  }

  /// Measured quantities at (q, qd), as ControlStack::sense computes them (one ArmData).
  void setJoints(const VecJ& q, const VecJ& qd) {
    s.q = q;
    s.qd = qd;
    control::fkj(model, d, q);
    control::factorTaskJacobian(d, s.R);
    control::gravity(model, d);
    s.pose = world_to_task.inverse() * d.tool_pose;
    s.sig.mez_p = control::poseVector(s.pose);
    s.sig.mez_xvel = Jt() * qd;
  }
  /// The task-frame Jacobian of the cycle (square for the six-joint DD Arm II).
  Mat6 Jt() const { return d.Jt; }
  /// blockdiag(R, R): task <- world for twists and wrenches.
  Mat6 R6() const {
    Mat6 r = Mat6::Zero();
    r.topLeftCorner<3, 3>() = s.R;
    r.bottomRightCorner<3, 3>() = s.R;
    return r;
  }
  /// Commands equal to the measurements: zero errors everywhere.
  void holdCommands() {
    s.pose_c = s.pose;
    s.x_c = s.sig.mez_p;
    s.xd_c = s.sig.mez_xvel;
    s.xdd_c.setZero();
    s.q_c = s.q;
    s.qd_c = s.qd;
    s.qdd_c.setZero(6);
  }
  Vec6 gravityTorque() const { return d.g; }
  /// Joint accelerations the model gives for `tau` with a wrench -f_m (task frame) on the tool:
  /// D qdd + h + g = tau - J^T f_m.
  Vec6 forwardDynamics(const Vec6& tau, const Vec6& f_m = Vec6::Zero()) {
    ArmData w = control::makeData(model);
    control::rnea(model, w, s.q, s.qd, VecJ::Zero(6), true);  // h + g
    const Vec6 bias = w.tau;
    control::massMatrix(model, w, s.q);
    const Mat6 M = w.M;
    return M.ldlt().solve(tau - Jt().transpose() * f_m - bias);
  }
  /// Task-frame tool acceleration for joint accelerations qdd at the present state:
  /// xdd = J qdd + R6 Jdot qdot.
  Vec6 taskAcceleration(const Vec6& qdd) {
    ArmData w = control::makeData(model);
    control::jdotQdot(model, w, s.q, s.qd);
    return Jt() * qdd + R6() * w.jdot_qdot;
  }
  /// Advances the model as a rigid plant by h under joint torques tau (semi-implicit Euler).
  void plantStep(const Vec6& tau, double h) {
    const Vec6 qdd = forwardDynamics(tau);
    const Vec6 qd = s.qd + qdd * h;
    const Vec6 q = s.q + qd * h;
    setJoints(q, qd);
  }
  /// Each joint's inertia at the start pose, as the simulation takes it for the defaults that scale
  /// with it (GainScale::kJointInertia).
  VecJ jointInertia() {
    ArmData w = control::makeData(model);
    control::massMatrix(model, w, ddArmQ0());
    return control::effectiveJointInertia(w);
  }
  /// The registry's defaults on this arm (as Simulation::paramsFor makes them).
  control::ParamValues defaults(const control::StrategyInfo& info) {
    const VecJ inertia = jointInertia();
    return control::defaultParams(info, model.nj, &inertia);
  }
  /// Makes a strategy from the registry with its default parameters, changed by `edit`.
  template <class Edit>
  std::unique_ptr<control::Strategy> make(std::string_view type, Edit&& edit) {
    const control::StrategyInfo* info = control::findStrategy(type);
    if (info == nullptr) return nullptr;
    control::ParamValues p = defaults(*info);
    edit(*info, p);
    std::string err;
    auto law = control::makeStrategy(*info, p, model, err);
    EXPECT_TRUE(law) << err;
    return law;
  }
  std::unique_ptr<control::Strategy> make(std::string_view type) {
    return make(type, [](const control::StrategyInfo&, control::ParamValues&) {});
  }
  /// Runs one update with the present state; returns the torques.
  VecJ update(control::Strategy& st) {
    VecJ tau = s.tau_last;
    st.update(s, d, tau);
    return tau;
  }
};

/// Sets parameter `name` of p to v (all its values), by the registry's spec order.
inline void setParam(const control::StrategyInfo& info, control::ParamValues& p,
                     std::string_view name, const VecJ& v) {
  const int i = control::paramIndex(info, name);
  if (i >= 0) p.v[static_cast<std::size_t>(i)] = v;
}
inline void setParam(const control::StrategyInfo& info, control::ParamValues& p,
                     std::string_view name, double x) {
  const int i = control::paramIndex(info, name);
  if (i >= 0) p.v[static_cast<std::size_t>(i)].setConstant(x);
}

}  // namespace forcelab::testing
