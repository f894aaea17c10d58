#include "gl/faults.h"

#include <cstdlib>
#include <cstring>

#include "kcbp/error.h"

namespace kcbp::gl {

const char* gl_fault_env_name() { return "KCBP_GL_FAULT"; }

GlFault active_gl_fault() {
  const char* value = std::getenv(gl_fault_env_name());
  if (!value || !*value) return GlFault::kNone;
  if (!std::strcmp(value, "nolib")) return GlFault::kNoLibrary;
  if (!std::strcmp(value, "nocontext")) return GlFault::kNoContext;
  if (!std::strcmp(value, "shader")) return GlFault::kShaderCompile;
  if (!std::strcmp(value, "oldgl")) return GlFault::kOldGl;
  throw InputError(std::string(gl_fault_env_name()) + "=" + value + " is not a known fault (nolib, nocontext, shader, oldgl)");
}

}  // namespace kcbp::gl
