#include "ui/frame_renderer.hpp"

#include <imgui.h>

#include <algorithm>
#include <chrono>
#include <cmath>

namespace forcelab::ui {

FrameRenderer::~FrameRenderer() { shutdown(); }

bool FrameRenderer::init(const GetProcAddressFn& get, std::string& err) {
  shutdown();
  if (!gl_.load(get, err)) return false;
  IMGUI_CHECKVERSION();
  ImGuiContext* prev = ImGui::GetCurrentContext();
  ctx_ = ImGui::CreateContext();
  ImGui::SetCurrentContext(ctx_);
  ImGuiIO& io = ImGui::GetIO();
  io.IniFilename = nullptr;
  io.LogFilename = nullptr;
  ImGui::StyleColorsDark();
  ImGuiStyle& st = ImGui::GetStyle();
  st.WindowRounding = 0;
  st.WindowBorderSize = 0;
  st.Colors[ImGuiCol_WindowBg].w = 0.96f;
  if (!scene_.init(gl_, err) || !imgui_.init(gl_, err)) {
    shutdown();
    if (prev) ImGui::SetCurrentContext(prev);
    return false;
  }
  return true;
}

void FrameRenderer::shutdown() {
  if (ctx_) {
    ImGui::SetCurrentContext(ctx_);
    imgui_.shutdown();
  }
  scene_.shutdown();
  if (ctx_) {
    ImGui::DestroyContext(ctx_);
    ctx_ = nullptr;
  }
}

namespace {

/// Milliseconds since `t0` after the GL work so far has finished (`gl` null: no finish), and
/// moves `t0` to now.
double lap(const GlApi* gl, std::chrono::steady_clock::time_point& t0) {
  if (gl != nullptr) gl->Finish();
  const auto t1 = std::chrono::steady_clock::now();
  const double ms = std::chrono::duration<double, std::milli>(t1 - t0).count();
  t0 = t1;
  return ms;
}

}  // namespace

void FrameRenderer::makeCurrent() const {
  if (ctx_) ImGui::SetCurrentContext(ctx_);
}

FrameLayout FrameRenderer::draw(const Scene& scene, const Snapshot& snap, UiModel& model,
                                UiRequests& req, int fb_w, int fb_h) {
  makeCurrent();
  ImGuiIO& io = ImGui::GetIO();
  if (io.DisplaySize.x <= 0 || io.DisplaySize.y <= 0) {
    io.DisplaySize = ImVec2(static_cast<float>(fb_w), static_cast<float>(fb_h));
  }
  if (!(io.DeltaTime > 0)) io.DeltaTime = 1.0f / 60.0f;
  const FrameLayout layout = computeLayout(static_cast<int>(io.DisplaySize.x),
                                           static_cast<int>(io.DisplaySize.y), model.layout);
  if (stages_ != nullptr) gl_.Finish();  // the previous frame's work is not this one's
  auto t0 = std::chrono::steady_clock::now();
  ImGui::NewFrame();
  drawPanels(model, layout, req);
  ImGui::Render();
  if (stages_ != nullptr) stages_->build_ms = lap(nullptr, t0);

  // Display coordinates -> framebuffer pixels (high-DPI windows have fb larger than display).
  const double sx = fb_w / std::max(1.0, static_cast<double>(io.DisplaySize.x));
  const double sy = fb_h / std::max(1.0, static_cast<double>(io.DisplaySize.y));
  gl_.Viewport(0, 0, fb_w, fb_h);
  gl_.Disable(GL_SCISSOR_TEST);
  const ImVec4 panel = panelBackground();  // the fixed panels draw no background of their own
  gl_.ClearColor(panel.x, panel.y, panel.z, 1.0f);
  gl_.Clear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
  if (stages_ != nullptr) stages_->clear_ms = lap(&gl_, t0);
  Viewport vp;
  vp.x = static_cast<int>(std::lround(layout.view_x * sx));
  vp.y = static_cast<int>(std::lround(layout.view_y * sy));
  vp.w = std::max(1, static_cast<int>(std::lround(layout.view_w * sx)));
  vp.h = std::max(1, static_cast<int>(std::lround(layout.view_h * sy)));
  scene_.render(scene, snap, vp, fb_w, fb_h);
  if (stages_ != nullptr) stages_->scene_ms = lap(&gl_, t0);
  const ImDrawData* dd = ImGui::GetDrawData();
  imgui_.render(dd, fb_w, fb_h);
  if (stages_ != nullptr) {
    stages_->imgui_ms = lap(&gl_, t0);
    stages_->vertices = dd->TotalVtxCount;
    stages_->indices = dd->TotalIdxCount;
    stages_->commands = 0;
    for (int n = 0; n < dd->CmdListsCount; ++n)
      stages_->commands += dd->CmdLists[n]->CmdBuffer.Size;
  }
  return layout;
}

void FrameRenderer::drawUi(const std::function<void()>& build, int fb_w, int fb_h) {
  makeCurrent();
  ImGuiIO& io = ImGui::GetIO();
  if (io.DisplaySize.x <= 0 || io.DisplaySize.y <= 0) {
    io.DisplaySize = ImVec2(static_cast<float>(fb_w), static_cast<float>(fb_h));
  }
  if (!(io.DeltaTime > 0)) io.DeltaTime = 1.0f / 60.0f;
  ImGui::NewFrame();
  build();
  ImGui::Render();
  gl_.Viewport(0, 0, fb_w, fb_h);
  gl_.Disable(GL_SCISSOR_TEST);
  gl_.ClearColor(0.1f, 0.1f, 0.12f, 1.0f);
  gl_.Clear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
  imgui_.render(ImGui::GetDrawData(), fb_w, fb_h);
}

}  // namespace forcelab::ui
