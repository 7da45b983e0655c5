// Arms other than the DD Arm II, end to end through the real program (or the real Simulation:
// real Bullet, the real control stack): the seven-joint Panda's shipped scenarios and its
// null-space posture task, a third-party-style URDF taken as it comes, and a four-joint arm that
// reaches only four task axes. Tolerances are argued next to each check.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <string>

#include "app/config/scenario.hpp"
#include "app/runtime/simulation.hpp"
#include "common/arms.hpp"
#include "common/run_forcelab.hpp"

namespace ft = forcelab::testing;
using namespace forcelab;

namespace {

const std::string kPandaArm =
    "arm: {model: assets/arms/panda.urdf, q0: [0.0, -0.4888, 0.0, -2.4342, 0.0, 1.9454, "
    "0.7854]}\nsurface: {position: [0.4, 0, 0.3], size: [0.5, 0.6, 0.05]}\n";

std::string zInput(double t, double d) {
  char b[96];
  std::snprintf(b, sizeof b, "  - {t: %g, axes: [0, 0, %g, 0, 0, 0]}\n", t, d);
  return b;
}

int countOf(const std::string& text, const std::string& what) {
  int n = 0;
  for (std::size_t at = text.find(what); at != std::string::npos; at = text.find(what, at + 1)) ++n;
  return n;
}

// ---- the null-space posture task ----------------------------------------------------------------

/// The elbow's swivel about the shoulder-wrist line (the Panda's self-motion: the task cannot see
/// it), as the arc the elbow has moved off its start plane, m. S: joints 1-2 (link 2's origin),
/// W: joints 5-6 (link 6's origin), E: joint 4 (link 4's origin).
struct Swivel {
  control::Vec3 v0 = control::Vec3::Zero();  // elbow off the S-W line at the start
  static control::Vec3 off(const physics::GroundTruth& t, control::Vec3* axis = nullptr) {
    const control::Vec3 S = t.link_pose[1].translation(), W = t.link_pose[5].translation();
    const control::Vec3 E = t.link_pose[3].translation();
    const control::Vec3 u = (W - S).normalized();
    if (axis != nullptr) *axis = u;
    return (E - S) - (E - S).dot(u) * u;
  }
  double arc(const physics::GroundTruth& t) const {
    control::Vec3 u;
    const control::Vec3 v = off(t, &u);
    const double ang = std::atan2(u.dot(v0.cross(v)), v0.dot(v));
    return std::abs(ang) * v.norm();
  }
};

struct ElbowRun {
  double max_mm = 0;    // elbow swivel arc from its start, worst over the whole run
  double still_mm = 0;  // worst once the tool is back and still (t >= 7 s)
  double at7_mm = 0, at10_mm = 0;
  double force = 0;  // N, mean true contact force over the last 2 s
  bool stop = false;
  long losses = 0;
};

/// A 10 s press with integral control on the Panda, in the real Simulation, watching the elbow in
/// the simulator's own link poses. The tool approaches at 0.1 m/s, presses with 10 N, slides
/// 10 cm along x and y and back while pressing (the paper's hybrid task: force on z, position on
/// x and y), and holds from 6 s.
ElbowRun pressAndWatchTheElbow(const std::string& gains) {
  app::ScenarioError err;
  const std::string yaml = "duration: 10.0\n" + kPandaArm + "controller: {type: integral" + gains +
                           "}\ninput:\n" + zInput(0, 0.5) +
                           "  - {t: 2.0, axes: [0.25, 0.25, 0.5, 0, 0, 0]}\n"
                           "  - {t: 4.0, axes: [-0.25, -0.25, 0.5, 0, 0, 0]}\n" +
                           zInput(6.0, 0.5);
  auto sc =
      app::parseScenarioText(yaml, ft::assetDir() + "/scenarios/panda/t.yaml", ft::assetDir(), err);
  EXPECT_TRUE(sc) << err.str();
  ElbowRun out;
  if (!sc) return out;
  std::string e;
  auto sim = app::Simulation::create(*sc, e);
  EXPECT_TRUE(sim) << e;
  if (!sim) return out;
  Swivel sw;
  sw.v0 = Swivel::off(sim->world().truth());
  double f_sum = 0;
  int f_n = 0;
  while (!sim->finished()) {
    sim->cycle();
    const double mm = 1e3 * sw.arc(sim->world().truth());
    const double t = sim->time();
    out.max_mm = std::max(out.max_mm, mm);
    if (t >= 7.0) out.still_mm = std::max(out.still_mm, mm);
    if (std::abs(t - 7.0) < 0.5 / 300) out.at7_mm = mm;
    out.at10_mm = mm;
    if (t >= 8.0) {
      f_sum += sim->world().truth().contact_wrench_task[2];
      ++f_n;
    }
  }
  out.force = f_n > 0 ? f_sum / f_n : 0;
  out.stop = sim->stats().safety.has_value();
  out.losses = sim->stats().contact_losses;
  return out;
}

// A seven-joint arm has one joint motion the task cannot see: the elbow swinging about the
// shoulder-wrist line. Nothing but the posture task holds or damps it, and a press that moves the
// tool sets it going: the task torque J^T f accelerates the self-motion through the inertia (the
// kinematic projection is exact in statics only), and the sideways slide does so off the arm's
// plane of symmetry. Measured (the swivel as the arc the elbow moves off its start plane):
// - with the default posture gains (10 rad/s on the self-motion) the elbow swings with the slide
//   (worst 31.7 mm while the task moves the tool 14 cm, the swivel geometry following the wrist)
//   and is back within 0.2 mm of its start posture once the tool is back and still (7-10 s).
//   Bound: 1 mm from 7 s on.
// - without (Kn = Dn = 0) it keeps swinging after the tool has stopped, undamped: 95 mm off at
//   7 s and 236 mm at 10 s. Required: more than 50 mm at 10 s and still growing by more than
//   20 mm from 7 to 10 s.
// The press is the same either way: 10 N within 0.2 N over the last 2 s (integral control's zero
// steady-state error; the posture torque exerts no static task force), no contact loss.
TEST(NullSpace, PostureTaskKeepsTheElbowThroughA10sPressAndWithoutItTheElbowDrifts) {
  const ElbowRun with = pressAndWatchTheElbow("");
  const ElbowRun without = pressAndWatchTheElbow(", gains: {Kn: 0, Dn: 0}");
  std::printf(
      "[null space] Panda, 10 s integral press with a 14 cm slide: elbow swivel from its start, "
      "posture task: worst %.1f mm (during the slide), %.2f mm once still (7-10 s), force %.3f N; "
      "without: %.1f mm at 7 s, %.1f mm at 10 s, force %.3f N\n",
      with.max_mm, with.still_mm, with.force, without.at7_mm, without.at10_mm, without.force);
  EXPECT_FALSE(with.stop);
  EXPECT_EQ(with.losses, 0);
  EXPECT_NEAR(with.force, 10.0, 0.2);
  EXPECT_LT(with.still_mm, 1.0);
  EXPECT_GT(without.at10_mm, 50.0);
  EXPECT_GT(without.at10_mm, without.at7_mm + 20.0);
  EXPECT_NEAR(without.force, 10.0, 0.2);
}

// ---- the Panda's shipped scenarios -------------------------------------------------------------

ft::ScenarioRun runShipped(const std::string& file) {
  ft::TempDir dir("forcelab-panda");
  ft::ScenarioRun r;
  r.result = ft::runForcelab("--headless --scenario '" + ft::assetDir() + "/scenarios/panda/" +
                             file + "' --out '" + dir.file("out") + "'");
  if (std::filesystem::exists(dir.file("out/log.csv")))
    r.log = ft::readLog(dir.file("out/log.csv"));
  if (std::filesystem::exists(dir.file("out/summary.json")))
    r.summary = ft::readSummary(dir.file("out/summary.json"));
  return r;
}
double meanOf(const ft::ScenarioRun& r, const std::string& col, double t0, double t1) {
  return ft::mean(ft::window(r.log, col, t0, t1));
}

// impedance and impedance_ss: the comments say contact at 1.4 s without a bounce and a press where
// the impedance spring in series with the table puts it: K k_e/(K + k_e) times how far the
// command went past the table top (11 mm with K = 1000, 7.7 mm with K = 1500: 10 N). Checked: no
// contact loss, contact within 0.05 s of 1.4 s (the creep at 1 cm/s: 0.05 s is 0.5 mm), the mean
// force over 3-4 s within 3% + 0.1 N of K (RefP_z - MezP_z) (the findings test's tolerance: the
// offset is read through 16-bit resolvers) and within 0.5 N of 10 N.
TEST(PandaScenarios, ImpedanceLawsPressWhereTheirSpringPutsThem) {
  struct Case {
    const char* type;
    double K;
  };
  for (const Case c : {Case{"impedance", 1000}, Case{"impedance_ss", 1500}}) {
    const auto r = runShipped(std::string(c.type) + ".yaml");
    ASSERT_EQ(r.result.status, 0) << c.type << ": " << r.result.err;
    const double t_contact = ft::firstTime(r.log, "contact");
    const double f = meanOf(r, "TrueForc[2]", 3.0, 4.0);
    const double dx = meanOf(r, "RefP[2]", 3.0, 4.0) - meanOf(r, "MezP[2]", 3.0, 4.0);
    std::printf("[panda %s] contact at %.3f s, losses %d, 3-4 s: %.3f N, K dx = %.3f N\n", c.type,
                t_contact, ft::losses(r), f, c.K * dx);
    EXPECT_EQ(ft::losses(r), 0) << c.type;
    EXPECT_NEAR(t_contact, 1.4, 0.05) << c.type;
    EXPECT_NEAR(f, c.K * dx, 0.03 * f + 0.1) << c.type;
    EXPECT_NEAR(f, 10.0, 0.5) << c.type;
  }
}

// The seven hybrid explicit laws and the two joint-space laws are checked by their scenarios'
// own expect: blocks (forcelab test assets); the two below need quantities derived from several
// columns (the spring's force K (RefP - MezP), the distance from the sphere).

// cartesian_pd: contact at 0.51 s and a steady press of Kp k_e/(Kp + k_e) times the commanded
// penetration (RefP_z: the task frame's origin is the table top). Checked within 3% + 0.1 N, no
// loss. resolved_accel: nothing touches the table; the tool comes no closer than 1 cm to the
// sphere's surface (the comment: about 1.5 cm), is pushed at least 5 mm off its commanded line
// while passing, and ends within 2 mm of its command (back on the line).
TEST(PandaScenarios, PositionLawsPressByStiffnessAndAvoidTheObstacle) {
  {
    const auto r = runShipped("cartesian_pd.yaml");
    ASSERT_EQ(r.result.status, 0) << r.result.err;
    const double f = meanOf(r, "TrueForc[2]", 3.0, 4.0);
    const double k = 1500.0 * 1e4 / (1500.0 + 1e4);
    const double pen = meanOf(r, "RefP[2]", 3.0, 4.0);
    std::printf("[panda cartesian_pd] 3-4 s: %.3f N, Kp k_e/(Kp + k_e) RefP_z = %.3f N\n", f,
                k * pen);
    EXPECT_NEAR(ft::firstTime(r.log, "contact"), 0.5, 0.02);
    EXPECT_EQ(ft::losses(r), 0);
    EXPECT_NEAR(f, k * pen, 0.03 * f + 0.1);
  }
  {
    const auto r = runShipped("resolved_accel.yaml");
    ASSERT_EQ(r.result.status, 0) << r.result.err;
    EXPECT_LT(ft::firstTime(r.log, "contact"), 0.0);  // never
    const control::Vec3 c(0.01, 0.1, -0.05);
    double closest = 1e9, off_line = 0;
    const auto& px = r.log["MezP[0]"];
    const auto& py = r.log["MezP[1]"];
    const auto& pz = r.log["MezP[2]"];
    const auto& rx = r.log["RefP[0]"];
    for (std::size_t i = 0; i < px.size(); ++i) {
      closest = std::min(closest, (control::Vec3(px[i], py[i], pz[i]) - c).norm() - 0.02);
      off_line = std::max(off_line, std::abs(px[i] - rx[i]));
    }
    const double end_err = std::hypot(px.back() - rx.back(), py.back() - r.log["RefP[1]"].back());
    std::printf(
        "[panda resolved_accel] closest %.1f mm from the sphere, %.1f mm off the line, "
        "%.2f mm from the command at the end\n",
        1e3 * closest, 1e3 * off_line, 1e3 * end_err);
    EXPECT_GT(closest, 0.01);
    EXPECT_GT(off_line, 0.005);
    EXPECT_LT(end_err, 0.002);
  }
}

// ---- a third-party-style URDF, as it comes ------------------------------------------------------

/// A six-joint arm in the layout of Universal Robots' ur_description (UR5: joint origins from UR's
/// published kinematics, link masses as UR publishes them, cylinder inertias), as such files come:
/// every visual and collision a package:// mesh, no sensor frame, no contact tip, two fixed
/// children of the last link (ee_link and tool0) and a fixed `base` frame on the base.
std::string ur5StyleUrdf() {
  auto link = [](const std::string& name, double m, const std::string& com, double ixx,
                 double izz) {
    char b[640];
    std::snprintf(b, sizeof b,
                  "<link name=\"%s\"><visual><geometry><mesh filename=\"package://ur_description/"
                  "meshes/ur5/visual/%s.dae\"/></geometry></visual><collision><geometry><mesh "
                  "filename=\"package://ur_description/meshes/ur5/collision/%s.stl\"/></geometry>"
                  "</collision><inertial><mass value=\"%g\"/><origin xyz=\"%s\"/><inertia "
                  "ixx=\"%g\" ixy=\"0\" ixz=\"0\" iyy=\"%g\" iyz=\"0\" izz=\"%g\"/></inertial>"
                  "</link>\n",
                  name.c_str(), name.c_str(), name.c_str(), m, com.c_str(), ixx, ixx, izz);
    return std::string(b);
  };
  auto joint = [](const std::string& name, const std::string& parent, const std::string& child,
                  const std::string& xyz, const std::string& rpy, const std::string& axis,
                  double effort) {
    return "<joint name=\"" + name + "\" type=\"revolute\"><parent link=\"" + parent +
           "\"/><child link=\"" + child + "\"/><origin xyz=\"" + xyz + "\" rpy=\"" + rpy +
           "\"/><axis xyz=\"" + axis +
           "\"/><limit lower=\"-6.2831853\" upper=\"6.2831853\" "
           "effort=\"" +
           std::to_string(effort) + "\" velocity=\"3.15\"/></joint>\n";
  };
  return "<?xml version=\"1.0\"?>\n<robot name=\"ur5_style\">\n" +
         link("base_link", 4.0, "0 0 0", 0.00443, 0.0072) +
         joint("shoulder_pan_joint", "base_link", "shoulder_link", "0 0 0.089159", "0 0 0", "0 0 1",
               150) +
         link("shoulder_link", 3.7, "0 0 0", 0.010267, 0.00666) +
         joint("shoulder_lift_joint", "shoulder_link", "upper_arm_link", "0 0.13585 0",
               "0 1.5707963 0", "0 1 0", 150) +
         link("upper_arm_link", 8.393, "0 0 0.28", 0.13389, 0.0151) +
         joint("elbow_joint", "upper_arm_link", "forearm_link", "0 -0.1197 0.425", "0 0 0", "0 1 0",
               150) +
         link("forearm_link", 2.275, "0 0 0.25", 0.03124, 0.0041) +
         joint("wrist_1_joint", "forearm_link", "wrist_1_link", "0 0 0.39225", "0 1.5707963 0",
               "0 1 0", 28) +
         link("wrist_1_link", 1.219, "0 0 0", 0.00255, 0.00219) +
         joint("wrist_2_joint", "wrist_1_link", "wrist_2_link", "0 0.093 0", "0 0 0", "0 0 1", 28) +
         link("wrist_2_link", 1.219, "0 0 0", 0.00255, 0.00219) +
         joint("wrist_3_joint", "wrist_2_link", "wrist_3_link", "0 0 0.09465", "0 0 0", "0 1 0",
               28) +
         link("wrist_3_link", 0.1879, "0 0 0", 0.000084, 0.000132) +
         "<joint name=\"ee_fixed_joint\" type=\"fixed\"><parent link=\"wrist_3_link\"/><child "
         "link=\"ee_link\"/><origin xyz=\"0 0.0823 0\" rpy=\"0 0 1.5707963\"/></joint>\n"
         "<link name=\"ee_link\"><collision><origin xyz=\"-0.01 0 0\"/><geometry><box "
         "size=\"0.01 0.01 0.01\"/></geometry></collision></link>\n"
         "<joint name=\"wrist_3_link-tool0_fixed_joint\" type=\"fixed\"><parent "
         "link=\"wrist_3_link\"/><child link=\"tool0\"/><origin xyz=\"0 0.0823 0\" "
         "rpy=\"-1.5707963 0 0\"/></joint>\n<link name=\"tool0\"/>\n"
         "<joint name=\"base_link-base_fixed_joint\" type=\"fixed\"><parent "
         "link=\"base_link\"/><child link=\"base\"/><origin xyz=\"0 0 0\" "
         "rpy=\"0 0 -3.1415926\"/></joint>\n<link name=\"base\"/>\n</robot>\n";
}

// The URDF goes in as it comes; the scenario names only the tool frame (tool0, the ROS-Industrial
// flange: wrist_3_link has two fixed children, ee_link and tool0, so unnamed the end of the chain
// stops at wrist_3_link itself, as the second run below checks) and a start pose with the tool 5 cm
// above the table, pointing down. The defaults' task-space gains are the DD Arm II's; this URDF's
// wrist 3 is 0.0001 kg m^2 (no rotor inertia in it), which they would drive past the sampled
// stability limit at 300 Hz, so the scenario sets gentler ones, as a user would. Checked: the run
// presses (exit 0, contact within 0.02 s of 0.5 s, the 2-3 s mean within 0.2 N of 10 N, no contact
// loss), and stderr carries each of the loader's choices exactly once: the sensor frame at the last
// link, the contact tip, the meshes drawn as capsules.
TEST(ThirdPartyUrdf, PressesAsItComesAndSaysOnceWhatForcelabChose) {
  ft::TempDir dir("forcelab-ur5");
  ft::writeText(dir.file("ur5_style.urdf"), ur5StyleUrdf());
  const std::string yaml =
      "duration: 3.0\n"
      "arm: {model: ur5_style.urdf, tool_frame: tool0, q0: [-0.0229, -1.6790, 2.1539, -2.0458, "
      "-1.5708, -1.5937]}\n"
      "surface: {position: [0.4, 0.1, 0.2], size: [0.4, 0.4, 0.05]}\n"
      "controller: {type: integral, gains: {Kv: [20, 20, 100, 0.05, 0.05, 0.005], "
      "Kp: [500, 500, 500, 1, 1, 0.1]}}\n"
      "input:\n" +
      zInput(0, 0.5);
  const auto r = ft::runScenario(dir, yaml);
  ASSERT_EQ(r.result.status, 0) << r.result.err;
  const double f = meanOf(r, "TrueForc[2]", 2.0, 3.0);
  std::printf("[third-party] contact at %.3f s, 2-3 s: %.3f N; stderr:\n%s",
              ft::firstTime(r.log, "contact"), f, r.result.err.c_str());
  EXPECT_NEAR(ft::firstTime(r.log, "contact"), 0.5, 0.02);
  EXPECT_NEAR(f, 10.0, 0.2);
  EXPECT_EQ(ft::losses(r), 0);
  EXPECT_EQ(countOf(r.result.err, "forcelab: note: "), 3) << r.result.err;
  EXPECT_EQ(countOf(r.result.err, "the force sensor is at the last link's frame, 'wrist_3_link'"),
            1);
  EXPECT_EQ(countOf(r.result.err, "added a sphere of radius 10 mm"), 1);
  EXPECT_EQ(countOf(r.result.err, "7 mesh visual(s) not found"), 1);
  EXPECT_EQ(countOf(r.result.err, "capsules between the joint origins"), 1);
  // Unnamed, the tool frame is the end of the chain: the walk stops where a link has two fixed
  // children (wrist_3_link), and the loader says which link it took.
  ft::TempDir dir2("forcelab-ur5");
  ft::writeText(dir2.file("ur5_style.urdf"), ur5StyleUrdf());
  std::string unnamed = yaml;
  unnamed.replace(unnamed.find("tool_frame: tool0, "), std::string("tool_frame: tool0, ").size(),
                  "");
  unnamed.replace(0, std::string("duration: 3.0").size(), "duration: 0.2");
  const auto r2 = ft::runScenario(dir2, unnamed);
  EXPECT_EQ(r2.result.status, 0) << r2.result.err;
  EXPECT_NE(r2.result.err.find("end of the chain, link 'wrist_3_link'"), std::string::npos)
      << r2.result.err;
}

// ---- fewer than six joints ----------------------------------------------------------------------

/// A four-joint arm: base yaw, shoulder, elbow and wrist pitch, a sensor and a 0.1 m tool.
std::string fourJointUrdf() {
  return R"(<?xml version="1.0"?>
<robot name="four">
  <link name="base_link"/>
  <joint name="yaw" type="revolute"><parent link="base_link"/><child link="l1"/>
    <origin xyz="0 0 0.4"/><axis xyz="0 0 1"/><limit lower="-3" upper="3" effort="200" velocity="3"/></joint>
  <link name="l1"><inertial><origin xyz="0 0 0.05"/><mass value="4"/>
    <inertia ixx="0.03" ixy="0" ixz="0" iyy="0.03" iyz="0" izz="0.02"/></inertial></link>
  <joint name="shoulder" type="revolute"><parent link="l1"/><child link="l2"/>
    <origin xyz="0 0 0.1"/><axis xyz="0 1 0"/><limit lower="-3" upper="3" effort="200" velocity="3"/></joint>
  <link name="l2"><inertial><origin xyz="0.22 0 0"/><mass value="3"/>
    <inertia ixx="0.005" ixy="0" ixz="0" iyy="0.05" iyz="0" izz="0.05"/></inertial></link>
  <joint name="elbow" type="revolute"><parent link="l2"/><child link="l3"/>
    <origin xyz="0.45 0 0"/><axis xyz="0 1 0"/><limit lower="-3" upper="3" effort="100" velocity="3"/></joint>
  <link name="l3"><inertial><origin xyz="0.2 0 0"/><mass value="2"/>
    <inertia ixx="0.003" ixy="0" ixz="0" iyy="0.03" iyz="0" izz="0.03"/></inertial></link>
  <joint name="wrist" type="revolute"><parent link="l3"/><child link="l4"/>
    <origin xyz="0.4 0 0"/><axis xyz="0 1 0"/><limit lower="-3" upper="3" effort="40" velocity="3"/></joint>
  <link name="l4"><inertial><origin xyz="0.04 0 0"/><mass value="1.5"/>
    <inertia ixx="0.004" ixy="0" ixz="0" iyy="0.01" iyz="0" izz="0.01"/></inertial></link>
  <joint name="sensor_joint" type="fixed"><parent link="l4"/><child link="ft_sensor"/>
    <origin xyz="0.08 0 0" rpy="0 1.5707963267948966 0"/></joint>
  <link name="ft_sensor"/>
  <joint name="tool_joint" type="fixed"><parent link="ft_sensor"/><child link="tool"/></joint>
  <link name="tool"><inertial><origin xyz="0 0 0.04"/><mass value="0.3"/>
    <inertia ixx="0.0002" ixy="0" ixz="0" iyy="0.0002" iyz="0" izz="0.00005"/></inertial>
    <collision><origin xyz="0 0 0.09"/><geometry><sphere radius="0.01"/></geometry></collision></link>
  <joint name="tip_joint" type="fixed"><parent link="tool"/><child link="tool_tip"/>
    <origin xyz="0 0 0.1"/></joint>
  <link name="tool_tip"/>
</robot>
)";
}

// Four joints reach four task axes. Yaw and three pitch joints about parallel axes control x, y, z
// and the pitch (ry in the table's task frame, whose y is -Y); rx and rz cannot be reached and are
// kept out of control. The start pose (q0 by planar inverse kinematics: the tool point at
// (0.6, 0, 0.3), pointing down) puts the tool 5 cm above the table. Checked: the program says
// which axes once, and integral control presses as on the six-joint arm: contact within 0.02 s
// of 0.5 s, one switch, no loss, 10 N within 0.2 N over 2-3 s.
TEST(ShortArm, FourJointArmPressesOnTheAxesItReachesAndSaysWhichOnce) {
  ft::TempDir dir("forcelab-four");
  ft::writeText(dir.file("four.urdf"), fourJointUrdf());
  const auto r =
      ft::runScenario(dir,
                      "duration: 3.0\narm: {model: four.urdf, q0: [0.0, -0.6957, 1.5766, 0.6899]}\n"
                      "surface: {position: [0.6, 0, 0.25], size: [0.4, 0.4, 0.05]}\n"
                      "controller: {type: integral}\ninput:\n" +
                          zInput(0, 0.5));
  ASSERT_EQ(r.result.status, 0) << r.result.err;
  const double f = meanOf(r, "TrueForc[2]", 2.0, 3.0);
  std::printf("[four joints] contact at %.3f s, 2-3 s: %.3f N; stderr: %s",
              ft::firstTime(r.log, "contact"), f, r.result.err.c_str());
  EXPECT_EQ(countOf(r.result.err,
                    "forcelab: note: a 4-joint arm controls task axes x y z ry at q0; rx rz kept "
                    "out of control"),
            1)
      << r.result.err;
  EXPECT_EQ(countOf(r.result.err, "forcelab: note: "), 1);
  EXPECT_NEAR(ft::firstTime(r.log, "contact"), 0.5, 0.02);
  EXPECT_EQ(r.summary.value("mode_switches", -1), 1);
  EXPECT_EQ(ft::losses(r), 0);
  EXPECT_NEAR(f, 10.0, 0.2);
  // Its log has four Tau columns.
  EXPECT_TRUE(r.log.col.count("Tau[3]"));
  EXPECT_FALSE(r.log.col.count("Tau[4]"));
}

}  // namespace
