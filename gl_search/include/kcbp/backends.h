// Choosing a support-search backend by name, for the CLI, the plugin and the Python bindings.
// Names: "cpu" (the fast CPU search), "cpu-reference", "gl-zbuffer", "gl-pingpong", "gl-compute",
// and "auto". GL contexts: "auto", "egl", "osmesa", and the finer "egl-device" (EGL device platform,
// hardware first) and "egl-surfaceless" (Mesa's surfaceless platform); the environment variable
// KCBP_GL overrides "auto". Every GL backend returns the CPU reference's indices and offsets.
// Test hooks: KCBP_GL_FAULT=nolib|nocontext|shader|oldgl injects a failure (src/gl/faults.h);
// KCBP_GL_AUTO_SOFTWARE=1 lets "auto" take a software context whatever the problem size.
#pragma once
#include <cstddef>
#include <memory>
#include <string>

#include "kcbp/support_search.h"

namespace kcbp {

struct BackendRequest {
  std::string backend = "auto";
  std::string gl = "auto";
  size_t work_hint = 0;  // points x normals of the expected problem; "auto" picks GL only when big and on a hardware GPU
};

// A named GL backend that cannot run throws BackendError saying why; "auto" falls back to the CPU
// and says so in *out_log (when given). An unknown name throws InputError listing the valid ones.
std::unique_ptr<SupportSearch> make_support_search(const BackendRequest& request, std::string* out_log = nullptr);

}  // namespace kcbp
