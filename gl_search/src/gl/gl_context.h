// A headless OpenGL context, current on the thread that opened it (see gl_worker.h). One backend
// per folder: egl/ (device or surfaceless platform) and osmesa/. The GL entry points live in a
// glad context struct, not in globals, because an EGL and an OSMesa context may coexist.
#pragma once
#include <memory>
#include <string>

#include "gl/expected.h"

struct GladGLContext;

namespace kcbp::gl {

enum class ContextKind {
  kAuto,            // EGL (hardware device, else surfaceless, else software device), else OSMesa
  kEgl,             // EGL only, in the order above
  kEglDevice,       // EGL device platform: a hardware device if any, else a software one
  kEglSurfaceless,  // EGL_PLATFORM_SURFACELESS_MESA
  kOsMesa,          // OSMesa core profile
};

// "auto", "egl", "egl-device", "egl-surfaceless", "osmesa"; throws InputError otherwise.
ContextKind parse_context_kind(const std::string& name);
const char* context_kind_name(ContextKind kind);

class GlContext {
 public:
  virtual ~GlContext() = default;
  GlContext(const GlContext&) = delete;
  GlContext& operator=(const GlContext&) = delete;

  const GladGLContext& gl() const { return *gl_; }
  // What was opened, e.g. "egl-device (llvmpipe (LLVM 15.0.6, 256 bits), GL 4.5)".
  const std::string& description() const { return description_; }
  bool is_software() const { return software_; }
  int gl_version() const { return gl_version_; }  // major * 10 + minor, e.g. 45

 protected:
  GlContext() = default;
  // Loads the entry points through get_proc (eglGetProcAddress or OSMesaGetProcAddress) once the
  // context is current, and fills description, version and software. Returns "" or an error.
  // known_software: the platform already said so (EGL_MESA_device_software, OSMesa).
  std::string load_entry_points(void* (*get_proc)(const char* name), const std::string& kind_name, bool known_software);

 private:
  std::shared_ptr<GladGLContext> gl_;
  std::string description_;
  bool software_ = false;
  int gl_version_ = 0;
};

// Opens a context of the given kind on the calling thread, or says why none could be opened.
Expected<std::unique_ptr<GlContext>> open_context(ContextKind kind);
Expected<std::unique_ptr<GlContext>> open_egl_context(ContextKind kind);  // kEgl, kEglDevice, kEglSurfaceless
Expected<std::unique_ptr<GlContext>> open_osmesa_context();

// Whether EGL offers a hardware device (one without EGL_MESA_device_software), without opening
// a context. Cached after the first call. *out_detail (if given) says what was found.
bool egl_has_hardware_device(std::string* out_detail);

}  // namespace kcbp::gl
