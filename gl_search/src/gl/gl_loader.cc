// The one translation unit that turns a platform's proc-address function into glad entry points.
#include <glad/gl.h>

#include <cstring>

#include "gl/faults.h"
#include "gl/gl_context.h"

namespace kcbp::gl {
namespace {

GLADapiproc load_through(void* userptr, const char* name) {
  auto get_proc = reinterpret_cast<void* (*)(const char*)>(userptr);
  return reinterpret_cast<GLADapiproc>(get_proc(name));
}

bool renderer_is_software(const char* renderer) {
  for (const char* word : {"llvmpipe", "softpipe", "Software", "swrast"})
    if (std::strstr(renderer, word)) return true;
  return false;
}

}  // namespace

std::string GlContext::load_entry_points(void* (*get_proc)(const char* name), const std::string& kind_name,
                                         bool known_software) {
  auto gl = std::make_shared<GladGLContext>();
  const int glad_version = gladLoadGLContextUserPtr(gl.get(), load_through, reinterpret_cast<void*>(get_proc));
  if (!glad_version || !gl->GetString || !gl->GetIntegerv)
    return kind_name + ": the context is current but GL entry points could not be loaded";
  GLint major = 0, minor = 0;
  gl->GetIntegerv(GL_MAJOR_VERSION, &major);
  gl->GetIntegerv(GL_MINOR_VERSION, &minor);
  if (active_gl_fault() == GlFault::kOldGl) major = 3, minor = 0;
  const char* renderer = reinterpret_cast<const char*>(gl->GetString(GL_RENDERER));
  if (!renderer) renderer = "unknown renderer";
  gl_ = std::move(gl);
  gl_version_ = major * 10 + minor;
  software_ = known_software || renderer_is_software(renderer);
  description_ = kind_name + " (" + renderer + ", GL " + std::to_string(major) + "." + std::to_string(minor) + ")";
  return "";
}

}  // namespace kcbp::gl
