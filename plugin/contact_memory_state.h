// Each pair's contact memory (kcbp::ContactMemory) lives in mjData's plugin_state, so it is part of
// MuJoCo's state: mj_copyData copies it, mj_resetData clears it, mj_getState/mj_setState
// (mjSTATE_PLUGIN, in mjSTATE_FULLPHYSICS) save and restore it, and a rollout from a saved state
// continues exactly as the original did. Trajectories are then the same whichever thread runs a
// pair (a per-thread memory would not be).
//
// The collision callback reads the memory from plugin_state and writes what it kept into the
// instance's per-mjData buffer (never into plugin_state: mj_forward leaves the state as it was);
// the plugin's advance callback, which mj_step calls after integrating, moves the buffer into
// plugin_state, and empties the memory of every pair that was not collided in that step.
#pragma once
#include <cstdint>
#include <vector>

#include <mujoco/mjdata.h>
#include <mujoco/mjmodel.h>

#include "kcbp/collide.h"

namespace kcbp::plugin {

// Per pair, in the lower-numbered geom's frame ("lower") and the higher's: the contact count, 1
// where the poses below are set, the margin and cap the contacts were found with, the higher
// geom's pose in the lower's frame then and at the pair's last query (15 numbers each: rotation
// column by column, then the translation both ways, contact_memory_state.cc), and per contact its point in the lower's frame and in the
// higher's, its normal in the lower's frame from lower to higher, its distance, and its
// triangles of the lower and the higher geom, then its vertices of the lower and the higher geom
// (Contact::vert_a, vert_b) (kcbp::ContactMemory, persistence included).
inline constexpr int kMemoryFoundAt = 4;   // where the pose the contacts were found at starts
inline constexpr int kMemoryLast = 19;     // where the pose at the pair's last query starts
// Then tracking's generation (kcbp::ContactMemory::generated): 1 or 2 where set, by a query whose
// A was the lower geom (1) or the higher (2); its pair fingerprint as two 32-bit halves; and the
// pose then (15 numbers). The fingerprint lists triangle pairs as (A's, B's), so a query whose A is
// the other geom does not track from it.
inline constexpr int kMemoryGenerated = 34;
inline constexpr int kMemoryGeneratedAt = 37;
inline constexpr int kMemoryHeader = 52;
inline constexpr int kMemoryPerContact = 14;
inline constexpr int kMemorySlotSize = kMemoryHeader + kMemoryPerContact * ContactMemory::kMax;
// Pairs with a memory per instance: beyond these (in geom order), pairs reduce afresh every step.
inline constexpr size_t kMaxMemoryPairs = 4096;

// The geom pairs whose contact memory instance `instance` keeps, as sorted keys (lower geom id
// * ngeom + higher): the pairs kcbp may collide for that instance (one of the geoms carries a
// kcbp.collision instance and this is the lower-numbered one of the two; mesh against mesh, a
// primitive, or a plane where the instance's `plane` is kcbp) that can collide (contype/conaffinity
// or an explicit <pair>; not within one body). Empty when the instance's `memory` is off.
std::vector<uint64_t> MemoryPairs(const mjModel* m, int instance);

// The slot of pair (g1, g2) in `pairs`, or -1.
int MemorySlot(const std::vector<uint64_t>& pairs, int ngeom, int g1, int g2);

// A slot's memory as the core wants it: A is geom `a` of the pair (the other is B).
void ReadMemory(const mjtNum* slot, bool a_is_lower, ContactMemory* memory);
void WriteMemory(const ContactMemory& memory, bool a_is_lower, mjtNum* slot);

}  // namespace kcbp::plugin
