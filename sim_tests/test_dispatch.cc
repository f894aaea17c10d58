// Models without kcbp must step bit-identically whether or not the plugin is loaded: kcbp
// replaces process-global collision-table entries and has to hand every pair it does not own to
// MuJoCo's own function. Its own program, since the plugin must not be loaded at the start.
//
// mj_geomDistance picks its native-CCD path by comparing the table entry with mjc_Convex, so
// kcbp's entries are in the table only while a model using kcbp is alive: then, and only then,
// mj_geomDistance on other models' mesh pairs takes the collision-function path
// (plugin/README.md, "Known limitations"). Both halves are tested here.
#include <cstring>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "scene_variants.h"

// Exported by libmujoco but not declared in its public headers.
extern "C" int mjc_Convex(const mjModel* m, mjData* d, mjPreContact* con, int g1, int g2, mjtNum margin);

namespace kcbp::sim {
namespace {

// Mesh-mesh, plane-, sphere-, capsule-, ellipsoid-, cylinder- and box-mesh pairs, all plain MuJoCo.
constexpr char kPlainXml[] = R"(<mujoco>
  <asset>
    <mesh name="torus" builtin="supertorus" params="24 0.4 1 1" scale="0.1 0.1 0.1"/>
    <mesh name="ball" builtin="sphere" params="2" scale="0.05 0.05 0.05"/>
  </asset>
  <worldbody>
    <geom type="plane" size="2 2 0.1"/>
    <geom name="torus" type="mesh" mesh="torus" pos="0 0 0.04"/>
    <body pos="0.01 0 0.2"><freejoint/><geom type="mesh" mesh="ball"/></body>
    <body pos="0.4 0 0.1"><freejoint/><geom type="mesh" mesh="torus"/></body>
    <body pos="0.1 0 0.3"><freejoint/><geom type="sphere" size="0.03"/></body>
    <body pos="-0.1 0 0.3" euler="0 1 0"><freejoint/><geom type="capsule" size="0.02 0.04"/></body>
    <body pos="0 0.1 0.3"><freejoint/><geom type="ellipsoid" size="0.03 0.02 0.04"/></body>
    <body pos="0 -0.1 0.3" euler="1 0 0"><freejoint/><geom type="cylinder" size="0.02 0.03"/></body>
    <body pos="0.07 0.07 0.4" euler="0.3 0.2 0.1"><freejoint/><geom type="box" size="0.02 0.03 0.02"/></body>
  </worldbody>
</mujoco>)";

constexpr char kKcbpXml[] = R"(<mujoco>
  <extension><plugin plugin="kcbp.collision"><instance name="kcbp"/></plugin></extension>
  <asset><mesh name="ball" builtin="sphere" params="2" scale="0.05 0.05 0.05"/></asset>
  <worldbody><geom type="mesh" mesh="ball"><plugin instance="kcbp"/></geom></worldbody>
</mujoco>)";

struct Result {
  std::vector<mjtNum> distances;  // mj_geomDistance between every pair of geoms, with fromto
  std::vector<mjtNum> qpos;
  std::vector<mjtNum> contact_dist;  // every contact's distance, in order
  int contacts = 0;
};

Result Simulate() {
  std::string error;
  ModelPtr m = LoadXmlString(kPlainXml, &error);
  EXPECT_TRUE(m) << error;
  Result r;
  if (!m) return r;
  DataPtr d(mj_makeData(m.get()));
  mj_forward(m.get(), d.get());
  for (int g1 = 0; g1 < m->ngeom; ++g1)
    for (int g2 = g1 + 1; g2 < m->ngeom; ++g2) {
      mjtNum fromto[6];
      r.distances.push_back(mj_geomDistance(m.get(), d.get(), g1, g2, 0.5, fromto));
      r.distances.insert(r.distances.end(), fromto, fromto + 6);
    }
  for (int i = 0; i < 500; ++i) {
    mj_step(m.get(), d.get());
    r.qpos.insert(r.qpos.end(), d->qpos, d->qpos + m->nq);
    r.contacts += d->ncon;
    for (int c = 0; c < d->ncon; ++c) r.contact_dist.push_back(d->contact[c].dist);
  }
  return r;
}

// The same trajectory and contacts, bit for bit.
void ExpectSameSteps(const Result& a, const Result& b) {
  ASSERT_EQ(a.qpos.size(), b.qpos.size());
  EXPECT_EQ(std::memcmp(a.qpos.data(), b.qpos.data(), a.qpos.size() * sizeof(mjtNum)), 0);
  ASSERT_EQ(a.contact_dist.size(), b.contact_dist.size());
  EXPECT_EQ(std::memcmp(a.contact_dist.data(), b.contact_dist.data(), a.contact_dist.size() * sizeof(mjtNum)), 0);
  EXPECT_EQ(a.contacts, b.contacts);
}

TEST(DispatchTest, ModelsWithoutKcbpAreBitIdenticalWithPluginLoaded) {
  const mjfCollision before_plane_entry = mjCOLLISIONFUNC[mjGEOM_PLANE][mjGEOM_MESH];
  Result before = Simulate();
  ASSERT_GT(before.contacts, 0);
  LoadKcbpPlugin();
  ASSERT_NE(mjp_getPlugin("kcbp.collision", nullptr), nullptr);
  Result after = Simulate();
  ExpectSameSteps(before, after);
  ASSERT_EQ(before.distances.size(), after.distances.size());
  EXPECT_EQ(std::memcmp(before.distances.data(), after.distances.data(), before.distances.size() * sizeof(mjtNum)), 0)
      << "mj_geomDistance changed with the plugin loaded and no kcbp model alive";
  // And while a kcbp model is alive, its entries in the table (plane-mesh included): the plain
  // model's pairs still go to MuJoCo's own functions.
  std::string error;
  ModelPtr kcbp_model = LoadXmlString(kKcbpXml, &error);
  ASSERT_TRUE(kcbp_model) << error;
  DataPtr kcbp_data(mj_makeData(kcbp_model.get()));
  ASSERT_NE(mjCOLLISIONFUNC[mjGEOM_PLANE][mjGEOM_MESH], before_plane_entry);
  ExpectSameSteps(before, Simulate());
}

TEST(DispatchTest, KcbpEntriesAreInTheTableOnlyWhileAKcbpModelIsAlive) {
  LoadKcbpPlugin();
  const mjfCollision own = mjCOLLISIONFUNC[mjGEOM_MESH][mjGEOM_MESH];
  {
    std::string error;
    ModelPtr m = LoadXmlString(kKcbpXml, &error);
    ASSERT_TRUE(m) << error;
    DataPtr d(mj_makeData(m.get()));
    EXPECT_NE(mjCOLLISIONFUNC[mjGEOM_MESH][mjGEOM_MESH], own) << "kcbp's entry should be installed";
    EXPECT_NE(mjCOLLISIONFUNC[mjGEOM_SPHERE][mjGEOM_MESH], mjc_Convex);
    DataPtr d2(mj_makeData(m.get()));
    d.reset();
    EXPECT_NE(mjCOLLISIONFUNC[mjGEOM_MESH][mjGEOM_MESH], own) << "still one mjData alive";
  }
  EXPECT_EQ(mjCOLLISIONFUNC[mjGEOM_MESH][mjGEOM_MESH], own) << "MuJoCo's entry should be back";
  EXPECT_EQ(own, mjc_Convex);
}

}  // namespace
}  // namespace kcbp::sim
