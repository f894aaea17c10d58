// OSMesa (Mesa's off-screen, software) core-profile context. libOSMesa is opened with dlopen.
// This file includes osmesa.h, which includes GL/gl.h, so it must not include glad (see
// gl_loader.cc, which loads the entry points).
#include <GL/osmesa.h>

#include <mutex>
#include <type_traits>

#include "gl/dynamic_library.h"
#include "gl/faults.h"
#include "gl/gl_context.h"

namespace kcbp::gl {
namespace {

struct OsMesaApi {
  decltype(&OSMesaCreateContextAttribs) CreateContextAttribs = nullptr;
  decltype(&OSMesaMakeCurrent) MakeCurrent = nullptr;
  decltype(&OSMesaDestroyContext) DestroyContext = nullptr;
  decltype(&OSMesaGetProcAddress) GetProcAddress = nullptr;
  std::string error;
};

const OsMesaApi& osmesa_api() {
  static OsMesaApi api;
  static std::once_flag once;
  static OsMesaApi faulted;
  if (active_gl_fault() == GlFault::kNoLibrary) {
    open_shared_library({"libOSMesa.so.8"}, &faulted.error);
    return faulted;
  }
  std::call_once(once, [] {
    void* lib = open_shared_library({"libOSMesa.so.8", "libOSMesa.so.6", "libOSMesa.so"}, &api.error);
    if (!lib) return;
    auto sym = [&](auto& fn, const char* name) { fn = reinterpret_cast<std::decay_t<decltype(fn)>>(library_symbol(lib, name)); };
    sym(api.CreateContextAttribs, "OSMesaCreateContextAttribs");
    sym(api.MakeCurrent, "OSMesaMakeCurrent");
    sym(api.DestroyContext, "OSMesaDestroyContext");
    sym(api.GetProcAddress, "OSMesaGetProcAddress");
    if (!api.CreateContextAttribs || !api.MakeCurrent || !api.DestroyContext || !api.GetProcAddress)
      api.error = "libOSMesa lacks OSMesaCreateContextAttribs (Mesa older than 11.2?)";
  });
  return api;
}

// OSMesaGetProcAddress has the right shape but returns a void(*)(); adapt it for the loader.
void* osmesa_proc(const char* name) { return reinterpret_cast<void*>(osmesa_api().GetProcAddress(name)); }

class OsMesaContext final : public GlContext {
 public:
  explicit OsMesaContext(const OsMesaApi& api) : api_(api) {}
  ~OsMesaContext() override {
    if (context_) {
      api_.MakeCurrent(nullptr, nullptr, 0, 0, 0);
      api_.DestroyContext(context_);
    }
  }

  std::string open() {
    const bool fault = active_gl_fault() == GlFault::kNoContext;
    const int versions[][2] = {{4, 6}, {4, 5}, {4, 3}, {3, 3}};
    for (const auto& v : versions) {
      const int attribs[] = {OSMESA_FORMAT, OSMESA_RGBA, OSMESA_DEPTH_BITS, 0, OSMESA_STENCIL_BITS, 0,
                             OSMESA_PROFILE, OSMESA_CORE_PROFILE,
                             OSMESA_CONTEXT_MAJOR_VERSION, fault ? 9 : v[0], OSMESA_CONTEXT_MINOR_VERSION, fault ? 9 : v[1], 0};
      if ((context_ = api_.CreateContextAttribs(attribs, nullptr))) break;
    }
    if (!context_)
      return std::string("osmesa: OSMesaCreateContextAttribs refused every GL core version from 4.6 to 3.3") +
             (fault ? std::string(" [") + gl_fault_env_name() + "=nocontext]" : "");
    // OSMesa needs a colour buffer to make a context current; the searches render into FBOs.
    if (!api_.MakeCurrent(context_, pixel_, GL_UNSIGNED_BYTE, 1, 1)) return "osmesa: OSMesaMakeCurrent failed";
    return load_entry_points(osmesa_proc, "osmesa", true);
  }

 private:
  const OsMesaApi& api_;
  OSMesaContext context_ = nullptr;
  unsigned char pixel_[4] = {};
};

}  // namespace

Expected<std::unique_ptr<GlContext>> open_osmesa_context() {
  using Result = Expected<std::unique_ptr<GlContext>>;
  const OsMesaApi& api = osmesa_api();
  if (!api.error.empty()) return Result::failure("OSMesa: " + api.error);
  auto context = std::make_unique<OsMesaContext>(api);
  std::string error = context->open();
  if (!error.empty()) return Result::failure(error);
  return std::unique_ptr<GlContext>(std::move(context));
}

}  // namespace kcbp::gl
