// The SDL window path (GL 3.3 core through SDL_GL_GetProcAddress, the same FrameRenderer as the
// offscreen path). Needs a display: run under `xvfb-run -a -s "-screen 0 1280x800x24"`; skipped
// when DISPLAY is not set.
#include "ui/window.hpp"

#include <SDL.h>
#include <gtest/gtest.h>

#include <cstdlib>

#include "ui/offscreen.hpp"
#include "ui_fixture.hpp"

namespace forcelab::ui {
namespace {

using namespace test;  // NOLINT: the shared fixture

TEST(Window, DrawsTheArmWhereItsPoseSaysAndCloses) {
  if (std::getenv("DISPLAY") == nullptr) GTEST_SKIP() << "no DISPLAY (run under xvfb-run)";
  Window w;
  WindowOptions opt;
  opt.width = 1280;
  opt.height = 800;
  opt.vsync = false;
  std::string err;
  ASSERT_TRUE(w.open(opt, err)) << err;
  EXPECT_NE(w.renderer().gl().describe().find("Core Profile"), std::string::npos)
      << w.renderer().gl().describe();

  control::ArmDescription desc = colouredArm();
  const control::ArmModel model = control::buildModel(desc);
  Scene scene;
  scene.arm = &model.desc;
  scene.surface_pose.translation() = Vec3(0.9, 0, 0.275);
  control::ArmData d;
  control::forwardKinematics(model, d, testing::ddArmQ0());
  Snapshot snap;
  snap.link_pose = d.link_pose;
  snap.sensor_pose = d.sensor_pose;
  snap.tool_pose = d.tool_pose;
  UiModel m = modelWithHistory(300);
  UiRequests req;
  SDL_WarpMouseInWindow(w.sdlWindow(), 900, 250);  // over the 3-D view, not a panel
  for (int k = 0; k < 3; ++k) {
    ASSERT_TRUE(w.pollEvents());
    if (k == 2) w.captureNextFrame();
    w.frame(scene, snap, m, req);
    ASSERT_EQ(w.renderer().gl().GetError(), static_cast<GLenum>(GL_NO_ERROR));
  }
  ASSERT_EQ(w.capturedWidth() * w.capturedHeight() * 4, static_cast<int>(w.captured().size()));
  if (const char* keep = std::getenv("FORCELAB_UI_KEEP_WINDOW_PNG")) {
    std::string perr;
    EXPECT_TRUE(writePng(keep, w.captured(), w.capturedWidth(), w.capturedHeight(), perr)) << perr;
  }
  // Same check as offscreen: the forearm's colour at its projected centre.
  Eigen::Vector2d px;
  ASSERT_TRUE(w.renderer().scene().project(snap.link_pose[2] * Vec3(0.25, 0, 0), px));
  EXPECT_TRUE(colourNear(w.captured(), w.capturedWidth(), w.capturedHeight(), px, kGreen));
  EXPECT_FALSE(colourNear(w.captured(), w.capturedWidth(), w.capturedHeight(), px, kRed, 1));

  // Dragging with the left button in the 3-D view orbits: yaw changes by -0.008 rad per pixel;
  // the wheel zooms by 0.9 per step. (The pointer was warped into the view, away from the
  // panels, so ImGui does not want the mouse.)
  const Camera before = w.renderer().scene().camera();
  auto push = [&](SDL_Event e) {
    e.button.windowID = SDL_GetWindowID(w.sdlWindow());
    SDL_PushEvent(&e);
  };
  SDL_Event e{};
  e.type = SDL_MOUSEBUTTONDOWN;
  e.button.button = SDL_BUTTON_LEFT;
  e.button.state = SDL_PRESSED;
  e.button.x = 900;
  e.button.y = 250;
  push(e);
  e = SDL_Event{};
  e.type = SDL_MOUSEMOTION;
  e.motion.x = 950;
  e.motion.y = 250;
  e.motion.xrel = 50;
  e.motion.state = SDL_BUTTON_LMASK;
  e.motion.windowID = SDL_GetWindowID(w.sdlWindow());
  SDL_PushEvent(&e);
  e = SDL_Event{};
  e.type = SDL_MOUSEBUTTONUP;
  e.button.button = SDL_BUTTON_LEFT;
  e.button.x = 950;
  e.button.y = 250;
  push(e);
  e = SDL_Event{};
  e.type = SDL_MOUSEWHEEL;
  e.wheel.y = 1;
  e.wheel.windowID = SDL_GetWindowID(w.sdlWindow());
  SDL_PushEvent(&e);
  ASSERT_TRUE(w.pollEvents());
  EXPECT_NEAR(w.renderer().scene().camera().yaw, before.yaw - 50 * 0.008, 1e-9);
  EXPECT_NEAR(w.renderer().scene().camera().distance, before.distance * 0.9, 1e-9);

  // 'R' resets the view (ImGui does not want the keyboard: no text field is active).
  SDL_Event key{};
  key.type = SDL_KEYDOWN;
  key.key.keysym.sym = SDLK_r;
  key.key.keysym.scancode = SDL_SCANCODE_R;
  key.key.windowID = SDL_GetWindowID(w.sdlWindow());
  SDL_PushEvent(&key);
  ASSERT_TRUE(w.pollEvents());
  EXPECT_EQ(w.renderer().scene().camera().yaw, Camera{}.yaw);

  // Closing the window makes pollEvents() report it.
  SDL_Event close{};
  close.type = SDL_WINDOWEVENT;
  close.window.event = SDL_WINDOWEVENT_CLOSE;
  close.window.windowID = SDL_GetWindowID(w.sdlWindow());
  SDL_PushEvent(&close);
  EXPECT_FALSE(w.pollEvents());
  EXPECT_TRUE(w.closeRequested());
  w.close();
  EXPECT_FALSE(w.isOpen());
}

}  // namespace
}  // namespace forcelab::ui
