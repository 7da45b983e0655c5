#include "control/model/start_pose.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>

namespace forcelab::control {
namespace {

constexpr int kSeeds = 24;           // starting poses tried (the zero pose first)
constexpr int kIterations = 400;     // damped-least-squares steps from each
constexpr double kTiltWeight = 0.2;  // m per rad: one radian of tilt counts as 20 cm of position
constexpr double kDamping = 0.02;    // m: lambda of the damped least squares
constexpr double kMaxStep = 0.2;     // rad a joint may move in one step
constexpr double kTiltTolerance = 1e-6;  // rad

/// Rotation vector that turns unit vector a onto unit vector b (about a x b).
Vec3 turnOnto(const Vec3& a, const Vec3& b) {
  const Vec3 c = a.cross(b);
  const double s = c.norm(), angle = std::atan2(s, a.dot(b));
  if (s > 1e-12) return c * (angle / s);
  if (a.dot(b) > 0) return Vec3::Zero();
  const Vec3 any = std::abs(a.x()) < 0.9 ? Vec3::UnitX() : Vec3::UnitY();
  return a.cross(any).normalized() * angle;  // opposite: any axis at right angles
}

struct Solve {
  VecJ q;
  double miss = 0, tilt = 0;
};

/// Damped least squares from q towards the goal; with `point` false the tilt rows are left out.
Solve descend(const ArmModel& m, ArmData& d, const StartPoseGoal& g, VecJ q, bool point) {
  const Vec3 p_goal = g.X_WS * Vec3(0, 0, -g.height);
  const Vec3 z_goal = g.X_WS.linear().col(2);
  const Mat3 across = Mat3::Identity() - z_goal * z_goal.transpose();  // spin about z is free
  const double w = point ? kTiltWeight : 0.0;
  Solve s;
  for (int it = 0;; ++it) {
    fkj(m, d, q);
    const Vec3 e_p = p_goal - d.tool_pose.translation();
    const Vec3 e_r = turnOnto(d.tool_pose.linear().col(2), z_goal);
    s = {q, e_p.norm(), e_r.norm()};
    if (it == kIterations ||
        (s.miss < 0.1 * kStartPoseTolerance && (!point || s.tilt < kTiltTolerance)))
      return s;
    Jac J(6, m.nj);
    J.topRows<3>() = d.J.topRows<3>();
    J.bottomRows<3>() = w * across * d.J.bottomRows<3>();
    Vec6 e;
    e << e_p, w * e_r;
    const Mat6 A = J * J.transpose() + kDamping * kDamping * Mat6::Identity();
    VecJ dq = J.transpose() * A.ldlt().solve(e);
    const double big = dq.cwiseAbs().maxCoeff();
    if (big > kMaxStep) dq *= kMaxStep / big;
    q += dq;
    for (int j = 0; j < m.nj; ++j) {
      const JointDesc& jd = m.desc.joints[static_cast<std::size_t>(j)];
      q[j] = std::clamp(q[j], jd.lower, jd.upper);
    }
  }
}

/// Every joint origin over the contact face lies on the arm's side of it.
bool clearOfSurface(const ArmModel& m, const ArmData& d, const StartPoseGoal& g) {
  const Iso3 X_SW = g.X_WS.inverse();
  for (int j = 0; j < m.nj; ++j) {
    const Vec3 p = X_SW * d.link_pose[static_cast<std::size_t>(j)].translation();
    if (std::abs(p.x()) < g.half_u && std::abs(p.y()) < g.half_v && p.z() > 0) return false;
  }
  return true;
}

/// The i-th starting pose: zero, then points spread over each joint's range (within +-pi) by a
/// fixed linear congruential sequence (the same on every platform).
VecJ seed(const ArmModel& m, int i, std::uint32_t& state) {
  VecJ q = VecJ::Zero(m.nj);
  if (i == 0) return q;
  for (int j = 0; j < m.nj; ++j) {
    state = static_cast<std::uint32_t>((std::uint64_t{state} * 48271u) % 2147483647u);
    const JointDesc& jd = m.desc.joints[static_cast<std::size_t>(j)];
    const double lo = std::max(jd.lower, -M_PI), hi = std::min(jd.upper, M_PI);
    q[j] = lo + (hi - lo) * (static_cast<double>(state) / 2147483647.0);
  }
  return q;
}

}  // namespace

StartPose startPoseAbove(const ArmModel& m, const StartPoseGoal& goal) {
  ArmData d = makeData(m);
  StartPose best;
  best.q = VecJ::Zero(m.nj);
  best.miss = INFINITY;
  std::uint32_t state = 1;
  // Pointing into the surface where the arm can; the position alone where it cannot.
  for (const bool point : {true, false}) {
    for (int i = 0; i < kSeeds; ++i) {
      const Solve s = descend(m, d, goal, seed(m, i, state), point);
      fkj(m, d, s.q);
      const bool clear = clearOfSurface(m, d, goal);
      const bool reached = s.miss < kStartPoseTolerance && (!point || s.tilt < kTiltTolerance);
      if (reached && clear) return {s.q, true, s.tilt, s.miss};
      if (clear && s.miss < best.miss) best = {s.q, false, s.tilt, s.miss};
    }
    state = 1;
  }
  return best;
}

}  // namespace forcelab::control
