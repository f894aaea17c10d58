// Temporal coherence (config `coherence`, on by default) is exact: every scene steps to
// bit-identical trajectories with it on and off, and with it on the thread pool changes nothing
// either (each thread keeps its own caches).
#include <algorithm>
#include <cstdlib>
#include <cstring>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "fixture.h"

namespace kcbp::sim {
namespace {

using CoherenceTest = MujocoTest;

struct Stepped {
  std::vector<mjtNum> qpos;
  int kcbp_contacts = 0;  // contacts of mesh pairs and mesh-primitive pairs (not planes) over the run
};

Stepped Step(const mjModel* m, mjData* d, int steps) {
  Stepped r;
  for (int i = 0; i < steps; ++i) {
    ScriptedControls(m, d);
    mj_step(m, d);
    r.qpos.insert(r.qpos.end(), d->qpos, d->qpos + m->nq);
    for (int c = 0; c < d->ncon; ++c) {
      const int t0 = m->geom_type[d->contact[c].geom[0]], t1 = m->geom_type[d->contact[c].geom[1]];
      r.kcbp_contacts += (t0 == mjGEOM_MESH || t1 == mjGEOM_MESH) && t0 != mjGEOM_PLANE && t1 != mjGEOM_PLANE;
    }
  }
  return r;
}

class EveryScene : public CoherenceTest, public ::testing::WithParamInterface<const char*> {};

TEST_P(EveryScene, OnAndOffGiveIdenticalTrajectories) {
  const std::string file = GetParam();
  // Long enough to fall into contact and settle (the nut is slow: fewer steps; the gripper
  // closes at 0.6 s).
  const int steps = file == "nut_bolt.xml" ? 150 : file == "gripper_mug.xml" ? 800 : 600;
  std::string error;
  ModelPtr on = Scene(file);
  setenv("KCBP_VERBOSE", "1", 1);
  testing::internal::CaptureStderr();
  ModelPtr off = LoadSceneWithConfig(file, "coherence", "false", &error);
  const std::string log = testing::internal::GetCapturedStderr();
  unsetenv("KCBP_VERBOSE");
  ASSERT_TRUE(on && off) << error;
  // Its own build, so the second model really runs with its own setting (coherence off).
  EXPECT_NE(log.find("kcbp.collision: built"), std::string::npos) << log;
  DataPtr d_on(mj_makeData(on.get())), d_off(mj_makeData(off.get()));
  const Stepped a = Step(on.get(), d_on.get(), steps), b = Step(off.get(), d_off.get(), steps);
  EXPECT_TRUE(BitIdentical(a.qpos, b.qpos));
  // The meshes touch for much of the run, so the caches had work to skip; the peg slides
  // through its hole without touching the walls (separation certificates instead).
  if (file != "peg_in_hole.xml") {
    EXPECT_GT(a.kcbp_contacts, steps / 4);
  }
}

INSTANTIATE_TEST_SUITE_P(Scenes, EveryScene,
                         ::testing::Values("ball_bowl.xml", "ball_torus.xml", "bowl_stack.xml", "gripper_mug.xml", "mug_hook.xml",
                                           "mug_peg.xml", "nut_bolt.xml", "peg_in_hole.xml"),
                         [](const ::testing::TestParamInfo<const char*>& info) {
                           std::string name = info.param;
                           return name.substr(0, name.find('.'));
                         });

TEST_F(CoherenceTest, ThreadPoolOnAndOffGiveIdenticalTrajectoriesWithCoherence) {
  for (const char* file : {"peg_in_hole.xml", "ball_bowl.xml"}) {
    ModelPtr m = Scene(file);
    ASSERT_TRUE(m);
    DataPtr serial(mj_makeData(m.get())), pooled(mj_makeData(m.get()));
    mju_threadpool(pooled.get(), 2);
    EXPECT_TRUE(BitIdentical(Step(m.get(), serial.get(), 400).qpos, Step(m.get(), pooled.get(), 400).qpos)) << file;
  }
}

}  // namespace
}  // namespace kcbp::sim
