#include "ui/gl.hpp"

namespace forcelab::ui {

bool GlApi::load(const GetProcAddressFn& get, std::string& err) {
  if (!get) {
    err = "GL loader: no getProcAddress function given";
    return false;
  }
#define FORCELAB_GL_LOAD(type, name)                                         \
  name = reinterpret_cast<type>(get("gl" #name));                            \
  if (name == nullptr) {                                                     \
    err = "GL loader: entry point gl" #name " not found (needs OpenGL 3.3)"; \
    Clear = nullptr;                                                         \
    return false;                                                            \
  }
  FORCELAB_GL_FUNCTIONS(FORCELAB_GL_LOAD)
#undef FORCELAB_GL_LOAD
  // A context older than 3.3 may still hand out addresses: check the version it reports.
  GLint major = 0, minor = 0;
  GetIntegerv(GL_MAJOR_VERSION, &major);
  GetIntegerv(GL_MINOR_VERSION, &minor);
  if (major * 10 + minor < 33) {
    err = "GL loader: context is OpenGL " + std::to_string(major) + "." + std::to_string(minor) +
          ", forcelab needs 3.3 or later";
    Clear = nullptr;
    return false;
  }
  return true;
}

std::string GlApi::describe() const {
  if (!loaded()) return "(GL not loaded)";
  auto str = [this](GLenum e) {
    const GLubyte* s = GetString(e);
    return s ? std::string(reinterpret_cast<const char*>(s)) : std::string("?");
  };
  return str(GL_VERSION) + ", " + str(GL_RENDERER);
}

namespace {
bool compile(const GlApi& gl, GLuint sh, const char* src, const char* what, const char* stage,
             std::string& err) {
  gl.ShaderSource(sh, 1, &src, nullptr);
  gl.CompileShader(sh);
  GLint ok = 0;
  gl.GetShaderiv(sh, GL_COMPILE_STATUS, &ok);
  if (ok) return true;
  GLint len = 0;
  gl.GetShaderiv(sh, GL_INFO_LOG_LENGTH, &len);
  std::string log(static_cast<size_t>(len > 1 ? len : 1), '\0');
  gl.GetShaderInfoLog(sh, static_cast<GLsizei>(log.size()), nullptr, log.data());
  err = std::string(what) + ": " + stage + " shader does not compile: " + log.c_str();
  return false;
}
}  // namespace

GLuint buildProgram(const GlApi& gl, const char* vs, const char* fs, const char* const* attribs,
                    const char* what, std::string& err) {
  const GLuint v = gl.CreateShader(GL_VERTEX_SHADER);
  const GLuint f = gl.CreateShader(GL_FRAGMENT_SHADER);
  if (!compile(gl, v, vs, what, "vertex", err) || !compile(gl, f, fs, what, "fragment", err)) {
    gl.DeleteShader(v);
    gl.DeleteShader(f);
    return 0;
  }
  const GLuint p = gl.CreateProgram();
  gl.AttachShader(p, v);
  gl.AttachShader(p, f);
  for (GLuint i = 0; attribs && attribs[i]; ++i) gl.BindAttribLocation(p, i, attribs[i]);
  gl.LinkProgram(p);
  gl.DeleteShader(v);
  gl.DeleteShader(f);
  GLint ok = 0;
  gl.GetProgramiv(p, GL_LINK_STATUS, &ok);
  if (!ok) {
    GLint len = 0;
    gl.GetProgramiv(p, GL_INFO_LOG_LENGTH, &len);
    std::string log(static_cast<size_t>(len > 1 ? len : 1), '\0');
    gl.GetProgramInfoLog(p, static_cast<GLsizei>(log.size()), nullptr, log.data());
    err = std::string(what) + ": program does not link: " + log.c_str();
    gl.DeleteProgram(p);
    return 0;
  }
  return p;
}

}  // namespace forcelab::ui
