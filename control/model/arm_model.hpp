// The controller's model of the arm (Pinocchio-style split): ArmModel is constant, built once from
// the description; ArmData is scratch sized once. Kinematics and dynamics are free functions that
// write into ArmData and never allocate, so they are safe in the control cycle.
//
// One ArmData a cycle (as Pinocchio passes one Data): forwardKinematics(q) runs once, and every
// other function reads the poses it left in ArmData instead of computing them again. So the
// order within a cycle is forwardKinematics, then any of computeJacobian, gravity, rnea,
// massMatrix, jdotQdot; factorTaskJacobian after computeJacobian; cartesianInertia after
// factorTaskJacobian and massMatrix. (The overloads taking q run forwardKinematics first: for code
// outside the cycle and tests.)
//
// Frames: everything is expressed in the base (= world) frame unless a name says otherwise.
// Twists and wrenches are stacked [linear; angular]. The Jacobian is the geometric Jacobian of the
// tool point: [v_tool; omega] = J qdot, 6 x n for an arm of n joints.
#pragma once

#include <Eigen/Cholesky>
#include <array>

#include "control/model/arm_description.hpp"
#include "control/model/types.hpp"

namespace forcelab::control {

struct ArmModel {
  ArmDescription desc;
  int nj = 0;                                 // joints, 1..kMaxJoints
  std::array<Iso3, kMaxJoints> joint_origin;  // parent link -> joint frame at q = 0
  std::array<Vec3, kMaxJoints> axis;          // in joint frame
  /// The axis as forwardKinematics turns about it: 0, 1, 2 for +-x, +-y, +-z of the joint frame
  /// (every shipped arm; a rotation about a frame axis mixes two columns), 3 for any other axis
  /// (Rodrigues' formula); axis_sign is -1 for a negative frame axis.
  std::array<std::int8_t, kMaxJoints> axis_kind{};
  std::array<double, kMaxJoints> axis_sign{};
  /// Link inertias for dynamics; the last link includes the sensor and the end effector (rigidly
  /// fixed beyond it).
  std::array<Inertial, kMaxJoints> link;
  Iso3 link6_to_sensor = Iso3::Identity();  // last link -> sensor frame
  Iso3 link6_to_tool = Iso3::Identity();    // last link -> tool point
  Vec3 gravity = Vec3(0, 0, -9.81);         // m/s^2, world frame
  VecJ torque_limit;                        // N m, from URDF effort
  VecJ velocity_limit;                      // rad/s, from URDF velocity (0: none given)
  double tool_mass = 0;                     // kg, beyond the sensing elements
  Vec3 tool_com_sensor = Vec3::Zero();      // m, in the sensor frame
};

/// The inverse of a symmetric positive definite 6 x 6 matrix A through its Cholesky factor
/// A = L L^T, in fixed loops (Eigen's LLT works through dynamic-size blocks: slower at this size),
/// and its reciprocal condition number in the 1-norm, 1 / (|A|_1 |A^-1|_1), exact (Eigen's
/// estimate is a lower bound of |A^-1|_1 that takes several solves). A solve is then one
/// product with A^-1 (36 independent products instead of two chains of triangular
/// substitutions); its error, about cond(A) times the rounding as the substitutions', stays
/// below 1e-8 relative where the factorization is used undamped (rcond >= kSingularRcond).
/// Real-time safe.
class Cholesky6 {
 public:
  /// False (and rcond() 0) when A is not positive definite or not finite.
  bool compute(const Mat6& A) noexcept;
  [[nodiscard]] Vec6 solve(const Vec6& b) const noexcept { return inv_ * b; }
  [[nodiscard]] double rcond() const noexcept { return rcond_; }
  [[nodiscard]] bool ok() const noexcept { return ok_; }
  [[nodiscard]] const Mat6& inverse() const noexcept { return inv_; }

 private:
  Mat6 inv_ = Mat6::Identity();
  double norm1_ = 1, rcond_ = 1;
  bool ok_ = true;
};

/// Task axes a law may control, as a bit mask (bit i: axis i of x y z rx ry rz). An arm of fewer
/// than six joints reaches only some of them; the others are kept out of control.
using AxisSet = std::uint8_t;
inline constexpr AxisSet kAllAxes = 0x3f;

struct ArmData {
  /// forwardKinematics() calls so far. The quantities every dynamics routine shares (the links'
  /// world centres of mass and inertias, the mass matrix) are computed at most once per pose:
  /// each remembers the pass it was computed in, and a second call in the same pass reuses it
  /// (so a cycle computes D(q) once, whoever asks first). Only forwardKinematics changes poses.
  std::uint64_t fk_pass = 0;
  std::array<Iso3, kMaxJoints> link_pose;  // world <- link i frame
  Iso3 sensor_pose = Iso3::Identity();     // world <- sensor frame
  Iso3 tool_pose = Iso3::Identity();       // world <- tool point
  Jac J;                                   // geometric Jacobian of the tool point, world frame
  VecJ tau, g;                             // outputs of rnea() and gravity()
  MatJ M;                                  // output of massMatrix()
  Vec6 jdot_qdot = Vec6::Zero();           // output of jdotQdot() (world frame)

  // ---- the task-frame view, from factorTaskJacobian() ----
  Jac Jt;                   // task-frame Jacobian, R6 J; rows of axes outside `axes` are zero
  AxisSet axes = kAllAxes;  // the controlled task axes
  /// Cholesky factor of A = Jt Jt^T (plus the identity on uncontrolled axes, so A stays 6 x 6
  /// and invertible, and plus lambda^2 I near a singularity: damped least squares).
  Cholesky6 A;
  /// Singularity measure: the reciprocal condition number of Jt Jt^T (1-norm, Cholesky6), about
  /// (sigma_min / sigma_max)^2 of Jt. 1 for a perfectly conditioned arm, 0 at a singularity.
  /// Costs a fraction of an SVD (one 6 x 6 Cholesky and its inverse).
  double rcond = 0;
  bool singular = false;       // rcond below the threshold given to factorTaskJacobian
  Mat6 Lambda = Mat6::Zero();  // task-frame Cartesian inertia, output of cartesianInertia()
  Jac JMinv;                   // Jt D^-1 (6 x n), output of cartesianInertia()

  // RNEA scratch
  std::array<Vec3, kMaxJoints> w, dw, a, ac, f, n, z, p;
  // Per-pass caches (valid while their pass equals fk_pass): world centre of mass and world-axes
  // inertia about it of each link; the pass massMatrix() last ran in.
  std::array<Vec3, kMaxJoints> com_w;
  std::array<Mat3, kMaxJoints> inertia_w;
  std::uint64_t com_pass = ~std::uint64_t{0}, inertia_pass = ~std::uint64_t{0},
                mass_pass = ~std::uint64_t{0};

  /// Sized for an arm of `nj` joints (the constructor of a cycle's data; allocation-free).
  void resize(int nj);
};

/// Builds the constant model. Merges the sensor and end-effector inertia into the last link.
ArmModel buildModel(const ArmDescription& desc);
/// Data sized for the model.
ArmData makeData(const ArmModel& m);

/// Forward kinematics: link, sensor and tool poses (paper: part of fkj, eq. 17).
void forwardKinematics(const ArmModel& m, ArmData& d, const VecJ& q);
/// Geometric Jacobian of the tool point in the world frame, from the present poses (eq. 19).
void computeJacobian(const ArmModel& m, ArmData& d);
/// fkj(): forward kinematics and Jacobian.
inline void fkj(const ArmModel& m, ArmData& d, const VecJ& q) {
  forwardKinematics(m, d, q);
  computeJacobian(m, d);
}

/// Threshold of ArmData::rcond below which the Jacobian counts as singular (sigma_min / sigma_max
/// of about 1e-4: the wrist of the DD Arm II within 0.006 degrees of alignment).
inline constexpr double kSingularRcond = 1e-8;
/// The task-frame Jacobian `R_task_world` J restricted to `axes`, and its factorization for the
/// inverse kinematics below (the inverse Jacobian of fkjij). Near a singularity (rcond below
/// `min_rcond`) the factorization is damped, so every solve stays finite.
void factorTaskJacobian(ArmData& d, const Mat3& R_task_world, AxisSet axes = kAllAxes,
                        double min_rcond = kSingularRcond);
/// fkjij(): forward kinematics, Jacobian and its (pseudo-)inverse.
inline void fkjij(const ArmModel& m, ArmData& d, const VecJ& q, const Mat3& R_task_world,
                  AxisSet axes = kAllAxes) {
  fkj(m, d, q);
  factorTaskJacobian(d, R_task_world, axes);
}
/// Joint rates for a task-frame twist on the controlled axes: Jt^# v, the inverse Jacobian for a
/// square Jacobian and the minimum-norm solution for a redundant arm (Jt^T (Jt Jt^T)^-1 v).
VecJ solveTaskTwist(const ArmData& d, const Vec6& v);
/// The task wrench f (controlled axes) for which Jt^T f best matches `tau` (least squares; exact
/// for a square Jacobian): (Jt Jt^T)^-1 Jt tau.
Vec6 taskWrenchFor(const ArmData& d, const VecJ& tau);
/// Jt^T f with f restricted to the controlled axes.
inline VecJ jointTorquesFor(const ArmData& d, const Vec6& f) { return d.Jt.transpose() * f; }

/// Recursive Newton-Euler inverse dynamics at the present poses: tau = D(q) qdd + h(q, qd) + g(q)
/// into d.tau (eq. 13). With `with_gravity` false the gravity term is left out.
void rnea(const ArmModel& m, ArmData& d, const VecJ& qd, const VecJ& qdd, bool with_gravity = true);
/// Gravity torques g(q) at the present poses into d.g (gravcomp, eq. 9).
void gravity(const ArmModel& m, ArmData& d);
/// Joint-space inertia D(q) at the present poses into d.M (composite rigid bodies, O(n^2)). Once
/// per pose: a second call after the same forwardKinematics() returns at once.
void massMatrix(const ArmModel& m, ArmData& d);
/// Each joint's effective inertia, 1 / (D^-1)_jj: what joint j sees when every other joint is free
/// (at most D_jj; much less where joints are coupled, e.g. two nearly parallel axes whose
/// counter-rotation moves almost nothing). The scale of the joint-space defaults: a gain sized on
/// it keeps K D^-1 within the Jacobi bound (its largest eigenvalue at most the joint count, about
/// 2 on the arms shipped), where gains sized on D_jj can be 50 times stiffer than meant on a
/// coupled mode (the Panda with its upper arm vertical). Needs massMatrix().
VecJ effectiveJointInertia(const ArmData& d);
/// Task-frame Cartesian inertia at the tool point, Lambda = (Jt D^-1 Jt^T)^-1 (= Jt^-T D Jt^-1
/// for a square Jacobian), into d.Lambda. Needs factorTaskJacobian() and massMatrix().
void cartesianInertia(ArmData& d);
/// Joint accelerations for the task-frame acceleration `v` (controlled axes) with `u0` in the
/// null space, by the dynamically consistent inverse J# = D^-1 Jt^T Lambda (Khatib 1987):
/// u = J# v + (I - J# Jt) u0 = u0 + J# (v - Jt u0). Jt u = v exactly, whatever u0. Runs
/// cartesianInertia() (needs factorTaskJacobian() and massMatrix()). Near a singularity
/// (d.singular, where Lambda is unbounded) the damped kinematic inverse replaces J#.
VecJ solveTaskAccel(ArmData& d, const Vec6& v, const VecJ& u0);
/// Jdot * qdot of the tool point (world frame) at the present poses into d.jdot_qdot.
void jdotQdot(const ArmModel& m, ArmData& d, const VecJ& qd);

// Convenience for code outside the cycle (tests, power-up): forward kinematics for q, then the
// quantity.
void rnea(const ArmModel& m, ArmData& d, const VecJ& q, const VecJ& qd, const VecJ& qdd,
          bool with_gravity);
void gravity(const ArmModel& m, ArmData& d, const VecJ& q);
void massMatrix(const ArmModel& m, ArmData& d, const VecJ& q);
void jdotQdot(const ArmModel& m, ArmData& d, const VecJ& q, const VecJ& qd);

}  // namespace forcelab::control
