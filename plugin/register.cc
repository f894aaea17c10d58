// Registers kcbp.collision when the library is loaded (mj_loadPluginLibrary, or linked in).
// Loading the same file again is a no-op (the loader runs this once per library image).
#include <mujoco/mjplugin.h>

#include "kcbp_collision.h"

namespace kcbp::plugin {

mjPLUGIN_LIB_INIT(kcbp_collision) { KcbpCollision::RegisterPlugin(); }

}  // namespace kcbp::plugin
