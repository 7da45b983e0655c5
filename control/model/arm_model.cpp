// The controller's arm model: forward kinematics, the tool Jacobian and its task-frame inverse,
// recursive Newton-Euler inverse dynamics, gravity, the joint-space and Cartesian inertias,
// Jdot*qdot.
//
// Everything below buildModel() works on fixed-size or fixed-maximum-size Eigen types held in
// ArmModel / ArmData or on the stack: no heap allocation, no locks, no exceptions, so it can run
// in the control cycle. The dynamics are formulated in the world frame (Craig's recursive
// Newton-Euler with the "base accelerates upwards" gravity trick): every link's axis z_i, joint
// origin p_i, centre of mass c_i and rotated inertia I_i come from one forward-kinematics pass.
#include "control/model/arm_model.hpp"

#include <cmath>
#include <limits>

namespace forcelab::control {

namespace {

/// Inertia of a point-mass offset r (parallel-axis term), in the axes r is given in.
Mat3 parallelAxis(double mass, const Vec3& r) {
  return mass * (r.squaredNorm() * Mat3::Identity() - r * r.transpose());
}

/// The links' world centres of mass (d.com_w), once per forward-kinematics pass.
void linkComs(const ArmModel& m, ArmData& d) {
  if (d.com_pass == d.fk_pass) return;
  for (int i = 0; i < m.nj; ++i) d.com_w[i] = d.link_pose[i] * m.link[i].com;
  d.com_pass = d.fk_pass;
}

/// ... and their inertias about them in world axes (d.inertia_w), R I R^T, once per pass.
void linkInertias(const ArmModel& m, ArmData& d) {
  linkComs(m, d);
  if (d.inertia_pass == d.fk_pass) return;
  for (int i = 0; i < m.nj; ++i) {
    const Mat3& R = d.link_pose[i].linear();
    d.inertia_w[i].noalias() = R * m.link[i].inertia * R.transpose();
  }
  d.inertia_pass = d.fk_pass;
}

/// Forward recursion (velocities, accelerations of joint origins and centres of mass) from the
/// current d.z / d.p. `a0` is the base's linear acceleration (-gravity for the gravity trick);
/// `qdd` may be null (zero accelerations).
void forwardRecursion(const ArmModel& m, ArmData& d, const VecJ& qd, const VecJ* qdd,
                      const Vec3& a0) {
  Vec3 w_prev = Vec3::Zero(), dw_prev = Vec3::Zero(), a_prev = a0, p_prev = Vec3::Zero();
  for (int i = 0; i < m.nj; ++i) {
    const Vec3& z = d.z[i];
    const Vec3 r = d.p[i] - p_prev;  // both points lie on link i-1
    d.a[i] = a_prev + dw_prev.cross(r) + w_prev.cross(w_prev.cross(r));
    d.w[i] = w_prev + z * qd[i];
    d.dw[i] = dw_prev + w_prev.cross(z * qd[i]);
    if (qdd != nullptr) d.dw[i] += z * (*qdd)[i];
    const Vec3 rc = d.com_w[i] - d.p[i];
    d.ac[i] = d.a[i] + d.dw[i].cross(rc) + d.w[i].cross(d.w[i].cross(rc));
    w_prev = d.w[i];
    dw_prev = d.dw[i];
    a_prev = d.a[i];
    p_prev = d.p[i];
  }
}

}  // namespace

Inertial transformed(const Inertial& in, const Iso3& T) {
  Inertial out;
  out.mass = in.mass;
  out.com = T * in.com;
  const Mat3 R = T.linear();
  out.inertia = R * in.inertia * R.transpose();
  return out;
}

Inertial merged(const Inertial& a, const Inertial& b) {
  Inertial out;
  out.mass = a.mass + b.mass;
  if (!(out.mass > 0.0)) {
    out.mass = 0.0;
    out.inertia = a.inertia + b.inertia;
    return out;
  }
  out.com = (a.mass * a.com + b.mass * b.com) / out.mass;
  const Mat3 I = a.inertia + parallelAxis(a.mass, a.com - out.com) + b.inertia +
                 parallelAxis(b.mass, b.com - out.com);
  out.inertia = 0.5 * (I + I.transpose());
  return out;
}

void ArmData::resize(int nj) {
  J.setZero(6, nj);
  Jt.setZero(6, nj);
  JMinv.setZero(6, nj);
  tau.setZero(nj);
  g.setZero(nj);
  M.setZero(nj, nj);
  for (auto& T : link_pose) T = Iso3::Identity();
  for (auto* arr : {&w, &dw, &a, &ac, &f, &n, &z, &p})
    for (auto& v : *arr) v.setZero();
  A.compute(Mat6::Identity());
  rcond = 1;
  singular = false;
  fk_pass = 0;
  com_pass = inertia_pass = mass_pass = ~std::uint64_t{0};
}

ArmModel buildModel(const ArmDescription& desc) {
  ArmModel m;
  m.desc = desc;
  m.nj = static_cast<int>(desc.joints.size());
  m.torque_limit.setZero(m.nj);
  m.velocity_limit.setZero(m.nj);
  for (int i = 0; i < m.nj; ++i) {
    const JointDesc& j = desc.joints[static_cast<std::size_t>(i)];
    m.joint_origin[i] = j.origin;
    const double n = j.axis.norm();
    m.axis[i] = n > 0.0 ? Vec3(j.axis / n) : Vec3(Vec3::UnitZ());
    m.axis_kind[i] = 3;
    m.axis_sign[i] = 1.0;
    for (int k = 0; k < 3; ++k) {
      if (std::abs(std::abs(m.axis[i][k]) - 1.0) == 0.0) {
        m.axis_kind[i] = static_cast<std::int8_t>(k);
        m.axis_sign[i] = m.axis[i][k] > 0 ? 1.0 : -1.0;
        m.axis[i] = m.axis_sign[i] * Vec3::Unit(k);
      }
    }
    m.link[i] = j.inertial;
    m.torque_limit[i] = j.effort;
    m.velocity_limit[i] = j.velocity;
  }
  m.link6_to_sensor = desc.link6_to_sensor;
  m.link6_to_tool = desc.link6_to_sensor * desc.sensor_to_tool;
  m.tool_mass = desc.tool.mass;
  m.tool_com_sensor = desc.tool.com;
  // The end effector is rigidly fixed beyond the sensor: for dynamics it is part of the last link.
  if (m.nj > 0)
    m.link[m.nj - 1] = merged(m.link[m.nj - 1], transformed(desc.tool, desc.link6_to_sensor));
  return m;
}

ArmData makeData(const ArmModel& m) {
  ArmData d;
  d.resize(m.nj);
  return d;
}

void forwardKinematics(const ArmModel& m, ArmData& d, const VecJ& q) {
  Mat3 R = Mat3::Identity();
  Vec3 p = Vec3::Zero();
  for (int i = 0; i < m.nj; ++i) {
    const Iso3& O = m.joint_origin[i];
    p += R * O.translation();
    const Mat3 Ro = R * O.linear();
    // The joint frame's origin lies on the axis: rotate about it. About a frame axis k the
    // rotation mixes the other two columns (a, b) = (k+1, k+2 mod 3): a' = c a + s b,
    // b' = c b - s a; any other axis by Rodrigues' formula.
    const double s = std::sin(q[i]) * m.axis_sign[i], c = std::cos(q[i]);
    const int k = m.axis_kind[i];
    if (k < 3) {
      const int ia = (k + 1) % 3, ib = (k + 2) % 3;
      R.col(k) = Ro.col(k);
      R.col(ia) = c * Ro.col(ia) + s * Ro.col(ib);
      R.col(ib) = c * Ro.col(ib) - s * Ro.col(ia);
      d.z[i] = m.axis_sign[i] * R.col(k);
    } else {
      R.noalias() = Ro * Eigen::AngleAxisd(q[i], m.axis[i]).toRotationMatrix();
      d.z[i] = R * m.axis[i];
    }
    d.link_pose[i].linear() = R;
    d.link_pose[i].translation() = p;
    d.p[i] = p;
  }
  const Iso3& T = d.link_pose[m.nj > 0 ? m.nj - 1 : 0];
  d.sensor_pose = T * m.link6_to_sensor;
  d.tool_pose = T * m.link6_to_tool;
  ++d.fk_pass;
}

void computeJacobian(const ArmModel& m, ArmData& d) {
  const Vec3 pt = d.tool_pose.translation();
  d.J.resize(6, m.nj);
  for (int i = 0; i < m.nj; ++i) {
    d.J.block<3, 1>(0, i) = d.z[i].cross(pt - d.p[i]);
    d.J.block<3, 1>(3, i) = d.z[i];
  }
}

bool Cholesky6::compute(const Mat6& A) noexcept {
  norm1_ = A.cwiseAbs().colwise().sum().maxCoeff();
  Mat6 L = Mat6::Zero();
  Vec6 inv_diag;
  ok_ = std::isfinite(norm1_);
  // Fixed 6 x 6 loops, unrolled: the triangular bounds would otherwise keep them loops.
#pragma GCC unroll 6
  for (int j = 0; j < 6; ++j) {
    if (!ok_) break;
    double s = A(j, j);
    for (int k = 0; k < j; ++k) s -= L(j, k) * L(j, k);
    if (!(s > 0)) {
      ok_ = false;
      break;
    }
    const double ljj = std::sqrt(s), inv = 1.0 / ljj;
    L(j, j) = ljj;
    inv_diag[j] = inv;
    for (int i = j + 1; i < 6; ++i) {
      double t = A(i, j);
      for (int k = 0; k < j; ++k) t -= L(i, k) * L(j, k);
      L(i, j) = t * inv;
    }
  }
  if (!ok_) {
    inv_.setIdentity();
    rcond_ = 0;
    return false;
  }
  // L^-1 (lower triangular), then A^-1 = L^-T L^-1 from the triangles only (its upper triangle,
  // mirrored): 56 products where a full product takes 216.
  Mat6 Li = Mat6::Zero();
#pragma GCC unroll 6
  for (int j = 0; j < 6; ++j) {
    Li(j, j) = inv_diag[j];
#pragma GCC unroll 6
    for (int i = j + 1; i < 6; ++i) {
      double t = 0;
#pragma GCC unroll 6
      for (int k = j; k < i; ++k) t -= L(i, k) * Li(k, j);
      Li(i, j) = t * inv_diag[i];
    }
  }
#pragma GCC unroll 6
  for (int j = 0; j < 6; ++j) {
#pragma GCC unroll 6
    for (int i = 0; i <= j; ++i) {
      double t = 0;
#pragma GCC unroll 6
      for (int k = j; k < 6; ++k) t += Li(k, i) * Li(k, j);
      inv_(i, j) = t;
      inv_(j, i) = t;
    }
  }
  const double r = 1.0 / (norm1_ * inv_.cwiseAbs().colwise().sum().maxCoeff());
  rcond_ = std::isfinite(r) ? r : 0.0;
  return true;
}

void factorTaskJacobian(ArmData& d, const Mat3& R, AxisSet axes, double min_rcond) {
  const int n = static_cast<int>(d.J.cols());
  d.axes = axes;
  d.Jt.resize(6, n);
  d.Jt.topRows<3>().noalias() = R * d.J.topRows<3>();
  d.Jt.bottomRows<3>().noalias() = R * d.J.bottomRows<3>();
  for (int i = 0; i < kAxes; ++i)
    if (((axes >> i) & 1u) == 0) d.Jt.row(i).setZero();
  Mat6 A;
  A.noalias() = d.Jt * d.Jt.transpose();
  for (int i = 0; i < kAxes; ++i)
    if (((axes >> i) & 1u) == 0) A(i, i) = 1.0;
  if (!A.allFinite() || !std::isfinite(min_rcond)) {
    d.A.compute(Mat6::Identity());
    d.rcond = 0;
    d.singular = true;
    d.Jt.setZero();
    return;
  }
  d.A.compute(A);
  d.rcond = d.A.rcond();
  d.singular = !(d.rcond >= min_rcond);
  if (d.singular) {
    // Damped least squares: (Jt Jt^T + lambda^2 I)^-1 keeps every solve bounded; lambda^2 is the
    // threshold times the matrix's scale, so the damping takes over where the conditioning fails.
    const double lambda2 = std::max(min_rcond, 1e-12) * std::max(A.diagonal().maxCoeff(), 1.0);
    A.diagonal().array() += lambda2;
    d.A.compute(A);
  }
}

VecJ solveTaskTwist(const ArmData& d, const Vec6& v) {
  Vec6 vs = v;
  for (int i = 0; i < kAxes; ++i)
    if (((d.axes >> i) & 1u) == 0) vs[i] = 0;
  const Vec6 y = d.A.solve(vs);
  return d.Jt.transpose() * y;
}

Vec6 taskWrenchFor(const ArmData& d, const VecJ& tau) {
  const Vec6 rhs = d.Jt * tau;
  Vec6 f = d.A.solve(rhs);
  for (int i = 0; i < kAxes; ++i)
    if (((d.axes >> i) & 1u) == 0) f[i] = 0;
  if (!f.allFinite()) f.setZero();
  return f;
}

void rnea(const ArmModel& m, ArmData& d, const VecJ& qd, const VecJ& qdd, bool with_gravity) {
  linkInertias(m, d);
  const Vec3 a0 = with_gravity ? Vec3(-m.gravity) : Vec3(Vec3::Zero());
  forwardRecursion(m, d, qd, &qdd, a0);
  d.tau.resize(m.nj);
  Vec3 f_next = Vec3::Zero(), n_next = Vec3::Zero();
  for (int i = m.nj - 1; i >= 0; --i) {
    const Vec3 F = m.link[i].mass * d.ac[i];
    const Mat3& I = d.inertia_w[i];
    const Vec3 N = I * d.dw[i] + d.w[i].cross(I * d.w[i]);
    d.f[i] = F + f_next;
    // Moment about joint origin p_i of everything from link i outwards.
    d.n[i] = N + (d.com_w[i] - d.p[i]).cross(F) + n_next;
    if (i + 1 < m.nj) d.n[i] += (d.p[i + 1] - d.p[i]).cross(f_next);
    d.tau[i] = d.z[i].dot(d.n[i]);
    f_next = d.f[i];
    n_next = d.n[i];
  }
}

void gravity(const ArmModel& m, ArmData& d) {
  // Static case of the Newton-Euler recursion: the moment about p_i the joint must supply is
  // n_i = sum_{k >= i} (c_k - p_i) x (-m_k g) = (sum m_k c_k - (sum m_k) p_i) x (-g). O(n).
  linkComs(m, d);
  d.g.resize(m.nj);
  double msum = 0.0;           // sum of m_k over links i..n
  Vec3 mc_acc = Vec3::Zero();  // sum of m_k * c_k over links i..n
  for (int i = m.nj - 1; i >= 0; --i) {
    const double mk = m.link[i].mass;
    msum += mk;
    mc_acc += mk * d.com_w[i];
    const Vec3 n = (mc_acc - msum * d.p[i]).cross(-m.gravity);
    d.g[i] = d.z[i].dot(n);
  }
}

void massMatrix(const ArmModel& m, ArmData& d) {
  // Composite rigid body algorithm in the world frame, about the world origin. Body C_i = links
  // i..n: mass mc, first moment h = sum m_k c_k, inertia Io about the origin (Io = sum I_k +
  // m_k (|c_k|^2 1 - c_k c_k^T)). Joint i as a Pluecker line (z_i, s_i = p_i x z_i): a unit
  // acceleration of it (at rest) is the twist (omega, v_o) = (z_i, s_i) at the origin, and C_i's
  // wrench F = mc s_i + z_i x h, N0 = Io z_i + h x s_i (about the origin). Joint j sees
  // M(j, i) = z_j . (N0 - p_j x F) = z_j . N0 + s_j . F: six products an entry. (Terms of
  // m |c|^2 cancel in the wrist's entries: relative rounding of about 1e-13 there, far inside
  // every use and the KDL cross-check's 1e-10.)
  if (d.mass_pass == d.fk_pass) return;
  linkInertias(m, d);
  d.M.resize(m.nj, m.nj);
  std::array<Vec3, kMaxJoints> s;  // p_j x z_j
  for (int j = 0; j < m.nj; ++j) s[j] = d.p[j].cross(d.z[j]);
  double mc = 0.0;
  Vec3 h = Vec3::Zero();
  Mat3 Io = Mat3::Zero();
  for (int i = m.nj - 1; i >= 0; --i) {
    const double mi = m.link[i].mass;
    const Vec3& ci = d.com_w[i];
    mc += mi;
    h += mi * ci;
    Io += d.inertia_w[i] + parallelAxis(mi, ci);
    const Vec3& z = d.z[i];
    const Vec3 F = mc * s[i] + z.cross(h);
    const Vec3 N0 = Io * z + h.cross(s[i]);
    for (int j = 0; j <= i; ++j) {
      const double v = d.z[j].dot(N0) + s[j].dot(F);
      d.M(j, i) = v;
      d.M(i, j) = v;
    }
  }
  d.mass_pass = d.fk_pass;
}

void cartesianInertia(ArmData& d) {
  // Lambda^-1 = Jt D^-1 Jt^T (identity on uncontrolled axes, as in A).
  const Eigen::LLT<MatJ> Ml(d.M);
  d.JMinv = Ml.solve(d.Jt.transpose()).transpose();  // (D^-1 Jt^T)^T = Jt D^-1, 6 x n
  Mat6 Linv;
  Linv.noalias() = d.JMinv * d.Jt.transpose();
  for (int i = 0; i < kAxes; ++i)
    if (((d.axes >> i) & 1u) == 0) Linv(i, i) = 1.0;
  Cholesky6 Ll;
  if (Ll.compute(Linv))
    d.Lambda = Ll.inverse();
  else
    d.Lambda.setConstant(std::numeric_limits<double>::quiet_NaN());  // callers fall back on it
  for (int i = 0; i < kAxes; ++i)
    if (((d.axes >> i) & 1u) == 0) d.Lambda(i, i) = 0.0;
  const Mat6 L = 0.5 * (d.Lambda + d.Lambda.transpose());
  d.Lambda = L;
}

VecJ effectiveJointInertia(const ArmData& d) {
  const Eigen::LLT<MatJ> Ml(d.M);
  const MatJ Minv = Ml.solve(MatJ::Identity(d.M.rows(), d.M.cols()));
  VecJ out = Minv.diagonal().cwiseInverse();
  for (int i = 0; i < out.size(); ++i)
    if (!std::isfinite(out[i]) || !(out[i] > 0)) out[i] = d.M(i, i);
  return out;
}

VecJ solveTaskAccel(ArmData& d, const Vec6& v, const VecJ& u0) {
  Vec6 r = v - d.Jt * u0;
  for (int i = 0; i < kAxes; ++i)
    if (((d.axes >> i) & 1u) == 0) r[i] = 0;
  if (d.singular) return u0 + solveTaskTwist(d, r);
  cartesianInertia(d);
  const Vec6 f = d.Lambda * r;  // the task "force" per unit mass: Lambda (v - Jt u0)
  VecJ u = u0 + d.JMinv.transpose() * f;
  if (!u.allFinite()) u = u0 + solveTaskTwist(d, r);
  return u;
}

void jdotQdot(const ArmModel& m, ArmData& d, const VecJ& qd) {
  // Tool-point acceleration with qdd = 0 and no gravity is exactly Jdot * qd.
  linkComs(m, d);
  forwardRecursion(m, d, qd, nullptr, Vec3::Zero());
  const int l = m.nj - 1;
  const Vec3 r = d.tool_pose.translation() - d.p[l];
  d.jdot_qdot.head<3>() = d.a[l] + d.dw[l].cross(r) + d.w[l].cross(d.w[l].cross(r));
  d.jdot_qdot.tail<3>() = d.dw[l];
}

void rnea(const ArmModel& m, ArmData& d, const VecJ& q, const VecJ& qd, const VecJ& qdd,
          bool with_gravity) {
  forwardKinematics(m, d, q);
  rnea(m, d, qd, qdd, with_gravity);
}
void gravity(const ArmModel& m, ArmData& d, const VecJ& q) {
  forwardKinematics(m, d, q);
  gravity(m, d);
}
void massMatrix(const ArmModel& m, ArmData& d, const VecJ& q) {
  forwardKinematics(m, d, q);
  massMatrix(m, d);
}
void jdotQdot(const ArmModel& m, ArmData& d, const VecJ& q, const VecJ& qd) {
  forwardKinematics(m, d, q);
  jdotQdot(m, d, qd);
}

}  // namespace forcelab::control
