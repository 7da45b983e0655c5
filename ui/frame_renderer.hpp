// One frame of the app: the 3-D view plus the ImGui panels, drawn through forcelab's own GL table.
// The SDL window and the OSMesa offscreen path both draw through this class: one rendering path.
#pragma once

#include <functional>
#include <string>

#include "ui/gl.hpp"
#include "ui/imgui_renderer.hpp"
#include "ui/panels.hpp"
#include "ui/scene_renderer.hpp"
#include "ui/snapshot.hpp"

struct ImGuiContext;

namespace forcelab::ui {

/// Where one frame's time went, for benchmarks (FrameRenderer::profile): each GL stage ends with a
/// glFinish, so a stage's figure is the rasteriser's work on it, not only the commands' submission.
/// Profiling slows the frame down (the stages no longer overlap): the frame's total is measured
/// without it.
struct FrameStages {
  double build_ms = 0;  // ImGui's CPU side: NewFrame, the panels, Render
  double clear_ms = 0;  // the window's clear
  double scene_ms = 0;  // the 3-D view (its viewport's clear, the meshes, the lines)
  double imgui_ms = 0;  // the panels' draw lists
  int vertices = 0, indices = 0, commands = 0;  // ImGui's draw data
};

class FrameRenderer {
 public:
  FrameRenderer() = default;
  FrameRenderer(const FrameRenderer&) = delete;
  FrameRenderer& operator=(const FrameRenderer&) = delete;
  ~FrameRenderer();

  /// Loads the GL table through `get` (the context must be current), creates this renderer's own
  /// ImGui context (no imgui.ini is read or written) and the GL objects.
  bool init(const GetProcAddressFn& get, std::string& err);
  void shutdown();

  /// Makes this renderer's ImGui context current (call before feeding ImGui platform input).
  void makeCurrent() const;
  ImGuiContext* imguiContext() const { return ctx_; }

  /// One frame: ImGui::NewFrame (the platform side must have set DisplaySize, DeltaTime and input
  /// first), panels, ImGui::Render, then the 3-D view and the panels into the bound framebuffer of
  /// fb_w x fb_h pixels. Returns the layout used (in ImGui display coordinates).
  FrameLayout draw(const Scene& scene, const Snapshot& snap, UiModel& model, UiRequests& req,
                   int fb_w, int fb_h);

  /// One frame of ImGui only (charts: compare.png, map.png): NewFrame, `build` (which draws the
  /// windows it wants), Render, into the bound framebuffer cleared to the app's background.
  void drawUi(const std::function<void()>& build, int fb_w, int fb_h);

  /// Times the stages of every following draw() into `*out` (null: off, the default).
  void profile(FrameStages* out) { stages_ = out; }

  const GlApi& gl() const { return gl_; }
  SceneRenderer& scene() { return scene_; }
  const SceneRenderer& scene() const { return scene_; }

 private:
  GlApi gl_;
  ImGuiContext* ctx_ = nullptr;
  SceneRenderer scene_;
  ImGuiRenderer imgui_;
  FrameStages* stages_ = nullptr;
};

}  // namespace forcelab::ui
