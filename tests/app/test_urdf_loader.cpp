// The shipped URDF against the fixture in code, and every class of bad URDF against its message.
#include <gtest/gtest.h>
#include <sys/stat.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <regex>
#include <string>

#include "app/config/urdf_loader.hpp"
#include "app/config/validate.hpp"
#include "common/ddarm_fixture.hpp"

namespace {

using forcelab::app::kMaxUrdfLinks;
using forcelab::app::loadArm;
using forcelab::app::loadArmText;
using forcelab::control::Iso3;
using forcelab::control::Mat3;
using forcelab::control::Vec3;

std::string assetDir() { return FORCELAB_ASSET_DIR; }

// Both sides are built from the same decimal numbers; the only differences are rounding of the
// rpy -> quaternion -> matrix path (1e-16) and of the inertia sums (1e-19 kg m^2). 1e-9 is far
// above that and far below any modelling difference (the smallest inertia entry is 1.8e-4).
constexpr double kTol = 1e-9;

void expectIso(const Iso3& a, const Iso3& b, const std::string& what) {
  EXPECT_LT((a.matrix() - b.matrix()).cwiseAbs().maxCoeff(), kTol) << what;
}

TEST(UrdfLoader, ShippedArmMatchesFixture) {
  std::string err;
  const auto d = loadArm(assetDir() + "/arms/ddarm2.urdf", "ft_sensor", "tool_tip", err);
  ASSERT_TRUE(d) << err;
  const auto f = forcelab::testing::ddArmDescription();
  EXPECT_EQ(d->name, "ddarm2");
  EXPECT_EQ(d->base_link, "base_link");
  EXPECT_EQ(d->sensor_frame, "ft_sensor");
  EXPECT_EQ(d->tool_frame, "tool_tip");
  for (int i = 0; i < 6; ++i) {
    const auto& a = d->joints[i];
    const auto& b = f.joints[i];
    SCOPED_TRACE(b.name);
    EXPECT_EQ(a.name, b.name);
    EXPECT_EQ(a.child_link, b.child_link);
    expectIso(a.origin, b.origin, "origin");
    EXPECT_LT((a.axis - b.axis).norm(), kTol);
    EXPECT_NEAR(a.lower, b.lower, kTol);
    EXPECT_NEAR(a.upper, b.upper, kTol);
    EXPECT_NEAR(a.effort, b.effort, kTol);
    EXPECT_NEAR(a.velocity, b.velocity, kTol);
    EXPECT_EQ(a.damping, 0.0);
    EXPECT_EQ(a.friction, 0.0);
    EXPECT_NEAR(a.inertial.mass, b.inertial.mass, kTol);
    EXPECT_LT((a.inertial.com - b.inertial.com).norm(), kTol);
    EXPECT_LT((a.inertial.inertia - b.inertial.inertia).cwiseAbs().maxCoeff(), kTol);
    EXPECT_FALSE(a.visuals.empty()) << "every link is drawn";
  }
  expectIso(d->link6_to_sensor, f.link6_to_sensor, "link6_to_sensor");
  expectIso(d->sensor_to_tool, f.sensor_to_tool, "sensor_to_tool");
  EXPECT_NEAR(d->tool.mass, 0.57, kTol);  // the paper's end effector
  EXPECT_LT((d->tool.com - Vec3(0, 0, 0.041)).norm(), kTol);
  EXPECT_LT((d->tool.inertia - f.tool.inertia).cwiseAbs().maxCoeff(), kTol);
  EXPECT_EQ(d->tool_collision.kind, forcelab::control::Shape::Kind::kSphere);
  EXPECT_NEAR(d->tool_collision.size.x(), 0.015, kTol);
  expectIso(d->tool_collision.origin, f.tool_collision.origin, "tool collision");
  // The sphere's far point along the sensor z axis is the tool point.
  EXPECT_NEAR(d->tool_collision.origin.translation().z() + d->tool_collision.size.x(),
              d->sensor_to_tool.translation().z(), kTol);
  EXPECT_FALSE(d->tool_visuals.empty());
  EXPECT_FALSE(d->base_visuals.empty());
  // Distinct colours per moving link, so the drawing tells them apart.
  for (int i = 1; i < 6; ++i)
    EXPECT_NE(d->joints[i].visuals[0].rgba, d->joints[i - 1].visuals[0].rgba) << i;
}

// A small arm written as text: six revolute joints with fixed links wherever a test wants them.
struct Arm {
  std::string joint_type[6] = {"revolute", "revolute", "revolute",
                               "revolute", "revolute", "revolute"};
  std::string link_inertial[6];  // empty: a default box inertial
  std::string extra;             // inserted before </robot>
  std::string sensor_joint_origin = R"(<origin xyz="0.1 0 0" rpy="0 1.5707963267948966 0"/>)";
  std::string tool_collision = R"(<collision><origin xyz="0 0 0.085"/>
      <geometry><sphere radius="0.015"/></geometry></collision>)";
  std::string limit = R"(<limit lower="-3" upper="3" effort="50" velocity="5"/>)";
  bool sensor_after_tool = false;

  [[nodiscard]] std::string xml() const {
    std::string s = "<?xml version=\"1.0\"?>\n<robot name=\"t\">\n<link name=\"base_link\"/>\n";
    std::string parent = "base_link";
    for (int i = 0; i < 6; ++i) {
      const std::string l = "link" + std::to_string(i + 1);
      s += "<joint name=\"joint" + std::to_string(i + 1) + "\" type=\"" + joint_type[i] +
           "\"><parent link=\"" + parent + "\"/><child link=\"" + l +
           "\"/><origin xyz=\"0 0 0.2\"/><axis xyz=\"0 1 0\"/>" + limit + "</joint>\n";
      s += "<link name=\"" + l + "\">" +
           (link_inertial[i].empty()
                ? std::string(R"(<inertial><origin xyz="0.1 0 0"/><mass value="2"/>)"
                              R"(<inertia ixx="0.01" ixy="0" ixz="0" iyy="0.02" iyz="0")"
                              R"( izz="0.02"/></inertial>)")
                : link_inertial[i]) +
           "</link>\n";
      parent = l;
    }
    s += "<joint name=\"sensor_joint\" type=\"fixed\"><parent link=\"link6\"/><child "
         "link=\"ft_sensor\"/>" +
         sensor_joint_origin + "</joint>\n<link name=\"ft_sensor\"/>\n";
    s += "<joint name=\"tool_joint\" type=\"fixed\"><parent link=\"ft_sensor\"/><child "
         "link=\"tool\"/></joint>\n<link name=\"tool\"><inertial><origin xyz=\"0 0 0.04\"/><mass "
         "value=\"0.5\"/><inertia ixx=\"0.001\" ixy=\"0\" ixz=\"0\" iyy=\"0.001\" iyz=\"0\" "
         "izz=\"0.0005\"/></inertial>" +
         tool_collision + "</link>\n";
    s += "<joint name=\"tip_joint\" type=\"fixed\"><parent link=\"tool\"/><child "
         "link=\"tool_tip\"/><origin xyz=\"0 0 0.1\"/></joint>\n<link name=\"tool_tip\"/>\n";
    s += extra + "</robot>\n";
    return s;
  }
};

std::string loadError(const std::string& xml, const std::string& sensor = "ft_sensor",
                      const std::string& tool = "tool_tip") {
  std::string err;
  const auto d = loadArmText(xml, "bad.urdf", sensor, tool, err);
  EXPECT_FALSE(d) << "accepted: " << xml;
  EXPECT_EQ(err.find('\n'), std::string::npos) << "one line: " << err;
  EXPECT_EQ(err.rfind("bad.urdf: ", 0), 0u) << "names the file: " << err;
  return err;
}

TEST(UrdfLoader, SmallArmLoads) {
  std::string err;
  const auto d = loadArmText(Arm{}.xml(), "good.urdf", "ft_sensor", "tool_tip", err);
  ASSERT_TRUE(d) << err;
  EXPECT_NEAR(d->tool.mass, 0.5, 1e-12);
  EXPECT_NEAR(d->joints[2].effort, 50, 1e-12);
}

TEST(UrdfLoader, FixedLinksMergeWithParallelAxisAndRotation) {
  // A 1 kg box hung on link 3 through a fixed joint 0.3 m along x, rotated 90 deg about z. The
  // merged link must have the combined mass, the mass-weighted centre, and the inertia of both
  // bodies about it (parallel-axis theorem with the rotated box inertia).
  Arm a;
  a.extra = R"(<joint name="bracket_joint" type="fixed"><parent link="link3"/>
    <child link="bracket"/><origin xyz="0.3 0 0" rpy="0 0 1.5707963267948966"/></joint>
    <link name="bracket"><inertial><origin xyz="0 0 0"/><mass value="1"/>
    <inertia ixx="0.001" ixy="0" ixz="0" iyy="0.004" iyz="0" izz="0.009"/></inertial>
    <visual><geometry><box size="0.1 0.1 0.1"/></geometry></visual></link>)";
  // The bracket is off the chain (a branch from link 3): lumped into link 3, the same union as
  // a fixed link on the chain would give (checked in full below, where the same box sits on the
  // chain). No notice: a fixed branch is simply part of the link that carries it.
  std::string err;
  auto d = loadArmText(a.xml(), "t.urdf", "ft_sensor", "tool_tip", err);
  ASSERT_TRUE(d) << err;
  EXPECT_NEAR(d->joints[2].inertial.mass, 3.0, 1e-12) << "an off-chain branch is lumped";
  EXPECT_LT((d->joints[2].inertial.com - Vec3(0.5 / 3, 0, 0)).norm(), 1e-12);
  const Mat3 branch_inertia = d->joints[2].inertial.inertia;
  EXPECT_TRUE(d->notices.empty()) << d->notices.front();

  // Now put a fixed link *on* the chain between link 3 and joint 4.
  std::string x = Arm{}.xml();
  const std::string from = R"(<joint name="joint4" type="revolute"><parent link="link3"/>)";
  const std::string to = R"(<joint name="mid" type="fixed"><parent link="link3"/>
    <child link="mid"/><origin xyz="0.3 0 0" rpy="0 0 1.5707963267948966"/></joint>
    <link name="mid"><inertial><origin xyz="0 0 0"/><mass value="1"/>
    <inertia ixx="0.001" ixy="0" ixz="0" iyy="0.004" iyz="0" izz="0.009"/></inertial>
    <visual><geometry><box size="0.1 0.1 0.1"/></geometry></visual></link>
    <joint name="joint4" type="revolute"><parent link="mid"/>)";
  ASSERT_NE(x.find(from), std::string::npos);
  x.replace(x.find(from), from.size(), to);
  d = loadArmText(x, "t.urdf", "ft_sensor", "tool_tip", err);
  ASSERT_TRUE(d) << err;
  const auto& in = d->joints[2].inertial;
  EXPECT_NEAR(in.mass, 3.0, 1e-12);
  // Centre: (2 kg at x = 0.1, 1 kg at x = 0.3) -> x = 0.5/3.
  EXPECT_LT((in.com - Vec3(0.5 / 3, 0, 0)).norm(), 1e-12);
  // Box rotated 90 deg about z: ixx <-> iyy. Link: diag(0.01, 0.02, 0.02) at x = 0.1.
  const double d1 = 0.1 - 0.5 / 3, d2 = 0.3 - 0.5 / 3;
  const double shift = 2 * d1 * d1 + 1 * d2 * d2;
  EXPECT_NEAR(in.inertia(0, 0), 0.01 + 0.004, 1e-12);
  EXPECT_NEAR(in.inertia(1, 1), 0.02 + 0.001 + shift, 1e-12);
  EXPECT_NEAR(in.inertia(2, 2), 0.02 + 0.009 + shift, 1e-12);
  EXPECT_NEAR(in.inertia(0, 1), 0.0, 1e-12);
  // Joint 4's origin is now in link 3's frame: 0.3 along x, then the rotation, then 0.2 along z.
  EXPECT_LT((d->joints[3].origin.translation() - Vec3(0.3, 0, 0.2)).norm(), 1e-12);
  EXPECT_NEAR(d->joints[3].origin.linear()(1, 0), 1.0, 1e-12);
  // The merged link's visual is kept with its transform.
  ASSERT_EQ(d->joints[2].visuals.size(), 1u);
  EXPECT_LT((d->joints[2].visuals[0].origin.translation() - Vec3(0.3, 0, 0)).norm(), 1e-12);
  // The branch gave exactly the on-chain union.
  EXPECT_LT((in.inertia - branch_inertia).cwiseAbs().maxCoeff(), 1e-15);
}

TEST(UrdfLoader, MissingFile) {
  std::string err;
  EXPECT_FALSE(loadArm("/nonexistent/arm.urdf", "ft_sensor", "tool_tip", err));
  EXPECT_NE(err.find("/nonexistent/arm.urdf"), std::string::npos) << err;
  EXPECT_NE(err.find("found no file there"), std::string::npos) << err;
}

TEST(UrdfLoader, NotXml) {
  const std::string e = loadError("this is not xml <<<");
  EXPECT_NE(e.find("not a valid URDF"), std::string::npos) << e;
  const std::string e2 = loadError("<?xml version=\"1.0\"?><notrobot/>");
  EXPECT_NE(e2.find("not a valid URDF"), std::string::npos) << e2;
  EXPECT_NE(loadError("").find("not a valid URDF"), std::string::npos);
}

TEST(UrdfLoader, NoSensorFrame) {
  const std::string e = loadError(Arm{}.xml(), "wrist_ft");
  EXPECT_NE(e.find("sensor frame"), std::string::npos) << e;
  EXPECT_NE(e.find("wrist_ft"), std::string::npos) << e;
}

TEST(UrdfLoader, NoToolFrame) {
  const std::string e = loadError(Arm{}.xml(), "ft_sensor", "gripper");
  EXPECT_NE(e.find("'gripper'"), std::string::npos) << e;
}

TEST(UrdfLoader, FewerJointsLoadAndTheCountComesFromTheUrdf) {
  // 1 to 7 revolute joints: a joint made fixed leaves a five-joint arm.
  Arm a;
  a.joint_type[4] = "fixed";
  std::string err;
  const auto d = loadArmText(a.xml(), "five.urdf", "ft_sensor", "tool_tip", err);
  ASSERT_TRUE(d) << err;
  EXPECT_EQ(d->joints_count(), 5);
  // Every joint fixed: no moving joint at all, which no controller can use.
  Arm none;
  for (auto& t : none.joint_type) t = "fixed";
  const std::string e = loadError(none.xml());
  EXPECT_NE(e.find("found 0 revolute/continuous joints"), std::string::npos) << e;
  EXPECT_NE(e.find("allowed 1 to 7"), std::string::npos) << e;
  // A sensor frame before the last joint leaves a moving joint after it: refused.
  const std::string e2 = loadError(Arm{}.xml(), "link3");
  EXPECT_NE(e2.find("after the sensor frame 'link3'"), std::string::npos) << e2;
}

TEST(UrdfLoader, ContinuousJointAccepted) {
  Arm a;
  a.joint_type[5] = "continuous";
  std::string err;
  const auto d = loadArmText(a.xml(), "t.urdf", "ft_sensor", "tool_tip", err);
  ASSERT_TRUE(d) << err;
  EXPECT_TRUE(std::isinf(d->joints[5].upper));
}

TEST(UrdfLoader, PrismaticJoint) {
  Arm a;
  a.joint_type[2] = "prismatic";
  const std::string e = loadError(a.xml());
  EXPECT_NE(e.find("joint 'joint3'"), std::string::npos) << e;
  EXPECT_NE(e.find("found type prismatic"), std::string::npos) << e;
  EXPECT_NE(e.find("allowed revolute, continuous or fixed"), std::string::npos) << e;
}

TEST(UrdfLoader, MissingInertialOnMovingLink) {
  Arm a;
  a.link_inertial[3] = "<visual><geometry><sphere radius=\"0.1\"/></geometry></visual>";
  const std::string e = loadError(a.xml());
  EXPECT_NE(e.find("link 'link4'"), std::string::npos) << e;
  EXPECT_NE(e.find("no <inertial>"), std::string::npos) << e;
}

TEST(UrdfLoader, NonPositiveMass) {
  Arm a;
  a.link_inertial[1] =
      R"(<inertial><mass value="0"/><inertia ixx="0.01" ixy="0" ixz="0" iyy="0.01" iyz="0" izz="0.01"/></inertial>)";
  const std::string e = loadError(a.xml());
  EXPECT_NE(e.find("link 'link2'"), std::string::npos) << e;
  EXPECT_NE(e.find("found mass 0"), std::string::npos) << e;
  a.link_inertial[1] =
      R"(<inertial><mass value="-2"/><inertia ixx="0.01" ixy="0" ixz="0" iyy="0.01" iyz="0" izz="0.01"/></inertial>)";
  const std::string e2 = loadError(a.xml());
  EXPECT_NE(e2.find("mass -2"), std::string::npos) << e2;
}

TEST(UrdfLoader, NonFiniteNumbers) {
  // urdfdom logs "not a float" for nan and out-of-range numbers and carries on with the element
  // dropped; the loader refuses the file and quotes urdfdom's reason.
  Arm a;
  a.link_inertial[0] =
      R"(<inertial><mass value="nan"/><inertia ixx="0.01" ixy="0" ixz="0" iyy="0.01" iyz="0" izz="0.01"/></inertial>)";
  std::string e = loadError(a.xml());
  EXPECT_NE(e.find("mass [nan] is not a float"), std::string::npos) << e;
  Arm b;
  b.sensor_joint_origin = R"(<origin xyz="1e999 0 0"/>)";
  e = loadError(b.xml());
  EXPECT_NE(e.find("1e999"), std::string::npos) << e;
  Arm c;
  c.limit = R"(<limit lower="-3" upper="3" effort="inf" velocity="5"/>)";
  e = loadError(c.xml());
  EXPECT_TRUE(e.find("non-finite") != std::string::npos || e.find("inf") != std::string::npos) << e;
}

TEST(UrdfLoader, BadInertiaAndLimits) {
  Arm a;
  a.link_inertial[2] =
      R"(<inertial><mass value="1"/><inertia ixx="-0.01" ixy="0" ixz="0" iyy="0.01" iyz="0" izz="0.01"/></inertial>)";
  std::string e = loadError(a.xml());
  EXPECT_NE(e.find("link 'link3'"), std::string::npos) << e;
  EXPECT_NE(e.find("positive semi-definite"), std::string::npos) << e;
  Arm b;
  b.limit = R"(<limit lower="-3" upper="3" effort="0" velocity="5"/>)";
  e = loadError(b.xml());
  EXPECT_NE(e.find("joint 'joint1' <limit>"), std::string::npos) << e;
  EXPECT_NE(e.find("effort > 0"), std::string::npos) << e;
}

TEST(UrdfLoader, ToolFrameNotAfterSensor) {
  // Tool frame before the sensor on the chain.
  std::string e = loadError(Arm{}.xml(), "ft_sensor", "link5");
  EXPECT_NE(e.find("tool frame 'link5'"), std::string::npos) << e;
  EXPECT_NE(e.find("before the sensor frame"), std::string::npos) << e;
}

// Issue 21: one link named as both frames (a flange-mounted sensor with the tool point at the
// flange) was refused, although the same choice made by default (a KUKA iiwa as it comes) was
// accepted. Named, it loads as the default does: the tool point at the sensor frame, everything
// beyond lumped into the arm side, and a contact tip added.
TEST(UrdfLoader, ToolFrameAtTheSensorFrameWhenNamed) {
  std::string err;
  const auto d = loadArmText(Arm{}.xml(), "flange.urdf", "ft_sensor", "ft_sensor", err);
  ASSERT_TRUE(d) << err;
  EXPECT_EQ(d->tool_frame, "ft_sensor");
  // The tool point is the sensor frame's origin (to rounding of the identity transform).
  EXPECT_LT(d->sensor_to_tool.translation().norm(), 1e-12);
  const bool tip = std::any_of(d->notices.begin(), d->notices.end(), [](const std::string& n) {
    return n.find("contact tip") != std::string::npos;
  });
  EXPECT_TRUE(tip);
}

TEST(UrdfLoader, MovingJointAfterSensor) {
  std::string x = Arm{}.xml();
  const std::string from = R"(name="tool_joint" type="fixed")";
  x.replace(x.find(from), from.size(), R"(name="tool_joint" type="revolute")");
  x.replace(x.find(R"(<child link="tool"/>)"), std::string(R"(<child link="tool"/>)").size(),
            R"(<child link="tool"/><limit lower="-1" upper="1" effort="5" velocity="1"/>)");
  const std::string e = loadError(x);
  EXPECT_NE(e.find("joint 'tool_joint'"), std::string::npos) << e;
  EXPECT_NE(e.find("after the sensor frame"), std::string::npos) << e;
}

TEST(UrdfLoader, NoToolCollisionAddsAContactTipAtTheToolFrame) {
  Arm a;
  a.tool_collision = "";
  std::string err;
  forcelab::app::ArmRequest req{"ft_sensor", "tool_tip", 0.01};
  auto d = loadArmText(a.xml(), "t.urdf", req, err);
  ASSERT_TRUE(d) << err;
  // A 1 cm sphere whose far point along the tool frame's z axis is the tool point (the sensor
  // frame here; the tool frame is 0.1 m along its z, unrotated).
  ASSERT_EQ(d->tool_collision.kind, forcelab::control::Shape::Kind::kSphere);
  EXPECT_NEAR(d->tool_collision.size.x(), 0.01, 1e-15);
  EXPECT_LT((d->tool_collision.origin.translation() - Vec3(0, 0, 0.09)).norm(), 1e-12);
  // Its mass, an aluminium ball (2700 kg/m^3 x 4/3 pi r^3 = 11.3 g), joins the end effector, so
  // the model and the simulator both carry it.
  const double m_tip = 2700 * 4.0 / 3.0 * 3.141592653589793 * 1e-6;
  EXPECT_NEAR(d->tool.mass, 0.5 + m_tip, 1e-12);
  EXPECT_LT(
      (d->tool.com - (0.5 * Vec3(0, 0, 0.04) + m_tip * Vec3(0, 0, 0.09)) / (0.5 + m_tip)).norm(),
      1e-12);
  ASSERT_EQ(d->notices.size(), 1u);
  EXPECT_NE(d->notices[0].find("added a sphere of radius 10 mm"), std::string::npos)
      << d->notices[0];
  EXPECT_NE(d->notices[0].find("arm.tip_radius"), std::string::npos) << d->notices[0];
  EXPECT_EQ(d->notices[0].find('\n'), std::string::npos);
  // The radius comes from the request (arm.tip_radius).
  req.tip_radius = 0.02;
  d = loadArmText(a.xml(), "t.urdf", req, err);
  ASSERT_TRUE(d) << err;
  EXPECT_NEAR(d->tool_collision.size.x(), 0.02, 1e-15);
  EXPECT_LT((d->tool_collision.origin.translation() - Vec3(0, 0, 0.08)).norm(), 1e-12);
}

TEST(UrdfLoader, UnnamedSensorFrameIsTheLastLink) {
  // No frame named and no link called ft_sensor: the sensor is at the last link's frame, and
  // everything after it (the renamed plate, the tool) is the end effector.
  std::string x = Arm{}.xml();
  for (std::size_t at; (at = x.find("ft_sensor")) != std::string::npos;)
    x.replace(at, std::string("ft_sensor").size(), "wrist_plate");
  std::string err;
  const auto d = loadArmText(x, "t.urdf", forcelab::app::ArmRequest{}, err);
  ASSERT_TRUE(d) << err;
  EXPECT_EQ(d->sensor_frame, "link6");
  EXPECT_EQ(d->tool_frame, "tool_tip");  // the URDF has one
  EXPECT_LT((d->link6_to_sensor.matrix() - Iso3::Identity().matrix()).norm(), 1e-15);
  // The tool point: 0.1 m along x, rotated (the plate's rpy), then 0.1 m along the tool's z.
  EXPECT_LT((d->sensor_to_tool.translation() - Vec3(0.2, 0, 0)).norm(), 1e-12);
  EXPECT_NEAR(d->tool.mass, 0.5, 1e-12);
  ASSERT_EQ(d->notices.size(), 1u);
  EXPECT_NE(d->notices[0].find("the last link's frame, 'link6'"), std::string::npos)
      << d->notices[0];
  // Named explicitly, a missing frame stays an error (NoSensorFrame).
}

TEST(UrdfLoader, UnnamedToolFrameIsTheEndOfTheChain) {
  std::string x = Arm{}.xml();
  for (std::size_t at; (at = x.find("tool_tip")) != std::string::npos;)
    x.replace(at, std::string("tool_tip").size(), "tcp");
  std::string err;
  auto d = loadArmText(x, "t.urdf", forcelab::app::ArmRequest{}, err);
  ASSERT_TRUE(d) << err;
  EXPECT_EQ(d->tool_frame, "tcp");
  EXPECT_EQ(d->sensor_frame, "ft_sensor");
  ASSERT_EQ(d->notices.size(), 1u);
  EXPECT_NE(d->notices[0].find("end of the chain, link 'tcp'"), std::string::npos) << d->notices[0];
  // Two fixed children after the last joint: the chain ends at the link that has them.
  Arm two;
  two.extra = R"(<joint name="ee_joint" type="fixed"><parent link="tool"/>
    <child link="ee_link"/><origin xyz="0 0 0.05"/></joint><link name="ee_link"/>)";
  x = two.xml();
  for (std::size_t at; (at = x.find("tool_tip")) != std::string::npos;)
    x.replace(at, std::string("tool_tip").size(), "tcp");
  d = loadArmText(x, "t.urdf", forcelab::app::ArmRequest{}, err);
  ASSERT_TRUE(d) << err;
  EXPECT_EQ(d->tool_frame, "tool");
  // Two chains with as many revolute joints: which one is the arm needs a name, and the message
  // says so.
  const std::string link_body = R"(<inertial><mass value="1"/><inertia ixx="0.01" ixy="0"
    ixz="0" iyy="0.01" iyz="0" izz="0.01"/></inertial>)";
  const std::string twin = R"(<?xml version="1.0"?><robot name="twin"><link name="base_link"/>
    <joint name="a1" type="revolute"><parent link="base_link"/><child link="arm_a"/>
    <axis xyz="0 0 1"/><limit lower="-1" upper="1" effort="5" velocity="1"/></joint>
    <joint name="b1" type="revolute"><parent link="base_link"/><child link="arm_b"/>
    <axis xyz="0 0 1"/><limit lower="-1" upper="1" effort="5" velocity="1"/></joint>
    <link name="arm_a">)" + link_body +
                           R"(</link><link name="arm_b">)" + link_body + "</link></robot>";
  err.clear();
  EXPECT_FALSE(loadArmText(twin, "bad.urdf", forcelab::app::ArmRequest{}, err));
  EXPECT_NE(err.find("found 2 branches of 1 revolute joints ('arm_a', 'arm_b')"), std::string::npos)
      << err;
  EXPECT_NE(err.find("arm.tool_frame"), std::string::npos) << err;
  // Naming one resolves it (the other is a moving side branch, held and lumped into the base).
  const auto named = loadArmText(twin, "t.urdf", forcelab::app::ArmRequest{"", "arm_a"}, err);
  ASSERT_TRUE(named) << err;
  EXPECT_EQ(named->joints_count(), 1);
}

TEST(UrdfLoader, MovingSideBranchIsHeldAtItsZeroAndLumped) {
  // A finger on a prismatic joint off the tool (a gripper): held fixed at its URDF zero, its
  // link lumped into the end effector, and one notice naming the joint.
  Arm a;
  a.extra = R"(<joint name="finger_joint" type="prismatic"><parent link="tool"/>
    <child link="finger"/><origin xyz="0.02 0 0.06"/><axis xyz="1 0 0"/>
    <limit lower="0" upper="0.04" effort="20" velocity="0.2"/></joint>
    <link name="finger"><inertial><origin xyz="0 0 0.01"/><mass value="0.1"/>
    <inertia ixx="0.00001" ixy="0" ixz="0" iyy="0.00001" iyz="0" izz="0.00001"/></inertial>
    </link>)";
  std::string err;
  const auto d = loadArmText(a.xml(), "t.urdf", "ft_sensor", "tool_tip", err);
  ASSERT_TRUE(d) << err;
  EXPECT_EQ(d->joints_count(), 6);  // the finger is not a joint of the arm
  EXPECT_NEAR(d->tool.mass, 0.6, 1e-12);
  const Vec3 com = (0.5 * Vec3(0, 0, 0.04) + 0.1 * Vec3(0.02, 0, 0.07)) / 0.6;
  EXPECT_LT((d->tool.com - com).norm(), 1e-12);
  ASSERT_EQ(d->notices.size(), 1u);
  EXPECT_NE(d->notices[0].find("'finger_joint'"), std::string::npos) << d->notices[0];
  EXPECT_NE(d->notices[0].find("held fixed at their URDF zero"), std::string::npos)
      << d->notices[0];
}

TEST(UrdfLoader, MeshesAreCountedOnceAndDrawnAsCapsules) {
  Arm a;
  a.link_inertial[1] = R"(<inertial><origin xyz="0.1 0 0"/><mass value="2"/>
    <inertia ixx="0.01" ixy="0" ixz="0" iyy="0.02" iyz="0" izz="0.02"/></inertial>
    <visual><geometry><mesh filename="package://some_robot/meshes/link2.dae"/></geometry></visual>
    <collision><geometry><mesh filename="package://some_robot/meshes/link2.stl"/></geometry>
    </collision>)";
  a.link_inertial[3] = R"(<inertial><origin xyz="0.1 0 0"/><mass value="2"/>
    <inertia ixx="0.01" ixy="0" ixz="0" iyy="0.02" iyz="0" izz="0.02"/></inertial>
    <visual><geometry><mesh filename="meshes/link4.stl"/></geometry></visual>)";
  std::string err;
  const auto d = loadArmText(a.xml(), "/nonexistent/t.urdf", "ft_sensor", "tool_tip", err);
  ASSERT_TRUE(d) << err;
  EXPECT_TRUE(d->joints[1].capsule);
  EXPECT_TRUE(d->joints[3].capsule);
  EXPECT_FALSE(d->joints[0].capsule);
  EXPECT_FALSE(d->base_capsule);
  ASSERT_EQ(d->notices.size(), 1u);
  EXPECT_NE(d->notices[0].find("2 mesh visual(s) not found (first: "
                               "'package://some_robot/meshes/link2.dae')"),
            std::string::npos)
      << d->notices[0];
  EXPECT_NE(d->notices[0].find("capsules between the joint origins"), std::string::npos);
  // A mesh file that exists next to the URDF is found (and still not drawn).
  namespace fs = std::filesystem;
  const fs::path dir = fs::temp_directory_path() / "forcelab_test_meshes";
  fs::create_directories(dir / "meshes");
  std::ofstream(dir / "meshes" / "link4.stl") << "solid x\nendsolid x\n";
  const auto d2 = loadArmText(a.xml(), (dir / "t.urdf").string(), "ft_sensor", "tool_tip", err);
  ASSERT_TRUE(d2) << err;
  ASSERT_EQ(d2->notices.size(), 1u);
  EXPECT_NE(d2->notices[0].find("1 mesh visual(s) not found"), std::string::npos) << d2->notices[0];
  EXPECT_NE(d2->notices[0].find("1 mesh visual(s) found but not drawn"), std::string::npos)
      << d2->notices[0];
  fs::remove_all(dir);
}

TEST(UrdfLoader, FromTempFile) {
  namespace fs = std::filesystem;
  const fs::path dir = fs::temp_directory_path() / "forcelab_test_urdf";
  fs::create_directories(dir);
  Arm a;
  a.joint_type[0] = "floating";
  const fs::path p = dir / "floating.urdf";
  std::ofstream(p) << a.xml();
  std::string err;
  EXPECT_FALSE(loadArm(p.string(), "ft_sensor", "tool_tip", err));
  EXPECT_EQ(err.rfind(p.string() + ": ", 0), 0u) << err;
  EXPECT_NE(err.find("joint 'joint1'"), std::string::npos) << err;
  EXPECT_NE(err.find("floating"), std::string::npos) << err;
  fs::remove_all(dir);
}

// The issue's file: 50,000 nested elements overflowed TinyXML's recursive parser (exit 139). The
// depth is checked on the text before urdfdom sees it, through the file path and the text path.
TEST(UrdfLoader, DeeplyNestedXmlRefusedBeforeParsing) {
  std::string deep = "<robot name=\"r\">";
  for (int i = 0; i < 50000; ++i) deep += "<a>";
  for (int i = 0; i < 50000; ++i) deep += "</a>";
  deep += "</robot>";
  const std::string e = loadError(deep);
  EXPECT_NE(e.find("found XML elements nested more than 32 deep"), std::string::npos) << e;
  EXPECT_NE(e.find("; allowed at most 32"), std::string::npos) << e;
  namespace fs = std::filesystem;
  const fs::path p = fs::temp_directory_path() / ("forcelab_deep_" + std::to_string(::getpid()));
  std::ofstream(p) << deep;
  std::string err;
  EXPECT_FALSE(loadArm(p.string(), "ft_sensor", "tool_tip", err));
  EXPECT_EQ(err.rfind(p.string() + ": found XML elements nested", 0), 0u) << err;
  fs::remove(p);
  // Exactly at the limit is fine for the check (urdfdom then says it is not a robot).
  std::string at_limit = "<robot name=\"r\">";
  for (int i = 0; i < 31; ++i) at_limit += "<a>";
  for (int i = 0; i < 31; ++i) at_limit += "</a>";
  at_limit += "</robot>";
  EXPECT_EQ(forcelab::app::cfg::xmlNestingDepth(at_limit, 32), 32);
  EXPECT_EQ(loadError(at_limit).find("nested"), std::string::npos);
}

/// `n` fixed links of 0.1 kg in a chain hanging off `parent`, as URDF text.
std::string fixedChain(const std::string& parent, int n) {
  std::string s;
  std::string p = parent;
  for (int i = 0; i < n; ++i) {
    const std::string l = "bracket" + std::to_string(i);
    s += "<joint name=\"bj" + std::to_string(i) + "\" type=\"fixed\"><parent link=\"" + p +
         "\"/><child link=\"" + l + "\"/><origin xyz=\"0 0.001 0\"/></joint><link name=\"" + l +
         "\"><inertial><mass value=\"0.1\"/><inertia ixx=\"1e-5\" ixy=\"0\" ixz=\"0\" "
         "iyy=\"1e-5\" iyz=\"0\" izz=\"1e-5\"/></inertial></link>\n";
    p = l;
  }
  return s;
}

// Issue 21: the Panda with 30,000 fixed links on a side branch overflowed the stack in the
// loader's recursive lumping, and 150,000 links on the base chain (16.7 MB, under the size limit)
// overflowed it inside urdfdom, whose links free their children recursively. The link count is
// bounded before urdfdom parses anything, and the lumping walks with a stack of its own: a side
// branch of 1,000 fixed links (under the bound) is lumped whole, its 100 kg on link 3.
TEST(UrdfLoader, LinkCountIsBoundedBeforeParsingAndBranchesLumpWithoutRecursion) {
  Arm a;
  a.extra = fixedChain("link3", kMaxUrdfLinks + 1);
  std::string e = loadError(a.xml());
  EXPECT_NE(e.find("found " + std::to_string(kMaxUrdfLinks + 1 + 10) + " <link> elements"),
            std::string::npos)
      << e;
  EXPECT_NE(e.find("allowed at most " + std::to_string(kMaxUrdfLinks)), std::string::npos) << e;
  // The issue's 150,000-link file, refused at once.
  Arm b;
  b.extra = fixedChain("base_link", 150000);
  ASSERT_GT(b.xml().size(), 10u << 20);
  e = loadError(b.xml());
  EXPECT_NE(e.find("<link> elements"), std::string::npos) << e;

  std::string err;
  const auto plain = loadArmText(Arm{}.xml(), "plain.urdf", "ft_sensor", "tool_tip", err);
  ASSERT_TRUE(plain) << err;
  Arm c;
  c.extra = fixedChain("link3", 1000);
  const auto d = loadArmText(c.xml(), "branch.urdf", "ft_sensor", "tool_tip", err);
  ASSERT_TRUE(d) << err;
  // 1000 x 0.1 kg, summed in double: exact to rounding (1e-9 kg of 100 kg).
  EXPECT_NEAR(d->joints[2].inertial.mass - plain->joints[2].inertial.mass, 100.0, 1e-9);
  EXPECT_EQ(d->joints[3].inertial.mass, plain->joints[3].inertial.mass);
}

// Issue 21: a UTF-16 URDF was refused as "nested more than 32 deep" (the byte scan saw no tags),
// and a second <robot> element was accepted (urdfdom reads the first and drops the rest).
TEST(UrdfLoader, Utf16AndASecondRobotAreRefusedByName) {
  const std::string x = Arm{}.xml();
  std::string utf16 = "\xFF\xFE";
  for (char ch : x) {
    utf16 += ch;
    utf16 += '\0';
  }
  std::string e = loadError(utf16);
  EXPECT_NE(e.find("found UTF-16 text"), std::string::npos) << e;
  EXPECT_NE(e.find("allowed a URDF in UTF-8"), std::string::npos) << e;
  e = loadError(x + "<robot name=\"second\"><link name=\"a\"/></robot>\n");
  EXPECT_NE(e.find("found 2 elements at the top level (<robot> and more); allowed one <robot>"),
            std::string::npos)
      << e;
  // A UTF-8 byte-order mark is UTF-8: accepted.
  {
    std::string err;
    EXPECT_TRUE(loadArmText("\xEF\xBB\xBF" + x, "bom.urdf", "ft_sensor", "tool_tip", err)) << err;
  }
}

TEST(UrdfLoader, XmlDepthSkipsCommentsQuotesAndSelfClosingTags) {
  using forcelab::app::cfg::xmlNestingDepth;
  EXPECT_EQ(
      xmlNestingDepth("<?xml version=\"1.0\"?><!-- <a><b><c> --><r><x/><y a=\"<b>\"/></r>", 99), 1);
  EXPECT_EQ(xmlNestingDepth("<r><![CDATA[<a><b><c>]]><s><t></t></s></r>", 99), 3);
  EXPECT_EQ(xmlNestingDepth("<r a='>'><s b=\"/>\"><t/></s></r>", 99), 2);
  // An unclosed start tag or comment swallows the rest: no element counted inside it.
  EXPECT_EQ(xmlNestingDepth("<r><!-- <a><b>", 99), 1);
  // The shipped arm is shallow.
  std::ifstream f(assetDir() + "/arms/ddarm2.urdf");
  const std::string text((std::istreambuf_iterator<char>(f)), std::istreambuf_iterator<char>());
  const int d = xmlNestingDepth(text, 99);
  EXPECT_GE(d, 4);
  EXPECT_LE(d, 6);
}

// urdfdom links children to parents without checking that the result is a tree; the loader does,
// for the whole file (a loop off the chain used to be accepted and ignored).
TEST(UrdfLoader, JointWhoseParentIsItsChildIsRefused) {
  const std::string inertial =
      R"(<inertial><mass value="1"/><inertia ixx="0.01" ixy="0" ixz="0" iyy="0.01" iyz="0" izz="0.01"/></inertial>)";
  Arm self;
  self.extra = "<link name=\"x\">" + inertial +
               "</link><joint name=\"jx\" type=\"fixed\"><parent link=\"x\"/><child "
               "link=\"x\"/></joint>\n";
  std::string e = loadError(self.xml());
  EXPECT_NE(e.find("bad.urdf: joint 'jx': found link 'x' as both its parent and its child"),
            std::string::npos)
      << e;
  // Two joints, each one's parent the other's child: a loop of two links off the chain.
  Arm two;
  two.extra = "<link name=\"x\">" + inertial + "</link><link name=\"y\">" + inertial +
              "</link><joint name=\"jx\" type=\"fixed\"><parent link=\"x\"/><child "
              "link=\"y\"/></joint><joint name=\"jy\" type=\"fixed\"><parent link=\"y\"/>"
              "<child link=\"x\"/></joint>\n";
  e = loadError(two.xml());
  EXPECT_NE(e.find("closes a loop"), std::string::npos) << e;
  EXPECT_NE(e.find("allowed a tree"), std::string::npos) << e;
  // A loop through the chain itself: the tool tip made the parent of link3 (link3 then has two
  // parent joints, which urdfdom resolves by keeping the last).
  Arm chain;
  chain.extra =
      "<joint name=\"jz\" type=\"fixed\"><parent link=\"tool_tip\"/><child "
      "link=\"link3\"/></joint>\n";
  e = loadError(chain.xml());
  EXPECT_NE(e.find("link 'link3': found it the child of two joints ('joint3' and 'jz')"),
            std::string::npos)
      << e;
}

// Every file forcelab reads goes through readConfigFile: a FIFO, a device or a folder is refused
// at once (never opened, so never blocking), an oversized file before it is read.
TEST(UrdfLoader, SpecialFilesRefusedWithoutBlocking) {
  namespace fs = std::filesystem;
  const fs::path dir =
      fs::temp_directory_path() / ("forcelab_special_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  const std::string fifo = (dir / "arm.urdf").string();
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
  std::string err;
  EXPECT_FALSE(loadArm(fifo, "ft_sensor", "tool_tip", err));
  EXPECT_EQ(err, fifo + ": found a FIFO; allowed a regular URDF file");
  EXPECT_FALSE(loadArm("/dev/zero", "ft_sensor", "tool_tip", err));
  EXPECT_EQ(err, "/dev/zero: found a character device; allowed a regular URDF file");
  EXPECT_FALSE(loadArm(dir.string(), "ft_sensor", "tool_tip", err));
  EXPECT_EQ(err, dir.string() + ": found a folder; allowed a regular URDF file");
  const std::string big = (dir / "big.urdf").string();
  {
    std::ofstream f(big);
    f << Arm{}.xml() << std::string(forcelab::app::kMaxUrdfBytes, ' ');
  }
  EXPECT_FALSE(loadArm(big, "ft_sensor", "tool_tip", err));
  EXPECT_NE(err.find("; allowed a URDF file of at most 16777216 bytes"), std::string::npos) << err;
  fs::remove_all(dir);
}

// Every message of the loader has the form "FILE: [WHERE: ]found ...; allowed ...". A sample of
// one failure per check class (the file, the XML, urdfdom, the tree, the chain, the numbers).
TEST(UrdfLoader, EveryMessageSaysWhatWasFoundAndWhatIsAllowed) {
  std::vector<std::string> errors;
  auto add = [&](const std::string& xml, const std::string& sensor = "ft_sensor",
                 const std::string& tool = "tool_tip") {
    errors.push_back(loadError(xml, sensor, tool));
  };
  std::string err;
  EXPECT_FALSE(loadArm("/nonexistent/arm.urdf", "ft_sensor", "tool_tip", err));
  errors.push_back(err);
  add("this is not xml <<<");
  add("<robot name='r'>" + std::string(100, '<') + "</robot>");
  Arm nan;
  nan.link_inertial[0] =
      R"(<inertial><mass value="nan"/><inertia ixx="0.01" ixy="0" ixz="0" iyy="0.01" iyz="0" izz="0.01"/></inertial>)";
  add(nan.xml());
  add(Arm{}.xml(), "wrist_ft");
  add(Arm{}.xml(), "ft_sensor", "gripper");
  add(Arm{}.xml(), "ft_sensor", "link5");
  add(Arm{}.xml(), "link3");
  add(Arm{}.xml() + "<robot name=\"second\"/>");
  Arm prismatic;
  prismatic.joint_type[2] = "prismatic";
  add(prismatic.xml());
  Arm none;
  for (auto& t : none.joint_type) t = "fixed";
  add(none.xml());
  Arm no_inertial;
  no_inertial.link_inertial[3] = "<visual><geometry><sphere radius=\"0.1\"/></geometry></visual>";
  add(no_inertial.xml());
  Arm effort;
  effort.limit = R"(<limit lower="-3" upper="3" effort="0" velocity="5"/>)";
  add(effort.xml());
  Arm order;
  order.limit = R"(<limit lower="3" upper="-3" effort="5" velocity="5"/>)";
  add(order.xml());
  Arm psd;
  psd.link_inertial[2] =
      R"(<inertial><mass value="1"/><inertia ixx="-0.01" ixy="0" ixz="0" iyy="0.01" iyz="0" izz="0.01"/></inertial>)";
  add(psd.xml());
  Arm loop;
  loop.extra =
      "<joint name=\"jz\" type=\"fixed\"><parent link=\"tool_tip\"/><child "
      "link=\"link3\"/></joint>\n";
  add(loop.xml());
  const std::regex form(R"(^(/nonexistent/arm\.urdf|bad\.urdf): ([^:]+: )?found .+; allowed .+$)");
  for (const auto& e : errors) EXPECT_TRUE(std::regex_match(e, form)) << e;
  EXPECT_EQ(errors.size(), 16u);
}

}  // namespace
