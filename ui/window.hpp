// The desktop window: SDL2 + OpenGL 3.3 core context + ImGui's SDL platform backend + forcelab's
// FrameRenderer (the same one the offscreen path uses). Main thread only.
#pragma once

#include <cstdint>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "ui/frame_renderer.hpp"
#include "ui/panels.hpp"
#include "ui/snapshot.hpp"

union SDL_Event;
struct SDL_Window;

namespace forcelab::ui {

struct WindowOptions {
  std::string title = "forcelab";
  /// The preferred size; the first window is fitted into the display's usable bounds (the
  /// screen minus panels and docks) and centred on it, so a 1280x800 screen shows it all.
  int width = 1440, height = 900;
  bool vsync = true;
  bool hidden = false;  // tests: create the window without showing it
};

/// A mouse the app drives itself (scripted GUI input: a click on a widget by its id), applied to
/// ImGui instead of SDL's pointer for the frames it is set.
struct MouseOverride {
  float x = 0, y = 0;
  bool down = false;
};

class Window {
 public:
  Window();
  Window(const Window&) = delete;
  Window& operator=(const Window&) = delete;
  ~Window();

  /// Initialises SDL video, creates the window and a 3.3 core context, loads GL through
  /// SDL_GL_GetProcAddress. False with a message (no display, no GL 3.3...) in `err`.
  bool open(const WindowOptions& opt, std::string& err);
  void close();
  bool isOpen() const;

  /// Drains SDL's event queue: ImGui input, mouse orbit (left drag), pan (right or middle drag),
  /// zoom (wheel) when ImGui does not want the mouse, 'R' resets the view. Events are also
  /// passed to `on_event` when set (gamepad hot-plug for the app). False once the user closed
  /// the window (or SDL_QUIT arrived), or the window is gone.
  bool pollEvents();
  std::function<void(const SDL_Event&)> on_event;

  /// Whether the window was destroyed under the app (a window manager's or `xdotool
  /// windowclose`'s XDestroyWindow, not the close button's polite request). Its X errors are
  /// absorbed (Xlib's default handler would end the process); frame() draws nothing once it is
  /// gone, and the app closes as after the close button.
  [[nodiscard]] bool lost() const;
  /// Called, on the main thread, when the connection to the display ends (`xkill`, the X server
  /// gone): the last chance to write what the session holds, since Xlib ends the process after
  /// it. Nothing of the window or SDL's video may be used from it.
  std::function<void()> on_display_lost;

  /// Draws one frame (3-D view + panels) and swaps; requests from the panels are appended.
  void frame(const Scene& scene, const Snapshot& snap, UiModel& model, UiRequests& req);

  /// Tests: the next frame() reads its pixels back before swapping (RGBA8, row 0 at the top).
  void captureNextFrame() { capture_ = true; }
  const std::vector<std::uint8_t>& captured() const { return captured_; }
  int capturedWidth() const { return cap_w_; }
  int capturedHeight() const { return cap_h_; }

  FrameRenderer& renderer() { return frame_; }
  SDL_Window* sdlWindow() const { return window_; }
  /// Drawable size in pixels.
  void drawableSize(int& w, int& h) const;
  /// Window size in screen coordinates, and the usable bounds of its display.
  void windowSize(int& w, int& h) const;
  void displayBounds(int& w, int& h) const;
  void setMouseOverride(std::optional<MouseOverride> m) { mouse_override_ = m; }
  bool closeRequested() const { return close_requested_; }
  /// The window's X id (0: not on X11), e.g. for tests that close it the X way.
  [[nodiscard]] unsigned long xWindow() const { return x_window_; }

 private:
  SDL_Window* window_ = nullptr;
  void* gl_ctx_ = nullptr;
  bool imgui_sdl_ = false, close_requested_ = false, sdl_video_ = false;
  int drag_button_ = 0;  // SDL button that started a drag in the 3-D view (0: none)
  FrameRenderer frame_;
  FrameLayout layout_;
  bool capture_ = false;
  std::optional<MouseOverride> mouse_override_;
  std::vector<std::uint8_t> captured_;
  int cap_w_ = 0, cap_h_ = 0;
  unsigned long x_window_ = 0;
  void* x_display_ = nullptr;  // Display*
  bool x_handlers_ = false;
  void installXHandlers();
  void removeXHandlers();
};

}  // namespace forcelab::ui
