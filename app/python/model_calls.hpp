// What each method of forcelab.Model computes, on raw arrays: the binding (model_binding.cpp)
// calls these with numpy's buffers, and forcelab_bench (tests/bench/bench_python.cpp) times the
// same calls, so "the C++ call" in the binding's overhead is exactly this code. Arrays are
// row-major (numpy's C order); each call runs forwardKinematics for q first, as every call from
// Python starts from a new q. Allocation-free.
#pragma once

#include "control/model/arm_model.hpp"

namespace forcelab::python::calls {

using control::ArmData;
using control::ArmModel;
using RowMajor = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor,
                               control::kMaxJoints, control::kMaxJoints>;

inline control::VecJ joints(const ArmModel& m, const double* v) {
  return Eigen::Map<const Eigen::VectorXd>(v, m.nj);
}

/// A frame fk can return: the tool point, the sensor frame, or link i's frame (0..nj-1).
struct Frame {
  enum Kind { kTool, kSensor, kLink } kind = kTool;
  int link = 0;
};

/// world <- frame at q, as a 4 x 4 homogeneous transform.
inline void fk(const ArmModel& m, ArmData& d, const double* q, Frame f, double* out) {
  control::forwardKinematics(m, d, joints(m, q));
  const control::Iso3& X = f.kind == Frame::kTool ? d.tool_pose
                           : f.kind == Frame::kSensor
                               ? d.sensor_pose
                               : d.link_pose[static_cast<std::size_t>(f.link)];
  Eigen::Map<Eigen::Matrix<double, 4, 4, Eigen::RowMajor>> M(out);
  M = X.matrix();
}

/// The tool point's geometric Jacobian in the world frame, 6 x nj ([v; omega] = J qdot).
inline void jacobian(const ArmModel& m, ArmData& d, const double* q, double* out) {
  control::fkj(m, d, joints(m, q));
  Eigen::Map<Eigen::Matrix<double, 6, Eigen::Dynamic, Eigen::RowMajor>>(out, 6, m.nj) = d.J;
}

/// tau = D(q) qdd + h(q, qd) (+ g(q) with `with_gravity`).
inline void rnea(const ArmModel& m, ArmData& d, const double* q, const double* qd,
                 const double* qdd, bool with_gravity, double* out) {
  control::rnea(m, d, joints(m, q), joints(m, qd), joints(m, qdd), with_gravity);
  Eigen::Map<Eigen::VectorXd>(out, m.nj) = d.tau;
}

/// g(q), the joint torques that hold the arm against gravity.
inline void gravity(const ArmModel& m, ArmData& d, const double* q, double* out) {
  control::gravity(m, d, joints(m, q));
  Eigen::Map<Eigen::VectorXd>(out, m.nj) = d.g;
}

/// D(q), nj x nj.
inline void massMatrix(const ArmModel& m, ArmData& d, const double* q, double* out) {
  control::massMatrix(m, d, joints(m, q));
  Eigen::Map<RowMajor>(out, m.nj, m.nj) = d.M;
}

/// Joint rates for the task twist v (6, in the frame whose rotation from the world is
/// R_task_world, row-major 3 x 3) on the task axes `axes`: the inverse Jacobian of the paper's
/// fkjij (the minimum-norm solution on a redundant arm, damped near a singularity).
inline void taskInverse(const ArmModel& m, ArmData& d, const double* q, const double* v,
                        const double* R_task_world, control::AxisSet axes, double* out) {
  const control::Mat3 R =
      Eigen::Map<const Eigen::Matrix<double, 3, 3, Eigen::RowMajor>>(R_task_world);
  control::fkjij(m, d, joints(m, q), R, axes);
  Eigen::Map<Eigen::VectorXd>(out, m.nj) =
      control::solveTaskTwist(d, Eigen::Map<const control::Vec6>(v));
}

}  // namespace forcelab::python::calls
