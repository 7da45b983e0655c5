#include "app/front/scripted_gui.hpp"

#ifdef FORCELAB_HAVE_UI

#include <algorithm>
#include <cstdio>

#include "app/output/atomic_file.hpp"

namespace forcelab::app {

namespace {

/// Frames a drag takes between its press and its release (ImGui starts a drag past 3 px and then
/// follows the mouse, so the distance, not the frame count, sets the change).
constexpr int kDragFrames = 8;
/// Frames a step may wait for its widget to come on screen before it is given up.
constexpr int kFindFrames = 240;

/// The mouse of a click: move (frame 0), press (1-2), release (3), done after frame 4.
bool clickFrame(ui::Window& w, float x, float y, int frame) {
  w.setMouseOverride(ui::MouseOverride{x, y, frame == 1 || frame == 2});
  return frame >= 4;
}

/// The mouse of a drag: move (0), press (1), move along in kDragFrames steps holding, release
/// at the end, done two frames later.
bool dragFrame(ui::Window& w, float x, float y, const GuiStep& s, int frame) {
  const int along = std::clamp(frame - 1, 0, kDragFrames);
  const float f = static_cast<float>(along) / kDragFrames;
  const bool down = frame >= 1 && frame <= kDragFrames + 1;
  w.setMouseOverride(ui::MouseOverride{x + f * s.dx, y + f * s.dy, down});
  return frame >= kDragFrames + 3;
}

}  // namespace

std::string widgetList(const ui::UiModel& m) {
  std::string out;
  char buf[160];
  for (const auto& w : m.widgets) {
    if (!w.shown) continue;
    std::snprintf(buf, sizeof buf, " %.1f %.1f %.1f %.1f", w.min.x, w.min.y, w.max.x, w.max.y);
    out += "widget " + w.id + buf + (w.text.empty() ? "" : " " + w.text) + "\n";
  }
  for (const auto& c : m.clipped) {
    std::snprintf(buf, sizeof buf, " %.1f", c.over);
    out += "clipped " + c.what + buf + "\n";
  }
  for (const auto& e : m.marks) {
    std::snprintf(buf, sizeof buf, "marker %.4f ", e.t);
    out += buf + e.label + "\n";
  }
  std::snprintf(buf, sizeof buf, "layout %.0f %.3f\n", static_cast<double>(m.layout.left_width),
                static_cast<double>(m.layout.plot_fraction));
  out += buf;
  if (!m.run.message.empty()) out += "message " + m.run.message + "\n";
  return out;
}

std::string ScriptedGui::beforeFrame(ui::UiModel& m, ui::Window& w) {
  if (steps_.empty()) return {};
  Active& a = steps_.front();
  std::string message;
  if (a.step.kind == GuiStep::Kind::kWidgets) {
    std::string err;
    if (!writeFileAtomic(a.step.file, widgetList(m), err)) message = "widgets: " + err;
    steps_.pop_front();
    return message;
  }
  if (a.frame == 0) {
    // The widget list is the last frame's: after a scroll it is stale until the frame after the
    // one that scrolled has been drawn.
    const bool settled = a.waited == 0 || a.waited >= a.scrolled + 3;
    const ui::WidgetRect* r = settled ? ui::findWidget(m, a.step.widget) : nullptr;
    if (r == nullptr) {
      if (++a.waited > kFindFrames) {
        message = std::string("scripted ") +
                  (a.step.kind == GuiStep::Kind::kDrag ? "drag" : "click") + ": no widget '" +
                  a.step.widget + "'";
        w.setMouseOverride(std::nullopt);
        steps_.pop_front();
      } else if (settled) {
        // Scrolled out of the left column: scroll it so the widget's centre is mid-screen, as a
        // user would (it is where it would be drawn); not there yet at all: wait for it.
        if (const ui::WidgetRect* any = ui::findAnyWidget(m, a.step.widget)) {
          int ww = 0, wh = 0;
          w.windowSize(ww, wh);
          const float cy = 0.5f * (any->min.y + any->max.y);
          m.left_scroll = std::clamp(m.left_scroll_now + cy - 0.5f * static_cast<float>(wh), 0.0f,
                                     m.left_scroll_max);
          a.scrolled = a.waited;
        }
      }
      return message;
    }
    a.x = 0.5f * (r->min.x + r->max.x);
    a.y = 0.5f * (r->min.y + r->max.y);
  }
  const bool done = a.step.kind == GuiStep::Kind::kDrag ? dragFrame(w, a.x, a.y, a.step, a.frame)
                                                        : clickFrame(w, a.x, a.y, a.frame);
  ++a.frame;
  if (done) {
    w.setMouseOverride(std::nullopt);
    steps_.pop_front();
  }
  return message;
}

}  // namespace forcelab::app

#endif
