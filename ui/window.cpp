#include "ui/window.hpp"

#include <SDL.h>
#include <SDL_syswm.h>
#include <backends/imgui_impl_sdl.h>
#include <imgui.h>

#include <algorithm>
#include <atomic>
#include <cstdlib>
#include <cstring>

namespace forcelab::ui {

namespace {

// Xlib's error handlers are the process's, not a window's: one window at a time installs them.
// An X error about a window that was destroyed under us (BadWindow, BadDrawable, GLX's
// BadDrawable from the swap) is expected once it is gone; Xlib's default handler would print it
// and exit(1) without the session's outputs.
std::atomic<unsigned long> g_x_window{0};
std::atomic<bool> g_x_lost{false};
XErrorHandler g_prev_error = nullptr;
XIOErrorHandler g_prev_io = nullptr;
std::function<void()>* g_on_display_lost = nullptr;

int onXError(Display* d, XErrorEvent* e) {
  const unsigned long w = g_x_window.load();
  if (w != 0 && (g_x_lost.load() || e->resourceid == w)) {
    g_x_lost.store(true);
    return 0;
  }
  return g_prev_error ? g_prev_error(d, e) : 0;
}

int onXIOError(Display* d) {
  // The connection is gone: Xlib ends the process when this returns. Write what can be written
  // first (the app's callback uses no X), then end with its status.
  if (g_on_display_lost != nullptr && *g_on_display_lost) (*g_on_display_lost)();
  if (g_prev_io != nullptr) return g_prev_io(d);
  std::_Exit(1);
}

}  // namespace

bool Window::lost() const { return x_window_ != 0 && g_x_lost.load(); }

void Window::installXHandlers() {
  SDL_SysWMinfo info;
  SDL_VERSION(&info.version);
  if (!SDL_GetWindowWMInfo(window_, &info) || info.subsystem != SDL_SYSWM_X11) return;
  x_window_ = static_cast<unsigned long>(info.info.x11.window);
  x_display_ = info.info.x11.display;
  g_x_window.store(x_window_);
  g_x_lost.store(false);
  g_on_display_lost = &on_display_lost;
  g_prev_error = XSetErrorHandler(onXError);
  g_prev_io = XSetIOErrorHandler(onXIOError);
  x_handlers_ = true;
  // DestroyNotify of our own window arrives as a window-manager event (SDL passes X events on).
  SDL_EventState(SDL_SYSWMEVENT, SDL_ENABLE);
}

void Window::removeXHandlers() {
  if (!x_handlers_) return;
  XSetErrorHandler(g_prev_error);
  XSetIOErrorHandler(g_prev_io);
  g_on_display_lost = nullptr;
  g_x_window.store(0);
  x_handlers_ = false;
  x_window_ = 0;
  x_display_ = nullptr;
}

Window::Window() = default;
Window::~Window() { close(); }

bool Window::isOpen() const { return window_ != nullptr; }

bool Window::open(const WindowOptions& opt, std::string& err) {
  close();
  if (SDL_InitSubSystem(SDL_INIT_VIDEO) != 0) {
    err = std::string("window: SDL video init failed: ") + SDL_GetError();
    return false;
  }
  sdl_video_ = true;
  SDL_GL_SetAttribute(SDL_GL_CONTEXT_PROFILE_MASK, SDL_GL_CONTEXT_PROFILE_CORE);
  SDL_GL_SetAttribute(SDL_GL_CONTEXT_MAJOR_VERSION, 3);
  SDL_GL_SetAttribute(SDL_GL_CONTEXT_MINOR_VERSION, 3);
  SDL_GL_SetAttribute(SDL_GL_CONTEXT_FLAGS, SDL_GL_CONTEXT_FORWARD_COMPATIBLE_FLAG);
  SDL_GL_SetAttribute(SDL_GL_DOUBLEBUFFER, 1);
  SDL_GL_SetAttribute(SDL_GL_DEPTH_SIZE, 24);
  SDL_GL_SetAttribute(SDL_GL_STENCIL_SIZE, 8);
  Uint32 flags = SDL_WINDOW_OPENGL | SDL_WINDOW_RESIZABLE | SDL_WINDOW_ALLOW_HIGHDPI;
  flags |= opt.hidden ? SDL_WINDOW_HIDDEN : SDL_WINDOW_SHOWN;
  // Fit the preferred size into the first display's usable bounds and centre it there.
  int w = opt.width, h = opt.height, x = static_cast<int>(SDL_WINDOWPOS_CENTERED),
      y = static_cast<int>(SDL_WINDOWPOS_CENTERED);
  SDL_Rect usable{0, 0, 0, 0};
  if (SDL_GetDisplayUsableBounds(0, &usable) == 0 && usable.w > 0 && usable.h > 0) {
    w = std::min(w, usable.w);
    h = std::min(h, usable.h);
    x = usable.x + (usable.w - w) / 2;
    y = usable.y + (usable.h - h) / 2;
  }
  window_ = SDL_CreateWindow(opt.title.c_str(), x, y, w, h, flags);
  if (!window_) {
    err = std::string("window: SDL_CreateWindow failed: ") + SDL_GetError();
    close();
    return false;
  }
  gl_ctx_ = SDL_GL_CreateContext(window_);
  if (!gl_ctx_) {
    err = std::string("window: no OpenGL 3.3 core context: ") + SDL_GetError();
    close();
    return false;
  }
  SDL_GL_MakeCurrent(window_, gl_ctx_);
  SDL_GL_SetSwapInterval(opt.vsync ? 1 : 0);
  auto get = [](const char* name) -> void* { return SDL_GL_GetProcAddress(name); };
  if (!frame_.init(get, err)) {
    err = "window: " + err;
    close();
    return false;
  }
  frame_.makeCurrent();
  if (!ImGui_ImplSDL2_InitForOpenGL(window_, gl_ctx_)) {
    err = "window: ImGui SDL2 platform backend failed to initialise";
    close();
    return false;
  }
  imgui_sdl_ = true;
  close_requested_ = false;
  installXHandlers();
  return true;
}

void Window::close() {
  if (imgui_sdl_) {
    frame_.makeCurrent();
    ImGui_ImplSDL2_Shutdown();
    imgui_sdl_ = false;
  }
  if (gl_ctx_) {
    SDL_GL_MakeCurrent(window_, gl_ctx_);
    frame_.shutdown();
    SDL_GL_DeleteContext(gl_ctx_);
    gl_ctx_ = nullptr;
  }
  if (window_) {
    SDL_DestroyWindow(window_);
    window_ = nullptr;
  }
  // The errors of a window destroyed under us (the destroy just now among them) are handled
  // while our handler is installed; then SDL's handlers are put back before SDL's video shuts
  // down (it restores the ones it found, Xlib's, which exit).
  if (x_handlers_ && x_display_ != nullptr) XSync(static_cast<Display*>(x_display_), False);
  removeXHandlers();
  if (sdl_video_) {
    SDL_QuitSubSystem(SDL_INIT_VIDEO);
    sdl_video_ = false;
  }
}

void Window::drawableSize(int& w, int& h) const {
  w = h = 0;
  if (window_) SDL_GL_GetDrawableSize(window_, &w, &h);
}

void Window::windowSize(int& w, int& h) const {
  w = h = 0;
  if (window_) SDL_GetWindowSize(window_, &w, &h);
}

void Window::displayBounds(int& w, int& h) const {
  w = h = 0;
  SDL_Rect r{0, 0, 0, 0};
  const int i = window_ ? SDL_GetWindowDisplayIndex(window_) : 0;
  if (SDL_GetDisplayUsableBounds(i < 0 ? 0 : i, &r) == 0) {
    w = r.w;
    h = r.h;
  }
}

bool Window::pollEvents() {
  if (!window_) return false;
  frame_.makeCurrent();
  ImGuiIO& io = ImGui::GetIO();
  Camera& cam = frame_.scene().camera();
  SDL_Event ev;
  while (SDL_PollEvent(&ev)) {
    if (imgui_sdl_) ImGui_ImplSDL2_ProcessEvent(&ev);
    switch (ev.type) {
      case SDL_QUIT:
        close_requested_ = true;
        break;
      case SDL_SYSWMEVENT:
        if (ev.syswm.msg != nullptr && ev.syswm.msg->subsystem == SDL_SYSWM_X11 &&
            ev.syswm.msg->msg.x11.event.type == DestroyNotify &&
            ev.syswm.msg->msg.x11.event.xdestroywindow.window == x_window_) {
          g_x_lost.store(true);
          close_requested_ = true;
        }
        break;
      case SDL_WINDOWEVENT:
        if (ev.window.event == SDL_WINDOWEVENT_CLOSE &&
            ev.window.windowID == SDL_GetWindowID(window_)) {
          close_requested_ = true;
        }
        break;
      case SDL_MOUSEBUTTONDOWN:
        if (!io.WantCaptureMouse && drag_button_ == 0) drag_button_ = ev.button.button;
        break;
      case SDL_MOUSEBUTTONUP:
        if (ev.button.button == drag_button_) drag_button_ = 0;
        break;
      case SDL_MOUSEMOTION:
        if (drag_button_ == SDL_BUTTON_LEFT) {
          cam.orbit(ev.motion.xrel, ev.motion.yrel);
        } else if (drag_button_ == SDL_BUTTON_RIGHT || drag_button_ == SDL_BUTTON_MIDDLE) {
          cam.pan(ev.motion.xrel, ev.motion.yrel, layout_.view_h);
        }
        break;
      case SDL_MOUSEWHEEL:
        if (!io.WantCaptureMouse) cam.zoom(ev.wheel.y);
        break;
      case SDL_KEYDOWN:
        if (!io.WantCaptureKeyboard && ev.key.keysym.sym == SDLK_r && ev.key.repeat == 0) {
          cam.reset();
        }
        break;
      default:
        break;
    }
    if (on_event) on_event(ev);
  }
  if (lost()) close_requested_ = true;
  return !close_requested_;
}

void Window::frame(const Scene& scene, const Snapshot& snap, UiModel& model, UiRequests& req) {
  if (!window_ || lost()) return;
  SDL_GL_MakeCurrent(window_, gl_ctx_);
  frame_.makeCurrent();
  ImGui_ImplSDL2_NewFrame();
  if (mouse_override_) {
    ImGuiIO& io = ImGui::GetIO();
    io.MousePos = ImVec2(mouse_override_->x, mouse_override_->y);
    io.MouseDown[0] = mouse_override_->down;
  }
  int fw = 0, fh = 0;
  drawableSize(fw, fh);
  layout_ = frame_.draw(scene, snap, model, req, fw, fh);
  if (capture_ && fw > 0 && fh > 0) {
    const GlApi& gl = frame_.gl();
    std::vector<std::uint8_t> raw(static_cast<size_t>(fw) * static_cast<size_t>(fh) * 4);
    gl.PixelStorei(GL_PACK_ALIGNMENT, 1);
    gl.ReadPixels(0, 0, fw, fh, GL_RGBA, GL_UNSIGNED_BYTE, raw.data());
    captured_.resize(raw.size());
    const size_t row = static_cast<size_t>(fw) * 4;
    for (int y = 0; y < fh; ++y) {
      std::memcpy(captured_.data() + static_cast<size_t>(y) * row,
                  raw.data() + static_cast<size_t>(fh - 1 - y) * row, row);
    }
    cap_w_ = fw;
    cap_h_ = fh;
    capture_ = false;
  }
  SDL_GL_SwapWindow(window_);
}

}  // namespace forcelab::ui
