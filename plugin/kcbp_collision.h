// The kcbp.collision plugin: mesh geoms that carry it collide as their real (non-convex) shapes.
//
// One object per (mjData, instance), made in `init`. It holds a reference to the model's shared,
// immutable build (model_build.h): MuJoCo calls init for every mjData (and for a throwaway one at
// compile time), so the expensive part is never redone per mjData.
#pragma once
#include <cstdint>
#include <memory>
#include <optional>
#include <vector>

#include <mujoco/mjdata.h>
#include <mujoco/mjmodel.h>
#include <mujoco/mjvisualize.h>

#include "contact_memory_state.h"
#include "model_build.h"

namespace kcbp::plugin {

class KcbpCollision {
 public:
  // Reads the configs and finds or makes the model's build. Logs a warning naming the instance,
  // key and value (or geom and mesh) and returns nullopt on failure, which MuJoCo turns into a
  // model compile error carrying that warning.
  static std::optional<KcbpCollision> Create(const mjModel* m, mjData* d, int instance);
  KcbpCollision(KcbpCollision&&) = default;
  KcbpCollision& operator=(KcbpCollision&&) = default;
  ~KcbpCollision();

  const ModelBuild& build() const { return *build_; }
  void Visualize(const mjModel* m, mjData* d, const mjvOption* opt, mjvScene* scn, int instance) const;

  // Contact memory (contact_memory_state.h). The slot of pair (g1, g2), or -1 where it keeps none;
  // the slot's buffer for this step, written by the collision callback (pairs run on several
  // threads at once, each writing only its own slot: the buffer is sized once, in init).
  int MemorySlotOf(int ngeom, int g1, int g2) const { return MemorySlot(memory_pairs_, ngeom, g1, g2); }
  // The slot's buffer; `time` (d->time of the collision) goes with it.
  mjtNum* NextMemory(int slot, mjtNum time) const {
    mjtNum* next = next_memory_.data() + static_cast<size_t>(slot) * (kMemorySlotSize + 1);
    next[kMemorySlotSize] = time;
    return next;
  }
  // mj_step's advance (after integration: the step ran from time - timestep to time): each slot's
  // buffer into plugin_state where it was written within this step; pairs not collided in it
  // forget. A buffer left by an mj_forward that no step followed (a rollout's last, a user's
  // inspection) is older and never lands.
  void AdvanceMemory(mjtNum* state, mjtNum time, mjtNum timestep);
  void CopyMemory(const KcbpCollision& from) { next_memory_ = from.next_memory_; }
  void ResetMemory(mjtNum* state);

  static void RegisterPlugin();

 private:
  explicit KcbpCollision(std::shared_ptr<const ModelBuild> build) : build_(std::move(build)) {}
  std::shared_ptr<const ModelBuild> build_;
  std::vector<uint64_t> memory_pairs_;
  mutable std::vector<mjtNum> next_memory_;  // per slot: kMemorySlotSize values and the time written; count -1 until then
};

}  // namespace kcbp::plugin
