// What kcbp computes once per model: the settings of every kcbp.collision instance and a
// bounding-volume hierarchy (k-CBP nodes) for every mesh geom that kcbp may be asked to collide.
//
// A ModelBuild is immutable once made and shared read-only by every mjData of the model (and by
// models with identical content, e.g. the same XML loaded twice or mj_copyModel). The collision
// callback only reads it, so any number of threads may use it at once.
#pragma once
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include <mujoco/mjmodel.h>

#include "config.h"
#include "kcbp/collide.h"

namespace kcbp::plugin {

struct ModelBuild {
  int slot = -1;                               // kcbp.collision's registered plugin slot
  std::vector<InstanceConfig> configs;         // (nplugin) valid only where is_kcbp[i]
  std::vector<char> is_kcbp;                   // (nplugin) instance i is a kcbp.collision instance
  std::vector<int> geom_instance;              // (ngeom) the geom's own kcbp instance, -1: none
  std::vector<int> geom_build_instance;        // (ngeom) instance whose settings built geom_bvh, -1: none
  std::vector<std::shared_ptr<const MeshBvh>> geom_bvh;  // (ngeom) null where kcbp never needs it
  std::vector<char> geom_convex;               // (ngeom) the geom's mesh is convex (kcbp/convexity.h)
  int meshes_built = 0;                        // distinct (mesh, build settings) pairs built for this model
  int meshes_reused = 0;                       // ... and found in kcbp's build cache (mesh_cache.h)
  int64_t triangles_built = 0;
  double build_ms = 0;
  bool verbose = false;                        // log its freeing too (config verbose or KCBP_VERBOSE)
  ~ModelBuild();
};

// Finds the build for `m` (made by an earlier mjData of this or an identical model) or makes it.
// On a bad config or an unusable mesh returns null and writes a message naming the instance,
// the key or the geom/mesh into *error.
std::shared_ptr<const ModelBuild> AcquireModelBuild(const mjModel* m, int slot, std::string* error);

// Gives back one mjData's reference. The most recently released build stays cached until another
// is released, so that MuJoCo's compile-time trial mjData and the user's first mjData share one
// build instead of building twice.
void ReleaseModelBuild(std::shared_ptr<const ModelBuild>* build);

// kcbp's build cache of mesh BVHs (mesh_cache.h), exported as kcbp_clear_build_cache and
// kcbp_set_build_cache_capacity (kcbp_collision_api.h).
void ClearBuildCache();
size_t SetBuildCacheCapacity(size_t bytes);  // returns the capacity before

}  // namespace kcbp::plugin
