#include "gl/dynamic_library.h"

#include <dlfcn.h>

#include <map>
#include <mutex>

#include "gl/faults.h"

namespace kcbp::gl {

void* open_shared_library(std::initializer_list<const char*> names, std::string* out_error) {
  static std::mutex mutex;
  static std::map<std::string, void*> opened;  // first name -> handle
  const std::lock_guard<std::mutex> lock(mutex);
  const std::string key = *names.begin();
  if (active_gl_fault() == GlFault::kNoLibrary) {
    if (out_error) *out_error = "cannot open " + key + " (" + gl_fault_env_name() + "=nolib)";
    return nullptr;
  }
  if (auto it = opened.find(key); it != opened.end()) return it->second;
  std::string tried;
  for (const char* name : names) {
    if (void* handle = dlopen(name, RTLD_NOW | RTLD_LOCAL)) return opened[key] = handle;
    const char* why = dlerror();
    tried += std::string(tried.empty() ? "" : "; ") + (why ? why : name);
  }
  if (out_error) *out_error = "cannot open " + key + ": " + tried;
  return nullptr;
}

void* library_symbol(void* library, const char* name) { return library ? dlsym(library, name) : nullptr; }

}  // namespace kcbp::gl
