#include "contact_memory_state.h"

#include <algorithm>
#include <cmath>
#include <cstring>

#include <glm/mat3x3.hpp>
#include <glm/vec3.hpp>

#include <mujoco/mujoco.h>

namespace kcbp::plugin {
namespace {

bool MemoryOn(const mjModel* m, int instance) {
  const char* v = mj_getPluginConfig(m, instance, "memory");  // checked by ReadConfig (config.cc)
  return !(v && (std::strcmp(v, "0") == 0 || std::strcmp(v, "false") == 0));
}

bool PlanesOurs(const mjModel* m, int instance) {
  const char* v = mj_getPluginConfig(m, instance, "plane");  // checked by ReadConfig (config.cc)
  return !(v && std::strcmp(v, "mujoco") == 0);
}

// The instance kcbp uses for geom g (the same test as the collision callback's), or -1.
int InstanceOf(const mjModel* m, int g, int slot) {
  const int inst = m->geom_plugin[g];
  return inst >= 0 && m->plugin[inst] == slot ? inst : -1;
}

// The primitives kcbp collides with meshes (collision_table.cc). Spheres and ellipsoids, whose cap
// is one contact, have no contact set to keep, but persistence carries their contact.
bool Primitive(int type) { return type >= mjGEOM_SPHERE && type <= mjGEOM_BOX; }

// A pose stored as 15 numbers: the higher geom's rotation in the lower's frame (column by column),
// the higher's origin in the lower's frame, and the lower's origin in the higher's. The core's is
// B in A's: the same where A is the lower geom, else its inverse, whose translation is stored as
// it is rather than recomputed, so that a pose read and written back stays bit for bit.
void ReadPose(const mjtNum* at, bool a_is_lower, glm::dmat3* rotation, glm::dvec3* translation) {
  glm::dmat3 r;
  for (int c = 0; c < 3; ++c)
    for (int i = 0; i < 3; ++i) r[c][i] = at[3 * c + i];
  *rotation = a_is_lower ? r : glm::transpose(r);
  const mjtNum* t = at + (a_is_lower ? 9 : 12);
  *translation = glm::dvec3(t[0], t[1], t[2]);
}

void WritePose(const glm::dmat3& rotation, const glm::dvec3& translation, bool a_is_lower, mjtNum* at) {
  const glm::dmat3 r = a_is_lower ? rotation : glm::transpose(rotation);
  const glm::dvec3 inverse = -(glm::transpose(rotation) * translation);  // A's origin in B's frame
  const glm::dvec3& in_lower = a_is_lower ? translation : inverse;
  const glm::dvec3& in_higher = a_is_lower ? inverse : translation;
  for (int c = 0; c < 3; ++c)
    for (int i = 0; i < 3; ++i) at[3 * c + i] = r[c][i];
  for (int i = 0; i < 3; ++i) at[9 + i] = in_lower[i], at[12 + i] = in_higher[i];
}

// A stored index (triangle or vertex, -1 for none) back as an int32: -1 for anything that is not
// one (plugin_state is the user's to set, and a NaN or a huge value cast to int is undefined).
int32_t ReadIndex(mjtNum x) { return x >= -1 && x < 2147483647.0 ? static_cast<int32_t>(x) : -1; }

}  // namespace

std::vector<uint64_t> MemoryPairs(const mjModel* m, int instance) {
  std::vector<uint64_t> keys;
  if (!MemoryOn(m, instance)) return keys;
  const int slot = m->plugin[instance], ngeom = m->ngeom;
  const bool planes = PlanesOurs(m, instance);
  std::vector<std::pair<int, int>> explicit_pairs;
  for (int p = 0; p < m->npair; ++p)
    explicit_pairs.emplace_back(std::min(m->pair_geom1[p], m->pair_geom2[p]), std::max(m->pair_geom1[p], m->pair_geom2[p]));
  std::sort(explicit_pairs.begin(), explicit_pairs.end());
  for (int g = 0; g < ngeom; ++g) {
    if (InstanceOf(m, g, slot) < 0) continue;  // one geom of every kcbp pair carries an instance
    for (int h = 0; h < ngeom; ++h) {
      if (h == g) continue;
      const int ig = InstanceOf(m, g, slot), ih = InstanceOf(m, h, slot);
      if (ih >= 0 && h < g) continue;  // both carry one: counted once, from the lower geom
      const int owner = ih >= 0 ? std::min(ig, ih) : ig;
      if (owner != instance) continue;
      const int tg = m->geom_type[g], th = m->geom_type[h];
      auto other_kind = [&](int t) { return t == mjGEOM_MESH || Primitive(t) || (t == mjGEOM_PLANE && planes); };
      const bool kinds = (tg == mjGEOM_MESH && other_kind(th)) || (th == mjGEOM_MESH && other_kind(tg));
      if (!kinds || m->geom_bodyid[g] == m->geom_bodyid[h]) continue;
      const int lo = std::min(g, h), hi = std::max(g, h);
      const bool filtered = (m->geom_contype[g] & m->geom_conaffinity[h]) || (m->geom_contype[h] & m->geom_conaffinity[g]);
      if (!filtered && !std::binary_search(explicit_pairs.begin(), explicit_pairs.end(), std::make_pair(lo, hi))) continue;
      keys.push_back(static_cast<uint64_t>(lo) * ngeom + hi);
    }
  }
  std::sort(keys.begin(), keys.end());
  keys.erase(std::unique(keys.begin(), keys.end()), keys.end());
  if (keys.size() > kMaxMemoryPairs) keys.resize(kMaxMemoryPairs);
  return keys;
}

int MemorySlot(const std::vector<uint64_t>& pairs, int ngeom, int g1, int g2) {
  const uint64_t key = static_cast<uint64_t>(std::min(g1, g2)) * ngeom + std::max(g1, g2);
  const auto it = std::lower_bound(pairs.begin(), pairs.end(), key);
  return it != pairs.end() && *it == key ? static_cast<int>(it - pairs.begin()) : -1;
}

void ReadMemory(const mjtNum* slot, bool a_is_lower, ContactMemory* memory) {
  memory->count = std::clamp(ReadIndex(slot[0]), 0, ContactMemory::kMax);
  memory->posed = slot[1] != 0;
  memory->margin = slot[2];
  memory->max_contacts = ReadIndex(slot[3]);  // -1 for a bad value: never a query's cap, so no persistence
  ReadPose(slot + kMemoryFoundAt, a_is_lower, &memory->rotation, &memory->translation);
  ReadPose(slot + kMemoryLast, a_is_lower, &memory->last_rotation, &memory->last_translation);
  memory->generated = slot[kMemoryGenerated] == (a_is_lower ? 1 : 2);
  memory->pair_set = 0;
  if (memory->generated) {
    // Each half was written as an integer below 2^32: exact in a double; anything else is no fingerprint.
    const mjtNum hi = slot[kMemoryGenerated + 1], lo = slot[kMemoryGenerated + 2];
    if (hi >= 0 && hi < 4294967296.0 && lo >= 0 && lo < 4294967296.0 && hi == std::floor(hi) && lo == std::floor(lo))
      memory->pair_set = (static_cast<uint64_t>(hi) << 32) | static_cast<uint64_t>(lo);
    else
      memory->generated = false;
    ReadPose(slot + kMemoryGeneratedAt, a_is_lower, &memory->generated_rotation, &memory->generated_translation);
  }
  for (int k = 0; k < memory->count; ++k) {
    const mjtNum* e = slot + kMemoryHeader + kMemoryPerContact * k;
    const glm::dvec3 p_lower(e[0], e[1], e[2]), p_higher(e[3], e[4], e[5]), n_lower(e[6], e[7], e[8]);
    memory->in_a[k] = a_is_lower ? p_lower : p_higher;
    memory->in_b[k] = a_is_lower ? p_higher : p_lower;
    // From the lower's frame, lower to higher, to A's frame, A to B.
    memory->normal[k] = a_is_lower ? n_lower : -(memory->rotation * n_lower);
    memory->dist[k] = e[9];
    const int32_t tri_lower = ReadIndex(e[10]), tri_higher = ReadIndex(e[11]);
    memory->tri_a[k] = a_is_lower ? tri_lower : tri_higher;
    memory->tri_b[k] = a_is_lower ? tri_higher : tri_lower;
    const int32_t vert_lower = ReadIndex(e[12]), vert_higher = ReadIndex(e[13]);
    memory->vert_a[k] = a_is_lower ? vert_lower : vert_higher;
    memory->vert_b[k] = a_is_lower ? vert_higher : vert_lower;
  }
}

void WriteMemory(const ContactMemory& memory, bool a_is_lower, mjtNum* slot) {
  // The whole slot, unused entries zero: the state is then a function of the contacts alone
  // (stale entries left by an earlier, longer memory would differ from run to run).
  std::fill(slot, slot + kMemorySlotSize, 0.0);
  slot[0] = memory.count;
  if (memory.count == 0) return;  // nothing to carry: the slot stays as an empty one is
  slot[1] = memory.posed ? 1 : 0;
  slot[2] = memory.margin;
  slot[3] = memory.max_contacts;
  WritePose(memory.rotation, memory.translation, a_is_lower, slot + kMemoryFoundAt);
  WritePose(memory.last_rotation, memory.last_translation, a_is_lower, slot + kMemoryLast);
  if (memory.generated) {
    slot[kMemoryGenerated] = a_is_lower ? 1 : 2;
    slot[kMemoryGenerated + 1] = static_cast<mjtNum>(memory.pair_set >> 32);
    slot[kMemoryGenerated + 2] = static_cast<mjtNum>(memory.pair_set & 0xffffffffu);
    WritePose(memory.generated_rotation, memory.generated_translation, a_is_lower, slot + kMemoryGeneratedAt);
  }
  for (int k = 0; k < memory.count; ++k) {
    const glm::dvec3& lower = a_is_lower ? memory.in_a[k] : memory.in_b[k];
    const glm::dvec3& higher = a_is_lower ? memory.in_b[k] : memory.in_a[k];
    // A's normal (A to B) in the lower's frame, from lower to higher.
    const glm::dvec3 n_lower = a_is_lower ? memory.normal[k] : -(glm::transpose(memory.rotation) * memory.normal[k]);
    mjtNum* e = slot + kMemoryHeader + kMemoryPerContact * k;
    for (int i = 0; i < 3; ++i) e[i] = lower[i], e[3 + i] = higher[i], e[6 + i] = n_lower[i];
    e[9] = memory.dist[k];
    e[10] = a_is_lower ? memory.tri_a[k] : memory.tri_b[k];
    e[11] = a_is_lower ? memory.tri_b[k] : memory.tri_a[k];
    e[12] = a_is_lower ? memory.vert_a[k] : memory.vert_b[k];
    e[13] = a_is_lower ? memory.vert_b[k] : memory.vert_a[k];
  }
}

}  // namespace kcbp::plugin
