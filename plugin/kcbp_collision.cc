#include "kcbp_collision.h"

#include <algorithm>
#include <cstdint>
#include <string>
#include <utility>

#include <mujoco/mjplugin.h>
#include <mujoco/mujoco.h>

#include "collision_table.h"
#include "config.h"
#include "visualize.h"

namespace kcbp::plugin {

std::optional<KcbpCollision> KcbpCollision::Create(const mjModel* m, mjData* d, int instance) {
  std::string error;
  std::shared_ptr<const ModelBuild> build = AcquireModelBuild(m, m->plugin[instance], &error);
  if (!build) {
    mju_warning("%s", error.c_str());
    return std::nullopt;
  }
  KcbpCollision made(std::move(build));
  made.memory_pairs_ = MemoryPairs(m, instance);
  // nstate sized plugin_state from the same pairs; anything else would write past it.
  if (static_cast<int64_t>(made.memory_pairs_.size()) * kMemorySlotSize != m->plugin_statenum[instance]) made.memory_pairs_.clear();
  made.next_memory_.assign(made.memory_pairs_.size() * (kMemorySlotSize + 1), 0.0);
  for (size_t s = 0; s < made.memory_pairs_.size(); ++s) made.next_memory_[s * (kMemorySlotSize + 1)] = -1;
  return made;
}

void KcbpCollision::AdvanceMemory(mjtNum* state, mjtNum time, mjtNum timestep) {
  // Within [time - timestep, time], allowing for the rounding of time += timestep (the explicit
  // integrators collide at the start; RK4's later stages at times inside the step).
  const mjtNum slack = 1e-6 * timestep, start = time - timestep - slack, end = time + slack;
  for (size_t s = 0; s < memory_pairs_.size(); ++s) {
    mjtNum* next = next_memory_.data() + s * (kMemorySlotSize + 1);
    mjtNum* now = state + s * kMemorySlotSize;
    const bool this_step = next[0] >= 0 && next[kMemorySlotSize] >= start && next[kMemorySlotSize] <= end;
    if (this_step) std::copy(next, next + kMemorySlotSize, now);
    else if (now[0] != 0) std::fill(now, now + kMemorySlotSize, 0.0);  // an empty slot is all zero already (slots are written whole)
    next[0] = -1;
  }
}

void KcbpCollision::ResetMemory(mjtNum* state) {
  std::fill(state, state + memory_pairs_.size() * kMemorySlotSize, 0.0);
  for (size_t s = 0; s < memory_pairs_.size(); ++s) next_memory_[s * (kMemorySlotSize + 1)] = -1;
}

KcbpCollision::~KcbpCollision() {
  if (build_) ReleaseModelBuild(&build_);
}

void KcbpCollision::Visualize(const mjModel* m, mjData* d, const mjvOption* opt, mjvScene* scn,
                              int instance) const {
  const InstanceConfig& config = build_->configs[instance];
  if (config.vis_depth < 0) return;
  for (int g = 0; g < m->ngeom; ++g) {
    if (build_->geom_instance[g] != instance || !build_->geom_bvh[g]) continue;
    if (config.vis_geom >= 0 && config.vis_geom != g) continue;
    DrawBvhNodes(*build_->geom_bvh[g], d->geom_xpos + 3 * g, d->geom_xmat + 9 * g, config.vis_depth, g, scn);
  }
}

void KcbpCollision::RegisterPlugin() {
  mjpPlugin plugin;
  mjp_defaultPlugin(&plugin);
  plugin.name = "kcbp.collision";
  // MuJoCo lets a geom carry a plugin only with the SDF capability; on mesh geoms the engine never
  // calls the sdf_* callbacks (kcbp rejects type="sdf" geoms, where it would).
  plugin.capabilityflags |= mjPLUGIN_SDF;
  plugin.nattribute = kNumConfigKeys;
  plugin.attributes = kConfigKeys.data();
  // The pairs' contact memories (contact_memory_state.h).
  plugin.nstate = +[](const mjModel* m, int instance) { return static_cast<int>(MemoryPairs(m, instance).size()) * kMemorySlotSize; };

  plugin.init = +[](const mjModel* m, mjData* d, int instance) {
    auto made = KcbpCollision::Create(m, d, instance);
    if (!made.has_value()) return -1;
    d->plugin_data[instance] = reinterpret_cast<uintptr_t>(new KcbpCollision(std::move(*made)));
    return 0;
  };
  plugin.destroy = +[](mjData* d, int instance) {
    delete reinterpret_cast<KcbpCollision*>(d->plugin_data[instance]);
    d->plugin_data[instance] = 0;
  };
  // mj_copyData calls init on the destination first, which already shares the source's build;
  // MuJoCo copies plugin_state, and this the step's memory buffer.
  plugin.copy = +[](mjData* dest, const mjModel* m, const mjData* src, int instance) {
    auto* to = reinterpret_cast<KcbpCollision*>(dest->plugin_data[instance]);
    const auto* from = reinterpret_cast<const KcbpCollision*>(src->plugin_data[instance]);
    if (to && from) to->CopyMemory(*from);
  };
  // The build is immutable; the contact memories start empty.
  plugin.reset = +[](const mjModel* m, mjtNum* plugin_state, void* plugin_data, int instance) {
    if (plugin_data) reinterpret_cast<KcbpCollision*>(plugin_data)->ResetMemory(plugin_state);
  };
  plugin.advance = +[](const mjModel* m, mjData* d, int instance) {
    if (auto* self = reinterpret_cast<KcbpCollision*>(d->plugin_data[instance])) self->AdvanceMemory(d->plugin_state + m->plugin_stateadr[instance], d->time, m->opt.timestep);
  };
  plugin.compute = +[](const mjModel* m, mjData* d, int instance, int capability_bit) {};
  plugin.visualize = +[](const mjModel* m, mjData* d, const mjvOption* opt, mjvScene* scn, int instance) {
    reinterpret_cast<const KcbpCollision*>(d->plugin_data[instance])->Visualize(m, d, opt, scn, instance);
  };

  int slot = mjp_registerPlugin(&plugin);
  SetPluginSlot(slot);
}

}  // namespace kcbp::plugin
