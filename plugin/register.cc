// Registers kcbp.collision when the library is loaded (mj_loadPluginLibrary, or linked in).
// Loading the same file again is a no-op (the loader runs this once per library image).
#include <mujoco/mjplugin.h>

#include "kcbp_collision.h"
#include "kcbp_collision_api.h"
#include "model_build.h"

namespace kcbp::plugin {

mjPLUGIN_LIB_INIT(kcbp_collision) { KcbpCollision::RegisterPlugin(); }

}  // namespace kcbp::plugin

// The C API of kcbp_collision_api.h.
extern "C" void kcbp_clear_build_cache(void) { kcbp::plugin::ClearBuildCache(); }
extern "C" size_t kcbp_set_build_cache_capacity(size_t bytes) { return kcbp::plugin::SetBuildCacheCapacity(bytes); }
