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

#include "common/ddarm_fixture.hpp"
#include "control/arm_model.hpp"
#include "control/strategy.hpp"
#include "ui/offscreen.hpp"
#include "ui/panels.hpp"

namespace forcelab::ui {
namespace {

using control::Iso3;
using control::Shape;
using control::Vec3;
using control::Vec6;

constexpr std::array<float, 4> kBlue = {0.20f, 0.35f, 0.90f, 1};
constexpr std::array<float, 4> kRed = {0.90f, 0.20f, 0.15f, 1};
constexpr std::array<float, 4> kGreen = {0.20f, 0.80f, 0.25f, 1};
constexpr std::array<float, 4> kPurple = {0.65f, 0.25f, 0.80f, 1};

Shape box(const Vec3& size, const Vec3& at, const std::array<float, 4>& rgba) {
  Shape s;
  s.kind = Shape::Kind::kBox;
  s.size = size;
  s.origin.translation() = at;
  s.rgba = rgba;
  return s;
}

/// The fixture arm with a visual per link in a distinct, saturated colour (the fixture itself has
/// none): link 1 a blue column, the upper arm red, the forearm green, the wrist purple.
control::ArmDescription colouredArm() {
  control::ArmDescription d = testing::ddArmDescription();
  d.joints[0].visuals = {box({0.16, 0.16, 0.25}, {0, 0, 0.125}, kBlue)};
  d.joints[1].visuals = {box({0.6, 0.12, 0.12}, {0.3, 0, 0}, kRed)};
  d.joints[2].visuals = {box({0.5, 0.10, 0.10}, {0.25, 0, 0}, kGreen)};
  Shape wrist;
  wrist.kind = Shape::Kind::kSphere;
  wrist.size = Vec3(0.05, 0, 0);
  wrist.rgba = kPurple;
  d.joints[3].visuals = {wrist};
  d.base_visuals = {box({0.2, 0.2, 0.45}, {0, 0, 0.225}, {0.4f, 0.4f, 0.42f, 1})};
  return d;
}

struct World {
  control::ArmDescription desc = colouredArm();
  control::ArmModel model = control::buildModel(desc);
  Scene scene;
  World() {
    scene.arm = &model.desc;
    // Table top at z = 0.3 (the fixture's start pose is 5 cm above it).
    scene.surface_pose.translation() = Vec3(0.9, 0, 0.275);
    scene.surface_size = Vec3(0.8, 0.8, 0.05);
  }
  Snapshot snapshot(const Vec6& q) const {
    control::ArmData d;
    control::forwardKinematics(model, d, q);
    Snapshot s;
    s.t = 1.0;
    s.link_pose = d.link_pose;
    s.sensor_pose = d.sensor_pose;
    s.tool_pose = d.tool_pose;
    // Task frame: centre of the table top, +z into the surface (contract).
    s.world_to_task.translation() = Vec3(0.9, 0, 0.3);
    s.world_to_task.linear() =
        Eigen::AngleAxisd(std::numbers::pi, Vec3::UnitX()).toRotationMatrix();
    s.contact = true;
    s.contact_point = Vec3(d.tool_pose.translation().x(), d.tool_pose.translation().y(), 0.3);
    s.f_m << 0, 0, 10, 0, 0, 0;
    s.f_c << 0, 0, 12, 0, 0, 0;
    return s;
  }
};

/// Does pixel p show the surface colour c under some brightness s? The mesh shader multiplies
/// the colour by s = 0.30 + 0.45 key + 0.25 head in [0.30, 1.0] (no specular, no tint), so a lit
/// surface pixel is s * c * 255 up to 8-bit rounding (0.5 per channel). We fit s by least
/// squares and accept s in [0.27, 1.03] with every channel within 4/255 of s * c: the channels of
/// our link colours differ by >= 0.1 in ratio, far more than 4/255 at s >= 0.27, so a neighbour's
/// colour or the background cannot pass (the negative checks below show it).
bool showsColour(const std::array<std::uint8_t, 4>& p, const std::array<float, 4>& c) {
  double pc = 0, cc = 0;
  for (int k = 0; k < 3; ++k) {
    pc += p[static_cast<size_t>(k)] * c[static_cast<size_t>(k)] * 255.0;
    cc += c[static_cast<size_t>(k)] * 255.0 * c[static_cast<size_t>(k)] * 255.0;
  }
  const double s = pc / cc;
  if (s < 0.27 || s > 1.03) return false;
  for (int k = 0; k < 3; ++k) {
    if (std::abs(p[static_cast<size_t>(k)] - s * c[static_cast<size_t>(k)] * 255.0) > 4.0) {
      return false;
    }
  }
  return true;
}

/// Searches a (2r+1)^2 neighbourhood: r = 3 px absorbs the projection's sub-pixel rounding and
/// the rasteriser's pixel-centre rule; the link faces tested span tens of pixels.
bool colourNear(const OffscreenRenderer& off, const Eigen::Vector2d& px,
                const std::array<float, 4>& c, int r = 3) {
  for (int dy = -r; dy <= r; ++dy) {
    for (int dx = -r; dx <= r; ++dx) {
      const int x = static_cast<int>(std::lround(px.x())) + dx;
      const int y = static_cast<int>(std::lround(px.y())) + dy;
      if (showsColour(off.pixel(x, y), c)) return true;
    }
  }
  return false;
}

UiModel modelWithHistory(int n) {
  UiModel m;
  m.strategies = strategyEntries();
  m.active = "integral";
  if (const auto* info = control::findStrategy(m.active)) m.gains = control::defaultParams(*info);
  m.force_axes = {false, false, true, false, false, false};
  m.mode = {control::AxisMode::kPosition, control::AxisMode::kPosition,
            control::AxisMode::kForce,    control::AxisMode::kPosition,
            control::AxisMode::kPosition, control::AxisMode::kPosition};
  m.timing = {{"fkjij", 4.1, 6.0, 9.0}, {"strategy", 1.2, 2.0, 3.5}, {"physics", 11.0, 19.0, 40}};
  for (int i = 0; i < n; ++i) {
    TelemetrySample s;
    s.t = i / 300.0;
    s.ref_force[2] = 10;
    s.mez_force[2] = 10 + 3 * std::sin(s.t * 6);
    s.filter_force[2] = 10 + 2.5 * std::sin(s.t * 6 - 0.3);
    s.fdot[2] = 15 * std::cos(s.t * 6);
    s.mez_xvel[0] = 0.1 * std::sin(s.t);
    s.mez_p[0] = 0.02 * s.t;
    m.history.push(s);
  }
  m.run.t = n / 300.0;
  m.run.duration = 4;
  return m;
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

TEST_F(OffscreenRender, LinksFollowThePose) {
  // Turn the waist by 0.9 rad: the forearm's colour moves to where the new pose projects it and
  // leaves the old place.
  const Vec6 q0 = testing::ddArmQ0();
  Vec6 q1 = q0;
  q1[0] += 0.9;
  UiModel m = modelWithHistory(10);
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
  EXPECT_FALSE(renderToPng(world.scene, world.snapshot(testing::ddArmQ0()), m, 320, 200,
                           "/nonexistent-dir/x.png", err));
  EXPECT_NE(err.find("/nonexistent-dir/x.png"), std::string::npos) << err;
}

}  // namespace
}  // namespace forcelab::ui
