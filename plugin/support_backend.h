// The support search a build uses, chosen by the instance's `backend` and `gl` keys.
// Builds without gl_search (KCBP_BUILD_GL=OFF) offer only "auto" and "cpu".
#pragma once
#include <cstddef>
#include <memory>
#include <string>

#include "config.h"
#include "kcbp/support_search.h"

namespace kcbp::plugin {

// False (with a message naming instance, key and value) when this build lacks the backend.
bool CheckBackendAvailable(const InstanceConfig& config, std::string* error);

// Null means the core's own fast CPU search. Throws BackendError when a named GL backend cannot
// run here ("auto" falls back to the CPU instead).
std::unique_ptr<SupportSearch> MakeSearch(const InstanceConfig& config, size_t num_points);

}  // namespace kcbp::plugin
