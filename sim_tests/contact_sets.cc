#include "contact_sets.h"

namespace kcbp::sim {

ContactPoints ObjectContacts(const mjModel* m, const mjData* d) {
  ContactPoints out;
  for (int i = 0; i < d->ncon; ++i) {
    const mjContact& c = d->contact[i];
    if (m->geom_type[c.geom[0]] == mjGEOM_PLANE || m->geom_type[c.geom[1]] == mjGEOM_PLANE) continue;
    out.push_back({c.pos[0], c.pos[1], c.pos[2]});
  }
  return out;
}

ContactPoints AllContacts(const mjModel* m, const mjData* d) {
  ContactPoints out;
  for (int i = 0; i < d->ncon; ++i) out.push_back({d->contact[i].pos[0], d->contact[i].pos[1], d->contact[i].pos[2]});
  return out;
}

bool ContactSetChanged(const ContactPoints& before, const ContactPoints& now) {
  if (before.size() != now.size()) return true;
  for (const auto& p : now) {
    bool matched = false;
    for (const auto& q : before) {
      const double dx = p[0] - q[0], dy = p[1] - q[1], dz = p[2] - q[2];
      matched = matched || dx * dx + dy * dy + dz * dz <= 1e-8;
    }
    if (!matched) return true;
  }
  return false;
}

CarriedPairs CountCarried(const mjModel* m, const std::vector<mjtNum>& before, const mjData* d) {
  CarriedPairs c;
  if (m->nplugin < 1 || static_cast<int>(before.size()) != m->plugin_statenum[0]) return c;
  const mjtNum* now = d->plugin_state + m->plugin_stateadr[0];
  for (int s = 0; s + kSlotSize <= m->plugin_statenum[0]; s += kSlotSize) {
    if (now[s] <= 0) continue;
    ++c.in_contact;
    bool found_at_same = true, last_moved = false;
    for (int i = kSlotFoundAt; i < kSlotLast; ++i) found_at_same = found_at_same && now[s + i] == before[s + i];
    for (int i = kSlotLast; i < kSlotHeader; ++i) last_moved = last_moved || now[s + i] != before[s + i];
    c.carried += found_at_same && last_moved;
  }
  return c;
}

}  // namespace kcbp::sim
