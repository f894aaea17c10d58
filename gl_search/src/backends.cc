// make_support_search: the CPU searches from kcbp_core, the GL ones from this library, and the
// "auto" policy between them.
#include "kcbp/backends.h"

#include <cstdio>
#include <cstdlib>
#include <mutex>
#include <set>

#include "gl/faults.h"
#include "gl/gl_context.h"
#include "kcbp/error.h"
#include "search/gl_support_search.h"

namespace kcbp {
namespace {

// Below this many point-normal pairs the upload and readback cost more than the CPU search takes
// (1M points x 4 normals: ~10 ms on the CPU).
constexpr size_t kAutoMinWork = size_t{1} << 22;

const gl::TechniqueInfo* gl_technique(const std::string& name) {
  if (name == "gl-zbuffer") return &gl::zbuffer_technique();
  if (name == "gl-pingpong") return &gl::pingpong_technique();
  if (name == "gl-compute") return &gl::compute_technique();
  return nullptr;
}

bool env_flag(const char* name) {
  const char* v = std::getenv(name);
  return v && *v && std::string(v) != "0";
}

// KCBP_GL replaces "auto" (only "auto": an explicit choice in the request wins).
std::string context_name(const BackendRequest& request) {
  const char* env = std::getenv("KCBP_GL");
  return request.gl == "auto" && env && *env ? std::string(env) : request.gl;
}

// Says the auto choice: into *out_log every time, else once per distinct line on stderr.
void log_choice(const std::string& line, std::string* out_log) {
  if (out_log) {
    *out_log += line + "\n";
    return;
  }
  static std::mutex mutex;
  static std::set<std::string> said;
  const std::lock_guard<std::mutex> lock(mutex);
  if (said.insert(line).second) std::fprintf(stderr, "%s\n", line.c_str());
}

std::unique_ptr<SupportSearch> make_auto(const BackendRequest& request, std::string* out_log) {
  const std::string gl_name = context_name(request);
  const gl::ContextKind kind = gl::parse_context_kind(gl_name);  // a bad name is an error even under auto
  gl::active_gl_fault();                                         // so is a bad KCBP_GL_FAULT
  // KCBP_GL_AUTO_SOFTWARE=1 lets auto take a software context: tests use it to reach the fallback.
  const bool allow_software = env_flag("KCBP_GL_AUTO_SOFTWARE");
  auto cpu = [&](const std::string& why) {
    log_choice("kcbp: support search auto -> cpu (" + why + ")", out_log);
    return make_cpu_fast_search();
  };
  if (request.work_hint < kAutoMinWork && !allow_software)
    return cpu("problem of " + std::to_string(request.work_hint) + " point-normal pairs is below the GL threshold of " +
               std::to_string(kAutoMinWork));
  if (!allow_software) {
    if (kind == gl::ContextKind::kOsMesa || kind == gl::ContextKind::kEglSurfaceless)
      return cpu("GL context '" + gl_name + "' renders in software, slower than the CPU");
    std::string detail;
    if (!gl::egl_has_hardware_device(&detail)) return cpu("no hardware GPU: " + detail);
  }
  // Hardware first (egl-device picks it), compute where GL 4.3 exists, else ping-pong.
  const gl::ContextKind open_kind = kind == gl::ContextKind::kAuto && !allow_software ? gl::ContextKind::kEglDevice : kind;
  std::string errors;
  for (const gl::TechniqueInfo* t : {&gl::compute_technique(), &gl::pingpong_technique()}) {
    try {
      auto search = std::make_unique<gl::GlSupportSearch>(*t, open_kind);
      if (!allow_software && search->is_software()) {
        errors += std::string(errors.empty() ? "" : "; ") + t->name + ": the context is software";
        continue;
      }
      log_choice("kcbp: support search auto -> " + search->name() + " (" +
                     (allow_software ? std::string("KCBP_GL_AUTO_SOFTWARE=1") : "hardware GPU, " + std::to_string(request.work_hint) + " point-normal pairs") +
                     ")", out_log);
      return search;
    } catch (const BackendError& e) {
      errors += std::string(errors.empty() ? "" : "; ") + e.what();
    }
  }
  return cpu("GL failed: " + errors);
}

}  // namespace

std::unique_ptr<SupportSearch> make_support_search(const BackendRequest& request, std::string* out_log) {
  if (request.backend == "cpu") return make_cpu_fast_search();
  if (request.backend == "cpu-reference") return make_cpu_reference_search();
  if (request.backend == "auto") return make_auto(request, out_log);
  if (const gl::TechniqueInfo* technique = gl_technique(request.backend)) {
    gl::active_gl_fault();  // a bad KCBP_GL_FAULT is an InputError here, not a BackendError from the GL thread
    return std::make_unique<gl::GlSupportSearch>(*technique, gl::parse_context_kind(context_name(request)));
  }
  throw InputError("support search backend '" + request.backend +
                   "' is not one of cpu, cpu-reference, gl-zbuffer, gl-pingpong, gl-compute, auto");
}

}  // namespace kcbp
