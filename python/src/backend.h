// The support search named by a Python `backend=` argument.
#pragma once
#include <cstddef>
#include <memory>
#include <string>

#include "kcbp/support_search.h"

namespace kcbp::py {

// nullptr means kcbp's default (the fast CPU search). Without gl_search linked in, the gl-*
// names raise ValueError saying so; an unknown name raises ValueError listing the valid ones.
std::unique_ptr<SupportSearch> make_search(const std::string& backend, size_t work_hint);
// The names this build accepts, for messages and kcbp.backends().
const char* backend_names();

}  // namespace kcbp::py
