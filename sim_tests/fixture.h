// The scene tests' fixture, after MuJoCo's own: any MuJoCo warning or error fails the test, and
// kcbp.collision is loaded from $KCBP_PLUGIN_DIR before the first test.
#pragma once
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <mujoco/mujoco.h>

#include "scene_variants.h"

namespace kcbp::sim {

// A compiled scene and a fresh mjData of it; both null where the scene did not compile (the test
// has failed then). Tests unpack it: auto [m, d] = Load("scene.xml");
struct LoadedScene {
  ModelPtr m;
  DataPtr d;
};

class MujocoTest : public ::testing::Test {
 protected:
  void SetUp() override;
  void TearDown() override;
  // Loads a scene and fails the test (returning null) when it does not compile.
  ModelPtr Scene(const std::string& file, Variant variant = Variant::kKcbp);
  // Steps d for `seconds` of simulated time.
  static void Run(const mjModel* m, mjData* d, double seconds);
  // Scene() and mj_makeData, then (LoadAndRun) Run for `seconds`: the opening of most scene tests.
  LoadedScene Load(const std::string& file, Variant variant = Variant::kKcbp);
  LoadedScene LoadAndRun(const std::string& file, double seconds) { return LoadAndRun(file, Variant::kKcbp, seconds); }
  LoadedScene LoadAndRun(const std::string& file, Variant variant, double seconds);
};

// Two recorded trajectories (or any mjtNum arrays) equal bit for bit.
bool BitIdentical(const std::vector<mjtNum>& a, const std::vector<mjtNum>& b);

// Position of a body's frame.
const mjtNum* BodyPos(const mjModel* m, const mjData* d, const char* body);
int BodyId(const mjModel* m, const char* body);
int GeomId(const mjModel* m, const char* geom);

}  // namespace kcbp::sim
