#include "kcbp_collision.h"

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
  return KcbpCollision(std::move(build));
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
  plugin.nstate = +[](const mjModel* m, int instance) { return 0; };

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
  // mj_copyData calls init on the destination first, which already shares the source's build.
  plugin.copy = +[](mjData* dest, const mjModel* m, const mjData* src, int instance) {};
  // No per-mjData state: the build is immutable.
  plugin.reset = +[](const mjModel* m, mjtNum* plugin_state, void* plugin_data, int instance) {};
  plugin.compute = +[](const mjModel* m, mjData* d, int instance, int capability_bit) {};
  plugin.visualize = +[](const mjModel* m, mjData* d, const mjvOption* opt, mjvScene* scn, int instance) {
    reinterpret_cast<const KcbpCollision*>(d->plugin_data[instance])->Visualize(m, d, opt, scn, instance);
  };

  int slot = mjp_registerPlugin(&plugin);
  SetPluginSlot(slot);
}

}  // namespace kcbp::plugin
