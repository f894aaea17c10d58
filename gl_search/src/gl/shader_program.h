// A linked GL program built from embedded shader files, each prefixed with its #version line and
// shaders/gpu_layout.h. Failures throw BackendError with the file name and the driver's log.
#pragma once
#include <initializer_list>
#include <string>
#include <utility>

struct GladGLContext;

namespace kcbp::gl {

class ShaderProgram {
 public:
  struct Stage {
    unsigned type;          // GL_VERTEX_SHADER, GL_FRAGMENT_SHADER, GL_COMPUTE_SHADER
    const char* file_name;  // in shaders/
  };
  // glsl_version: e.g. "330 core". who: the backend, for messages ("gl-pingpong").
  ShaderProgram(const GladGLContext& gl, std::initializer_list<Stage> stages, const char* glsl_version, const std::string& who);
  ~ShaderProgram();
  ShaderProgram(const ShaderProgram&) = delete;
  ShaderProgram& operator=(const ShaderProgram&) = delete;

  unsigned id() const { return program_; }
  // Location of a uniform the program must have; throws BackendError if the linker dropped it.
  int uniform(const char* name) const;

 private:
  const GladGLContext& gl_;
  std::string who_;
  unsigned program_ = 0;
};

}  // namespace kcbp::gl
