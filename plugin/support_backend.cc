#include "support_backend.h"

#include <cstdio>

#ifdef KCBP_HAVE_GL
#include "kcbp/backends.h"
#endif

namespace kcbp::plugin {

bool CheckBackendAvailable(const InstanceConfig& config, std::string* error) {
#ifdef KCBP_HAVE_GL
  return true;
#else
  if (config.backend == "auto" || config.backend == "cpu") return true;
  *error = "kcbp.collision instance '" + config.name + "': config 'backend' must be one of auto, cpu " +
           "(this build has no OpenGL support search), got '" + config.backend + "'";
  return false;
#endif
}

std::unique_ptr<SupportSearch> MakeSearch(const InstanceConfig& config, size_t num_points) {
#ifdef KCBP_HAVE_GL
  BackendRequest request;
  request.backend = config.backend;
  request.gl = config.gl;
  request.work_hint = num_points * static_cast<size_t>(config.k);
  std::string log;
  auto search = make_support_search(request, &log);
  if (config.verbose && !log.empty()) std::fprintf(stderr, "kcbp.collision: %s\n", log.c_str());
  return search;
#else
  return nullptr;
#endif
}

}  // namespace kcbp::plugin
