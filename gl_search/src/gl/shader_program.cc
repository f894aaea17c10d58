#include "gl/shader_program.h"

#include <glad/gl.h>

#include <atomic>
#include <string>
#include <vector>

#include <unistd.h>

#include "gl/faults.h"
#include "gl/shader_sources.h"
#include "kcbp/error.h"

namespace kcbp::gl {
namespace {

std::string info_log(const GladGLContext& gl, GLuint object, bool is_program) {
  GLint length = 0;
  (is_program ? gl.GetProgramiv : gl.GetShaderiv)(object, GL_INFO_LOG_LENGTH, &length);
  std::string log(length > 0 ? length : 0, '\0');
  if (length > 0) (is_program ? gl.GetProgramInfoLog : gl.GetShaderInfoLog)(object, length, nullptr, log.data());
  while (!log.empty() && (log.back() == '\0' || log.back() == '\n')) log.pop_back();
  return log;
}

}  // namespace

ShaderProgram::ShaderProgram(const GladGLContext& gl, std::initializer_list<Stage> stages, const char* glsl_version,
                             const std::string& who)
    : gl_(gl), who_(who) {
  const std::string version = std::string("#version ") + glsl_version + "\n";
  // An injected fault makes the real compiler fail, so the real log reaches the message. It is
  // code, not an #error: Mesa keys its shader cache on the preprocessed text, so a cached shader
  // plus an #error line (which preprocessing drops) still "compiles". A unique name per call
  // keeps the text out of any cache.
  static std::atomic<unsigned> injected{0};
  const std::string fault = active_gl_fault() == GlFault::kShaderCompile
                                ? "const int kcbp_fault = injected_by_KCBP_GL_FAULT_shader_" + std::to_string(getpid()) + "_" +
                                      std::to_string(++injected) + ";\n"
                                : "";
  const char* layout = shader_source("gpu_layout.h");
  std::vector<GLuint> shaders;
  auto cleanup = [&] {
    for (GLuint s : shaders) gl_.DeleteShader(s);
  };
  for (const Stage& stage : stages) {
    const char* body = shader_source(stage.file_name);
    if (!body || !layout) {
      cleanup();
      throw BackendError(who_ + ": shader " + stage.file_name + " was not embedded in the build");
    }
    const char* parts[] = {version.c_str(), layout, "\n", fault.c_str(), body};
    GLuint shader = gl_.CreateShader(stage.type);
    shaders.push_back(shader);
    gl_.ShaderSource(shader, 5, parts, nullptr);
    gl_.CompileShader(shader);
    GLint ok = GL_FALSE;
    gl_.GetShaderiv(shader, GL_COMPILE_STATUS, &ok);
    if (!ok) {
      const std::string log = info_log(gl_, shader, false);
      cleanup();
      throw BackendError(who_ + ": shader " + stage.file_name + " failed to compile:\n" + log);
    }
  }
  program_ = gl_.CreateProgram();
  for (GLuint s : shaders) gl_.AttachShader(program_, s);
  gl_.LinkProgram(program_);
  cleanup();  // the program keeps what it needs
  GLint ok = GL_FALSE;
  gl_.GetProgramiv(program_, GL_LINK_STATUS, &ok);
  if (!ok) {
    const std::string log = info_log(gl_, program_, true);
    gl_.DeleteProgram(program_);
    program_ = 0;
    throw BackendError(who_ + ": shader program failed to link:\n" + log);
  }
}

ShaderProgram::~ShaderProgram() {
  if (program_) gl_.DeleteProgram(program_);
}

int ShaderProgram::uniform(const char* name) const {
  const GLint location = gl_.GetUniformLocation(program_, name);
  if (location < 0) throw BackendError(who_ + ": the linked program has no uniform " + name);
  return location;
}

}  // namespace kcbp::gl
