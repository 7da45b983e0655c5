// The plant against physics facts and against the controller's own model (control/model/arm_model),
// through real Bullet (float64). Tolerances are argued next to each check.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <numbers>
#include <random>

#include "common/ddarm_fixture.hpp"
#include "control/model/arm_model.hpp"
#include "control/sensing/lord_sensor.hpp"
#include "physics/world.hpp"

namespace forcelab::physics {
namespace {

using control::Mat3;

constexpr double kG = 9.81;

WorldConfig baseConfig() {
  WorldConfig cfg;
  cfg.arm = testing::ddArmDescription();
  cfg.q0 = testing::ddArmQ0();
  return cfg;
}

/// The table far below the arm: no contact possible.
WorldConfig freeConfig() {
  WorldConfig cfg = baseConfig();
  cfg.surface.position = Vec3(0.9, 0, -5.0);
  return cfg;
}

/// World z of the tool point at q0 (the sphere's lowest point when the tool points down).
double toolZAtQ0() {
  World w(baseConfig());
  return w.truth().tool_pose.translation().z();
}

struct Model {
  control::ArmModel m;
  control::ArmData d;
  explicit Model(const WorldConfig& cfg)
      : m(control::buildModel(cfg.arm)), d(control::makeData(m)) {}
  /// tau = J^T F + g(q) - kd qd: the arm pushes the tool with wrench F (world, [force; torque]),
  /// gravity compensated, with a little joint damping so the arm settles.
  Vec6 pushTorque(const GroundTruth& t, const Vec6& F, double kd = 2.0) {
    control::fkj(m, d, t.q);
    control::gravity(m, d, t.q);
    return d.J.transpose() * F + d.g - kd * t.qd;
  }
  Vec6 gravityTorque(const Vec6& q) {
    control::gravity(m, d, q);
    return d.g;
  }
};

// ---------------------------------------------------------------------------------------------
// Kinematics: Bullet's link frames, converted back, are control's forwardKinematics frames.

TEST(PhysicsWorld, LinkPosesMatchControlForwardKinematics) {
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> u(-2.0, 2.0);
  for (int trial = 0; trial < 5; ++trial) {
    WorldConfig cfg = freeConfig();
    for (int i = 0; i < 6; ++i) cfg.q0[i] = trial == 0 ? testing::ddArmQ0()[i] : u(rng);
    World w(cfg);
    Model model(cfg);
    control::forwardKinematics(model.m, model.d, cfg.q0);
    const auto& t = w.truth();
    // Both are exact rigid transforms of the same numbers: agreement to rounding (1e-12 m over
    // metres of arm, a few 1e-12 in rotation) is expected; 1e-9 leaves margin for the
    // quaternion round trip inside Bullet.
    for (int i = 0; i < 6; ++i) {
      EXPECT_LT((t.link_pose[i].matrix() - model.d.link_pose[i].matrix()).norm(), 1e-9)
          << "link " << i + 1 << " trial " << trial;
    }
    EXPECT_LT((t.sensor_pose.matrix() - model.d.sensor_pose.matrix()).norm(), 1e-9);
    EXPECT_LT((t.tool_pose.matrix() - model.d.tool_pose.matrix()).norm(), 1e-9);
    EXPECT_EQ(t.q, cfg.q0);
  }
}

TEST(PhysicsWorld, TaskFramesAreRightHandedAndPointIntoTheSurface) {
  SurfaceSpec table;
  const Iso3 Tt = taskFrame(table);
  EXPECT_NEAR(Tt.linear().determinant(), 1.0, 1e-15);
  EXPECT_TRUE(Tt.linear().col(2).isApprox(-Vec3::UnitZ()));
  EXPECT_TRUE(Tt.linear().col(0).isApprox(Vec3::UnitX()));
  EXPECT_TRUE(Tt.translation().isApprox(table.position));
  SurfaceSpec wall;
  wall.kind = SurfaceSpec::Kind::kWall;
  const Iso3 Tw = taskFrame(wall);
  EXPECT_NEAR(Tw.linear().determinant(), 1.0, 1e-15);
  EXPECT_TRUE(Tw.linear().col(2).isApprox(Vec3::UnitX()));
}

TEST(PhysicsWorld, BadConfigThrowsWithAClearMessage) {
  WorldConfig cfg = baseConfig();
  cfg.arm.joints[2].inertial.mass = -1;
  try {
    World w(cfg);
    FAIL() << "negative mass accepted";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("joint3"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("mass"), std::string::npos) << e.what();
  }
  cfg = baseConfig();
  cfg.physics_rate = 0;
  EXPECT_THROW(World{cfg}, std::runtime_error);
  cfg = baseConfig();
  cfg.arm.joints[1].axis = Vec3::Zero();
  EXPECT_THROW(World{cfg}, std::runtime_error);
}

// ---------------------------------------------------------------------------------------------
// Dynamics against the controller's model.

TEST(PhysicsWorld, GravityCompensationHoldsTheArmFor5s) {
  const WorldConfig cfg = freeConfig();
  World w(cfg);
  Model model(cfg);
  const Vec3 p0 = w.truth().tool_pose.translation();
  double worst = 0;
  const int n = static_cast<int>(5.0 * cfg.physics_rate);
  for (int k = 0; k < n; ++k) {
    w.step(model.gravityTorque(w.truth().q));
    worst = std::max(worst, (w.truth().tool_pose.translation() - p0).norm());
  }
  // The model's g(q) and Bullet's gravity load are the same physics: any mismatch in the link
  // conversion (a COM, a mass, an axis) of even 1e-3 kg m would accelerate the tool by far more
  // than 1 mm within 5 s (x = a t^2 / 2: 1 mm needs a < 8e-5 m/s^2).
  EXPECT_LT(worst, 1e-3) << "tool drifted " << worst << " m";
  EXPECT_FALSE(w.truth().contact);
}

TEST(PhysicsWorld, InverseDynamicsTorquesReproduceBulletAccelerations) {
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (int trial = 0; trial < 10; ++trial) {
    WorldConfig cfg = freeConfig();
    for (int i = 0; i < 6; ++i) cfg.q0[i] = 1.5 * u(rng);
    World w(cfg);
    Model model(cfg);
    Vec6 qdd_des;
    for (int i = 0; i < 6; ++i) qdd_des[i] = 3.0 * u(rng);
    // A few steps from rest with rnea torques, then compare at a moving state (qd != 0, so the
    // Coriolis/centrifugal terms are exercised too).
    for (int k = 0; k < 300; ++k) {
      const auto& t = w.truth();
      control::rnea(model.m, model.d, t.q, t.qd, qdd_des, true);
      const Vec6 qd_before = t.qd;
      w.step(model.d.tau);
      const Vec6 qdd = (w.truth().qd - qd_before) / w.dt();
      // Bullet integrates qd_{n+1} = qd_n + dt * qdd(q_n, qd_n, tau_n) (semi-implicit Euler), so
      // the finite difference is Bullet's acceleration at the state rnea saw, exactly up to
      // rounding: 1e-6 rad/s^2 on accelerations of a few rad/s^2 allows dt-amplified rounding
      // (1e-16 / 3e-4 s ~ 1e-12) with a wide margin, and catches any modelling difference.
      ASSERT_LT((qdd - qdd_des).norm(), 1e-6)
          << "trial " << trial << " step " << k << "\nqdd    " << qdd.transpose() << "\ndesired "
          << qdd_des.transpose();
    }
    // Constant acceleration from rest for 300 steps (0.1 s): the arm really moved, qd = 0.1 qdd.
    EXPECT_LT((w.truth().qd - 300 * w.dt() * qdd_des).norm(), 1e-6);
    EXPECT_GT(w.truth().qd.norm(), 0.1);
  }
}

// ---------------------------------------------------------------------------------------------
// Contact.

struct ContactResult {
  double penetration = 0;  // m, mean over the last 0.5 s
  double force_z = 0;      // N, mean task-frame z force (tool on table)
  bool contact = false;
  Vec3 lateral = Vec3::Zero();
};

/// Table top exactly at the tool point at q0; press with `force` N for 2 s, average the last 0.5 s.
ContactResult pressIntoTable(double stiffness, double force) {
  WorldConfig cfg = baseConfig();
  cfg.surface.position.z() = toolZAtQ0();
  cfg.surface.stiffness = stiffness;
  cfg.surface.damping = 2.0 * std::sqrt(stiffness * 5.0);  // roughly critical for a few kg
  World w(cfg);
  Model model(cfg);
  Vec6 F = Vec6::Zero();
  F[2] = -force;  // the arm pushes the tool down
  const double r = cfg.arm.tool_collision.size.x();
  const int settle = static_cast<int>(2.0 * cfg.physics_rate);
  const int avg = static_cast<int>(0.5 * cfg.physics_rate);
  ContactResult res;
  res.contact = true;
  for (int k = 0; k < settle + avg; ++k) {
    w.step(model.pushTorque(w.truth(), F));
    if (k < settle) continue;
    const Vec3 centre = w.truth().sensor_pose * cfg.arm.tool_collision.origin.translation();
    res.penetration += (cfg.surface.position.z() - (centre.z() - r)) / avg;
    res.force_z += w.truth().contact_wrench_task[2] / avg;
    res.lateral += w.truth().contact_wrench_task.head<3>().cwiseAbs() / avg;
    res.contact = res.contact && w.truth().contact;
  }
  return res;
}

TEST(PhysicsWorld, CompliantContactPenetrationIsForceOverStiffness) {
  for (double k : {1e3, 1e4, 1e5}) {
    const ContactResult r = pressIntoTable(k, 10.0);
    EXPECT_TRUE(r.contact) << "k = " << k;
    // At rest the contact force balances the 10 N push (the arm's own weight is compensated by
    // g(q), which includes the tool): force error of a few 1e-3 N from the residual motion.
    EXPECT_NEAR(r.force_z, 10.0, 0.05) << "k = " << k;
    // One contact point (sphere tip) with Bullet's erp/cfm from (k, c) behaves as a spring of
    // stiffness k at rest: penetration F/k. The force is right to 1e-5 relative (above), so the
    // penetration error is the spring's: allow 0.2% (the arm's residual motion while averaging)
    // plus 20 nm absolute (collision-detection rounding of the sphere-box distance).
    const double expected = 10.0 / k;
    EXPECT_NEAR(r.penetration, expected, 0.002 * expected + 2e-8)
        << "k = " << k << " penetration " << r.penetration << " expected " << expected;
    std::printf(
        "[ measured ] k = %.0e N/m: penetration %.6e m (F/k %.6e, error %.2f%%), Fz %.5f N\n", k,
        r.penetration, expected, 100.0 * (r.penetration - expected) / expected, r.force_z);
  }
}

TEST(PhysicsWorld, WallContactIsPositiveAlongTaskZ) {
  // A wall whose face touches the side of the tool's sphere at q0; the arm pushes +x into it.
  WorldConfig probe = freeConfig();
  World p(probe);
  const double r = probe.arm.tool_collision.size.x();
  const Vec3 centre = p.truth().sensor_pose * probe.arm.tool_collision.origin.translation();
  WorldConfig cfg = freeConfig();
  cfg.surface.kind = SurfaceSpec::Kind::kWall;
  cfg.surface.position = centre + Vec3(r, 0, 0);
  cfg.surface.size = Vec3(0.4, 0.4, 0.05);
  cfg.surface.damping = 200;
  World w(cfg);
  Model model(cfg);
  // The contact is on the sphere's side, (r, 0, r) from the tool point: push with the moment of
  // that offset too, so the arm is in equilibrium with the wall's reaction alone.
  Vec6 F = Vec6::Zero();
  F.head<3>() = Vec3(6.0, 0, 0);
  F.tail<3>() = Vec3(r, 0, r).cross(Vec3(6.0, 0, 0));
  for (int k = 0; k < static_cast<int>(2.0 * cfg.physics_rate); ++k)
    w.step(model.pushTorque(w.truth(), F, 5.0));
  ASSERT_TRUE(w.truth().contact);
  // Pushing into the surface is a positive task z force (CONTRACT.md), 6 N at rest (1% for the
  // residual motion of a settled arm); the contact point lies on the wall face.
  EXPECT_NEAR(w.truth().contact_wrench_task[2], 6.0, 0.06);
  EXPECT_NEAR(w.truth().contact_wrench_task.head<2>().norm(), 0.0, 0.06);
  EXPECT_NEAR(w.truth().contact_point.x(), cfg.surface.position.x(),
              6.0 / cfg.surface.stiffness + 1e-6);
  // The sphere sinks F/k into the wall.
  const Vec3 c = w.truth().sensor_pose * cfg.arm.tool_collision.origin.translation();
  EXPECT_NEAR(c.x() + r - cfg.surface.position.x(), 6.0 / cfg.surface.stiffness, 1e-5);
}

TEST(PhysicsWorld, LinksNeverTouchTheTableOnlyTheToolDoes) {
  // A small table whose top lies just above the forearm (link 3) at q0, far from the tool.
  WorldConfig probe = freeConfig();
  World p(probe);
  const Vec3 elbow = p.truth().link_pose[2].translation();
  const Vec3 wrist = p.truth().link_pose[3].translation();
  const Vec3 mid = 0.5 * (elbow + wrist);
  WorldConfig cfg = freeConfig();
  cfg.surface.position = mid + Vec3(0, 0, 0.03);
  cfg.surface.size = Vec3(0.12, 0.3, 0.1);
  World w(cfg);
  Model model(cfg);
  // Drive joint 2 down by 0.4 rad over 1 s (PD on top of gravity compensation): the forearm sweeps
  // down through the table top and the table's whole thickness.
  const Vec6 q0 = cfg.q0;
  double min_mid_z = 1e9;
  for (int k = 0; k < static_cast<int>(1.5 * cfg.physics_rate); ++k) {
    const double s = std::min(1.0, w.time());
    Vec6 q_ref = q0;
    q_ref[1] += 0.4 * s;
    const auto& t = w.truth();
    const Vec6 tau = model.gravityTorque(t.q) + 2000.0 * (q_ref - t.q) - 100.0 * t.qd;
    w.step(tau);
    ASSERT_FALSE(w.truth().contact) << "at t = " << w.time();
    ASSERT_EQ(w.truth().contact_wrench_task, Vec6::Zero()) << "at t = " << w.time();
    const Vec3 m =
        0.5 * (w.truth().link_pose[2].translation() + w.truth().link_pose[3].translation());
    min_mid_z = std::min(min_mid_z, m.z());
  }
  // The forearm really went through: its midpoint ended below the table's bottom face.
  EXPECT_LT(min_mid_z, cfg.surface.position.z() - cfg.surface.size.z());

  // The tool, on the other hand, does touch the (default) table.
  const ContactResult r = pressIntoTable(1e4, 5.0);
  EXPECT_TRUE(r.contact);
  EXPECT_NEAR(r.force_z, 5.0, 0.05);
}

// ---------------------------------------------------------------------------------------------
// Sensors.

Vec6 gaugesToSi(const control::StrainGaugeSet& s, const control::GaugeVec& bias) {
  return control::englishToSi(control::lordCalibration() * (s.counts - bias));
}

TEST(PhysicsWorld, SensorProducesSetsAt416HzOnItsOwnClock) {
  const WorldConfig cfg = freeConfig();
  World w(cfg);
  Model model(cfg);
  control::StrainGaugeSet s;
  EXPECT_FALSE(w.latestGauges(s));
  std::uint64_t first_seq = 0;
  double first_t = 0;
  bool have_first = false;
  std::uint64_t last_seq = ~0ull;
  const int n = static_cast<int>(1.0 * cfg.physics_rate);
  for (int k = 0; k < n; ++k) {
    w.step(model.gravityTorque(w.truth().q));
    if (w.latestGauges(s) && s.seq != last_seq) {
      last_seq = s.seq;
      if (!have_first) {
        first_seq = s.seq;
        first_t = s.t;
        have_first = true;
      }
      // A new set is sampled on the first step ending at or after its clock time t_k.
      EXPECT_LE(s.t, w.time() + 1e-12);
      EXPECT_GT(s.t, w.time() - w.dt() - 1e-12);
    }
  }
  ASSERT_TRUE(have_first);
  EXPECT_NEAR(first_t, cfg.sensor.phase / cfg.sensor.rate, 1e-12);
  // Sets in (0, 1 s]: t_k = (k + 0.37)/416 <= 1  <=>  k <= 415.63: k = 0..415, 416 sets.
  EXPECT_EQ(s.seq - first_seq + 1, 416u);
  EXPECT_NEAR(s.t, (415 + cfg.sensor.phase) / 416.0, 1e-12);
}

TEST(PhysicsWorld, SensorNoiseHasTheConfiguredStdDev) {
  WorldConfig cfg = freeConfig();
  cfg.sensor.force_noise = 0.1;
  cfg.sensor.torque_noise = 0.005;
  World w(cfg);
  Model model(cfg);
  control::StrainGaugeSet s;
  std::uint64_t last = ~0ull;
  double sum_f = 0, sum_t = 0;
  int n = 0;
  for (int k = 0; k < static_cast<int>(6.0 * cfg.physics_rate); ++k) {
    w.step(model.gravityTorque(w.truth().q));
    if (!w.latestGauges(s) || s.seq == last) continue;
    last = s.seq;
    const Vec6 e = gaugesToSi(s, w.gaugeBias()) - w.truth().sensor_wrench;
    sum_f += e.head<3>().squaredNorm();
    sum_t += e.tail<3>().squaredNorm();
    ++n;
  }
  ASSERT_GT(n, 2400);
  const double sf = std::sqrt(sum_f / (3.0 * n)), st = std::sqrt(sum_t / (3.0 * n));
  // ~7500 samples per group: the sample std dev has relative standard error 1/sqrt(2N) = 0.8%;
  // 4% is five standard errors.
  EXPECT_NEAR(sf, 0.1, 0.004);
  EXPECT_NEAR(st, 0.005, 0.0002);
  std::printf("[ measured ] force noise %.5f N, torque noise %.6f N m over %d sets\n", sf, st, n);
}

TEST(PhysicsWorld, StaticReadingMinusWeightEqualsContactWrench) {
  WorldConfig cfg = baseConfig();
  cfg.surface.position.z() = toolZAtQ0();
  cfg.surface.damping = 200;
  cfg.sensor.force_noise = 0;
  cfg.sensor.torque_noise = 0;
  World w(cfg);
  Model model(cfg);
  Vec6 F = Vec6::Zero();
  F << 2.0, -1.0, -15.0, 0, 0, 0;  // press down and a little sideways (friction 0.3 holds it)
  for (int k = 0; k < static_cast<int>(2.0 * cfg.physics_rate); ++k)
    w.step(model.pushTorque(w.truth(), F, 5.0));
  ASSERT_TRUE(w.truth().contact);
  control::StrainGaugeSet s;
  ASSERT_TRUE(w.latestGauges(s));
  // Step until a fresh set is sampled, so reading and contact truth belong to the same step.
  const std::uint64_t seq = s.seq;
  while (s.seq == seq) {
    w.step(model.pushTorque(w.truth(), F, 5.0));
    w.latestGauges(s);
  }
  const auto& t = w.truth();
  const Vec6 reading = gaugesToSi(s, w.gaugeBias());
  const Mat3 Rs = t.sensor_pose.linear();
  const Vec3 so = t.sensor_pose.translation();
  // Tool weight in the sensor frame, and its moment about the sensor origin.
  const Vec3 com = t.sensor_pose * cfg.arm.tool.com;
  const Vec3 weight = cfg.arm.tool.mass * Vec3(0, 0, -kG);
  Vec6 wsensor;
  wsensor.head<3>() = Rs.transpose() * weight;
  wsensor.tail<3>() = Rs.transpose() * (com - so).cross(weight);
  // Contact wrench on the tool (= - tool on surface), from the task frame, about the sensor.
  const Iso3 T = taskFrame(cfg.surface);
  const Vec3 f_tool = -(T.linear() * t.contact_wrench_task.head<3>());
  const Vec3 n_tool_tip = -(T.linear() * t.contact_wrench_task.tail<3>());
  const Vec3 n_tool_sensor = n_tool_tip + (t.tool_pose.translation() - so).cross(f_tool);
  Vec6 contact;
  contact.head<3>() = Rs.transpose() * f_tool;
  contact.tail<3>() = Rs.transpose() * n_tool_sensor;
  // Static: the tool's inertial term is the residual acceleration of a settled, damped arm
  // (< 1e-3 m/s^2 -> < 1e-3 N on 0.57 kg). The gauge round trip (matrix and its left inverse) is
  // exact to 1e-12. 2e-3 N and 2e-4 N m cover both.
  const Vec6 diff = reading - wsensor - contact;
  EXPECT_LT(diff.head<3>().norm(), 2e-3)
      << "reading " << reading.transpose() << "\nweight " << wsensor.transpose() << "\ncontact "
      << contact.transpose();
  EXPECT_LT(diff.tail<3>().norm(), 2e-4) << diff.transpose();
  std::printf("[ measured ] reading - weight - contact: |force| %.2e N, |torque| %.2e N m\n",
              diff.head<3>().norm(), diff.tail<3>().norm());
  EXPECT_NEAR(t.contact_wrench_task[2], 15.0, 0.05);   // and it really is 15 N into the table
  EXPECT_GT(std::abs(t.contact_wrench_task[0]), 1.0);  // with a lateral part held by friction
}

TEST(PhysicsWorld, SensorReadsTheToolsInertiaInMotion) {
  // Free motion, no contact: the end effector exerts m (g - a_com) on the sensor. a_com here comes
  // from the second difference of the tool COM's positions (independent of the velocity difference
  // the sensor model uses).
  WorldConfig cfg = freeConfig();
  cfg.sensor.force_noise = 0;
  cfg.sensor.torque_noise = 0;
  World w(cfg);
  Model model(cfg);
  Vec6 amp;
  amp << 4, 6, 3, 0.4, 0.4, 0.2;
  // COM positions at steps n-2, n-1, n; sensor orientations and angular velocities at n-1, n.
  std::array<Vec3, 3> p = {Vec3::Zero(), Vec3::Zero(), Vec3::Zero()};
  std::array<Mat3, 2> R = {Mat3::Identity(), Mat3::Identity()};
  std::array<Vec3, 2> om = {Vec3::Zero(), Vec3::Zero()};
  control::StrainGaugeSet s;
  std::uint64_t last = ~0ull;
  double worst = 0, max_dyn = 0, worst_n = 0, max_euler = 0;
  int checked = 0;
  for (int k = 0; k < static_cast<int>(0.6 * cfg.physics_rate); ++k) {
    const double ph = 2 * std::numbers::pi * 2.0 * w.time();
    w.step(model.gravityTorque(w.truth().q) + amp * std::sin(ph));
    p[0] = p[1];
    p[1] = p[2];
    p[2] = w.truth().sensor_pose * cfg.arm.tool.com;
    R[0] = R[1];
    R[1] = w.truth().sensor_pose.linear();
    om[0] = om[1];
    const Eigen::AngleAxisd dR(Mat3(R[1] * R[0].transpose()));
    om[1] = dR.axis() * dR.angle() / w.dt();
    if (k < 2 || !w.latestGauges(s) || s.seq == last) continue;
    last = s.seq;
    const Vec3 a = (p[2] - 2 * p[1] + p[0]) / (w.dt() * w.dt());
    const Vec3 expected = cfg.arm.tool.mass * (Vec3(0, 0, -kG) - a);
    const Vec3 f = w.truth().sensor_pose.linear() * w.truth().sensor_wrench.head<3>();
    worst = std::max(worst, (f - expected).norm());
    // Torque about the sensor origin: r x m (g - a) minus the Euler terms I wdot + w x I w.
    const Vec3 r = p[2] - w.truth().sensor_pose.translation();
    const Mat3 I = R[1] * cfg.arm.tool.inertia * R[1].transpose();
    const Vec3 wdot = (om[1] - om[0]) / w.dt();
    const Vec3 euler = I * wdot + om[1].cross(I * om[1]);
    const Vec3 n_expected = r.cross(expected) - euler;
    const Vec3 n = w.truth().sensor_pose.linear() * w.truth().sensor_wrench.tail<3>();
    worst_n = std::max(worst_n, (n - n_expected).norm());
    max_euler = std::max(max_euler, euler.norm());
    max_dyn = std::max(max_dyn, cfg.arm.tool.mass * a.norm());
    ++checked;
  }
  ASSERT_GT(checked, 200);
  // The motion is violent enough that the inertial part matters (several N on a 5.6 N weight).
  EXPECT_GT(max_dyn, 2.0);
  // The two accelerations differ by O(dt * jerk) (semi-implicit Euler, positions nonlinear in q):
  // relative to the acceleration that is dt times the motion's fastest rate (a few 10 rad/s for
  // the wrist), about 1%; 2% of the largest dynamic force. A sensor without the inertial term
  // would be off by the whole dynamic part (100%).
  EXPECT_LT(worst, 0.02 * max_dyn) << "largest dynamic force " << max_dyn;
  // Same argument for the torque (2% of its dynamic scale: the moment arm, 4 cm, times the
  // dynamic force, plus the Euler terms). Leaving out the Euler terms (up to 0.03 N m here) or the
  // moment of the inertial force (0.09 N m) would exceed it several times.
  EXPECT_LT(worst_n, 0.02 * (0.041 * max_dyn + max_euler)) << "worst " << worst_n;
  std::printf(
      "[ measured ] moving tool: sensor torque error %.2e N m (Euler term up to %.2e N m)\n",
      worst_n, max_euler);
  std::printf(
      "[ measured ] moving tool: sensor force vs m(g - a): worst %.2e N (dynamic part up to "
      "%.2f N)\n",
      worst, max_dyn);
}

TEST(PhysicsWorld, ResolversQuantizeTo16Bits) {
  WorldConfig cfg = freeConfig();
  cfg.q0 << 0.1234567, -0.3688, 1.1910, -2.5, 0.7486, 3.0;
  World w(cfg);
  const Vec6 q = w.readJoints();
  const double step = 2 * std::numbers::pi / 65536.0;
  for (int i = 0; i < 6; ++i) {
    const double n = q[i] / step;
    EXPECT_NEAR(n, std::round(n), 1e-6) << "joint " << i + 1;  // on the resolver grid
    EXPECT_LE(std::abs(q[i] - cfg.q0[i]), 0.5 * step + 1e-15) << "joint " << i + 1;
  }
  EXPECT_NE(q[0], cfg.q0[0]);  // really quantized
  cfg.sensor.resolver_bits = 8;
  World w8(cfg);
  EXPECT_NEAR(w8.readJoints()[0],
              std::round(0.1234567 / (2 * std::numbers::pi / 256)) * (2 * std::numbers::pi / 256),
              1e-15);
}

// ---------------------------------------------------------------------------------------------
// Actuators.

TEST(PhysicsWorld, TorqueScaleDeliversThatFraction) {
  WorldConfig cfg = freeConfig();
  cfg.actuator.torque_scale = 0.85;
  World w(cfg);
  Model model(cfg);
  for (int k = 0; k < 100; ++k) {
    const Vec6 cmd = model.gravityTorque(w.truth().q);
    w.step(cmd);
    EXPECT_LT((w.truth().applied_torque - 0.85 * cmd).norm(), 1e-12 * cmd.norm());
  }
  // And Bullet got the 85%: the arm sags under the missing 15% of gravity compensation.
  EXPECT_GT((w.truth().q - cfg.q0).norm(), 1e-3);
}

TEST(PhysicsWorld, SaturationAndFrictionModel) {
  WorldConfig cfg = freeConfig();
  cfg.actuator.torque_limit = Vec6::Constant(50.0);
  cfg.actuator.coulomb = Vec6::Constant(2.0);
  cfg.actuator.viscous = Vec6::Constant(0.5);
  World w(cfg);
  Vec6 cmd;
  cmd << 500, -500, 10, -10, 1, 0;
  for (int k = 0; k < 30; ++k) {
    const Vec6 qd = w.truth().qd;
    w.step(cmd);
    for (int i = 0; i < 6; ++i) {
      const double expected =
          std::clamp(cmd[i], -50.0, 50.0) - 2.0 * std::tanh(qd[i] / 0.01) - 0.5 * qd[i];
      EXPECT_NEAR(w.truth().applied_torque[i], expected, 1e-12) << "joint " << i + 1;
    }
  }
}

TEST(PhysicsWorld, NonFiniteCommandDeliversZeroTorqueAndStateStaysFinite) {
  const WorldConfig cfg = freeConfig();
  World w(cfg);
  Model model(cfg);
  for (int k = 0; k < 300; ++k) {
    Vec6 cmd = model.gravityTorque(w.truth().q);
    cmd[1] = std::numeric_limits<double>::quiet_NaN();
    cmd[2] = std::numeric_limits<double>::infinity();
    w.step(cmd);
    ASSERT_EQ(w.truth().applied_torque[1], 0.0);
    ASSERT_EQ(w.truth().applied_torque[2], 0.0);
    ASSERT_TRUE(w.truth().q.allFinite());
    ASSERT_TRUE(w.truth().qd.allFinite());
    ASSERT_TRUE(w.truth().tool_pose.matrix().allFinite());
  }
  control::StrainGaugeSet s;
  ASSERT_TRUE(w.latestGauges(s));
  EXPECT_TRUE(s.counts.allFinite());
}

// ---------------------------------------------------------------------------------------------
// Determinism.

TEST(PhysicsWorld, SameSeedIsBitIdenticalDifferentSeedDiffersInGaugeNoise) {
  auto run = [](std::uint64_t seed, Vec6& q, control::GaugeVec& counts) {
    WorldConfig cfg = baseConfig();
    cfg.surface.position.z() = toolZAtQ0() + 0.002;  // touch the table too
    cfg.seed = seed;
    World w(cfg);
    Model model(cfg);
    Vec6 F = Vec6::Zero();
    F[2] = -8.0;
    for (int k = 0; k < 1500; ++k) w.step(model.pushTorque(w.truth(), F));
    q = w.truth().q;
    control::StrainGaugeSet s;
    w.latestGauges(s);
    counts = s.counts;
  };
  Vec6 qa, qb, qc;
  control::GaugeVec ga, gb, gc;
  run(42, qa, ga);
  run(42, qb, gb);
  run(43, qc, gc);
  for (int i = 0; i < 6; ++i) EXPECT_EQ(qa[i], qb[i]) << "joint " << i + 1;  // bit-identical
  for (int i = 0; i < 8; ++i) EXPECT_EQ(ga[i], gb[i]) << "gauge " << i;
  // The noise only enters the gauges: the arm's motion does not depend on the seed.
  for (int i = 0; i < 6; ++i) EXPECT_EQ(qa[i], qc[i]) << "joint " << i + 1;
  EXPECT_GT((ga - gc).norm(), 0.1);  // noise of ~1 count per gauge and a different bias
}

// A state saved after some steps and restored into a new world of the same configuration
// continues bit for bit: the tool held 2 mm above the table (the sweeps' press_near distance: the
// broad phase pairs tool and table, and Bullet's manifold may keep a point without impulse), then
// pressed into it with 8 N, both worlds stepping alike. Exact equality: the claim is that nothing
// the steps depend on is left out.
TEST(PhysicsWorld, SavedStateContinuesBitIdenticallyInANewWorld) {
  WorldConfig cfg = baseConfig();
  cfg.surface.position.z() = toolZAtQ0() - 0.002;
  cfg.seed = 7;
  Model model(cfg);
  World a(cfg);
  for (int k = 0; k < 1500; ++k) a.step(model.pushTorque(a.truth(), Vec6::Zero()));
  const auto saved = a.saveState();
  ASSERT_NE(saved, nullptr) << "a tool at rest over the table carries no impulse";
  World b(cfg);
  ASSERT_TRUE(b.restoreState(*saved));
  EXPECT_EQ(b.time(), a.time());
  Vec6 F = Vec6::Zero();
  F[2] = -8.0;
  bool touched = false;
  for (int k = 0; k < 3000; ++k) {
    a.step(model.pushTorque(a.truth(), F));
    b.step(model.pushTorque(b.truth(), F));
    const GroundTruth &ta = a.truth(), &tb = b.truth();
    for (int i = 0; i < 6; ++i) {
      ASSERT_EQ(ta.q[i], tb.q[i]) << "step " << k << " joint " << i + 1;
      ASSERT_EQ(ta.qd[i], tb.qd[i]) << "step " << k << " joint " << i + 1;
      ASSERT_EQ(ta.contact_wrench_task[i], tb.contact_wrench_task[i]) << "step " << k;
    }
    ASSERT_EQ(ta.contact, tb.contact) << "step " << k;
    touched = touched || ta.contact;
    control::StrainGaugeSet ga, gb;
    ASSERT_EQ(a.latestGauges(ga), b.latestGauges(gb));
    ASSERT_EQ(ga.seq, gb.seq) << "step " << k;
    ASSERT_EQ(ga.t, gb.t) << "step " << k;
    for (int g = 0; g < control::kGauges; ++g)
      ASSERT_EQ(ga.counts[g], gb.counts[g]) << "step " << k;
    ASSERT_EQ(a.readResolvers().seq, b.readResolvers().seq);
  }
  EXPECT_TRUE(touched);
  // Pressing, the manifold's point carries the solver's warm start: no state to carry.
  EXPECT_EQ(a.saveState(), nullptr);
  // Only a new world of the same configuration takes a state.
  EXPECT_FALSE(a.restoreState(*saved)) << "a world that has stepped";
  WorldConfig other = cfg;
  other.seed = 8;
  World c(other);
  EXPECT_FALSE(c.restoreState(*saved)) << "another seed";
  EXPECT_EQ(c.time(), 0.0);
  EXPECT_NE(stateKey(other), stateKey(cfg));
  other = cfg;
  other.arm.joints[2].inertial.mass *= 1.0 + 1e-12;
  EXPECT_NE(stateKey(other), stateKey(cfg)) << "another arm";
}

}  // namespace
}  // namespace forcelab::physics
