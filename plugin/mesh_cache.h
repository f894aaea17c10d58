// kcbp's build cache: mesh BVHs by content, across models. MuJoCo keeps its meshes and their
// hulls in an asset cache, so compiling a model again takes it about 1 ms where the first compile
// took 10 to 20; without this cache kcbp built every BVH again (5 to 50 ms a mesh), and the
// second compile of a kcbp scene was 5 to 9 times MuJoCo's (kcbp_bench_scenes). An entry is the
// BVH of one mesh (its exact vertices, faces and name) under one set of build settings.
//
// Entries that a live model uses are kept while it lives (sharing them costs nothing); released
// ones stay while their bytes fit the capacity, least recently used out first. Not thread-safe:
// model_build.cc's Registry calls it under its lock.
#pragma once
#include <cstddef>
#include <cstdint>
#include <memory>
#include <string>
#include <unordered_map>

#include <mujoco/mjmodel.h>

#include "kcbp/bvh.h"

namespace kcbp::plugin {

// The capacity a process starts with: half of MuJoCo's own asset cache's default (500 MiB).
constexpr size_t kDefaultBuildCacheBytes = size_t(256) << 20;

class MeshBvhCache {
 public:
  struct Built {
    std::shared_ptr<const MeshBvh> bvh;
    bool convex = false;  // kcbp/convexity.h's verdict on the mesh
  };

  // The content key of mesh `mesh` of `m` built with `build_key` (InstanceConfig::BuildKey).
  static std::string Key(const mjModel* m, int mesh, const std::string& build_key);

  // The entry for `key`, marked as just used; null when there is none.
  const Built* Find(const std::string& key);
  void Insert(std::string key, Built built);

  // Drops released entries, least recently used first, until their bytes fit the capacity.
  void Trim();
  // Drops every entry: later compiles build afresh (BVHs in use stay with their models).
  void Clear();
  void SetCapacity(size_t bytes);
  size_t capacity() const { return capacity_; }

 private:
  struct Entry {
    Built built;
    size_t bytes = 0;   // the BVH's and the key's
    uint64_t used = 0;  // tick of the last Find or Insert
  };
  static bool Released(const Entry& e) { return e.built.bvh.use_count() == 1; }
  std::unordered_map<std::string, Entry> entries_;
  uint64_t tick_ = 0;
  size_t capacity_ = kDefaultBuildCacheBytes;
};

}  // namespace kcbp::plugin
