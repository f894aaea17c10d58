// Opening libEGL / libOSMesa at run time, so that kcbp links no GL library: on a machine without
// them a GL backend reports an error instead of the program failing to start, and -lEGL and
// -lOSMesa never compete for the gl* symbols of one process.
#pragma once
#include <initializer_list>
#include <string>

namespace kcbp::gl {

// The first of `names` that dlopen accepts, or nullptr with *out_error saying what was tried.
// Handles are cached per process and never closed: drivers keep thread-local state and atexit
// handlers that outlive any one context.
void* open_shared_library(std::initializer_list<const char*> names, std::string* out_error);
void* library_symbol(void* library, const char* name);

}  // namespace kcbp::gl
