// The plant in Bullet (float64): a btMultiBody arm with a fixed base at the world origin, a tool
// link behind a fixed joint at the sensor frame, one compliant surface, an actuator model, 16-bit
// resolvers and a Lord-style wrist force sensor on its own clock.
//
// Frames. Our link frame L_i (control/'s forwardKinematics convention: joint i frame rotated by
// q_i about its axis) is not Bullet's link frame: Bullet puts each link frame at the centre of mass
// with principal inertia axes. For every link we keep T_{L_i <- B_i} = [R_i, c_i] (R_i the inertia
// eigenvectors, c_i the COM), and convert joint offsets and poses through it.
//
// Actuator model (applied every physics step, in step()):
//   cmd'      = finite(cmd) ? cmd : 0                       (hardware's last guard against NaN)
//   delivered = clamp(torque_scale * cmd', -limit, +limit)
//               - coulomb * tanh(qd / 0.01 rad/s)            (smooth Coulomb friction)
//               - viscous * qd
// The tanh regularisation reaches 76% of the Coulomb level at 0.01 rad/s and 99.9% at 0.04 rad/s.
//
// Force sensor: sets at t_k = (k + phase) / rate, sampled on the first physics step ending at or
// after t_k. The wrench the end effector exerts on the sensor (sensor frame, about its origin):
//   F = F_c + m g - m a_com
//   N = N_c(about sensor) + r x (m g - m a_com) - (I wdot + w x I w),   r = com - sensor origin,
// with a_com and wdot finite-differenced from Bullet's tool-link velocity over the step, F_c, N_c
// the contact-manifold wrench on the tool. Then Gaussian noise (own Box-Muller on mt19937_64),
// SI -> English, times lordGaugeMatrix(), plus a fixed per-gauge bias drawn from the same seed.
#include "physics/world.hpp"

#include <BulletDynamics/Featherstone/btMultiBody.h>
#include <BulletDynamics/Featherstone/btMultiBodyConstraintSolver.h>
#include <BulletDynamics/Featherstone/btMultiBodyDynamicsWorld.h>
#include <BulletDynamics/Featherstone/btMultiBodyLinkCollider.h>
#include <btBulletDynamicsCommon.h>

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <numbers>
#include <sstream>
#include <stdexcept>
#include <type_traits>

#include "control/sensing/lord_sensor.hpp"

namespace forcelab::physics {

namespace {

constexpr double kCoulombVelocity = 0.01;  // rad/s, tanh regularisation of Coulomb friction
// Collision filter groups: only the tool and the surface have colliders, and they only see each
// other. Links carry no collider at all, so they can never touch anything.
constexpr int kToolGroup = 1 << 6;
constexpr int kSurfaceGroup = 1 << 7;

btVector3 btVec(const Vec3& v) { return btVector3(v.x(), v.y(), v.z()); }
Vec3 toEigen(const btVector3& v) { return Vec3(v.x(), v.y(), v.z()); }
btMatrix3x3 btMat(const control::Mat3& m) {
  return btMatrix3x3(m(0, 0), m(0, 1), m(0, 2), m(1, 0), m(1, 1), m(1, 2), m(2, 0), m(2, 1),
                     m(2, 2));
}
control::Mat3 toEigen(const btMatrix3x3& m) {
  control::Mat3 r;
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) r(i, j) = m[i][j];
  return r;
}
btQuaternion quatOf(const control::Mat3& m) {
  btQuaternion q;
  btMat(m).getRotation(q);
  return q;
}
Iso3 toEigen(const btTransform& t) {
  Iso3 r = Iso3::Identity();
  r.linear() = toEigen(t.getBasis());
  r.translation() = toEigen(t.getOrigin());
  return r;
}
btTransform btTf(const Iso3& t) { return btTransform(btMat(t.linear()), btVec(t.translation())); }

[[noreturn]] void fail(const WorldConfig& cfg, const std::string& what) {
  std::ostringstream os;
  os << "physics::World: arm '" << cfg.arm.name << "'";
  if (!cfg.arm.source.empty()) os << " (" << cfg.arm.source << ")";
  os << ": " << what;
  throw std::runtime_error(os.str());
}

/// A link's inertial as Bullet wants it: principal moments and T_{link <- principal COM frame}.
struct Principal {
  Vec3 moments = Vec3::Zero();
  Iso3 link_to_com = Iso3::Identity();
};

Principal principal(const WorldConfig& cfg, const control::Inertial& in, const std::string& who) {
  if (!std::isfinite(in.mass) || in.mass <= 0)
    fail(cfg, who + ": mass must be a positive number, got " + std::to_string(in.mass));
  if (!in.com.allFinite() || !in.inertia.allFinite()) fail(cfg, who + ": non-finite inertial");
  const control::Mat3 I = 0.5 * (in.inertia + in.inertia.transpose());
  Eigen::SelfAdjointEigenSolver<control::Mat3> es(I);
  Principal p;
  control::Mat3 R = es.eigenvectors();
  if (R.determinant() < 0) R.col(2) = -R.col(2);
  Vec3 ev = es.eigenvalues();
  const double scale = std::max(ev.maxCoeff(), in.mass * 1e-6);
  for (int k = 0; k < 3; ++k) {
    if (ev(k) < -1e-9 * scale)
      fail(cfg, who + ": inertia tensor is not positive semidefinite (eigenvalue " +
                    std::to_string(ev(k)) + " kg m^2)");
    ev(k) = std::max(ev(k), 1e-9 * scale);  // Bullet needs strictly positive moments
  }
  p.moments = ev;
  p.link_to_com.linear() = R;
  p.link_to_com.translation() = in.com;
  return p;
}

/// Gaussian numbers from a 64-bit Mersenne Twister through our own Box-Muller, so the sequence
/// does not depend on the standard library's normal_distribution.
class Gauss {
 public:
  explicit Gauss(std::uint64_t seed) : rng_(seed) {}
  double operator()() {
    if (has_spare_) {
      has_spare_ = false;
      return spare_;
    }
    // u1 in (0, 1], u2 in [0, 1): 53-bit mantissas.
    const double u1 = (static_cast<double>(rng_() >> 11) + 1.0) * 0x1.0p-53;
    const double u2 = static_cast<double>(rng_() >> 11) * 0x1.0p-53;
    const double r = std::sqrt(-2.0 * std::log(u1));
    const double a = 2.0 * std::numbers::pi * u2;
    spare_ = r * std::sin(a);
    has_spare_ = true;
    return r * std::cos(a);
  }

 private:
  std::mt19937_64 rng_;
  double spare_ = 0;
  bool has_spare_ = false;
};

btCollisionShape* makeShape(const control::Shape& s) {
  switch (s.kind) {
    case control::Shape::Kind::kSphere:
      return new btSphereShape(s.size.x());
    case control::Shape::Kind::kBox:
      return new btBoxShape(btVec(Vec3(0.5 * s.size)));
    case control::Shape::Kind::kCylinder:
      return new btCylinderShapeZ(btVector3(s.size.x(), s.size.x(), 0.5 * s.size.y()));
    case control::Shape::Kind::kNone:
      break;
  }
  return nullptr;
}

}  // namespace

Iso3 taskFrame(const SurfaceSpec& s) {
  Iso3 T = Iso3::Identity();
  control::Mat3 R;
  if (s.kind == SurfaceSpec::Kind::kTable) {
    // x_task = +X, z_task = -Z (into the table top), y_task = z x x = -Y.
    R.col(0) = Vec3::UnitX();
    R.col(1) = -Vec3::UnitY();
    R.col(2) = -Vec3::UnitZ();
  } else {
    // Wall face normal -X: into the wall is +X. x_task = +Y, y_task = +Z, z_task = +X.
    R.col(0) = Vec3::UnitY();
    R.col(1) = Vec3::UnitZ();
    R.col(2) = Vec3::UnitX();
  }
  T.linear() = R;
  T.translation() = s.position;
  return T;
}

namespace {

/// Appends values' bytes: a key equal byte for byte means equal values, bit for bit.
class KeyBytes {
 public:
  template <class T>
  void raw(const T& v) {
    static_assert(std::is_trivially_copyable_v<T>);
    out_.append(reinterpret_cast<const char*>(&v), sizeof v);
  }
  template <class Derived>
  void mat(const Eigen::DenseBase<Derived>& m) {
    raw(static_cast<std::int64_t>(m.size()));
    for (Eigen::Index k = 0; k < m.size(); ++k) raw(static_cast<double>(m.derived()(k)));
  }
  void iso(const Iso3& t) { mat(t.matrix()); }
  void inertial(const control::Inertial& in) {
    raw(in.mass);
    mat(in.com);
    mat(in.inertia);
  }
  std::string take() { return std::move(out_); }

 private:
  std::string out_;
};

}  // namespace

std::string stateKey(const WorldConfig& cfg) {
  KeyBytes k;
  // The arm, as World::Impl::build() and control::buildModel() read it.
  k.raw(static_cast<std::int64_t>(cfg.arm.joints.size()));
  for (const auto& j : cfg.arm.joints) {
    k.iso(j.origin);
    k.mat(j.axis);
    k.inertial(j.inertial);
  }
  k.iso(cfg.arm.link6_to_sensor);
  k.iso(cfg.arm.sensor_to_tool);
  k.inertial(cfg.arm.tool);
  k.raw(cfg.arm.tool_collision.kind);
  k.mat(cfg.arm.tool_collision.size);
  k.iso(cfg.arm.tool_collision.origin);
  k.mat(cfg.q0);
  const SurfaceSpec& s = cfg.surface;
  k.raw(s.kind);
  k.raw(s.stiffness);
  k.raw(s.damping);
  k.raw(s.friction);
  k.mat(s.position);
  k.mat(s.size);
  const ActuatorSpec& a = cfg.actuator;
  k.raw(a.torque_scale);
  k.mat(a.torque_limit);
  k.mat(a.coulomb);
  k.mat(a.viscous);
  const SensorSpec& n = cfg.sensor;
  k.raw(n.rate);
  k.raw(n.phase);
  k.raw(n.force_noise);
  k.raw(n.torque_noise);
  k.raw(n.resolver_bits);
  k.raw(cfg.physics_rate);
  k.raw(cfg.seed);
  return k.take();
}

struct World::Impl {
  WorldConfig cfg;
  int nj = 0;         // revolute joints (Bullet links 0..nj-1)
  int tool_link = 0;  // Bullet link index of the tool (= nj)
  int links = 0;      // nj + 1
  double dt = 0;
  std::uint64_t steps = 0;

  // Bullet objects, destroyed in reverse order.
  std::unique_ptr<btDefaultCollisionConfiguration> collision_config;
  std::unique_ptr<btCollisionDispatcher> dispatcher;
  std::unique_ptr<btBroadphaseInterface> broadphase;
  std::unique_ptr<btMultiBodyConstraintSolver> solver;
  std::unique_ptr<btMultiBodyDynamicsWorld> world;
  std::unique_ptr<btMultiBody> body;
  std::unique_ptr<btCollisionShape> tool_child_shape;
  std::unique_ptr<btCompoundShape> tool_shape;
  std::unique_ptr<btMultiBodyLinkCollider> tool_collider;
  std::unique_ptr<btBoxShape> surface_shape;
  std::unique_ptr<btCollisionObject> surface;

  std::array<Iso3, control::kMaxJoints + 1> link_to_com;  // T_{L_i <- B_i}; tool: T_{S <- B_tool}
  Iso3 link6_to_sensor = Iso3::Identity();
  Iso3 sensor_to_tool = Iso3::Identity();
  Iso3 task = Iso3::Identity();
  control::Mat3 tool_inertia_com = control::Mat3::Identity();  // in B_tool, diagonal
  double tool_mass = 0;
  Vec3 gravity = Vec3(0, 0, -9.81);

  // Scratch, sized once.
  btAlignedObjectArray<btQuaternion> scratch_q;
  btAlignedObjectArray<btVector3> scratch_v;
  std::array<btVector3, control::kMaxJoints + 2> omega_local, vel_local;

  // Tool link state for finite differences (world frame).
  Vec3 tool_v = Vec3::Zero(), tool_w = Vec3::Zero();
  Vec3 tool_a = Vec3::Zero(), tool_wdot = Vec3::Zero();
  Vec3 contact_force_tool = Vec3::Zero();     // surface on tool, world
  Vec3 contact_torque_sensor = Vec3::Zero();  // surface on tool, about the sensor origin, world

  GroundTruth truth;

  // Sensor.
  Gauss gauss;
  control::GaugeVec bias = control::GaugeVec::Zero();
  std::uint64_t next_set = 0;  // k of the next set to sample
  control::StrainGaugeSet latest;
  bool have_set = false;
  double resolver_step = 0;
  control::ResolverSample resolvers;
  bool sensor_fault = false, resolver_fault = false;

  void sampleResolvers() {
    if (resolver_fault) return;
    resolvers.seq = steps;
    resolvers.q.resize(nj);
    for (int i = 0; i < nj; ++i)
      resolvers.q[i] = std::round(truth.q[i] / resolver_step) * resolver_step;
  }

  explicit Impl(const WorldConfig& c)
      : cfg(c),
        nj(c.arm.joints_count()),
        tool_link(c.arm.joints_count()),
        links(c.arm.joints_count() + 1),
        gauss(c.seed) {}

  void validate() const;
  void build();
  void readState();
  void readContacts();
  void sampleSensor(double t_k);
};

struct World::State {
  std::string key;  // stateKey() of the configuration it was saved from
  std::uint64_t steps = 0;
  VecJ q, qd;  // Bullet's joint positions and velocities
  GroundTruth truth;
  Vec3 tool_v, tool_w, tool_a, tool_wdot, contact_force_tool, contact_torque_sensor;
  Gauss gauss{0};
  control::GaugeVec bias;
  std::uint64_t next_set = 0;
  control::StrainGaugeSet latest;
  bool have_set = false;
  control::ResolverSample resolvers;
};

void World::Impl::validate() const {
  const auto positive = [&](double v, const char* what) {
    if (!std::isfinite(v) || v <= 0)
      fail(cfg, std::string(what) + " must be a positive number, got " + std::to_string(v));
  };
  positive(cfg.physics_rate, "physics_rate (Hz)");
  positive(cfg.sensor.rate, "sensor.rate (Hz)");
  positive(cfg.surface.stiffness, "surface.stiffness (N/m)");
  if (!std::isfinite(cfg.surface.damping) || cfg.surface.damping < 0)
    fail(cfg, "surface.damping (N s/m) must be >= 0, got " + std::to_string(cfg.surface.damping));
  if (!std::isfinite(cfg.surface.friction) || cfg.surface.friction < 0)
    fail(cfg, "surface.friction must be >= 0, got " + std::to_string(cfg.surface.friction));
  if (!cfg.surface.position.allFinite()) fail(cfg, "surface.position is not finite");
  if (!cfg.surface.size.allFinite() || (cfg.surface.size.array() <= 0).any())
    fail(cfg, "surface.size must be three positive extents (m)");
  if (!std::isfinite(cfg.sensor.phase) || cfg.sensor.phase < 0 || cfg.sensor.phase >= 1)
    fail(cfg, "sensor.phase must be in [0, 1), got " + std::to_string(cfg.sensor.phase));
  if (!std::isfinite(cfg.sensor.force_noise) || cfg.sensor.force_noise < 0 ||
      !std::isfinite(cfg.sensor.torque_noise) || cfg.sensor.torque_noise < 0)
    fail(cfg, "sensor noise levels must be >= 0");
  if (cfg.sensor.resolver_bits < 1 || cfg.sensor.resolver_bits > 52)
    fail(cfg,
         "sensor.resolver_bits must be in 1..52, got " + std::to_string(cfg.sensor.resolver_bits));
  if (!std::isfinite(cfg.actuator.torque_scale)) fail(cfg, "actuator.torque_scale is not finite");
  if (nj < 1 || nj > control::kMaxJoints)
    fail(cfg, "the arm has " + std::to_string(nj) + " joints; allowed 1 to " +
                  std::to_string(control::kMaxJoints));
  const auto perJoint = [&](const VecJ& v, const char* what) {
    if (v.size() != 0 && v.size() != nj)
      fail(cfg, std::string(what) + " has " + std::to_string(v.size()) + " values; allowed " +
                    std::to_string(nj) + " (one per joint)");
    if (!v.allFinite() || (v.array() < 0).any())
      fail(cfg, std::string(what) + " must be >= 0 on every joint");
  };
  perJoint(cfg.actuator.torque_limit, "actuator.torque_limit (N m)");
  perJoint(cfg.actuator.coulomb, "actuator.coulomb friction (N m)");
  perJoint(cfg.actuator.viscous, "actuator.viscous friction (N m s/rad)");
  if (cfg.q0.size() != nj)
    fail(cfg, "q0 has " + std::to_string(cfg.q0.size()) + " values; allowed " + std::to_string(nj) +
                  " (one per joint)");
  if (!cfg.q0.allFinite()) fail(cfg, "q0 is not finite");
  for (int i = 0; i < nj; ++i) {
    const auto& j = cfg.arm.joints[static_cast<std::size_t>(i)];
    const std::string who = "joint " + std::to_string(i + 1) + " '" + j.name + "'";
    if (!j.axis.allFinite() || j.axis.norm() < 1e-9) fail(cfg, who + ": axis is zero");
    if (!j.origin.matrix().allFinite()) fail(cfg, who + ": origin is not finite");
  }
  const auto& tc = cfg.arm.tool_collision;
  if (tc.kind != control::Shape::Kind::kNone) {
    const bool ok = tc.size.allFinite() && tc.size.x() > 0 &&
                    (tc.kind != control::Shape::Kind::kBox || (tc.size.array() > 0).all()) &&
                    (tc.kind != control::Shape::Kind::kCylinder || tc.size.y() > 0);
    if (!ok) fail(cfg, "tool_collision: shape size must be positive");
  }
}

void World::Impl::build() {
  validate();
  dt = 1.0 / cfg.physics_rate;
  resolver_step = 2.0 * std::numbers::pi / std::ldexp(1.0, cfg.sensor.resolver_bits);
  task = taskFrame(cfg.surface);
  link6_to_sensor = cfg.arm.link6_to_sensor;
  sensor_to_tool = cfg.arm.sensor_to_tool;

  // Bullet's default pools (4 096 manifolds and 4 096 collision algorithms, zeroed at
  // construction: 7 MB, 9 of a sweep point's 14 ms set-up) are sized for games with thousands of
  // bodies. An arm of at most 7 links with its base, a tool, the table and the ground is at most
  // 11 colliders, 55 pairs, each with at most one algorithm and one manifold: 256 of each is
  // more than four times that, and a pool that ran out would only fall back to Bullet's heap
  // allocator. Every shipped scenario's log is byte-identical with the smaller pools.
  btDefaultCollisionConstructionInfo cci;
  cci.m_defaultMaxPersistentManifoldPoolSize = 256;
  cci.m_defaultMaxCollisionAlgorithmPoolSize = 256;
  collision_config = std::make_unique<btDefaultCollisionConfiguration>(cci);
  dispatcher = std::make_unique<btCollisionDispatcher>(collision_config.get());
  broadphase = std::make_unique<btDbvtBroadphase>();
  solver = std::make_unique<btMultiBodyConstraintSolver>();
  world = std::make_unique<btMultiBodyDynamicsWorld>(dispatcher.get(), broadphase.get(),
                                                     solver.get(), collision_config.get());
  world->setGravity(btVec(gravity));
  auto& si = world->getSolverInfo();
  si.m_numIterations = 50;
  si.m_leastSquaresResidualThreshold = 1e-14;
  si.m_solverMode |= SOLVER_USE_2_FRICTION_DIRECTIONS;
  si.m_restitution = 0;

  // The arm.
  std::array<Principal, control::kMaxJoints + 1> pr;
  for (int i = 0; i < nj; ++i) {
    const auto& j = cfg.arm.joints[static_cast<std::size_t>(i)];
    pr[i] = principal(cfg, j.inertial, "joint " + std::to_string(i + 1) + " '" + j.name + "'");
  }
  pr[tool_link] = principal(cfg, cfg.arm.tool, "tool (end effector)");
  for (int i = 0; i < links; ++i) link_to_com[i] = pr[i].link_to_com;
  tool_mass = cfg.arm.tool.mass;
  tool_inertia_com = pr[tool_link].moments.asDiagonal();

  body = std::make_unique<btMultiBody>(links, 0.0, btVector3(0, 0, 0), true, false);
  body->setBaseWorldTransform(btTransform::getIdentity());
  for (int i = 0; i < nj; ++i) {
    const auto& j = cfg.arm.joints[static_cast<std::size_t>(i)];
    // Parent Bullet frame: the base (= world = L_0) or B_{i-1}.
    const Iso3 parent_to_com = i == 0 ? Iso3::Identity() : link_to_com[i - 1];
    const control::Mat3 Rp = parent_to_com.linear();
    const control::Mat3 Ri = link_to_com[i].linear();
    const control::Mat3 R_parent_this = Rp.transpose() * j.origin.linear() * Ri;  // B_{i-1} <- B_i
    const Vec3 e = Rp.transpose() * (j.origin.translation() - parent_to_com.translation());
    const Vec3 d = Ri.transpose() * link_to_com[i].translation();
    const Vec3 axis = Ri.transpose() * j.axis.normalized();
    body->setupRevolute(i, j.inertial.mass, btVec(pr[i].moments), i - 1,
                        quatOf(R_parent_this.transpose()), btVec(axis), btVec(e), btVec(d), true);
  }
  {
    // Tool: fixed joint at the sensor frame, child of the last link.
    const Iso3& p6 = link_to_com[tool_link - 1];
    const control::Mat3 Rp = p6.linear();
    const control::Mat3 Rt = link_to_com[tool_link].linear();
    const control::Mat3 R_parent_this = Rp.transpose() * link6_to_sensor.linear() * Rt;
    const Vec3 e = Rp.transpose() * (link6_to_sensor.translation() - p6.translation());
    const Vec3 d = Rt.transpose() * link_to_com[tool_link].translation();
    body->setupFixed(tool_link, cfg.arm.tool.mass, btVec(pr[tool_link].moments), tool_link - 1,
                     quatOf(R_parent_this.transpose()), btVec(e), btVec(d), true);
  }
  body->finalizeMultiDof();
  body->setLinearDamping(0);
  body->setAngularDamping(0);
  body->setMaxAppliedImpulse(1e9);
  body->setMaxCoordinateVelocity(1e6);
  body->setHasSelfCollision(false);
  body->setCanSleep(false);
  for (int i = 0; i < nj; ++i) {
    body->setJointPos(i, cfg.q0[i]);
    body->setJointVel(i, 0);
  }
  world->addMultiBody(body.get(), 0, 0);

  scratch_q.resize(links + 1);
  scratch_v.resize(links + 1);
  truth.q.setZero(nj);
  truth.qd.setZero(nj);
  truth.applied_torque.setZero(nj);
  for (auto& T : truth.link_pose) T = Iso3::Identity();

  // Tool collider, in the tool's Bullet frame B_tool.
  if (auto* s = makeShape(cfg.arm.tool_collision)) {
    tool_child_shape.reset(s);
    tool_shape = std::make_unique<btCompoundShape>(false, 1);
    const Iso3 child = link_to_com[tool_link].inverse() * cfg.arm.tool_collision.origin;
    tool_shape->addChildShape(btTf(child), tool_child_shape.get());
    tool_collider = std::make_unique<btMultiBodyLinkCollider>(body.get(), tool_link);
    tool_collider->setCollisionShape(tool_shape.get());
    tool_collider->setFriction(1.0);  // combined friction = product: the surface's coefficient
    tool_collider->setRestitution(0);
    // Flag the tool too so the default contact damping (0.1) is not added; series stiffness
    // 1/(1/k + 1/1e18) = k.
    tool_collider->setContactStiffnessAndDamping(1e18, 0);
    tool_collider->setActivationState(DISABLE_DEACTIVATION);
    world->addCollisionObject(tool_collider.get(), kToolGroup, kSurfaceGroup);
    body->getLink(tool_link).m_collider = tool_collider.get();
  }

  // Surface: a static box.
  {
    const auto& s = cfg.surface;
    Iso3 T = Iso3::Identity();
    if (s.kind == SurfaceSpec::Kind::kTable) {
      surface_shape = std::make_unique<btBoxShape>(
          btVector3(0.5 * s.size.x(), 0.5 * s.size.y(), 0.5 * s.size.z()));
      T.translation() = s.position - Vec3(0, 0, 0.5 * s.size.z());
    } else {
      surface_shape = std::make_unique<btBoxShape>(
          btVector3(0.5 * s.size.z(), 0.5 * s.size.x(), 0.5 * s.size.y()));
      T.translation() = s.position + Vec3(0.5 * s.size.z(), 0, 0);
    }
    surface_shape->setMargin(0.0);  // the contact face is exactly where the spec puts it
    surface = std::make_unique<btCollisionObject>();
    surface->setCollisionShape(surface_shape.get());
    surface->setWorldTransform(btTf(T));
    surface->setFriction(s.friction);
    surface->setRestitution(0);
    surface->setContactStiffnessAndDamping(s.stiffness, s.damping);
    world->addCollisionObject(surface.get(), kSurfaceGroup, kToolGroup);
  }

  body->forwardKinematics(scratch_q, scratch_v);
  body->updateCollisionObjectWorldTransforms(scratch_q, scratch_v);

  // Sensor bias: a fixed few counts per gauge, drawn first from the seeded stream.
  for (int g = 0; g < control::kGauges; ++g) bias(g) = 3.0 * gauss();

  readState();
  tool_v.setZero();
  tool_w.setZero();
  sampleResolvers();
}

void World::Impl::readState() {
  body->forwardKinematics(scratch_q, scratch_v);
  for (int i = 0; i < nj; ++i) {
    truth.q[i] = body->getJointPos(i);
    truth.qd[i] = body->getJointVel(i);
    truth.link_pose[i] =
        toEigen(body->getLink(i).m_cachedWorldTransform) * link_to_com[i].inverse();
  }
  const Iso3 tool_com = toEigen(body->getLink(tool_link).m_cachedWorldTransform);
  truth.sensor_pose = tool_com * link_to_com[tool_link].inverse();
  truth.tool_pose = truth.sensor_pose * sensor_to_tool;

  // Tool COM velocity (Bullet: local to the link's COM frame) -> world, and its finite difference.
  body->compTreeLinkVelocities(omega_local.data(), vel_local.data());
  const control::Mat3 R = tool_com.linear();
  const Vec3 v = R * toEigen(vel_local[tool_link + 1]);
  const Vec3 w = R * toEigen(omega_local[tool_link + 1]);
  tool_a = (v - tool_v) / dt;
  tool_wdot = (w - tool_w) / dt;
  tool_v = v;
  tool_w = w;
}

void World::Impl::readContacts() {
  contact_force_tool.setZero();
  contact_torque_sensor.setZero();
  truth.contact = false;
  Vec3 torque_tool_point = Vec3::Zero();
  Vec3 point_sum = Vec3::Zero();
  double weight = 0;
  Vec3 any_point = Vec3::Zero();
  const Vec3 sensor_origin = truth.sensor_pose.translation();
  const Vec3 tool_point = truth.tool_pose.translation();
  const int n = dispatcher->getNumManifolds();
  for (int m = 0; m < n; ++m) {
    const btPersistentManifold* man = dispatcher->getManifoldByIndexInternal(m);
    const bool tool_is_a = man->getBody0() == tool_collider.get();
    const bool tool_is_b = man->getBody1() == tool_collider.get();
    if (!tool_is_a && !tool_is_b) continue;
    const double sign = tool_is_a ? 1.0 : -1.0;
    for (int p = 0; p < man->getNumContacts(); ++p) {
      const btManifoldPoint& pt = man->getContactPoint(p);
      const Vec3 f = sign *
                     (toEigen(pt.m_normalWorldOnB) * pt.m_appliedImpulse +
                      toEigen(pt.m_lateralFrictionDir1) * pt.m_appliedImpulseLateral1 +
                      toEigen(pt.m_lateralFrictionDir2) * pt.m_appliedImpulseLateral2) /
                     dt;
      const Vec3 at = toEigen(tool_is_a ? pt.getPositionWorldOnA() : pt.getPositionWorldOnB());
      contact_force_tool += f;
      contact_torque_sensor += (at - sensor_origin).cross(f);
      torque_tool_point += (at - tool_point).cross(f);
      if (pt.getDistance() < 0 || pt.m_appliedImpulse > 0) {
        truth.contact = true;
        any_point = at;
      }
      const double wgt = std::abs(pt.m_appliedImpulse);
      point_sum += wgt * at;
      weight += wgt;
    }
  }
  if (truth.contact) truth.contact_point = weight > 0 ? Vec3(point_sum / weight) : any_point;
  // Tool on surface = - surface on tool; in the task frame.
  const control::Mat3 Rt = task.linear().transpose();
  truth.contact_wrench_task.head<3>() = -(Rt * contact_force_tool);
  truth.contact_wrench_task.tail<3>() = -(Rt * torque_tool_point);
}

void World::Impl::sampleSensor(double t_k) {
  const Iso3 tool_com = toEigen(body->getLink(tool_link).m_cachedWorldTransform);
  const Vec3 so = truth.sensor_pose.translation();
  const Vec3 rc = tool_com.translation() - so;
  const Vec3 inertial_force = tool_mass * (gravity - tool_a);
  const Vec3 F = contact_force_tool + inertial_force;
  // Euler terms, computed in the tool's principal frame.
  const control::Mat3 Rc = tool_com.linear();
  const Vec3 wl = Rc.transpose() * tool_w;
  const Vec3 wdl = Rc.transpose() * tool_wdot;
  const Vec3 euler = Rc * (tool_inertia_com * wdl + wl.cross(tool_inertia_com * wl));
  const Vec3 N = contact_torque_sensor + rc.cross(inertial_force) - euler;
  const control::Mat3 Rs = truth.sensor_pose.linear().transpose();
  Vec6 w;
  w.head<3>() = Rs * F;
  w.tail<3>() = Rs * N;
  truth.sensor_wrench = w;
  for (int k = 0; k < 3; ++k) w[k] += cfg.sensor.force_noise * gauss();
  for (int k = 3; k < 6; ++k) w[k] += cfg.sensor.torque_noise * gauss();
  latest.t = t_k;
  latest.seq = have_set ? latest.seq + 1 : 0;
  latest.counts = control::lordGaugeMatrix() * control::siToEnglish(w) + bias;
  have_set = true;
}

World::World(const WorldConfig& cfg) : impl_(std::make_unique<Impl>(cfg)) { impl_->build(); }

World::~World() {
  if (!impl_) return;
  auto& m = *impl_;
  if (m.surface) m.world->removeCollisionObject(m.surface.get());
  if (m.tool_collider) {
    m.world->removeCollisionObject(m.tool_collider.get());
    m.body->getLink(m.tool_link).m_collider = nullptr;
  }
  if (m.body) m.world->removeMultiBody(m.body.get());
}

void World::step(const VecJ& commanded_torque) {
  auto& m = *impl_;
  const auto& a = m.cfg.actuator;
  for (int i = 0; i < m.nj; ++i) {
    const double c = i < commanded_torque.size() && std::isfinite(commanded_torque[i])
                         ? commanded_torque[i]
                         : 0.0;
    const double lim = a.torque_limit.size() != 0 ? a.torque_limit[i] : 1e300;
    const double qd = m.truth.qd[i];
    double tau = std::clamp(a.torque_scale * c, -lim, lim);
    if (a.coulomb.size() != 0) tau -= a.coulomb[i] * std::tanh(qd / kCoulombVelocity);
    if (a.viscous.size() != 0) tau -= a.viscous[i] * qd;
    if (!std::isfinite(tau)) tau = 0.0;
    m.truth.applied_torque[i] = tau;
    m.body->addJointTorque(i, tau);
  }
  m.world->stepSimulation(m.dt, 0, m.dt);
  ++m.steps;
  m.readState();
  m.readContacts();
  m.sampleResolvers();
  const double now = static_cast<double>(m.steps) * m.dt;
  const double eps = 1e-12 * std::max(1.0, now);
  for (;;) {
    const double t_k = (static_cast<double>(m.next_set) + m.cfg.sensor.phase) / m.cfg.sensor.rate;
    if (t_k > now + eps) break;
    if (!m.sensor_fault) m.sampleSensor(t_k);
    ++m.next_set;
  }
}

double World::time() const { return static_cast<double>(impl_->steps) * impl_->dt; }
double World::dt() const { return impl_->dt; }

VecJ World::readJoints() const { return impl_->resolvers.q; }

control::ResolverSample World::readResolvers() const { return impl_->resolvers; }

void World::setSensorFault(bool on) { impl_->sensor_fault = on; }
void World::setResolverFault(bool on) { impl_->resolver_fault = on; }

bool World::latestGauges(control::StrainGaugeSet& out) const {
  if (!impl_->have_set) return false;
  out = impl_->latest;
  return true;
}

const GroundTruth& World::truth() const { return impl_->truth; }
const WorldConfig& World::config() const { return impl_->cfg; }

const control::GaugeVec& World::gaugeBias() const { return impl_->bias; }

namespace {

/// The plant's state outside Bullet, from a world's Impl into a State or back (the same names in
/// both): one list for saveState() and restoreState().
template <class From, class To>
void copyDynamic(const From& f, To& t) {
  t.steps = f.steps;
  t.truth = f.truth;
  t.tool_v = f.tool_v;
  t.tool_w = f.tool_w;
  t.tool_a = f.tool_a;
  t.tool_wdot = f.tool_wdot;
  t.contact_force_tool = f.contact_force_tool;
  t.contact_torque_sensor = f.contact_torque_sensor;
  t.gauss = f.gauss;
  t.bias = f.bias;
  t.next_set = f.next_set;
  t.latest = f.latest;
  t.have_set = f.have_set;
  t.resolvers = f.resolvers;
}

}  // namespace

std::shared_ptr<const World::State> World::saveState() const {
  const auto& m = *impl_;
  if (m.sensor_fault || m.resolver_fault) return nullptr;
  for (int i = 0; i < m.dispatcher->getNumManifolds(); ++i) {
    const btPersistentManifold* man = m.dispatcher->getManifoldByIndexInternal(i);
    for (int p = 0; p < man->getNumContacts(); ++p) {
      const btManifoldPoint& pt = man->getContactPoint(p);
      if (pt.m_appliedImpulse != 0 || pt.m_appliedImpulseLateral1 != 0 ||
          pt.m_appliedImpulseLateral2 != 0)
        return nullptr;
    }
  }
  auto s = std::make_shared<State>();
  s->key = stateKey(m.cfg);
  s->q.resize(m.nj);
  s->qd.resize(m.nj);
  for (int i = 0; i < m.nj; ++i) {
    s->q[i] = m.body->getJointPos(i);
    s->qd[i] = m.body->getJointVel(i);
  }
  copyDynamic(m, *s);
  return s;
}

bool World::restoreState(const State& s) {
  auto& m = *impl_;
  if (m.steps != 0 || s.q.size() != m.nj || s.key != stateKey(m.cfg)) return false;
  for (int i = 0; i < m.nj; ++i) {
    m.body->setJointPos(i, s.q[i]);
    m.body->setJointVel(i, s.qd[i]);
  }
  // The links' cached frames and the tool collider's pose, as the saved world's last step left
  // them (both are functions of the joint positions alone).
  m.body->forwardKinematics(m.scratch_q, m.scratch_v);
  m.body->updateCollisionObjectWorldTransforms(m.scratch_q, m.scratch_v);
  copyDynamic(s, m);
  return true;
}

}  // namespace forcelab::physics
