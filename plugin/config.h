// The settings of one kcbp.collision instance, read from its MJCF <config> keys.
// Every key is optional; the defaults below are the documented ones (plugin/README.md).
#pragma once
#include <array>
#include <string>

#include <mujoco/mjmodel.h>

namespace kcbp::plugin {

// Keys in the order MuJoCo's registration lists them. Unknown keys are MuJoCo's compile error.
inline constexpr int kNumConfigKeys = 17;
inline constexpr std::array<const char*, kNumConfigKeys> kConfigKeys = {
    "k", "keep", "grid", "leaf", "backend", "gl", "maxcontact", "vis_depth", "vis_geom", "verbose", "convex", "coherence",
    "quality", "memory", "persist", "plane", "track"};

struct InstanceConfig {
  std::string name;         // instance name from MJCF, used in every message
  // How each mesh's bounding-volume hierarchy is built (see kcbp::MeshBvhOptions).
  int k = 26;               // planes per node volume, [4, 1024]
  int keep = -1;            // the thesis's a (largest hull faces kept as normals); -1: min(6, k / 4)
  int grid = 10;            // the thesis's xi (approximate-hull grid cells per side), [1, 1000]
  int leaf = 8;             // triangles per leaf, [1, 64] (MeshBvhOptions::leaf)
  std::string backend = "auto";  // support search: auto, cpu, gl-zbuffer, gl-pingpong, gl-compute
  std::string gl = "auto";       // GL context for the gl-* backends: auto, egl, osmesa
  // BVH topology quality (kcbp::MeshBvhOptions::quality): low, medium, high. Low by default:
  // compile time is a load-time cost every user pays, and steps run mostly from the candidate
  // cache, where the tree's quality does not show (see plugin/README.md for the measurements).
  std::string quality = "low";
  // How each pair is answered.
  int maxcontact = 0;       // contacts per pair, [1, 64], further clamped to mj_maxContact; 0: the cap
  // Visualisation: the BVH nodes at this depth (0 = root) are drawn; -1: off.
  int vis_depth = -1;
  int vis_geom = -1;        // draw only this geom id; -1: every geom of the instance
  bool verbose = false;     // log build times to stderr (also env KCBP_VERBOSE=1)
  // Pairs whose meshes are all convex: "mujoco" hands them to MuJoCo's own convex collision
  // (exact for convex shapes, and faster); "kcbp" answers them with the BVH like any other.
  std::string convex = "mujoco";
  // Temporal coherence (coherence_cache.h): true skips work that provably finds nothing, with
  // results bit-identical to false, which runs every query in full (for checking and timing).
  bool coherence = true;
  // Contact memory (kcbp::ContactMemory, contact_memory_state.h): each pair keeps its contact set
  // from step to step where it still holds, in mjData's plugin state; false reduces every step
  // afresh (a resting ring contact then alternates between sets and rocks).
  bool memory = true;
  // Persistence (kcbp::CollideOptions::persist): with the memory on, a pair that has moved less
  // than this fraction of its smaller shape's size since its contacts were found carries them
  // to the new pose instead of querying; 0 queries every step.
  double persist = 3e-5;
  // Tracking (kcbp::CollideOptions::track): with the memory on, two meshes whose intersecting
  // triangle pairs are those of the step that last generated their contacts, and which have moved
  // less than this fraction of the smaller mesh's size since, measure their remembered contact
  // vertices again instead of generating contacts afresh; 0 generates every step.
  double track = 2e-4;
  // Plane pairs (a floor under a kcbp mesh): "kcbp" collides them with kcbp::collide_plane, whose
  // contacts the memory keeps; "mujoco" leaves them to MuJoCo's plane-mesh collision, which
  // re-chooses its four hull vertices every step.
  std::string plane = "kcbp";

  // The build settings only: two geoms whose build keys are equal share one BVH per mesh.
  std::string BuildKey() const;
  // Every setting, for the build cache's content key: a model is only handed a cached build
  // whose configs equal its own in every field (the pair settings live in the build too).
  std::string FullKey() const;
};

// Reads and checks every key of `instance`. On a bad value returns false and writes
//   kcbp.collision instance 'NAME': config 'KEY' must be ..., got 'VALUE'
// into *error.
bool ReadConfig(const mjModel* m, int instance, InstanceConfig* config, std::string* error);

}  // namespace kcbp::plugin
