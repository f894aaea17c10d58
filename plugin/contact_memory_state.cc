#include "contact_memory_state.h"

#include <algorithm>
#include <cstring>

#include <mujoco/mujoco.h>

namespace kcbp::plugin {
namespace {

bool MemoryOn(const mjModel* m, int instance) {
  const char* v = mj_getPluginConfig(m, instance, "memory");  // checked by ReadConfig (config.cc)
  return !(v && (std::strcmp(v, "0") == 0 || std::strcmp(v, "false") == 0));
}

// The instance kcbp uses for geom g (the same test as the collision callback's), or -1.
int InstanceOf(const mjModel* m, int g, int slot) {
  const int inst = m->geom_plugin[g];
  return inst >= 0 && m->plugin[inst] == slot ? inst : -1;
}

bool MultiContactPrimitive(int type) { return type == mjGEOM_CAPSULE || type == mjGEOM_CYLINDER || type == mjGEOM_BOX; }

}  // namespace

std::vector<uint64_t> MemoryPairs(const mjModel* m, int instance) {
  std::vector<uint64_t> keys;
  if (!MemoryOn(m, instance)) return keys;
  const int slot = m->plugin[instance], ngeom = m->ngeom;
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
      const bool kinds = (tg == mjGEOM_MESH && (th == mjGEOM_MESH || MultiContactPrimitive(th))) ||
                         (th == mjGEOM_MESH && MultiContactPrimitive(tg));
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
  memory->count = std::clamp(static_cast<int>(slot[0]), 0, ContactMemory::kMax);
  for (int k = 0; k < memory->count; ++k) {
    const mjtNum* lower = slot + 1 + 6 * k;
    const glm::dvec3 p_lower(lower[0], lower[1], lower[2]), p_higher(lower[3], lower[4], lower[5]);
    memory->in_a[k] = a_is_lower ? p_lower : p_higher;
    memory->in_b[k] = a_is_lower ? p_higher : p_lower;
  }
}

void WriteMemory(const ContactMemory& memory, bool a_is_lower, mjtNum* slot) {
  // The whole slot, unused entries zero: the state is then a function of the contacts alone
  // (stale entries left by an earlier, longer memory would differ from run to run).
  std::fill(slot, slot + kMemorySlotSize, 0.0);
  slot[0] = memory.count;
  for (int k = 0; k < memory.count; ++k) {
    const glm::dvec3& lower = a_is_lower ? memory.in_a[k] : memory.in_b[k];
    const glm::dvec3& higher = a_is_lower ? memory.in_b[k] : memory.in_a[k];
    mjtNum* out = slot + 1 + 6 * k;
    for (int i = 0; i < 3; ++i) out[i] = lower[i], out[3 + i] = higher[i];
  }
}

}  // namespace kcbp::plugin
