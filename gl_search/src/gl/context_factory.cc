// Choosing and opening a context by kind.
#include "gl/gl_context.h"
#include "kcbp/error.h"

namespace kcbp::gl {

ContextKind parse_context_kind(const std::string& name) {
  if (name == "auto") return ContextKind::kAuto;
  if (name == "egl") return ContextKind::kEgl;
  if (name == "egl-device") return ContextKind::kEglDevice;
  if (name == "egl-surfaceless") return ContextKind::kEglSurfaceless;
  if (name == "osmesa") return ContextKind::kOsMesa;
  throw InputError("GL context '" + name + "' is not one of auto, egl, egl-device, egl-surfaceless, osmesa");
}

const char* context_kind_name(ContextKind kind) {
  switch (kind) {
    case ContextKind::kAuto: return "auto";
    case ContextKind::kEgl: return "egl";
    case ContextKind::kEglDevice: return "egl-device";
    case ContextKind::kEglSurfaceless: return "egl-surfaceless";
    case ContextKind::kOsMesa: return "osmesa";
  }
  return "?";
}

Expected<std::unique_ptr<GlContext>> open_context(ContextKind kind) {
  if (kind == ContextKind::kOsMesa) return open_osmesa_context();
  if (kind != ContextKind::kAuto) return open_egl_context(kind);
  auto egl = open_egl_context(ContextKind::kEgl);
  if (egl.ok()) return egl;
  auto osmesa = open_osmesa_context();
  if (osmesa.ok()) return osmesa;
  return Expected<std::unique_ptr<GlContext>>::failure(egl.error() + "; " + osmesa.error());
}

}  // namespace kcbp::gl
