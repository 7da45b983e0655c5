// The real desktop app in a real X window (Xvfb in CI), driven by SDL's virtual gamepad through
// the app's own input path: the right trigger pushes the tool into the table (velocity in free
// space, force once in contact), the right shoulder button switches strategy through the app's
// request path, and a quit event (what the window's close button sends) ends it. The log it
// writes on close shows the switch and the contact, and the app exits 0.
#include <gtest/gtest.h>
#include <stb_image.h>

#include <algorithm>
#include <cstdlib>
#include <vector>

#include "common/run_forcelab.hpp"

namespace ft = forcelab::testing;

TEST(AppWindow, GamepadDrivesIntoContactSwitchesStrategyAndClosesCleanly) {
  if (std::getenv("DISPLAY") == nullptr) GTEST_SKIP() << "needs an X display (CI runs Xvfb)";
  ft::TempDir d;
  // Trigger at 0.5 from 0.3 s: deflection (0.5 - 0.05) / 0.95 = 0.47 after the trigger dead zone,
  // 0.095 m/s towards the table 5 cm below, so contact about 0.5 s later; then 9.5 N of force.
  ft::writeText(d.file("pad.txt"),
                "0.3 axis righttrigger 0.5\n2.5 press rightshoulder\n4.0 quit\n");
  ft::writeText(d.file("s.yaml"), ft::scenarioText("duration: 8\ncontroller: {type: integral}\n"));
  auto r = ft::runForcelab("--scenario '" + d.file("s.yaml") + "' --virtual-gamepad '" +
                           d.file("pad.txt") + "' --out '" + d.file("out") + "'");
  ASSERT_EQ(r.status, 0) << r.err;
  const auto log = ft::readLog(d.file("out/log.csv"));
  ASSERT_GT(log.rows, 300u);  // about 4 s of a 300 Hz run (real time), at least 1 s of it
  // The default mapping's strategy list starts [integral, impact, ...]: one press -> impact.
  EXPECT_EQ(log.controller.front(), "integral");
  EXPECT_EQ(log.controller.back(), "impact");
  // The switch happened once, after the press at 2.5 s wall time (the run starts a little later
  // than the app, so only the order is checked against the log's own clock).
  size_t switches = 0;
  for (size_t i = 1; i < log.rows; ++i) switches += log.controller[i] != log.controller[i - 1];
  EXPECT_EQ(switches, 1u);
  // Contact was made and held, and the force axis was force controlled, pressing with the
  // trigger's force command (deflection x 20 N) on the simulator's own contact signal.
  const auto& contact = log["contact"];
  EXPECT_GT(std::count(contact.begin(), contact.end(), 1.0), 100);
  EXPECT_EQ(log["SHybrid[2]"].back(), 1.0);
  EXPECT_NEAR(log["RefForc[2]"].back(), 20.0 * 0.45 / 0.95, 0.5);
  const auto s = ft::readSummary(d.file("out/summary.json"));
  ASSERT_FALSE(s.is_discarded());
  EXPECT_TRUE(s["safety_stop"].is_null());
}

TEST(AppScreenshot, HeadlessRunRendersItsLastFrameThroughOsmesa) {
  // No display needed: OSMesa renders the same 3-D view and panels offscreen.
  ft::TempDir d;
  ft::writeText(
      d.file("s.yaml"),
      ft::scenarioText("duration: 1.0\ninput:\n  - {t: 0, axes: [0, 0, 0.5, 0, 0, 0]}\n"));
  auto r = ft::runForcelab("--headless --scenario '" + d.file("s.yaml") + "' --out '" +
                               d.file("out") + "' --screenshot '" + d.file("shot.png") + "'",
                           "env -u DISPLAY");
  ASSERT_EQ(r.status, 0) << r.err;
  int w = 0, h = 0, c = 0;
  unsigned char* px = stbi_load(d.file("shot.png").c_str(), &w, &h, &c, 4);
  ASSERT_NE(px, nullptr);
  EXPECT_EQ(w, 1280);
  EXPECT_EQ(h, 800);
  // Not blank: many distinct colours (arm links, table, plots, text), not a cleared buffer.
  std::vector<unsigned> seen;
  for (int i = 0; i < w * h; i += 97) {
    const unsigned v = (px[4 * i] << 16) | (px[4 * i + 1] << 8) | px[4 * i + 2];
    if (std::find(seen.begin(), seen.end(), v) == seen.end()) seen.push_back(v);
    if (seen.size() > 200) break;
  }
  stbi_image_free(px);
  EXPECT_GT(seen.size(), 50u);
}
