// The scripted GUI driver: plays --virtual-gamepad's click, drag and widgets steps on the app's
// own mouse, through ImGui as a real mouse would (the same widgets, the same requests). It is the
// desktop's one test and demo seam: the app calls beforeFrame() once a frame and nothing else of
// its loop knows about scripts.
#pragma once

#ifdef FORCELAB_HAVE_UI

#include <deque>
#include <string>

#include "app/input/virtual_pad.hpp"
#include "ui/panels.hpp"
#include "ui/window.hpp"

namespace forcelab::app {

class ScriptedGui {
 public:
  void add(GuiStep s) { steps_.push_back({std::move(s), 0}); }
  [[nodiscard]] bool idle() const { return steps_.empty(); }
  /// Before a frame: moves, presses or releases the app's mouse for the step in progress (a
  /// widget scrolled out of the left column is scrolled to first; one not drawn at all is waited
  /// for, at most 240 frames), or writes the widget list of the last frame. Returns a message for
  /// the status line ("" when none).
  std::string beforeFrame(ui::UiModel& m, ui::Window& w);

 private:
  struct Active {
    GuiStep step;
    int frame = 0;       // of the gesture, from the frame its widget was found
    int waited = 0;      // frames spent looking for the widget
    int scrolled = 0;    // the value of `waited` when the column last scrolled to it
    float x = 0, y = 0;  // the widget's centre when the gesture began (a splitter moves on)
  };
  std::deque<Active> steps_;
};

/// The widget list a `widgets FILE` step writes: one line per widget on screen ("widget ID X0 Y0 X1
/// Y1 TEXT"), per text cut off ("clipped WHAT PIXELS") and per plot marker ("marker T LABEL"), then
/// "layout LEFT_WIDTH PLOT_FRACTION" and the status line ("message TEXT").
std::string widgetList(const ui::UiModel& m);

}  // namespace forcelab::app

#endif
