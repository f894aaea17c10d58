#include "collision_table.h"

#include <algorithm>
#include <mutex>

#include <mujoco/mujoco.h>

#include "kcbp/collide.h"
#include "kcbp_collision.h"
#include "model_build.h"
#include "coherence_cache.h"
#include "contact_memory_state.h"

namespace kcbp::plugin {
namespace {

// slot: written once at registration. original: saved by the first user of the table, read-only
// while any model with kcbp is alive (the only time Collide can be reached).
struct Table {
  int slot = -1;
  mjfCollision original[mjNGEOMTYPES][mjNGEOMTYPES] = {};
};
Table g_table;
std::mutex g_users_mutex;
int g_users = 0;  // live model builds using the table

int KcbpInstance(const mjModel* m, int g) {
  int inst = m->geom_plugin[g];
  return (inst >= 0 && m->plugin[inst] == g_table.slot) ? inst : -1;
}

Primitive PrimitiveOfGeom(const mjModel* m, int g) {
  Primitive p;
  switch (m->geom_type[g]) {
    case mjGEOM_SPHERE: p.type = PrimitiveType::kSphere; break;
    case mjGEOM_CAPSULE: p.type = PrimitiveType::kCapsule; break;
    case mjGEOM_ELLIPSOID: p.type = PrimitiveType::kEllipsoid; break;
    case mjGEOM_CYLINDER: p.type = PrimitiveType::kCylinder; break;
    default: p.type = PrimitiveType::kBox; break;
  }
  const mjtNum* size = m->geom_size + 3 * g;
  p.size = glm::dvec3(size[0], size[1], size[2]);
  return p;
}

Pose PoseOfGeom(const mjData* d, int g) { return Pose::from_mujoco(d->geom_xpos + 3 * g, d->geom_xmat + 9 * g); }

// MuJoCo's pair order puts the lower geom type first, so a primitive is always g1 against a
// mesh g2; kcbp answers mesh-vs-primitive (normal from mesh to primitive), hence `flip`.
int WriteContacts(const CollideResult& result, int count, bool flip, mjPreContact* con) {
  for (int i = 0; i < count; ++i) {
    const Contact& c = result.contacts[i];
    double s = flip ? -1.0 : 1.0;
    con[i].dist = c.dist;
    for (int j = 0; j < 3; ++j) {
      con[i].pos[j] = c.pos[j];
      con[i].normal[j] = s * c.normal[j];
      con[i].tangent[j] = 0;  // MuJoCo completes the frame from the normal
    }
  }
  return count;
}

// `margin` is MuJoCo's margin + gap for the pair: kcbp reports everything closer than that and
// MuJoCo's own mj_setContact then applies includemargin = margin - gap.
int Collide(const mjModel* m, mjData* d, mjPreContact* con, int g1, int g2, mjtNum margin) {
  int i1 = KcbpInstance(m, g1), i2 = KcbpInstance(m, g2);
  mjfCollision original = g_table.original[m->geom_type[g1]][m->geom_type[g2]];
  if (i1 < 0 && i2 < 0) return original(m, d, con, g1, g2, margin);

  // Two instances on one pair: the lower instance id (declared first in MJCF) sets the pair's
  // query settings; each geom's BVH keeps the build settings of its own instance.
  int inst = (i1 >= 0 && (i2 < 0 || i1 <= i2)) ? i1 : i2;
  const auto* self = reinterpret_cast<const KcbpCollision*>(d->plugin_data[inst]);
  const ModelBuild& build = self->build();
  const InstanceConfig& config = build.configs[inst];

  // The engine sized `con` with mj_maxContact; writing past it corrupts the heap.
  int cap = mj_maxContact(m, g1, g2, margin > 0);
  if (config.maxcontact > 0) cap = std::min(cap, config.maxcontact);
  if (cap <= 0) return 0;

  bool mesh1 = m->geom_type[g1] == mjGEOM_MESH;
  // Convex meshes where MuJoCo's own convex collision (native CCD/EPA) is exact and faster: a pair
  // of convex meshes, and a convex mesh against a box, cylinder or ellipsoid, whose edge-edge
  // contacts need the polytope EPA that kcbp's primitive distance lacks (box mesh vs box: 50%
  // agreement through kcbp, python -m kcbp.compare --suite primitives). Against a sphere or a
  // capsule kcbp's closest-point answer is exact and stays (box mesh vs capsule: kcbp 100%,
  // MuJoCo's mesh path 94% against MuJoCo's own primitive collider).
  const int t1 = m->geom_type[g1];
  if (t1 == mjGEOM_PLANE && config.plane != "kcbp") return original(m, d, con, g1, g2, margin);
  const bool convex_pair = build.geom_convex[g2] && (mesh1 ? build.geom_convex[g1] : t1 != mjGEOM_SPHERE && t1 != mjGEOM_CAPSULE);
  // (A plane's answer is the mesh's vertices below it, exact for convex meshes too.)
  if (config.convex == "mujoco" && convex_pair && t1 != mjGEOM_PLANE)
    return original(m, d, con, g1, g2, margin);
  const MeshBvh* bvh1 = mesh1 ? build.geom_bvh[g1].get() : nullptr;
  const MeshBvh* bvh2 = build.geom_bvh[g2].get();
  // A BVH is missing only for pairs the plan ruled out (e.g. mj_geomDistance on geoms whose
  // contype/conaffinity never meet): MuJoCo's hull answer is the best available there.
  if (!bvh2 || (mesh1 && !bvh1)) return original(m, d, con, g1, g2, margin);

  CollideOptions options;
  options.margin = margin;
  options.max_contacts = cap;
  options.persist = config.persist;  // acts only with the pair's memory
  options.track = config.track;      // the same
  // Per thread: scratch that keeps its capacity, and the coherence caches (coherence_cache.h: a
  // cached answer is exactly what the query would return).
  thread_local CollideResult result;
  thread_local CoherenceCache coherence;
  // The pair's contact memory (contact_memory_state.h): read from plugin_state, written to this
  // step's buffer. A is the mesh: g1 for a mesh pair, g2 (the mesh) against a primitive.
  const int memory_slot = self->MemorySlotOf(m->ngeom, g1, g2);
  ContactMemory memory;
  const int geom_a = mesh1 ? g1 : g2;
  const bool a_is_lower = geom_a == std::min(g1, g2);
  if (memory_slot >= 0)
    ReadMemory(d->plugin_state + m->plugin_stateadr[inst] + static_cast<size_t>(memory_slot) * kMemorySlotSize, a_is_lower, &memory);
  ContactMemory* use_memory = memory_slot >= 0 ? &memory : nullptr;
  auto remember = [&] {
    if (use_memory) WriteMemory(memory, a_is_lower, self->NextMemory(memory_slot, d->time));
  };
  try {
    const uint64_t key = CoherenceCache::Key(m, g1, g2);
    if (t1 == mjGEOM_PLANE) {
      int n = collide_plane(*bvh2, PoseOfGeom(d, g2), PoseOfGeom(d, g1), options, result, use_memory);
      remember();
      n = std::min({n, cap, static_cast<int>(result.contacts.size())});
      return WriteContacts(result, n, /*flip=*/true, con);
    }
    if (!mesh1) {
      int n = collide(*bvh2, PoseOfGeom(d, g2), PrimitiveOfGeom(m, g1), PoseOfGeom(d, g1), options, result,
                      config.coherence ? &coherence.For(key, build.geom_bvh[g2], nullptr).candidates : nullptr, use_memory);
      remember();
      n = std::min({n, cap, static_cast<int>(result.contacts.size())});
      return WriteContacts(result, n, /*flip=*/true, con);
    }
    int n = collide(*bvh1, PoseOfGeom(d, g1), *bvh2, PoseOfGeom(d, g2), options, result,
                    config.coherence ? &coherence.For(key, build.geom_bvh[g1], build.geom_bvh[g2]).candidates : nullptr, use_memory);
    remember();
    n = std::min({n, cap, static_cast<int>(result.contacts.size())});
    return WriteContacts(result, n, /*flip=*/false, con);
  } catch (...) {
    // Only a non-finite pose throws: the simulation has diverged and MuJoCo's own checks will
    // report it; no exception may cross into C.
    return 0;
  }
}

}  // namespace

void SetPluginSlot(int slot) { g_table.slot = slot; }

// The entries go in when the first model with kcbp is built and come out when the last one is
// released. While none is alive the table is MuJoCo's own, so a process that loaded the plugin
// but uses no kcbp model is MuJoCo bit for bit, mj_geomDistance included (MuJoCo picks its
// native-CCD distance path by comparing the table entry with its own mjc_Convex). Entries are
// written with atomic stores: another thread may be reading the table for another model.
void AcquireCollisionTable() {
  std::lock_guard<std::mutex> lock(g_users_mutex);
  if (g_users++ > 0) return;
  for (int a = 0; a < mjNGEOMTYPES; ++a)
    for (int b = 0; b < mjNGEOMTYPES; ++b) g_table.original[a][b] = __atomic_load_n(&mjCOLLISIONFUNC[a][b], __ATOMIC_ACQUIRE);
  for (int t = mjGEOM_PLANE; t <= mjGEOM_MESH; ++t) {
    if (t == mjGEOM_HFIELD) continue;  // MuJoCo's own (its prisms against the mesh's hull)
    __atomic_store_n(&mjCOLLISIONFUNC[t][mjGEOM_MESH], &Collide, __ATOMIC_RELEASE);
  }
}

void ReleaseCollisionTable() {
  std::lock_guard<std::mutex> lock(g_users_mutex);
  if (g_users == 0 || --g_users > 0) return;
  for (int t = mjGEOM_PLANE; t <= mjGEOM_MESH; ++t)
    __atomic_store_n(&mjCOLLISIONFUNC[t][mjGEOM_MESH], g_table.original[t][mjGEOM_MESH], __ATOMIC_RELEASE);
}

}  // namespace kcbp::plugin
