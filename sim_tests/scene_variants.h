// Loading a scene of models/scenes/ in the forms the tests and the benchmark compare:
// as written (kcbp), with every kcbp.collision use removed (MuJoCo's hull collision), and with
// kcbp's mesh geoms turned into type="sdf" (MuJoCo's own octree SDF collision).
#pragma once
#include <cstddef>
#include <memory>
#include <string>

#include <mujoco/mujoco.h>

namespace kcbp::sim {

// kKcbpQueried: kcbp with `persist` 0, every step queried (for the benchmark's exact-path figures).
enum class Variant { kKcbp, kKcbpQueried, kHull, kSdf };
const char* VariantName(Variant v);

struct ModelDeleter { void operator()(mjModel* m) const { mj_deleteModel(m); } };
struct DataDeleter { void operator()(mjData* d) const { mj_deleteData(d); } };
using ModelPtr = std::unique_ptr<mjModel, ModelDeleter>;
using DataPtr = std::unique_ptr<mjData, DataDeleter>;

// models/ of this checkout: $KCBP_MODELS, else the path compiled in.
std::string ModelsDir();
std::string ScenePath(const std::string& file);  // models/scenes/<file>

// Parses `path`, rewrites it for `variant` and compiles it. Null with *error set on failure;
// *compile_seconds (when given) gets the time of mj_compile alone.
ModelPtr LoadScene(const std::string& path, Variant variant, std::string* error,
                   double* compile_seconds = nullptr);
// The text of models/scenes/<file>, its meshdir made absolute so that LoadXmlString compiles it.
std::string SceneText(const std::string& file);
// The scene as written, with <config key="KEY" value="VALUE"/> added to its kcbp.collision
// instance (written <instance name="kcbp"/> in every scene of models/scenes/).
ModelPtr LoadSceneWithConfig(const std::string& file, const std::string& key, const std::string& value, std::string* error);
// The scripted actuation of scenes that have actuators, to call before each mj_step: for
// gripper_mug.xml (actuators "lift" and "fingers_actuator") descend 75 mm in 0.5 s, then close
// from 0.6 s on, so that the pads squeeze the mug; nothing for the other scenes.
void ScriptedControls(const mjModel* m, mjData* d);
// Compiles inline MJCF (no files needed: builtin meshes only).
ModelPtr LoadXmlString(const std::string& xml, std::string* error);

}  // namespace kcbp::sim

namespace kcbp::sim {
// $KCBP_PLUGIN_DIR/libkcbp_collision.so (else the build's lib/), loaded once per process.
std::string PluginPath();
void LoadKcbpPlugin();
// kcbp's build cache (plugin/kcbp_collision_api.h), through the loaded plugin library: false /
// -1 when the library does not export the call. The capacity call returns the capacity before.
bool ClearKcbpBuildCache();
long long SetKcbpBuildCacheCapacity(size_t bytes);
}  // namespace kcbp::sim
