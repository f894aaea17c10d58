// The contact set between objects, step to step: what kcbp_bench_scenes's set_change% and the
// contact-set tests count.
#pragma once
#include <array>
#include <vector>

#include <mujoco/mujoco.h>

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

}  // namespace kcbp::sim
