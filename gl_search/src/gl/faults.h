// Injected faults, so that tests can walk every failure path of a GL backend on a machine where
// GL works. KCBP_GL_FAULT (read each time a backend is made) is one of:
//   nolib      the GL libraries (libEGL, libOSMesa) "cannot be opened"
//   nocontext  context creation asks for an impossible GL version, so the driver refuses it
//   shader     every shader gets an #error line, so the driver's compiler fails with its log
//   oldgl      the context reports GL 3.0, below what every technique needs
// The faults run the real failure code: only the input that triggers it is forced.
#pragma once
#include <string>

namespace kcbp::gl {

enum class GlFault { kNone, kNoLibrary, kNoContext, kShaderCompile, kOldGl };

// Throws InputError for a value that is none of the above (a typo must not look like "no fault").
GlFault active_gl_fault();
const char* gl_fault_env_name();  // "KCBP_GL_FAULT", for messages

}  // namespace kcbp::gl
