#include "ui/imgui_renderer.hpp"

#include <imgui.h>

#include <cstddef>
#include <cstdint>

namespace forcelab::ui {

namespace {
const char* kVs = R"(#version 330 core
layout(location = 0) in vec2 Position;
layout(location = 1) in vec2 UV;
layout(location = 2) in vec4 Color;
uniform mat4 ProjMtx;
out vec2 Frag_UV;
out vec4 Frag_Color;
void main() {
  Frag_UV = UV;
  Frag_Color = Color;
  gl_Position = ProjMtx * vec4(Position.xy, 0, 1);
})";
const char* kFs = R"(#version 330 core
in vec2 Frag_UV;
in vec4 Frag_Color;
uniform sampler2D Texture;
layout(location = 0) out vec4 Out_Color;
void main() { Out_Color = Frag_Color * texture(Texture, Frag_UV.st); })";
}  // namespace

ImGuiRenderer::~ImGuiRenderer() { shutdown(); }

bool ImGuiRenderer::init(const GlApi& gl, std::string& err) {
  shutdown();
  if (!gl.loaded()) {
    err = "ImGui renderer: GL table not loaded";
    return false;
  }
  if (ImGui::GetCurrentContext() == nullptr) {
    err = "ImGui renderer: no current ImGui context";
    return false;
  }
  gl_ = &gl;
  const char* attribs[] = {"Position", "UV", "Color", nullptr};
  program_ = buildProgram(gl, kVs, kFs, attribs, "ImGui renderer", err);
  if (!program_) return false;
  loc_proj_ = gl.GetUniformLocation(program_, "ProjMtx");
  loc_tex_ = gl.GetUniformLocation(program_, "Texture");

  gl.GenVertexArrays(1, &vao_);
  gl.GenBuffers(1, &vbo_);
  gl.GenBuffers(1, &ibo_);
  gl.BindVertexArray(vao_);
  gl.BindBuffer(GL_ARRAY_BUFFER, vbo_);
  gl.EnableVertexAttribArray(0);
  gl.EnableVertexAttribArray(1);
  gl.EnableVertexAttribArray(2);
  const auto stride = static_cast<GLsizei>(sizeof(ImDrawVert));
  gl.VertexAttribPointer(0, 2, GL_FLOAT, GL_FALSE, stride,
                         reinterpret_cast<void*>(offsetof(ImDrawVert, pos)));
  gl.VertexAttribPointer(1, 2, GL_FLOAT, GL_FALSE, stride,
                         reinterpret_cast<void*>(offsetof(ImDrawVert, uv)));
  gl.VertexAttribPointer(2, 4, GL_UNSIGNED_BYTE, GL_TRUE, stride,
                         reinterpret_cast<void*>(offsetof(ImDrawVert, col)));
  gl.BindVertexArray(0);

  ImGuiIO& io = ImGui::GetIO();
  // Every fragment ImGui draws samples the font atlas (a solid fill samples its white texel).
  // Nearest sampling is exact for what forcelab draws: the default font is a bitmap font placed on
  // whole pixels at 1:1 (no oversampling), so a glyph's texels land on pixel centres. Only the
  // baked anti-aliased lines need bilinear filtering: they are left out of the atlas, and ImGui
  // draws those lines' anti-aliasing as geometry. On Mesa's llvmpipe, the software rasteriser,
  // bilinear sampling cost about a fifth of the panels' fill.
  io.Fonts->Flags |= ImFontAtlasFlags_NoBakedLines;
  unsigned char* pixels = nullptr;
  int w = 0, h = 0;
  io.Fonts->GetTexDataAsRGBA32(&pixels, &w, &h);
  gl.GenTextures(1, &font_tex_);
  gl.BindTexture(GL_TEXTURE_2D, font_tex_);
  gl.TexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, GL_NEAREST);
  gl.TexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, GL_NEAREST);
  gl.PixelStorei(GL_UNPACK_ROW_LENGTH, 0);
  gl.PixelStorei(GL_UNPACK_ALIGNMENT, 1);
  gl.TexImage2D(GL_TEXTURE_2D, 0, GL_RGBA, w, h, 0, GL_RGBA, GL_UNSIGNED_BYTE, pixels);
  gl.BindTexture(GL_TEXTURE_2D, 0);
  io.Fonts->SetTexID(reinterpret_cast<ImTextureID>(static_cast<std::intptr_t>(font_tex_)));

  io.BackendRendererName = "forcelab_gl33";
  io.BackendFlags |= ImGuiBackendFlags_RendererHasVtxOffset;
  if (const GLenum e = gl.GetError(); e != GL_NO_ERROR) {
    err = "ImGui renderer: GL error " + std::to_string(e) + " while creating device objects";
    shutdown();
    return false;
  }
  return true;
}

void ImGuiRenderer::shutdown() {
  if (!gl_) return;
  const GlApi& gl = *gl_;
  if (font_tex_) gl.DeleteTextures(1, &font_tex_);
  if (vbo_) gl.DeleteBuffers(1, &vbo_);
  if (ibo_) gl.DeleteBuffers(1, &ibo_);
  if (vao_) gl.DeleteVertexArrays(1, &vao_);
  if (program_) gl.DeleteProgram(program_);
  font_tex_ = vbo_ = ibo_ = vao_ = program_ = 0;
  if (ImGui::GetCurrentContext()) ImGui::GetIO().Fonts->SetTexID(ImTextureID{});
  gl_ = nullptr;
}

void ImGuiRenderer::render(const ImDrawData* dd, int fb_w, int fb_h) {
  if (!gl_ || !dd || fb_w <= 0 || fb_h <= 0 || dd->CmdListsCount == 0) return;
  const GlApi& gl = *gl_;
  gl.Enable(GL_BLEND);
  gl.BlendEquation(GL_FUNC_ADD);
  gl.BlendFuncSeparate(GL_SRC_ALPHA, GL_ONE_MINUS_SRC_ALPHA, GL_ONE, GL_ONE_MINUS_SRC_ALPHA);
  gl.Disable(GL_CULL_FACE);
  gl.Disable(GL_DEPTH_TEST);
  gl.Enable(GL_SCISSOR_TEST);
  gl.Viewport(0, 0, fb_w, fb_h);

  // Display coordinates to framebuffer pixels (differs on high-DPI windows).
  const ImVec2 scale(dd->DisplaySize.x > 0 ? static_cast<float>(fb_w) / dd->DisplaySize.x : 1.f,
                     dd->DisplaySize.y > 0 ? static_cast<float>(fb_h) / dd->DisplaySize.y : 1.f);
  const float L = dd->DisplayPos.x, R = dd->DisplayPos.x + dd->DisplaySize.x;
  const float T = dd->DisplayPos.y, B = dd->DisplayPos.y + dd->DisplaySize.y;
  const float proj[16] = {
      2.f / (R - L),     0, 0,  0, 0, 2.f / (T - B), 0, 0, 0, 0, -1.f, 0, (R + L) / (L - R),
      (T + B) / (B - T), 0, 1.f};
  gl.UseProgram(program_);
  gl.Uniform1i(loc_tex_, 0);
  gl.UniformMatrix4fv(loc_proj_, 1, GL_FALSE, proj);
  gl.ActiveTexture(GL_TEXTURE0);
  gl.BindVertexArray(vao_);
  gl.BindBuffer(GL_ARRAY_BUFFER, vbo_);
  gl.BindBuffer(GL_ELEMENT_ARRAY_BUFFER, ibo_);

  const ImVec2 off = dd->DisplayPos;
  for (int n = 0; n < dd->CmdListsCount; ++n) {
    const ImDrawList* cl = dd->CmdLists[n];
    gl.BufferData(
        GL_ARRAY_BUFFER,
        static_cast<GLsizeiptr>(cl->VtxBuffer.Size) * static_cast<GLsizeiptr>(sizeof(ImDrawVert)),
        cl->VtxBuffer.Data, GL_STREAM_DRAW);
    gl.BufferData(
        GL_ELEMENT_ARRAY_BUFFER,
        static_cast<GLsizeiptr>(cl->IdxBuffer.Size) * static_cast<GLsizeiptr>(sizeof(ImDrawIdx)),
        cl->IdxBuffer.Data, GL_STREAM_DRAW);
    for (int c = 0; c < cl->CmdBuffer.Size; ++c) {
      const ImDrawCmd& cmd = cl->CmdBuffer[c];
      if (cmd.UserCallback != nullptr) {
        // ImDrawCallback_ResetRenderState is the only special value; our state is set per list.
        if (cmd.UserCallback != ImDrawCallback_ResetRenderState) cmd.UserCallback(cl, &cmd);
        continue;
      }
      const float x0 = (cmd.ClipRect.x - off.x) * scale.x, y0 = (cmd.ClipRect.y - off.y) * scale.y;
      const float x1 = (cmd.ClipRect.z - off.x) * scale.x, y1 = (cmd.ClipRect.w - off.y) * scale.y;
      if (x1 <= x0 || y1 <= y0) continue;
      gl.Scissor(static_cast<GLint>(x0), static_cast<GLint>(static_cast<float>(fb_h) - y1),
                 static_cast<GLsizei>(x1 - x0), static_cast<GLsizei>(y1 - y0));
      gl.BindTexture(GL_TEXTURE_2D,
                     static_cast<GLuint>(reinterpret_cast<std::intptr_t>(cmd.GetTexID())));
      gl.DrawElementsBaseVertex(
          GL_TRIANGLES, static_cast<GLsizei>(cmd.ElemCount),
          sizeof(ImDrawIdx) == 2 ? GL_UNSIGNED_SHORT : GL_UNSIGNED_INT,
          reinterpret_cast<void*>(static_cast<std::uintptr_t>(cmd.IdxOffset * sizeof(ImDrawIdx))),
          static_cast<GLint>(cmd.VtxOffset));
    }
  }
  gl.BindVertexArray(0);
  gl.UseProgram(0);
  gl.Disable(GL_SCISSOR_TEST);
  gl.Disable(GL_BLEND);
}

}  // namespace forcelab::ui
