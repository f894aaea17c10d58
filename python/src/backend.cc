#include "backend.h"

#include "kcbp/error.h"
#ifdef KCBP_HAVE_GL
#include "kcbp/backends.h"
#endif

namespace kcbp::py {

const char* backend_names() {
#ifdef KCBP_HAVE_GL
  return "auto, cpu, cpu-reference, gl-zbuffer, gl-pingpong, gl-compute";
#else
  return "auto, cpu, cpu-reference";
#endif
}

std::unique_ptr<SupportSearch> make_search(const std::string& backend, size_t work_hint) {
#ifdef KCBP_HAVE_GL
  BackendRequest request;
  request.backend = backend;
  request.work_hint = work_hint;
  return make_support_search(request);
#else
  if (backend == "auto" || backend == "cpu") return nullptr;
  if (backend == "cpu-reference") return make_cpu_reference_search();
  if (backend.rfind("gl-", 0) == 0)
    throw InputError("backend '" + backend + "': this kcbp extension was built without gl_search "
                     "(reinstall with -C cmake.define.KCBP_PY_GL=ON); available: " + backend_names());
  throw InputError("unknown backend '" + backend + "'; available: " + backend_names());
#endif
}

}  // namespace kcbp::py
