// Dear ImGui renderer backend on forcelab's own GL table (GLSL 330 core). Serves the SDL window and
// OSMesa alike: the prebuilt OpenGL3 backend loads GL through libGL/GLX and fails under OSMesa.
#pragma once

#include <string>

#include "ui/gl.hpp"

struct ImDrawData;

namespace forcelab::ui {

class ImGuiRenderer {
 public:
  ImGuiRenderer() = default;
  ImGuiRenderer(const ImGuiRenderer&) = delete;
  ImGuiRenderer& operator=(const ImGuiRenderer&) = delete;
  ~ImGuiRenderer();

  /// Needs a current GL context (the one `gl` was loaded from) and a current ImGui context:
  /// builds the program, the buffers and the font atlas texture of ImGui::GetIO().Fonts.
  bool init(const GlApi& gl, std::string& err);
  /// Releases the GL objects (the same GL context must be current).
  void shutdown();
  /// Draws ImGui::GetDrawData() output into the bound framebuffer of size fb_w x fb_h (pixels).
  void render(const ImDrawData* data, int fb_w, int fb_h);

 private:
  const GlApi* gl_ = nullptr;
  GLuint program_ = 0, vao_ = 0, vbo_ = 0, ibo_ = 0, font_tex_ = 0;
  GLint loc_proj_ = -1, loc_tex_ = -1;
};

}  // namespace forcelab::ui
