// A scripted SDL virtual gamepad inside the desktop app (--virtual-gamepad FILE): it plugs a
// virtual game controller into SDL and plays a timeline of stick, trigger and button changes on
// wall time, so the whole input path (SDL's events, the mapping, the dead zone, the 30 Hz reader,
// the 150 Hz interpolator, buttons to strategy switches) runs exactly as with a real pad. Used by
// the app's end-to-end test under Xvfb, and for demos.
//
// File: one step per line, '#' comments:
//   T axis NAME VALUE     NAME: leftx lefty rightx righty lefttrigger righttrigger; VALUE -1..1
//   T press NAME          a button (a b x y back start leftshoulder rightshoulder dpup ...)
//   T click WIDGET        a left click on a panel widget, by its id (ui::WidgetRect ids:
//                         "button:export CSV", "gain+:Kfi", "strategy:pi", ...): the app moves
//                         its own mouse there and clicks, through ImGui like a real click
//   T drag WIDGET DX DY   a left drag from the widget's centre by DX, DY pixels (a gain field
//                         "gain:Kv[2]", a splitter "splitter:plots"), over several frames
//   T widgets FILE        writes what the panels show to FILE: each widget's id, rectangle and
//                         value, each text cut off, each plot marker, the layout and the status
//                         line (app/front/scripted_gui.hpp; tests read it)
//   T quit                closes the app as the window's close button does
// T is seconds since the app started, non-decreasing.
#pragma once

#include <atomic>
#include <cstddef>
#include <cstdint>
#include <memory>
#include <string>
#include <utility>
#include <vector>

namespace forcelab::app {

inline constexpr std::size_t kMaxVirtualPadBytes = 1u << 20;

/// A step of the script for the app's own mouse (the desktop's scripted GUI driver plays it).
struct GuiStep {
  enum class Kind : std::uint8_t { kClick, kDrag, kWidgets } kind = Kind::kClick;
  std::string widget;    // kClick, kDrag: the widget's id
  float dx = 0, dy = 0;  // kDrag: pixels
  std::string file;      // kWidgets: where to write
};

class VirtualPad {
 public:
  /// Parses the file; on error returns nullptr with a one-line message naming file and line.
  static std::unique_ptr<VirtualPad> load(const std::string& path, std::string& err);
  /// The same from the file's text (`path` names it in messages).
  static std::unique_ptr<VirtualPad> parse(const std::string& text, const std::string& path,
                                           std::string& err);
  ~VirtualPad();
  /// Attaches the virtual controller (SDL's joystick subsystem must be initialised).
  bool attach(std::string& err);
  /// Applies every step due at `t` (s since start); call once per frame. Returns false once a
  /// quit step ran.
  bool play(double t);
  /// The GUI steps that came due in the last play() calls (the caller plays them).
  std::vector<GuiStep> takeGuiSteps() { return std::exchange(gui_, {}); }
  /// The newest rumble level the app set on this pad (0..65535: SDL's virtual-joystick rumble
  /// callback), for tests.
  [[nodiscard]] int rumbleLevel() const { return rumble_.load(std::memory_order_relaxed); }

 private:
  struct Step {
    double t;
    enum class Kind { kAxis, kPress, kRelease, kQuit, kGui } kind;
    int id;
    double value;
    GuiStep gui = {};
  };
  std::vector<GuiStep> gui_;
  std::vector<Step> steps_;
  size_t next_ = 0;
  int calls_since_press_ = 1000;
  void* joy_ = nullptr;  // SDL_Joystick*
  int index_ = -1;
  std::atomic<int> rumble_{0};
};

}  // namespace forcelab::app
