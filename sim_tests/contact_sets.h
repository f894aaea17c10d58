// The contact set between objects, step to step: what kcbp_bench_scenes's set_change% and the
// contact-set tests count.
#pragma once
#include <array>
#include <vector>

#include <mujoco/mujoco.h>

#include "contact_memory_state.h"  // plugin/: the slot layout, shared rather than copied

namespace kcbp::sim {

using ContactPoints = std::vector<std::array<double, 3>>;

// The positions of the contacts between two geoms that are not planes (the objects' contacts
// with each other, not with the floor).
ContactPoints ObjectContacts(const mjModel* m, const mjData* d);
// The positions of all contacts, the floor's included.
ContactPoints AllContacts(const mjModel* m, const mjData* d);

// Whether the set changed from `before` to `now`: another count, or a contact with none of the
// other set's within 0.1 mm. A resting object keeps its set (its contacts move with the pose, by
// far less than that); one that alternates between sets rocks.
bool ContactSetChanged(const ContactPoints& before, const ContactPoints& now);

// The kcbp instance's per-pair memory slots in plugin_state, as the plugin lays them out
// (plugin/contact_memory_state.h: contact count, flags, the pose the contacts were found at, the
// pose at the last query, then the contacts). A step that carried a pair's contacts (persistence)
// leaves the found-at pose as it was and moves the last pose.
inline constexpr int kSlotFoundAt = plugin::kMemoryFoundAt, kSlotLast = plugin::kMemoryLast, kSlotHeader = plugin::kMemoryHeader,
                     kSlotSize = plugin::kMemorySlotSize;

// Of the pairs of plugin instance 0 holding contacts now, how many carried them into this step
// (`before`: plugin_state before the step).
struct CarriedPairs {
  int carried = 0;
  int in_contact = 0;
};
CarriedPairs CountCarried(const mjModel* m, const std::vector<mjtNum>& before, const mjData* d);

}  // namespace kcbp::sim
