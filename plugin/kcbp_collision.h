// The kcbp.collision plugin: mesh geoms that carry it collide as their real (non-convex) shapes.
//
// One object per (mjData, instance), made in `init`. It holds a reference to the model's shared,
// immutable build (model_build.h): MuJoCo calls init for every mjData (and for a throwaway one at
// compile time), so the expensive part is never redone per mjData.
#pragma once
#include <memory>
#include <optional>

#include <mujoco/mjdata.h>
#include <mujoco/mjmodel.h>
#include <mujoco/mjvisualize.h>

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

  static void RegisterPlugin();

 private:
  explicit KcbpCollision(std::shared_ptr<const ModelBuild> build) : build_(std::move(build)) {}
  std::shared_ptr<const ModelBuild> build_;
};

}  // namespace kcbp::plugin
