#include "model_build.h"

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <exception>
#include <map>
#include <mutex>
#include <unordered_map>
#include <utility>

#include <mujoco/mujoco.h>

#include "collision_table.h"
#include "kcbp/convexity.h"
#include "kcbp/mesh_limits.h"
#include "mesh_cache.h"
#include "support_backend.h"

namespace kcbp::plugin {
namespace {

// kcbp answers these geom types against a mesh (the table entries it replaces).
bool IsPairableType(int type) { return type >= mjGEOM_SPHERE && type <= mjGEOM_MESH; }

std::string GeomLabel(const mjModel* m, int g) {
  const char* name = m->names + m->name_geomadr[g];
  std::string label = name[0] ? "geom '" + std::string(name) + "'" : "geom #" + std::to_string(g);
  int mesh = m->geom_dataid[g];
  if ((m->geom_type[g] == mjGEOM_MESH || m->geom_type[g] == mjGEOM_SDF) && mesh >= 0) {
    label += " (mesh '" + std::string(m->names + m->name_meshadr[mesh]) + "')";
  }
  return label;
}

// 64-bit FNV-1a over 8-byte words: the registry key. Content-based, so that MuJoCo's compile-time
// trial mjData, the user's mjData and identical models (same XML loaded twice) find one build.
struct Hasher {
  uint64_t h = 1469598103934665603ull;
  void Bytes(const void* data, size_t n) {
    const unsigned char* p = static_cast<const unsigned char*>(data);
    size_t i = 0;
    for (; i + 8 <= n; i += 8) {
      uint64_t w;
      std::memcpy(&w, p + i, 8);
      h = (h ^ w) * 1099511628211ull;
    }
    for (; i < n; ++i) h = (h ^ p[i]) * 1099511628211ull;
  }
  void Int(int64_t v) { Bytes(&v, sizeof v); }
  void Str(const std::string& s) { Int(static_cast<int64_t>(s.size())); Bytes(s.data(), s.size()); }
};

// Which instance's settings build each geom's BVH (-1: no BVH needed), decided without building.
struct Plan {
  std::vector<InstanceConfig> configs;
  std::vector<char> is_kcbp;
  std::vector<int> geom_instance;
  std::vector<int> geom_build_instance;
  uint64_t key = 0;
};

bool MakePlan(const mjModel* m, int slot, Plan* plan, std::string* error) {
  int nplugin = static_cast<int>(m->nplugin), ngeom = static_cast<int>(m->ngeom);
  plan->configs.assign(nplugin, InstanceConfig());
  plan->is_kcbp.assign(nplugin, 0);
  for (int i = 0; i < nplugin; ++i) {
    if (m->plugin[i] != slot) continue;
    plan->is_kcbp[i] = 1;
    if (!ReadConfig(m, i, &plan->configs[i], error)) return false;
    if (!CheckBackendAvailable(plan->configs[i], error)) return false;
  }

  // Own instances; kcbp on an SDF geom would make MuJoCo call sdf_* callbacks kcbp lacks.
  plan->geom_instance.assign(ngeom, -1);
  std::vector<int> contype_of(nplugin, 0), conaffinity_of(nplugin, 0);
  for (int g = 0; g < ngeom; ++g) {
    int inst = m->geom_plugin[g];
    if (inst < 0 || !plan->is_kcbp[inst]) continue;
    if (m->geom_type[g] == mjGEOM_SDF) {
      *error = "kcbp.collision instance '" + plan->configs[inst].name + "': " + GeomLabel(m, g) +
               " has type=\"sdf\"; kcbp.collision works on type=\"mesh\" (and primitive) geoms";
      return false;
    }
    plan->geom_instance[g] = inst;
    contype_of[inst] |= m->geom_contype[g];
    conaffinity_of[inst] |= m->geom_conaffinity[g];
  }

  // A kcbp mesh uses its own settings. A plain mesh that may meet a kcbp geom (by the
  // contype/conaffinity test, conservatively per instance, or through an explicit <pair>) gets a
  // BVH built with the settings of the lowest such instance id.
  plan->geom_build_instance.assign(ngeom, -1);
  auto consider = [&](int g, int inst) {
    if (m->geom_type[g] != mjGEOM_MESH || plan->geom_instance[g] >= 0) return;
    int& b = plan->geom_build_instance[g];
    if (b < 0 || inst < b) b = inst;
  };
  for (int g = 0; g < ngeom; ++g) {
    if (m->geom_type[g] != mjGEOM_MESH) continue;
    if (plan->geom_instance[g] >= 0) {
      plan->geom_build_instance[g] = plan->geom_instance[g];
      continue;
    }
    for (int i = 0; i < nplugin; ++i) {
      if (plan->is_kcbp[i] && ((m->geom_contype[g] & conaffinity_of[i]) || (m->geom_conaffinity[g] & contype_of[i])))
        consider(g, i);
    }
  }
  for (int p = 0; p < m->npair; ++p) {
    int a = m->pair_geom1[p], b = m->pair_geom2[p];
    if (plan->geom_instance[a] >= 0 && IsPairableType(m->geom_type[a])) consider(b, plan->geom_instance[a]);
    if (plan->geom_instance[b] >= 0 && IsPairableType(m->geom_type[b])) consider(a, plan->geom_instance[b]);
  }

  Hasher hash;
  hash.Int(slot);
  hash.Int(nplugin);
  hash.Int(ngeom);
  for (int i = 0; i < nplugin; ++i) {
    const InstanceConfig& c = plan->configs[i];
    hash.Int(plan->is_kcbp[i]);
    hash.Str(c.FullKey());
  }
  std::vector<char> mesh_hashed(m->nmesh, 0);
  for (int g = 0; g < ngeom; ++g) {
    hash.Int(plan->geom_instance[g]);
    hash.Int(plan->geom_build_instance[g]);
    if (plan->geom_build_instance[g] < 0) continue;
    int mesh = m->geom_dataid[g];
    hash.Int(mesh);
    if (mesh_hashed[mesh]) continue;
    mesh_hashed[mesh] = 1;
    hash.Int(m->mesh_vertnum[mesh]);
    hash.Int(m->mesh_facenum[mesh]);
    hash.Bytes(m->mesh_vert + 3 * m->mesh_vertadr[mesh], sizeof(float) * 3 * m->mesh_vertnum[mesh]);
    hash.Bytes(m->mesh_face + 3 * m->mesh_faceadr[mesh], sizeof(int) * 3 * m->mesh_facenum[mesh]);
  }
  plan->key = hash.h;
  return true;
}

// MuJoCo stores mesh vertices in the geom frame (recentred on the inertial frame), as floats.
TriMesh MeshOfGeom(const mjModel* m, int g) {
  int mesh = m->geom_dataid[g];
  TriMesh tri;
  tri.name = m->names + m->name_meshadr[mesh];
  const float* vert = m->mesh_vert + 3 * m->mesh_vertadr[mesh];
  tri.vertices.resize(m->mesh_vertnum[mesh]);
  for (size_t v = 0; v < tri.vertices.size(); ++v) {
    tri.vertices[v] = glm::dvec3(vert[3 * v], vert[3 * v + 1], vert[3 * v + 2]);
  }
  const int* face = m->mesh_face + 3 * m->mesh_faceadr[mesh];
  tri.triangles.resize(m->mesh_facenum[mesh]);
  for (size_t f = 0; f < tri.triangles.size(); ++f) {
    tri.triangles[f] = {static_cast<uint32_t>(face[3 * f]), static_cast<uint32_t>(face[3 * f + 1]),
                        static_cast<uint32_t>(face[3 * f + 2])};
  }
  return tri;
}

// Volume of the convex hull MuJoCo's compiler made for the mesh (qhull, in mesh_graph:
// numvert, numface, vert_edgeadr, vert_globalid, edge_localid, then face_globalid, 3 per face,
// indices into the mesh's vertices); -1 when it made none. Summed as tetrahedra from a point
// inside, so the faces' orientation does not matter.
double MujocoHullVolume(const mjModel* m, int mesh) {
  const int adr = m->mesh_graphadr[mesh];
  if (adr < 0) return -1;
  const int* graph = m->mesh_graph + adr;
  const int numvert = graph[0], numface = graph[1];
  if (numvert < 4 || numface < 4) return -1;
  const float* vert = m->mesh_vert + 3 * m->mesh_vertadr[mesh];
  const int* vert_globalid = graph + 2 + numvert;
  const int* face = graph + 2 + 3 * numvert + 3 * numface;
  auto point = [&](int v) { return glm::dvec3(vert[3 * v], vert[3 * v + 1], vert[3 * v + 2]); };
  glm::dvec3 inside(0.0);
  for (int i = 0; i < numvert; ++i) inside += point(vert_globalid[i]);
  inside /= double(numvert);
  double volume = 0;
  for (int f = 0; f < numface; ++f) {
    const glm::dvec3 a = point(face[3 * f]) - inside, b = point(face[3 * f + 1]) - inside, c = point(face[3 * f + 2]) - inside;
    volume += std::abs(glm::dot(a, glm::cross(b, c))) / 6.0;
  }
  return volume;
}

// Always said (not only when verbose): an asset whose faces were wound wrongly collided wrongly
// before kcbp turned them (meshes passed through each other), and may elsewhere.
void ReportOrientation(const mjModel* m, int g, const BvhStats& s, size_t faces) {
  std::string why;
  auto add = [&](const std::string& part) { why += (why.empty() ? "" : "; ") + part; };
  if (s.inside_out) add("inside out (its closed surface encloses a negative volume)");
  if (s.open_pieces_turned > 0)
    add(std::to_string(s.open_pieces_turned) + " open piece(s) faced inward (rays from their faces cross the mesh an odd number of times)");
  if (s.inconsistent_pieces > 0) add("faces wound against their neighbours in " + std::to_string(s.inconsistent_pieces) + " piece(s)");
  if (s.turned_faces > 0)
    std::fprintf(stderr, "kcbp.collision: %s: %s; kcbp turned %d of its %zu faces\n", GeomLabel(m, g).c_str(), why.c_str(), s.turned_faces, faces);
  if (s.non_orientable_pieces > 0)
    std::fprintf(stderr, "kcbp.collision: %s: %d piece(s) have no consistent winding (a Moebius-like surface): inside and outside, and so contacts there, are uncertain\n",
                 GeomLabel(m, g).c_str(), s.non_orientable_pieces);
}

bool Verbose(const Plan& plan) {
  const char* env = std::getenv("KCBP_VERBOSE");
  if (env && env[0] && std::strcmp(env, "0") != 0) return true;
  for (size_t i = 0; i < plan.configs.size(); ++i) {
    if (plan.is_kcbp[i] && plan.configs[i].verbose) return true;
  }
  return false;
}

// `cache` (the Registry's, under its lock) hands over the BVHs of meshes built before, by this
// model or another, and takes the new ones.
std::shared_ptr<const ModelBuild> Build(const mjModel* m, int slot, Plan&& plan, MeshBvhCache& cache, std::string* error) {
  bool plan_verbose = Verbose(plan);
  auto start = std::chrono::steady_clock::now();
  auto build = std::make_shared<ModelBuild>();
  build->slot = slot;
  int ngeom = static_cast<int>(m->ngeom);
  build->geom_bvh.assign(ngeom, nullptr);
  build->geom_convex.assign(ngeom, 0);
  std::map<int, bool> mesh_convex;  // by mesh id: a property of the mesh, whatever the settings

  // One BVH per (mesh, build settings): a mesh used by several geoms is built once.
  std::map<std::pair<int, std::string>, std::shared_ptr<const MeshBvh>> built;
  std::map<std::string, std::unique_ptr<SupportSearch>> searches;
  for (int g = 0; g < ngeom; ++g) {
    int inst = plan.geom_build_instance[g];
    if (inst < 0) continue;
    const InstanceConfig& c = plan.configs[inst];
    auto id = std::make_pair(m->geom_dataid[g], c.BuildKey());
    auto found = built.find(id);
    if (found != built.end()) {
      build->geom_bvh[g] = found->second;
      build->geom_convex[g] = mesh_convex[m->geom_dataid[g]];
      continue;
    }
    std::string key = MeshBvhCache::Key(m, m->geom_dataid[g], c.BuildKey());
    try {
      // A hit skips the build but not the size limit, which the environment may have lowered since.
      const MeshBvhCache::Built* cached = cache.Find(key);
      if (cached && cached->bvh->triangles.size() <= max_mesh_triangles()) {
        build->geom_bvh[g] = built[id] = cached->bvh;
        build->geom_convex[g] = mesh_convex[m->geom_dataid[g]] = cached->convex;
        ReportOrientation(m, g, bvh_stats(*cached->bvh), cached->bvh->triangles.size());
        build->meshes_reused += 1;
        continue;
      }
      TriMesh tri = MeshOfGeom(m, g);
      check_mesh_limits(tri, tri.name);
      auto convex = mesh_convex.find(m->geom_dataid[g]);
      if (convex == mesh_convex.end()) {
        // MuJoCo's own hull where it made one (measured: the exact hull took 13 of a 1,152-
        // triangle peg's 15 ms of build); the exact one otherwise.
        const double hull = MujocoHullVolume(m, m->geom_dataid[g]);
        const bool is_convex = hull > 0 ? is_convex_mesh_with_hull_volume(tri, hull) : is_convex_mesh(tri);
        convex = mesh_convex.emplace(m->geom_dataid[g], is_convex).first;
      }
      build->geom_convex[g] = convex->second;
      MeshBvhOptions options;
      options.k = c.k;
      options.keep = c.keep;
      options.grid = c.grid;
      options.leaf = c.leaf;
      options.quality = c.quality == "high"     ? MeshBvhOptions::Quality::kHigh
                        : c.quality == "medium" ? MeshBvhOptions::Quality::kMedium
                                                : MeshBvhOptions::Quality::kLow;
      auto& search = searches[c.BuildKey()];
      if (!search) search = MakeSearch(c, tri.vertices.size());
      options.search = search.get();  // null: the core's fast CPU search
      build->geom_bvh[g] = built[id] = build_mesh_bvh(tri, options);
      ReportOrientation(m, g, bvh_stats(*build->geom_bvh[g]), tri.triangles.size());
      cache.Insert(std::move(key), {build->geom_bvh[g], build->geom_convex[g] != 0});
      build->meshes_built += 1;
      build->triangles_built += static_cast<int64_t>(tri.triangles.size());
    } catch (const std::exception& e) {
      *error = "kcbp.collision instance '" + c.name + "': " + GeomLabel(m, g) + ": " + e.what();
      return nullptr;
    }
  }
  build->configs = std::move(plan.configs);
  build->is_kcbp = std::move(plan.is_kcbp);
  build->geom_instance = std::move(plan.geom_instance);
  build->geom_build_instance = std::move(plan.geom_build_instance);
  build->verbose = plan_verbose;
  build->build_ms =
      std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
  return build;
}

// The only mutable state shared between mjData: touched in plugin init/destroy, never while
// colliding. Function-local static, so its construction is thread-safe (like std::call_once).
class Registry {
 public:
  static Registry& Get() {
    static Registry* registry = new Registry();  // never destroyed: plugins may outlive statics
    return *registry;
  }

  std::shared_ptr<const ModelBuild> Acquire(const mjModel* m, int slot, std::string* error) {
    Plan plan;
    if (!MakePlan(m, slot, &plan, error)) return nullptr;
    bool verbose = Verbose(plan);
    uint64_t key = plan.key;
    std::lock_guard<std::mutex> lock(mutex_);
    auto found = live_.find(key);
    if (found != live_.end()) {
      if (auto build = found->second.lock()) return build;
    }
    // Building under the lock: a second mjData of the same model waits instead of building again.
    std::shared_ptr<const ModelBuild> build = Build(m, slot, std::move(plan), meshes_, error);
    if (!build) return nullptr;
    live_[key] = build;
    if (verbose) {
      std::fprintf(stderr, "kcbp.collision: built %d mesh BVH(s), %lld triangles, in %.1f ms; %d from kcbp's build cache\n",
                   build->meshes_built, static_cast<long long>(build->triangles_built), build->build_ms, build->meshes_reused);
    }
    return build;
  }

  void Release(std::shared_ptr<const ModelBuild>* build) {
    std::shared_ptr<const ModelBuild> previous;  // freed after the lock is dropped
    {
      std::lock_guard<std::mutex> lock(mutex_);
      if (build->use_count() == 1) {
        previous = std::move(parked_);
        parked_ = std::move(*build);
      }
      build->reset();
      for (auto it = live_.begin(); it != live_.end();) {
        it = it->second.expired() ? live_.erase(it) : std::next(it);
      }
    }
    if (!previous) return;
    previous.reset();  // its BVHs may now be the cache's alone: within the capacity again
    std::lock_guard<std::mutex> lock(mutex_);
    meshes_.Trim();
  }

  // Also the parked model build: a cache too, and clearing promises that the next compile builds.
  void Clear() {
    std::shared_ptr<const ModelBuild> parked;  // freed after the lock is dropped
    std::lock_guard<std::mutex> lock(mutex_);
    parked = std::move(parked_);
    meshes_.Clear();
  }
  size_t SetMeshCapacity(size_t bytes) {
    std::lock_guard<std::mutex> lock(mutex_);
    const size_t before = meshes_.capacity();
    meshes_.SetCapacity(bytes);
    return before;
  }

 private:
  std::mutex mutex_;
  std::unordered_map<uint64_t, std::weak_ptr<const ModelBuild>> live_;
  std::shared_ptr<const ModelBuild> parked_;
  MeshBvhCache meshes_;
};

}  // namespace

ModelBuild::~ModelBuild() {
  // Its BVHs stay in kcbp's build cache while it has room (mesh_cache.h).
  if (verbose) std::fprintf(stderr, "kcbp.collision: freed a model build of %d mesh BVH(s)\n", meshes_built + meshes_reused);
}

// Every live reference to a build also holds kcbp's entries in MuJoCo's collision table.
std::shared_ptr<const ModelBuild> AcquireModelBuild(const mjModel* m, int slot, std::string* error) {
  auto build = Registry::Get().Acquire(m, slot, error);
  if (build) AcquireCollisionTable();
  return build;
}

void ClearBuildCache() { Registry::Get().Clear(); }
size_t SetBuildCacheCapacity(size_t bytes) { return Registry::Get().SetMeshCapacity(bytes); }

void ReleaseModelBuild(std::shared_ptr<const ModelBuild>* build) {
  if (!*build) return;
  Registry::Get().Release(build);
  ReleaseCollisionTable();
}

}  // namespace kcbp::plugin
