// EGL contexts without a window: the device platform (EGL_EXT_platform_device), preferring a
// hardware device, or Mesa's surfaceless platform. libEGL is opened with dlopen; core entry
// points come from dlsym, extension ones from eglGetProcAddress.
#define EGL_EGL_PROTOTYPES 0
#include <EGL/egl.h>
#include <EGL/eglext.h>

#include <cstdio>
#include <cstring>
#include <mutex>
#include <type_traits>
#include <vector>

#include "gl/dynamic_library.h"
#include "gl/faults.h"
#include "gl/gl_context.h"

namespace kcbp::gl {
namespace {

struct EglApi {
  PFNEGLGETPROCADDRESSPROC GetProcAddress = nullptr;
  PFNEGLQUERYSTRINGPROC QueryString = nullptr;
  PFNEGLGETERRORPROC GetError = nullptr;
  PFNEGLINITIALIZEPROC Initialize = nullptr;
  PFNEGLTERMINATEPROC Terminate = nullptr;
  PFNEGLBINDAPIPROC BindAPI = nullptr;
  PFNEGLCHOOSECONFIGPROC ChooseConfig = nullptr;
  PFNEGLCREATECONTEXTPROC CreateContext = nullptr;
  PFNEGLDESTROYCONTEXTPROC DestroyContext = nullptr;
  PFNEGLMAKECURRENTPROC MakeCurrent = nullptr;
  PFNEGLRELEASETHREADPROC ReleaseThread = nullptr;
  PFNEGLGETPLATFORMDISPLAYEXTPROC GetPlatformDisplayEXT = nullptr;
  PFNEGLQUERYDEVICESEXTPROC QueryDevicesEXT = nullptr;
  PFNEGLQUERYDEVICESTRINGEXTPROC QueryDeviceStringEXT = nullptr;
  std::string error;  // why the API is unusable, "" when it is
};

bool has_word(const char* list, const char* word) {
  if (!list) return false;
  const size_t n = std::strlen(word);
  for (const char* p = list; (p = std::strstr(p, word)); p += n)
    if ((p == list || p[-1] == ' ') && (p[n] == ' ' || p[n] == '\0')) return true;
  return false;
}

// Loaded once per process; a nolib fault is honoured on every call so tests can toggle it.
const EglApi& egl_api() {
  static EglApi api;
  static std::once_flag once;
  static EglApi faulted;
  if (active_gl_fault() == GlFault::kNoLibrary) {
    open_shared_library({"libEGL.so.1"}, &faulted.error);
    return faulted;
  }
  std::call_once(once, [] {
    void* lib = open_shared_library({"libEGL.so.1", "libEGL.so"}, &api.error);
    if (!lib) return;
    auto sym = [&](auto& fn, const char* name) { fn = reinterpret_cast<std::decay_t<decltype(fn)>>(library_symbol(lib, name)); };
    sym(api.GetProcAddress, "eglGetProcAddress");
    sym(api.QueryString, "eglQueryString");
    sym(api.GetError, "eglGetError");
    sym(api.Initialize, "eglInitialize");
    sym(api.Terminate, "eglTerminate");
    sym(api.BindAPI, "eglBindAPI");
    sym(api.ChooseConfig, "eglChooseConfig");
    sym(api.CreateContext, "eglCreateContext");
    sym(api.DestroyContext, "eglDestroyContext");
    sym(api.MakeCurrent, "eglMakeCurrent");
    sym(api.ReleaseThread, "eglReleaseThread");
    if (!api.GetProcAddress || !api.QueryString || !api.Initialize || !api.CreateContext || !api.MakeCurrent) {
      api.error = "libEGL.so.1 lacks core EGL 1.4 entry points";
      return;
    }
    const char* client = api.QueryString(EGL_NO_DISPLAY, EGL_EXTENSIONS);
    auto ext = [&](auto& fn, const char* name) { fn = reinterpret_cast<std::decay_t<decltype(fn)>>(api.GetProcAddress(name)); };
    if (has_word(client, "EGL_EXT_platform_base")) ext(api.GetPlatformDisplayEXT, "eglGetPlatformDisplayEXT");
    if (has_word(client, "EGL_EXT_device_enumeration") || has_word(client, "EGL_EXT_device_base")) {
      ext(api.QueryDevicesEXT, "eglQueryDevicesEXT");
      ext(api.QueryDeviceStringEXT, "eglQueryDeviceStringEXT");
    }
    if (!api.GetPlatformDisplayEXT) api.error = "libEGL lacks EGL_EXT_platform_base (no headless platform)";
  });
  return api;
}

std::string egl_error_text(const EglApi& api) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "EGL error 0x%04x", api.GetError ? static_cast<unsigned>(api.GetError()) : 0u);
  return buf;
}

struct EglDevices {
  std::vector<EGLDeviceEXT> hardware, software;
};

EglDevices list_devices(const EglApi& api) {
  EglDevices out;
  if (!api.QueryDevicesEXT) return out;
  EGLint count = 0;
  if (!api.QueryDevicesEXT(0, nullptr, &count) || count <= 0) return out;
  std::vector<EGLDeviceEXT> devices(count);
  if (!api.QueryDevicesEXT(count, devices.data(), &count)) return out;
  for (EGLint i = 0; i < count; ++i) {
    const char* ext = api.QueryDeviceStringEXT ? api.QueryDeviceStringEXT(devices[i], EGL_EXTENSIONS) : nullptr;
    (has_word(ext, "EGL_MESA_device_software") ? out.software : out.hardware).push_back(devices[i]);
  }
  return out;
}

// Only the thread that made the context current may use it; the worker thread destroys it.
class EglContext final : public GlContext {
 public:
  EglContext(const EglApi& api, EGLDisplay display, bool own_display) : api_(api), display_(display), own_display_(own_display) {}
  ~EglContext() override {
    if (context_ != EGL_NO_CONTEXT) {
      api_.MakeCurrent(display_, EGL_NO_SURFACE, EGL_NO_SURFACE, EGL_NO_CONTEXT);
      api_.DestroyContext(display_, context_);
    }
    if (api_.ReleaseThread) api_.ReleaseThread();
    // A display returned by eglGetPlatformDisplayEXT is shared process-wide (MuJoCo's renderer may
    // hold the same one): terminate it only when EGL_KHR_display_reference counts our reference.
    if (own_display_ && api_.Terminate) api_.Terminate(display_);
  }

  std::string open(const char* kind_name, bool software) {
    EGLint major = 0, minor = 0;
    if (!api_.Initialize(display_, &major, &minor)) return std::string(kind_name) + ": eglInitialize failed (" + egl_error_text(api_) + ")";
    if (!api_.BindAPI(EGL_OPENGL_API)) return std::string(kind_name) + ": eglBindAPI(EGL_OPENGL_API) failed (" + egl_error_text(api_) + ")";
    const char* display_ext = api_.QueryString(display_, EGL_EXTENSIONS);
    if (!has_word(display_ext, "EGL_KHR_surfaceless_context"))
      return std::string(kind_name) + ": the display lacks EGL_KHR_surfaceless_context";
    EGLConfig config = EGL_NO_CONFIG_KHR;
    if (!has_word(display_ext, "EGL_KHR_no_config_context")) {
      const EGLint want[] = {EGL_RENDERABLE_TYPE, EGL_OPENGL_BIT, EGL_NONE};
      EGLint found = 0;
      if (!api_.ChooseConfig(display_, want, &config, 1, &found) || found < 1)
        return std::string(kind_name) + ": no EGL config renders OpenGL";
    }
    // Newest first; the techniques check the version they need. An injected fault asks for 9.9.
    const int versions[][2] = {{4, 6}, {4, 5}, {4, 3}, {3, 3}};
    for (const auto& v : versions) {
      const bool fault = active_gl_fault() == GlFault::kNoContext;
      const EGLint attribs[] = {EGL_CONTEXT_MAJOR_VERSION, fault ? 9 : v[0], EGL_CONTEXT_MINOR_VERSION, fault ? 9 : v[1],
                                EGL_CONTEXT_OPENGL_PROFILE_MASK, EGL_CONTEXT_OPENGL_CORE_PROFILE_BIT, EGL_NONE};
      context_ = api_.CreateContext(display_, config, EGL_NO_CONTEXT, attribs);
      if (context_ != EGL_NO_CONTEXT) break;
    }
    if (context_ == EGL_NO_CONTEXT)
      return std::string(kind_name) + ": eglCreateContext refused every GL core version from 4.6 to 3.3 (" + egl_error_text(api_) + ")" +
             (active_gl_fault() == GlFault::kNoContext ? std::string(" [") + gl_fault_env_name() + "=nocontext]" : "");
    if (!api_.MakeCurrent(display_, EGL_NO_SURFACE, EGL_NO_SURFACE, context_))
      return std::string(kind_name) + ": eglMakeCurrent without a surface failed (" + egl_error_text(api_) + ")";
    return load_entry_points(reinterpret_cast<void* (*)(const char*)>(api_.GetProcAddress), kind_name, software);
  }

 private:
  const EglApi& api_;
  EGLDisplay display_;
  bool own_display_;
  EGLContext context_ = EGL_NO_CONTEXT;
};

Expected<std::unique_ptr<GlContext>> open_on_display(const EglApi& api, EGLenum platform, void* native, const char* kind_name,
                                                     bool software) {
  // With EGL_KHR_display_reference the display counts references and eglTerminate is ours to call.
  const bool counted = has_word(api.QueryString(EGL_NO_DISPLAY, EGL_EXTENSIONS), "EGL_KHR_display_reference");
  const EGLint track[] = {EGL_TRACK_REFERENCES_KHR, EGL_TRUE, EGL_NONE};
  EGLDisplay display = api.GetPlatformDisplayEXT(platform, native, counted ? track : nullptr);
  if (display == EGL_NO_DISPLAY)
    return Expected<std::unique_ptr<GlContext>>::failure(std::string(kind_name) + ": no EGL display (" + egl_error_text(api) + ")");
  auto context = std::make_unique<EglContext>(api, display, counted);
  std::string error = context->open(kind_name, software);
  if (!error.empty()) return Expected<std::unique_ptr<GlContext>>::failure(error);
  return std::unique_ptr<GlContext>(std::move(context));
}

}  // namespace

Expected<std::unique_ptr<GlContext>> open_egl_context(ContextKind kind) {
  using Result = Expected<std::unique_ptr<GlContext>>;
  const EglApi& api = egl_api();
  if (!api.error.empty()) return Result::failure("EGL: " + api.error);
  const EglDevices devices = list_devices(api);
  const char* client = api.QueryString(EGL_NO_DISPLAY, EGL_EXTENSIONS);
  const bool has_device_platform = has_word(client, "EGL_EXT_platform_device") && (devices.hardware.size() + devices.software.size()) > 0;
  const bool has_surfaceless = has_word(client, "EGL_MESA_platform_surfaceless");
  std::string errors;
  auto attempt = [&](EGLenum platform, void* native, const char* name, bool software) -> Result {
    Result r = open_on_display(api, platform, native, name, software);
    if (!r.ok()) errors += (errors.empty() ? "" : "; ") + r.error();
    return r;
  };
  // Hardware devices first (auto, egl, egl-device), then surfaceless, then software devices.
  if (kind != ContextKind::kEglSurfaceless && has_device_platform)
    for (EGLDeviceEXT d : devices.hardware)
      if (Result r = attempt(EGL_PLATFORM_DEVICE_EXT, d, "egl-device", false); r.ok()) return r;
  if (kind != ContextKind::kEglDevice && has_surfaceless)
    if (Result r = attempt(EGL_PLATFORM_SURFACELESS_MESA, EGL_DEFAULT_DISPLAY, "egl-surfaceless", false); r.ok()) return r;
  if (kind != ContextKind::kEglSurfaceless && has_device_platform)
    for (EGLDeviceEXT d : devices.software)
      if (Result r = attempt(EGL_PLATFORM_DEVICE_EXT, d, "egl-device", true); r.ok()) return r;
  if (errors.empty()) {
    if (kind == ContextKind::kEglDevice) errors = "EGL offers no device (EGL_EXT_platform_device / EGL_EXT_device_enumeration)";
    else if (kind == ContextKind::kEglSurfaceless) errors = "EGL offers no EGL_MESA_platform_surfaceless";
    else errors = "EGL offers neither a device nor the surfaceless platform";
  }
  return Result::failure("EGL: " + errors);
}

bool egl_has_hardware_device(std::string* out_detail) {
  static std::once_flag once;
  static bool hardware = false;
  static std::string detail;
  if (active_gl_fault() == GlFault::kNoLibrary) {
    if (out_detail) *out_detail = std::string("EGL: cannot open libEGL.so.1 (") + gl_fault_env_name() + "=nolib)";
    return false;
  }
  std::call_once(once, [] {
    const EglApi& api = egl_api();
    if (!api.error.empty()) {
      detail = "EGL: " + api.error;
      return;
    }
    const EglDevices d = list_devices(api);
    hardware = !d.hardware.empty();
    detail = "EGL devices: " + std::to_string(d.hardware.size()) + " hardware, " + std::to_string(d.software.size()) + " software";
  });
  if (out_detail) *out_detail = detail;
  return hardware;
}

}  // namespace kcbp::gl
