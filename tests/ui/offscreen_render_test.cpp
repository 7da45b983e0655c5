// Renders frames of the DD Arm II through OSMesa (the headless --screenshot path) and checks the
// pixels: each link is drawn where its pose (forward kinematics) puts it, the plots are drawn,
// the PNG decodes to the same image.
#include <gtest/gtest.h>
#include <stb_image.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <numbers>
#include <set>
#include <utility>

#include "app/input/mapping.hpp"
#include "common/ddarm_fixture.hpp"
#include "control/model/arm_model.hpp"
#include "control/strategies/strategy.hpp"
#include "ui/commands.hpp"
#include "ui/offscreen.hpp"
#include "ui/panels.hpp"
#include "ui/widgets.hpp"
#include "ui_fixture.hpp"

namespace forcelab::ui {
namespace {

using namespace test;  // NOLINT: the shared fixture

bool colourNear(const OffscreenRenderer& off, const Eigen::Vector2d& px,
                const std::array<float, 4>& c, int r = 3) {
  return test::colourNear(off.pixels(), off.width(), off.height(), px, c, r);
}

class OffscreenRender : public ::testing::Test {
 protected:
  void SetUp() override {
    std::string err;
    ASSERT_TRUE(off.init(1280, 800, err)) << err;
  }
  OffscreenRenderer off;
  World world;
};

TEST_F(OffscreenRender, ContextIsCoreProfile33OrLater) {
  const std::string d = off.describe();
  EXPECT_NE(d.find("Core Profile"), std::string::npos) << d;
}

TEST_F(OffscreenRender, EachLinkIsWhereItsPoseSays) {
  const Vec6 q0 = testing::ddArmQ0();
  UiModel m = modelWithHistory(600);
  UiRequests req;
  std::string err;
  ASSERT_TRUE(off.render(world.scene, world.snapshot(q0), m, req, err)) << err;
  const Snapshot snap = world.snapshot(q0);
  const SceneRenderer& sr = off.frame().scene();

  struct Probe {
    int link;
    Vec3 local;  // a point on the link's visual, link frame: the box centre (the face in front
                 // of it along the view ray is the same box unless something occludes it)
    std::array<float, 4> colour;
  };
  const Probe probes[] = {
      {1, {0.3, 0, 0}, kRed}, {2, {0.25, 0, 0}, kGreen}, {0, {0, 0, 0.1}, kBlue}};
  for (const Probe& p : probes) {
    Eigen::Vector2d px;
    const Vec3 w = snap.link_pose[static_cast<size_t>(p.link)] * p.local;
    ASSERT_TRUE(sr.project(w, px)) << "link " << p.link + 1 << " point outside the view";
    EXPECT_TRUE(colourNear(off, px, p.colour))
        << "link " << p.link + 1 << " colour not found at pixel (" << px.x() << ", " << px.y()
        << ")";
    // The other links' colours are not there: the check discriminates.
    for (const Probe& o : probes) {
      if (o.link != p.link) {
        EXPECT_FALSE(colourNear(off, px, o.colour, 1)) << p.link << o.link;
      }
    }
  }
  // Far above the arm there is only background: no link colour.
  Eigen::Vector2d sky;
  ASSERT_TRUE(sr.project(Vec3(0.4, 0, 1.25), sky));
  for (const Probe& p : probes) EXPECT_FALSE(colourNear(off, sky, p.colour));
}

// A link whose URDF visual is a mesh (ArmDescription's capsule flag: forcelab draws no meshes) is
// drawn as a capsule from its joint to the next, in the palette's colour for the link, beside any
// primitive visuals it has. Here the forearm keeps only a small green ball, 0.1 m along it and
// 0.1 m off its axis towards the camera: the capsule (radius 0.046 m on link 3) cannot hide it,
// since every point between the ball and the eye is farther than 0.1 m from the axis, and the
// ball (0.03 m, 0.25 m along the link from the probe) does not cover the probe. With the flag the
// probe at 0.35 m along the axis shows the capsule's colour; without it, nothing of that colour
// is there (the probe discriminates), and the ball is drawn both times.
TEST_F(OffscreenRender, MeshLinksAreCapsulesBetweenTheJointOrigins) {
  const Vec6 q0 = testing::ddArmQ0();
  const Snapshot snap = world.snapshot(q0);
  const Iso3& T = snap.link_pose[2];
  // The camera is the renderer's default: the same before and after the first render.
  const Vec3 eye = off.frame().scene().camera().eye();
  const Vec3 axis = T.linear() * Vec3::UnitX();
  Vec3 to_eye = eye - T * Vec3(0.1, 0, 0);
  to_eye -= axis * axis.dot(to_eye);
  const Vec3 ball_w = T * Vec3(0.1, 0, 0) + 0.1 * to_eye.normalized();
  Shape ball;
  ball.kind = Shape::Kind::kSphere;
  ball.size = Vec3(0.03, 0, 0);
  ball.origin.translation() = T.inverse() * ball_w;
  ball.rgba = kGreen;
  auto& forearm = world.model.desc.joints[2];
  forearm.visuals = {ball};
  UiModel m = modelWithHistory(10);
  UiRequests req;
  std::string err;
  const Vec3 probe = T * Vec3(0.35, 0, 0);
  for (const bool capsule : {true, false}) {
    forearm.capsule = capsule;
    ASSERT_TRUE(off.render(world.scene, snap, m, req, err)) << err;
    const SceneRenderer& sr = off.frame().scene();
    Eigen::Vector2d px, pb;
    ASSERT_TRUE(sr.project(probe, px));
    ASSERT_TRUE(sr.project(ball_w, pb));
    EXPECT_EQ(colourNear(off, px, defaultLinkColour(2)), capsule) << "capsule " << capsule;
    EXPECT_TRUE(colourNear(off, pb, kGreen)) << "the primitive visual, capsule " << capsule;
  }
}

// A seven-joint arm: the DD Arm II with a seventh joint on the wrist (rolling about the tool
// axis, 0.1 m past the wrist centre, the sensor 0.12 m beyond it) and no visuals, so every link is
// a capsule in its palette colour. The seventh link's capsule shows its own colour (the palette
// has one per joint; before, link 7 took link 6's) and not link 6's.
TEST_F(OffscreenRender, SevenJointArmDrawsItsSeventhLink) {
  control::ArmDescription desc = testing::ddArmDescription();
  control::JointDesc j7 = desc.joints[5];
  j7.name = "joint7";
  j7.child_link = "link7";
  j7.origin = Iso3::Identity();
  j7.origin.translation() = Vec3(0.1, 0, 0);
  j7.axis = Vec3::UnitX();
  j7.inertial.com = Vec3(0.05, 0, 0);
  desc.joints.push_back(j7);
  desc.link6_to_sensor.translation() = Vec3(0.12, 0, 0);
  const control::ArmModel model = control::buildModel(desc);
  ASSERT_EQ(model.desc.joints_count(), 7);
  control::VecJ q(7);
  q << testing::ddArmQ0(), 0.4;
  control::ArmData d = control::makeData(model);
  control::forwardKinematics(model, d, q);
  Snapshot snap = world.snapshot(testing::ddArmQ0());
  snap.link_pose = d.link_pose;
  snap.sensor_pose = d.sensor_pose;
  snap.tool_pose = d.tool_pose;
  Scene scene = world.scene;
  scene.arm = &model.desc;
  UiModel m = modelWithHistory(10);
  UiRequests req;
  std::string err;
  ASSERT_TRUE(off.render(scene, snap, m, req, err)) << err;
  const SceneRenderer& sr = off.frame().scene();
  Eigen::Vector2d px;
  ASSERT_TRUE(sr.project(d.link_pose[6] * Vec3(0.06, 0, 0), px));
  EXPECT_TRUE(colourNear(off, px, defaultLinkColour(6)));
  EXPECT_FALSE(colourNear(off, px, defaultLinkColour(5), 1));
}

TEST_F(OffscreenRender, LinksFollowThePose) {
  // Turn the waist by 0.9 rad: the forearm's colour moves to where the new pose projects it and
  // leaves the old place.
  const Vec6 q0 = testing::ddArmQ0();
  Vec6 q1 = q0;
  q1[0] += 0.9;
  UiModel m = modelWithHistory(10);
  m.layout.plot_fraction = 0.35f;  // the "3-D view large" layout: this test is about the view
  UiRequests req;
  std::string err;
  const Vec3 local(0.25, 0, 0);
  ASSERT_TRUE(off.render(world.scene, world.snapshot(q0), m, req, err)) << err;
  Eigen::Vector2d p0, p1;
  ASSERT_TRUE(off.frame().scene().project(world.snapshot(q0).link_pose[2] * local, p0));
  ASSERT_TRUE(off.frame().scene().project(world.snapshot(q1).link_pose[2] * local, p1));
  ASSERT_GT((p1 - p0).norm(), 40.0) << "the poses must project apart for the test to mean much";
  EXPECT_TRUE(colourNear(off, p0, kGreen));
  ASSERT_TRUE(off.render(world.scene, world.snapshot(q1), m, req, err)) << err;
  EXPECT_TRUE(colourNear(off, p1, kGreen));
  EXPECT_FALSE(colourNear(off, p0, kGreen));
}

TEST_F(OffscreenRender, ForceArrowsEndAtTheContact) {
  // 10 N measured, 12 N reference, pushing into the table (task +z = world -z): the arrows end at
  // the contact point and rise from it by force_scale * |f| (0.2 m and 0.24 m), the head taking
  // the last 35 % (7 cm, 8.4 cm). A point 11 cm above the contact is on both shafts; the
  // reference stands 3 cm to the camera's right of the measured one.
  const Vec6 q0 = testing::ddArmQ0();
  UiModel m = modelWithHistory(10);
  UiRequests req;
  std::string err;
  Snapshot snap = world.snapshot(q0);
  ASSERT_TRUE(off.render(world.scene, snap, m, req, err)) << err;
  const SceneRenderer& sr = off.frame().scene();
  const Vec3 on_shaft = snap.contact_point + Vec3(0, 0, 0.11);
  Eigen::Vector2d px;
  ASSERT_TRUE(sr.project(on_shaft, px));
  EXPECT_TRUE(colourNear(off, px, SceneStyle{}.measured_rgba, 1));
  const Vec3 right = sr.camera().view().block<1, 3>(0, 0).transpose();
  Eigen::Vector2d pr;
  ASSERT_TRUE(sr.project(on_shaft + right * 0.03, pr));
  EXPECT_TRUE(colourNear(off, pr, SceneStyle{}.reference_rgba, 1));
  // Without force there is no arrow: the measured colour is gone from there.
  snap.f_m.setZero();
  snap.f_c.setZero();
  ASSERT_TRUE(off.render(world.scene, snap, m, req, err)) << err;
  EXPECT_FALSE(colourNear(off, px, SceneStyle{}.measured_rgba, 1));
  EXPECT_FALSE(colourNear(off, pr, SceneStyle{}.reference_rgba, 1));
}

/// Pixels within the right half of a plot's data area (the legend sits at the left) whose colour
/// is within 60 (Euclidean, 0-255) of `col`: anti-aliased 1.5 px lines keep their centre pixels
/// close to the series colour; the dark plot background is > 200 away from every series colour.
int seriesPixels(const OffscreenRenderer& off, const PlotFrame& f, ImU32 col) {
  const double r = (col >> IM_COL32_R_SHIFT) & 0xFF, g = (col >> IM_COL32_G_SHIFT) & 0xFF,
               b = (col >> IM_COL32_B_SHIFT) & 0xFF;
  int n = 0;
  for (int y = static_cast<int>(f.min.y) + 1; y < static_cast<int>(f.max.y) - 1; ++y) {
    for (int x = static_cast<int>((f.min.x + f.max.x) / 2); x < static_cast<int>(f.max.x) - 1;
         ++x) {
      const auto p = off.pixel(x, y);
      const double d = std::hypot(p[0] - r, p[1] - g, p[2] - b);
      if (d < 60) ++n;
    }
  }
  return n;
}

TEST_F(OffscreenRender, PlotsShowTheSeries) {
  UiRequests req;
  std::string err;
  UiModel empty = modelWithHistory(0);
  ASSERT_TRUE(off.render(world.scene, world.snapshot(testing::ddArmQ0()), empty, req, err)) << err;
  ASSERT_GT(empty.last_force_plot.max.x - empty.last_force_plot.min.x, 100);
  ASSERT_GT(empty.last_force_plot.max.y - empty.last_force_plot.min.y, 60);
  EXPECT_EQ(seriesPixels(off, empty.last_force_plot, kColMezForc), 0);

  UiModel m = modelWithHistory(1500);  // 5 s at 300 Hz, the default window
  ASSERT_TRUE(off.render(world.scene, world.snapshot(testing::ddArmQ0()), m, req, err)) << err;
  // A 1.5 px line across half of a plot of >= 100 px width covers well over 50 pixels.
  EXPECT_GT(seriesPixels(off, m.last_force_plot, kColMezForc), 50);
  EXPECT_GT(seriesPixels(off, m.last_force_plot, kColRefForc), 50);
  EXPECT_GT(seriesPixels(off, m.last_fdot_plot, kColFdot), 50);
  EXPECT_GT(seriesPixels(off, m.last_motion_plot, kColMezP), 50);
  EXPECT_GT(m.last_force_plot.points_drawn, 100);
  EXPECT_NEAR(m.last_force_plot.t1, 1499 / 300.0, 1e-9);
  EXPECT_FALSE(req.any()) << "a frame without input must not raise requests";
}

TEST_F(OffscreenRender, PngIsWrittenAndDecodes) {
  UiModel m = modelWithHistory(900);
  UiRequests req;
  std::string err;
  ASSERT_TRUE(off.render(world.scene, world.snapshot(testing::ddArmQ0()), m, req, err)) << err;
  const auto path = std::filesystem::temp_directory_path() / "forcelab_ui_test_frame.png";
  ASSERT_TRUE(off.writePng(path.string(), err)) << err;
  int w = 0, h = 0, c = 0;
  unsigned char* data = stbi_load(path.string().c_str(), &w, &h, &c, 4);
  ASSERT_NE(data, nullptr) << stbi_failure_reason();
  EXPECT_EQ(w, 1280);
  EXPECT_EQ(h, 800);
  const bool same = std::equal(off.pixels().begin(), off.pixels().end(), data);
  stbi_image_free(data);
  EXPECT_TRUE(same) << "decoded PNG differs from the rendered pixels";
  // FORCELAB_UI_KEEP_PNG=file keeps a copy to look at.
  if (const char* keep = std::getenv("FORCELAB_UI_KEEP_PNG")) {
    std::filesystem::copy_file(path, keep, std::filesystem::copy_options::overwrite_existing);
  }
  std::filesystem::remove(path);
}

TEST(OffscreenErrors, BadPathAndSizeGiveMessages) {
  OffscreenRenderer off;
  std::string err;
  EXPECT_FALSE(off.init(4, 4, err));
  EXPECT_NE(err.find("4x4"), std::string::npos) << err;
  World world;
  UiModel m;
  err.clear();
  std::vector<std::uint8_t> png;
  ASSERT_TRUE(
      renderToPngBytes(world.scene, world.snapshot(testing::ddArmQ0()), m, 320, 200, png, err))
      << err;
  EXPECT_EQ(png.size() > 8 && png[1] == 'P' && png[2] == 'N' && png[3] == 'G', true);
  const std::vector<std::uint8_t> rgba(320 * 200 * 4, 255);
  EXPECT_FALSE(writePng("/nonexistent-dir/x.png", rgba, 320, 200, err));
  EXPECT_NE(err.find("/nonexistent-dir/x.png"), std::string::npos) << err;
}

}  // namespace
}  // namespace forcelab::ui

namespace forcelab::ui {
namespace {

using namespace test;  // NOLINT: the shared fixture

/// Clicks the centre of widget `id` (hover frame, press frame, release frame).
UiRequests click(OffscreenRenderer& off, const Scene& scene, const Snapshot& snap, UiModel& m,
                 const std::string& id) {
  UiRequests req;
  std::string err;
  const WidgetRect* w = findWidget(m, id);
  // Off screen: scroll the left column on, as a user would (round to the top), until it shows.
  for (int k = 0; k < 30 && w == nullptr; ++k) {
    m.left_scroll = m.left_scroll_now >= m.left_scroll_max ? 0 : m.left_scroll_now + 120;
    EXPECT_TRUE(off.render(scene, snap, m, req, err, 1)) << err;
    req.clear();
    w = findWidget(m, id);
  }
  EXPECT_NE(w, nullptr) << "no widget " << id;
  if (!w) return req;
  const float x = (w->min.x + w->max.x) / 2, y = (w->min.y + w->max.y) / 2;
  for (bool down : {false, true, false}) {
    off.setMouse(x, y, down);
    EXPECT_TRUE(off.render(scene, snap, m, req, err, 1)) << err;
  }
  off.setMouse(-1e6f, -1e6f, false);
  return req;
}

TEST(OffscreenPanels, ClicksBecomeRequests) {
  OffscreenRenderer off;
  std::string err;
  ASSERT_TRUE(off.init(1280, 800, err)) << err;
  World world;
  const Snapshot snap = world.snapshot(testing::ddArmQ0());
  UiModel m = modelWithHistory(300);
  UiRequests req;
  ASSERT_TRUE(off.render(world.scene, snap, m, req, err)) << err;
  EXPECT_FALSE(req.any());
  ASSERT_GE(m.strategies.size(), 2u) << "the registry lists the paper's strategies";

  // Clicking another strategy asks for the switch (by its index in the registry); clicking the
  // active one asks nothing: re-selecting the running strategy is no switch.
  const std::size_t other_i = m.strategies[0].type == m.active ? 1 : 0;
  const UiRequests r1 = click(off, world.scene, snap, m, "strategy:" + m.strategies[other_i].type);
  ASSERT_EQ(r1.commands.size(), 1u);
  ASSERT_NE(r1.last<act::Switch>(), nullptr);
  EXPECT_EQ(r1.last<act::Switch>()->type, static_cast<int>(other_i));
  EXPECT_FALSE(click(off, world.scene, snap, m, "strategy:" + m.active).any());

  // Actions for the arm and the desktop's own requests, one command per click.
  const UiRequests r0 = click(off, world.scene, snap, m, "button:zero sensor");
  EXPECT_EQ(r0.commands.size(), 1u);
  EXPECT_EQ(r0.count<act::ZeroSensor>(), 1);
  const UiRequests r2 = click(off, world.scene, snap, m, "button:pause");
  ASSERT_NE(r2.last<desk::Pause>(), nullptr);
  EXPECT_TRUE(r2.last<desk::Pause>()->on);
  // 'step' is disabled while running: clicking it asks nothing.
  EXPECT_FALSE(click(off, world.scene, snap, m, "button:step").any());
  m.run.paused = true;
  ASSERT_TRUE(off.render(world.scene, snap, m, req, err)) << err;
  EXPECT_EQ(click(off, world.scene, snap, m, "button:step").count<desk::Step>(), 1);
  const UiRequests r3 = click(off, world.scene, snap, m, "checkbox:bidirectional");
  ASSERT_NE(r3.last<act::Bidirectional>(), nullptr);
  EXPECT_FALSE(r3.last<act::Bidirectional>()->on);  // the model said bidirectional: now off
  // Every desktop request's widget is the one its row of kRequests names.
  EXPECT_EQ(click(off, world.scene, snap, m, std::string(desk::infoOf<desk::ExportLog>().widget))
                .count<desk::ExportLog>(),
            1);
}

/// Drags the centre of widget `id` by dx over `steps` frames holding the button, then releases;
/// the requests of every frame, in order.
UiRequests drag(OffscreenRenderer& off, const Scene& scene, const Snapshot& snap, UiModel& m,
                const std::string& id, float dx, std::vector<int>* per_frame = nullptr) {
  UiRequests all;
  std::string err;
  const WidgetRect* w = findWidget(m, id);
  EXPECT_NE(w, nullptr) << "no widget " << id;
  if (!w) return all;
  const float x = (w->min.x + w->max.x) / 2, y = (w->min.y + w->max.y) / 2;
  const std::pair<float, bool> steps[] = {{0, false},        {0, true},         {0.2f * dx, true},
                                          {0.5f * dx, true}, {0.8f * dx, true}, {dx, true},
                                          {dx, false},       {dx, false}};
  for (const auto& [d, down] : steps) {
    UiRequests req;
    off.setMouse(x + d, y, down);
    EXPECT_TRUE(off.render(scene, snap, m, req, err, 1)) << err;
    if (per_frame) per_frame->push_back(static_cast<int>(req.commands.size()));
    for (auto& c : req.commands) all.commands.push_back(c);
  }
  off.setMouse(-1e6f, -1e6f, false);
  return all;
}

// Issue 18: a vector gain shows each of its values in a field of its own, a drag changes only the
// value dragged, and one drag is one gain change, sent on release (none while the mouse holds).
TEST(OffscreenPanels, DraggingOneAxisOfAGainChangesThatAxisOnceOnRelease) {
  OffscreenRenderer off;
  std::string err;
  ASSERT_TRUE(off.init(1280, 1400, err)) << err;  // tall: every gain's fields on screen at once
  World world;
  const Snapshot snap = world.snapshot(testing::ddArmQ0());
  UiModel m = modelWithHistory(10);  // integral: Kv, a task gain in N s/m and N m s/rad
  const auto* info = control::findStrategy(m.active);
  ASSERT_NE(info, nullptr);
  m.active_type = control::strategyIndex(m.active);
  m.instance = 7;
  m.gains = control::defaultParams(*info, 6);
  const int kv = control::paramIndex(*info, "Kv");
  ASSERT_GE(kv, 0);
  // The sweep cell of issue 18: Kv's z at 30 while x and y stay at their defaults.
  m.gains.v[static_cast<std::size_t>(kv)][2] = 30;
  const control::GainValue before = m.gains.v[static_cast<std::size_t>(kv)];
  UiRequests req;
  ASSERT_TRUE(off.render(world.scene, snap, m, req, err, 2)) << err;
  // Each value shows, z as 30 (not x's value with "(first)").
  const WidgetRect* z = findWidget(m, "gain:Kv[2]");
  ASSERT_NE(z, nullptr);
  EXPECT_EQ(z->text, "z 30");
  for (int a = 0; a < 6; ++a)
    EXPECT_NE(findWidget(m, "gain:Kv[" + std::to_string(a) + "]"), nullptr) << a;

  std::vector<int> per_frame;
  const UiRequests r = drag(off, world.scene, snap, m, "gain:Kv[2]", 60, &per_frame);
  ASSERT_EQ(r.commands.size(), 1u) << "one drag, one gain change";
  // Nothing while the button was held (frames 0-5); the change on the release's frame.
  for (std::size_t i = 0; i + 2 < per_frame.size(); ++i) EXPECT_EQ(per_frame[i], 0) << i;
  const act::Gains* g = r.last<act::Gains>();
  ASSERT_NE(g, nullptr);
  EXPECT_EQ(g->type, m.active_type);
  EXPECT_EQ(g->instance, 7u);
  const control::GainValue& after = g->params.v[static_cast<std::size_t>(kv)];
  EXPECT_GT(after[2], 30.0);
  for (int a : {0, 1, 3, 4, 5}) EXPECT_EQ(after[a], before[a]) << "axis " << a << " changed";
  for (int k = 0; k < g->params.n; ++k) {
    if (k != kv) {
      EXPECT_EQ(g->params.v[static_cast<std::size_t>(k)], m.gains.v[static_cast<std::size_t>(k)]);
    }
  }
  // Until the control thread runs it, the field shows the value sent.
  EXPECT_EQ(m.gain_edit.param, kv);
  EXPECT_EQ(m.gain_edit.value, after);
}

// The -/+ buttons scale the whole gain in one click: one change.
TEST(OffscreenPanels, AGainsPlusButtonIsOneChangeOfEveryValue) {
  OffscreenRenderer off;
  std::string err;
  ASSERT_TRUE(off.init(1280, 800, err)) << err;
  World world;
  const Snapshot snap = world.snapshot(testing::ddArmQ0());
  UiModel m = modelWithHistory(10);
  UiRequests req;
  ASSERT_TRUE(off.render(world.scene, snap, m, req, err)) << err;
  const auto* info = control::findStrategy(m.active);
  ASSERT_NE(info, nullptr);
  const std::string name(info->params[0].name);
  const UiRequests r = click(off, world.scene, snap, m, "gain+:" + name);
  ASSERT_EQ(r.count<act::Gains>(), 1);
  const control::GainValue v = r.last<act::Gains>()->params.v[0];
  EXPECT_TRUE(v.isApprox((m.gains.v[0] * 1.25).cwiseMin(info->params[0].max)));
}

TEST(OffscreenPanels, HoverReadsOutThePlot) {
  OffscreenRenderer off;
  std::string err;
  ASSERT_TRUE(off.init(1280, 800, err)) << err;
  World world;
  const Snapshot snap = world.snapshot(testing::ddArmQ0());
  UiModel m = modelWithHistory(1500);
  UiRequests req;
  ASSERT_TRUE(off.render(world.scene, snap, m, req, err)) << err;
  const PlotFrame f = m.last_force_plot;
  // Hover at 3/4 of the plot's width: the read-out time is t0 + 0.75 (t1 - t0), to within one
  // pixel column of time.
  const float x = f.min.x + 0.75f * (f.max.x - f.min.x), y = (f.min.y + f.max.y) / 2;
  off.setMouse(x, y, false);
  ASSERT_TRUE(off.render(world.scene, snap, m, req, err)) << err;
  ASSERT_TRUE(m.force_plot.hovered);
  const double px_time = (f.t1 - f.t0) / (f.max.x - f.min.x);
  EXPECT_NEAR(m.force_plot.hover_t, f.t0 + 0.75 * (f.t1 - f.t0), px_time);
  // The vertical read-out line (white, alpha 160 over the dark plot) is drawn at x.
  int bright = 0;
  for (int yy = static_cast<int>(f.min.y) + 2; yy < static_cast<int>(f.max.y) - 2; ++yy) {
    const auto p = off.pixel(static_cast<int>(x), yy);
    if (p[0] > 150 && p[1] > 150 && p[2] > 150) ++bright;
  }
  EXPECT_GT(bright, (f.max.y - f.min.y) / 2);
  EXPECT_FALSE(m.fdot_plot.hovered);
}

}  // namespace
}  // namespace forcelab::ui

namespace forcelab::ui {
namespace {

// Every panel is reachable on a small screen and a large one: at 1280x720 and 1920x1080 each
// panel's header is on screen with the left column at the top or scrolled to its end, and the
// plots' time axis is inside the frame (the window used to open at 1440x900 and hide both).
TEST(Layout, EveryPanelIsReachableAt1280x720And1920x1080) {
  for (const auto& size : {std::pair{1280, 720}, std::pair{1920, 1080}}) {
    OffscreenRenderer off;
    std::string err;
    ASSERT_TRUE(off.init(size.first, size.second, err)) << err;
    test::World world;
    UiModel m = test::modelWithHistory(900);
    UiRequests req;
    std::set<std::string> seen;
    // Scrolled from the top to the end by half a screen at a time, as a user scrolls.
    const float half = static_cast<float>(size.second) / 2;
    for (float scroll = 0; scroll <= m.left_scroll_max + half; scroll += half) {
      m.left_scroll = scroll;  // ImGui clamps to the column's real maximum
      ASSERT_TRUE(off.render(world.scene, world.snapshot(testing::ddArmQ0()), m, req, err, 3))
          << err;
      for (const auto& w : m.widgets) {
        if (w.id.rfind("header:", 0) == 0 && w.max.y <= static_cast<float>(size.second) &&
            w.min.y >= 0)
          seen.insert(w.id);
      }
    }
    for (const char* h : {"Run", "Strategy", "Gains", "Hybrid", "Compare", "Timing", "Input"})
      EXPECT_TRUE(seen.count(std::string("header:") + h)) << h << " at " << size.first;
    // The force plot's data area, its time axis labels below it, lie inside the frame.
    EXPECT_GT(m.last_force_plot.max.x, m.last_force_plot.min.x + 100) << size.first;
    EXPECT_LT(m.last_mode_plot.max.y + ImGui::GetFontSize() * 1.6f,
              static_cast<float>(size.second) + 1)
        << size.first;
    EXPECT_LE(m.last_force_plot.max.x, static_cast<float>(size.first));
  }
}

}  // namespace
}  // namespace forcelab::ui

namespace forcelab::ui {
namespace {

/// The fraction of the columns of the right half of `f`'s data area where, within 2 rows of `level`
/// (a value on the y axis), a pixel shows `col` blended over the plot background at a fraction in
/// [0.4, 0.95] (within 16 of the segment bg -> col, Euclidean, 0-255). A reference line (alpha
/// kGhostAlpha / 255 = 0.78, 1.5 px, anti-aliased over 2-3 rows) puts its brightest pixel at 0.5 -
/// 0.78, in dashes of 7 px with 4 px gaps: 7/11 = 64 % of the columns at most. A live line is
/// drawn at full colour (fraction near 1) and lies elsewhere; the levels are off the grid.
double ghostColumns(const OffscreenRenderer& off, const PlotFrame& f, ImU32 col, double level) {
  const double bg[3] = {22, 24, 28};  // the plot's background (ui/plot.cpp)
  const double c[3] = {static_cast<double>((col >> IM_COL32_R_SHIFT) & 0xFF) - bg[0],
                       static_cast<double>((col >> IM_COL32_G_SHIFT) & 0xFF) - bg[1],
                       static_cast<double>((col >> IM_COL32_B_SHIFT) & 0xFF) - bg[2]};
  const double cc = c[0] * c[0] + c[1] * c[1] + c[2] * c[2];
  const double yl = f.max.y - (level - f.y0) / (f.y1 - f.y0) * (f.max.y - f.min.y);
  int n = 0, cols = 0;
  for (int x = static_cast<int>((f.min.x + f.max.x) / 2); x < static_cast<int>(f.max.x) - 1;
       ++x, ++cols) {
    bool hit = false;
    for (int y = static_cast<int>(yl) - 2; y <= static_cast<int>(yl) + 2 && !hit; ++y) {
      const auto p = off.pixel(x, y);
      double d[3], k = 0;
      for (int i = 0; i < 3; ++i) {
        d[i] = p[static_cast<size_t>(i)] - bg[i];
        k += d[i] * c[i] / cc;
      }
      double r2 = 0;
      for (int i = 0; i < 3; ++i) r2 += (d[i] - k * c[i]) * (d[i] - k * c[i]);
      hit = k >= 0.4 && k <= 0.95 && r2 < 16.0 * 16.0;
    }
    n += hit ? 1 : 0;
  }
  return cols > 0 ? static_cast<double>(n) / cols : 0.0;
}

// Issue 9: a reference run is drawn as ghost lines under the live ones, in the live colours,
// dashed (issue 18: dimmed to 110/255 they were too faint to read); a reference longer than the
// live run does not move the time axis; clearing it removes the lines.
TEST(OffscreenReference, AReferenceRunIsDrawnDimUnderTheLiveLinesAndClears) {
  OffscreenRenderer off;
  std::string err;
  ASSERT_TRUE(off.init(1280, 800, err)) << err;
  test::World world;
  UiModel m = test::modelWithHistory(1500);  // live: 5 s, forces 7..13 N on z
  ReferenceRun r;
  r.name = "reference";
  const int n = 6000;  // 20 s at 300 Hz, longer than the live run
  for (int i = 0; i < n; ++i) {
    r.t.push_back(i / 300.0);
    // Each column on its own level, below the live lines, so that no line covers another, and
    // off the grid lines (ticks every 20 N and 0.5 m here: the blend over a grid line differs).
    r.ref[2].push_back(-25.f);
    r.mez[2].push_back(-35.f);
    r.filt[2].push_back(-45.f);
    r.tru[2].push_back(-55.f);
    r.fdot[2].push_back(-30.f);
    r.xvel[2].push_back(-0.5f);
    r.pos[2].push_back(-0.8f);
    r.shybrid.push_back(4);
    for (std::size_t k : {0u, 1u, 3u, 4u, 5u})
      for (auto* v :
           {&r.ref[k], &r.mez[k], &r.filt[k], &r.tru[k], &r.fdot[k], &r.xvel[k], &r.pos[k]})
        v->push_back(0.f);
  }
  m.reference = std::move(r);
  m.plot_axis = 2;
  // Fixed y ranges, so that the levels stay on screen once the reference is cleared.
  auto range = [](PlotState& p, double lo, double hi) {
    p.auto_y = false;
    p.y_min = lo;
    p.y_max = hi;
  };
  range(m.force_plot, -60, 20);
  range(m.fdot_plot, -60, 30);
  range(m.motion_plot, -1, 0.5);
  UiRequests req;
  const Snapshot snap = world.snapshot(testing::ddArmQ0());
  ASSERT_TRUE(off.render(world.scene, snap, m, req, err)) << err;
  // The time axis follows the live run (its last sample at 1499 / 300 s), not the reference.
  EXPECT_NEAR(m.last_force_plot.t1, 1499 / 300.0, 1e-9);
  // A dashed line across the plot shows in over half the columns (its dashes cover 64 %); without
  // it, hardly any pixel of that blend is on its rows (< 10 %: stray anti-aliasing).
  const std::pair<ImU32, double> levels[] = {
      {kColRefForc, -25}, {kColMezForc, -35}, {kColFilterForc, -45}, {kColTrueForc, -55}};
  for (const auto& [c, v] : levels)
    EXPECT_GT(ghostColumns(off, m.last_force_plot, c, v), 0.5) << std::hex << c;
  EXPECT_GT(ghostColumns(off, m.last_fdot_plot, kColFdot, -30), 0.5);
  EXPECT_GT(ghostColumns(off, m.last_motion_plot, kColMezP, -0.8), 0.5);
  // The live lines are still drawn in full colour over them.
  EXPECT_GT(seriesPixels(off, m.last_force_plot, kColMezForc), 50);
  EXPECT_FALSE(req.any());

  m.reference.reset();
  ASSERT_TRUE(off.render(world.scene, snap, m, req, err)) << err;
  for (const auto& [c, v] : levels)
    EXPECT_LT(ghostColumns(off, m.last_force_plot, c, v), 0.1) << std::hex << c;
  EXPECT_LT(ghostColumns(off, m.last_fdot_plot, kColFdot, -30), 0.1);
  EXPECT_LT(ghostColumns(off, m.last_motion_plot, kColMezP, -0.8), 0.1);
}

}  // namespace
}  // namespace forcelab::ui

namespace forcelab::ui {
namespace {

/// WCAG 2's relative luminance of an sRGB colour (0-255 channels).
double luminance(double r, double g, double b) {
  auto lin = [](double c) {
    c /= 255.0;
    return c <= 0.04045 ? c / 12.92 : std::pow((c + 0.055) / 1.055, 2.4);
  };
  return 0.2126 * lin(r) + 0.7152 * lin(g) + 0.0722 * lin(b);
}

// Issue 18: the reference run drawn with enough contrast to read. Every series colour at the
// reference's alpha over the plots' background has a contrast ratio of at least 3:1 (WCAG 2.1's
// minimum for graphical objects, 1.4.11); at the old alpha (110) MezForc had 1.9:1.
TEST(PlotColours, TheReferenceRunKeepsAContrastOfThreeToOne) {
  const double bg[3] = {22, 24, 28};  // the plots' background (ui/plot.cpp)
  const double l_bg = luminance(bg[0], bg[1], bg[2]);
  const double a = kGhostAlpha / 255.0;
  for (ImU32 c : {kColRefForc, kColMezForc, kColFilterForc, kColFdot, kColMezXVel, kColMezP,
                  kColTrueForc, kColSHybrid}) {
    const double ch[3] = {static_cast<double>((c >> IM_COL32_R_SHIFT) & 0xFF),
                          static_cast<double>((c >> IM_COL32_G_SHIFT) & 0xFF),
                          static_cast<double>((c >> IM_COL32_B_SHIFT) & 0xFF)};
    const double l = luminance(bg[0] + a * (ch[0] - bg[0]), bg[1] + a * (ch[1] - bg[1]),
                               bg[2] + a * (ch[2] - bg[2]));
    EXPECT_GE((l + 0.05) / (l_bg + 0.05), 3.0) << std::hex << c;
  }
}

}  // namespace
}  // namespace forcelab::ui

namespace forcelab::ui {
namespace {

/// A model as the desktop app fills it, with every panel's text at its longest: the Timing
/// panel's rows, the default mapping's tables, a reference run with a long name, the metrics, a
/// long scenario path and status line, and the mapping's tree open.
UiModel fullModel() {
  UiModel m = test::modelWithHistory(900);
  m.timing.clear();
  for (const char* r : {"sgtoft", "eq. 27 velocity", "fkjij", "gravcomp", "150 Hz process", "law",
                        "to320s (safety)", "whole cycle (xfg())", "simulator steps"})
    m.timing.push_back({r, 1234.56, 12345.6, 23456.7, 151});
  const app::Mapping map = app::defaultMapping();
  for (const auto& r : app::describeAxes(map)) m.input.axes.push_back({r.what, r.source, r.scale});
  for (const auto& r : app::describeActions(map))
    m.input.actions.push_back({r.what, r.source, r.scale});
  m.input.connected = true;
  m.input.name = "forcelab virtual gamepad";
  m.input.source = "the gamepad";
  m.input.rumble_available = true;
  ReferenceRun r;
  r.name =
      "/home/someone/experiments/2026-12-15/press_integral_Kfi_22.5/log.csv (integral, 12.0 s)";
  for (int i = 0; i < 10; ++i) r.t.push_back(i * 0.1);
  for (auto* c : {&r.ref, &r.mez, &r.tru, &r.filt, &r.fdot, &r.xvel, &r.pos})
    for (auto& v : *c) v.assign(10, 0.f);
  r.shybrid.assign(10, 0);
  m.reference = std::move(r);
  for (const char* name : {"steady_error", "overshoot", "settle_time", "ringing", "contact_losses"})
    m.metrics.push_back({name, "-12.345 N", "-0.001 N"});
  m.metrics_note = "live over 0 - 12.00 s, the reference's span";
  m.previous_name = "previous run (integral, 20.3 s)";
  m.run.scenario_path = "/work/wt/ui/assets/scenarios/panda/press_with_a_long_name_for_layout.yaml";
  m.output_dir = "/home/someone/.local/share/forcelab";
  m.run.message = "exported 123456 rows to /home/someone/.local/share/forcelab/export.csv";
  m.run.log_rows = 1234567;
  m.run.log_seconds = 4115.2;
  m.run.log_capacity_s = 7158;
  m.cycle_mean_us = 106.1;
  m.cycle_period_us = 3333.3;
  m.cycles = 123456789;
  m.overruns = 12;
  return m;
}

// Issue 18: no text is cut at 1280x800 or at 1024x700 (the Timing rows, the gain ranges, the
// mapping's tables, the Compare lines and the scenario's path were): every text the panels draw is
// audited against the clip rectangle it is drawn in (ui/widgets.hpp), on screen or scrolled out.
// The audit itself is checked: a column too narrow for the same text reports cuts.
TEST(Layout, NoTextIsCutAt1280x800Or1024x700) {
  for (const auto& size : {std::pair{1280, 800}, std::pair{1024, 700}}) {
    OffscreenRenderer off;
    std::string err;
    ASSERT_TRUE(off.init(size.first, size.second, err)) << err;
    test::World world;
    UiModel m = fullModel();
    const Snapshot snap = world.snapshot(testing::ddArmQ0());
    UiRequests req;
    ASSERT_TRUE(off.render(world.scene, snap, m, req, err, 2)) << err;
    click(off, world.scene, snap, m, "tree:buttons and keys");
    // Twice more: tables fit their columns to the widest cell of the frame before.
    ASSERT_TRUE(off.render(world.scene, snap, m, req, err, 2)) << err;
    std::string cut;
    for (const auto& c : m.clipped) cut += "\n  " + c.what + " (" + std::to_string(c.over) + " px)";
    EXPECT_TRUE(m.clipped.empty()) << size.first << "x" << size.second << ":" << cut;
    EXPECT_NE(findWidget(m, "tree:buttons and keys"), nullptr);
  }
}

// The audit can fail: in a window 160 px wide a long line, a long button and a header wider than
// its column are reported, wrapped text and what fits are not.
TEST(Layout, TheClipAuditReportsWhatACutHides) {
  OffscreenRenderer off;
  std::string err;
  ASSERT_TRUE(off.init(400, 300, err)) << err;
  UiModel m;
  ASSERT_TRUE(off.renderUi(
      [&m] {
        m.clipped.clear();
        ImGui::SetNextWindowPos(ImVec2(0, 0));
        ImGui::SetNextWindowSize(ImVec2(160, 300));
        ImGui::Begin("narrow", nullptr, ImGuiWindowFlags_NoDecoration);
        text(m, "%s", "a line far too long for a window this narrow");
        wrapped("%s", "a wrapped line far too long for one line of a window this narrow");
        text(m, "%s", "fits");
        button(m, "button:long", "a button far too long to fit");
        if (ImGui::BeginTable("t", 2)) {
          ImGui::TableSetupColumn("a header too long for half");
          ImGui::TableSetupColumn("b");
          headerRow(m, "t");
          ImGui::EndTable();
        }
        ImGui::End();
      },
      err, 2))
      << err;
  std::set<std::string> cut;
  for (const auto& c : m.clipped) cut.insert(c.what);
  EXPECT_EQ(cut.size(), 3u);
  EXPECT_TRUE(cut.count("a line far too long for a window this narrow"));
  EXPECT_TRUE(cut.count("button:long"));
  EXPECT_TRUE(cut.count("t header a header too long for half"));
}

}  // namespace
}  // namespace forcelab::ui

namespace forcelab::ui {
namespace {

bool overlap(const PlotRect& a, const PlotRect& b) {
  return a.min.x < b.max.x && b.min.x < a.max.x && a.min.y < b.max.y && b.min.y < a.max.y;
}

// Issue 18: marker labels never overlap each other ("-> integral" was drawn over "STOP: ..."),
// and the legend sits above the data, not on it. Twelve events within 0.3 s, as a burst of
// switches, gain clicks and a stop makes them.
TEST(OffscreenPlots, MarkerLabelsNeverOverlapAndTheLegendIsOffTheData) {
  OffscreenRenderer off;
  std::string err;
  ASSERT_TRUE(off.init(1280, 800, err)) << err;
  test::World world;
  UiModel m = test::modelWithHistory(1500);
  const char* labels[] = {"-> integral", "STOP: measured force limit", "stop cleared",
                          "gains: Kfi"};
  for (int i = 0; i < 12; ++i)
    m.marks.push_back({4.0 + 0.025 * i, labels[i % 4], IM_COL32(255, 200, 100, 255)});
  UiRequests req;
  ASSERT_TRUE(off.render(world.scene, world.snapshot(testing::ddArmQ0()), m, req, err)) << err;
  const PlotFrame& f = m.last_force_plot;
  ASSERT_GE(f.labels.size(), 3u) << "several labels fit, in lanes";
  EXPECT_EQ(f.labels.size() + static_cast<std::size_t>(f.labels_hidden), 12u);
  for (std::size_t i = 0; i < f.labels.size(); ++i) {
    for (std::size_t j = i + 1; j < f.labels.size(); ++j)
      EXPECT_FALSE(overlap(f.labels[i], f.labels[j])) << i << " and " << j;
    EXPECT_GE(f.labels[i].min.y, f.min.y) << "inside the data area";
    EXPECT_LE(f.labels[i].max.y, f.max.y);
  }
  // The legend: above the data area, across its width.
  EXPECT_LE(f.legend.max.y, f.min.y);
  EXPECT_GT(f.legend.max.x - f.legend.min.x, 100.f);
}

}  // namespace
}  // namespace forcelab::ui

namespace forcelab::ui {
namespace {

// Issue 18: tooltips ran off the screen. Every tooltip wraps to at most 32 lines of text wide
// (under half the display), so ImGui keeps it inside; the audit checks each one shown, here a
// gain's (its meaning is a long line), a strategy's and a sweep cell's, hovered near the
// display's edges.
TEST(Layout, TooltipsStayOnScreen) {
  OffscreenRenderer off;
  std::string err;
  ASSERT_TRUE(off.init(1024, 700, err)) << err;
  test::World world;
  UiModel m = test::modelWithHistory(300);
  const Snapshot snap = world.snapshot(testing::ddArmQ0());
  UiRequests req;
  ASSERT_TRUE(off.render(world.scene, snap, m, req, err, 2)) << err;
  for (const char* id : {"gain name:Kv", "strategy:joint_computed_torque", "gain:Kv[5]"}) {
    const WidgetRect* w = nullptr;
    for (int k = 0; k < 30 && (w = findWidget(m, id)) == nullptr; ++k) {
      m.left_scroll = m.left_scroll_now >= m.left_scroll_max ? 0 : m.left_scroll_now + 120;
      ASSERT_TRUE(off.render(world.scene, snap, m, req, err, 2)) << err;
    }
    ASSERT_NE(w, nullptr) << id;
    // Near the bottom right of the widget: the tooltip opens below and right of the mouse.
    off.setMouse(w->max.x - 2, w->max.y - 2, false);
    ASSERT_TRUE(off.render(world.scene, snap, m, req, err, 3)) << err;
    EXPECT_EQ(m.tooltips, 1) << id;
    for (const auto& c : m.clipped) EXPECT_NE(c.what, "tooltip") << id << ": " << c.over << " px";
    off.setMouse(-1e6f, -1e6f, false);
  }
}

}  // namespace
}  // namespace forcelab::ui
