// One build per model shared by every mjData; mj_copyData, mj_resetData, a model saved as MJB
// and loaded back, several models, the thread pool and loading the library twice give the same
// trajectories as the plain path.
#include <cstdlib>
#include <cstring>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "fixture.h"
#include "inline_models.h"

namespace kcbp::sim {
namespace {

using LifecycleTest = MujocoTest;

int Count(const std::string& text, const std::string& what) {
  int n = 0;
  for (size_t at = text.find(what); at != std::string::npos; at = text.find(what, at + 1)) ++n;
  return n;
}

std::vector<mjtNum> Trajectory(const mjModel* m, mjData* d, int steps) {
  std::vector<mjtNum> out;
  for (int i = 0; i < steps; ++i) {
    mj_step(m, d);
    out.insert(out.end(), d->qpos, d->qpos + m->nq);
  }
  return out;
}

// Each test uses its own k so that no build cached by an earlier test is found.
std::string UniqueK(int k) { return "<config key=\"k\" value=\"" + std::to_string(k) + "\"/>"; }

TEST_F(LifecycleTest, CompileAndManyDataShareOneBuild) {
  setenv("KCBP_VERBOSE", "1", 1);
  testing::internal::CaptureStderr();
  {
    std::string error;
    ModelPtr m = LoadXmlString(TorusBallXml(UniqueK(17)), &error);
    ASSERT_TRUE(m) << error;
    DataPtr d1(mj_makeData(m.get())), d2(mj_makeData(m.get())), d3(mj_makeData(m.get()));
    DataPtr copy(mj_copyData(nullptr, m.get(), d1.get()));
  }
  std::string log = testing::internal::GetCapturedStderr();
  unsetenv("KCBP_VERBOSE");
  // The torus and the ball: two meshes, built once for compile, four mjData and a copy.
  EXPECT_EQ(Count(log, "built 2 mesh BVH(s)"), 1) << log;
}

// The build holds the pair settings too, so a model that differs from a live one only in a
// setting that no BVH depends on (convex, coherence, maxcontact) still gets its own (found: the
// cache key once left out convex and coherence, and such a model ran with the other's settings).
TEST_F(LifecycleTest, ModelsDifferingInAnySettingGetTheirOwnBuild) {
  setenv("KCBP_VERBOSE", "1", 1);
  testing::internal::CaptureStderr();
  {
    std::string error;
    const std::string k = "<config key=\"k\" value=\"19\"/>";
    // Each kept alive by an mjData (a build lives with its mjData, not its model).
    std::vector<ModelPtr> models;
    std::vector<DataPtr> datas;
    for (const std::string extra : {"", "<config key=\"convex\" value=\"kcbp\"/>", "<config key=\"coherence\" value=\"false\"/>",
                                     "<config key=\"maxcontact\" value=\"2\"/>", ""}) {  // the last equals the first: shares its build
      models.emplace_back(LoadXmlString(TorusBallXml(k + extra), &error));
      ASSERT_TRUE(models.back()) << error;
      datas.emplace_back(mj_makeData(models.back().get()));
    }
  }
  std::string log = testing::internal::GetCapturedStderr();
  unsetenv("KCBP_VERBOSE");
  // Four model builds; the BVHs depend on none of those settings, so the last three take the
  // first's from kcbp's mesh cache.
  EXPECT_EQ(Count(log, "kcbp.collision: built "), 4) << log;
  EXPECT_EQ(Count(log, "built 2 mesh BVH(s)"), 1) << log;
  EXPECT_EQ(Count(log, "built 0 mesh BVH(s), 0 triangles"), 3) << log;
  EXPECT_EQ(Count(log, "; 2 from kcbp's build cache"), 3) << log;
}

// Verbose compile log of each XML in turn, each model freed before the next.
std::vector<std::string> CompileLogs(const std::vector<std::string>& xmls) {
  std::vector<std::string> logs;
  setenv("KCBP_VERBOSE", "1", 1);
  for (const std::string& xml : xmls) {
    testing::internal::CaptureStderr();
    std::string error;
    ModelPtr m = LoadXmlString(xml, &error);
    EXPECT_TRUE(m) << error;
    m.reset();
    logs.push_back(testing::internal::GetCapturedStderr());
  }
  unsetenv("KCBP_VERBOSE");
  return logs;
}

// A model with other geoms but the same meshes and build settings (a scene generator's next
// scene) takes the BVHs from kcbp's mesh cache, also after other models were compiled between.
TEST_F(LifecycleTest, AnotherModelWithTheSameMeshesReusesTheirBvhs) {
  const std::string box = R"(<body pos="-0.4 0 0.1"><freejoint/><geom type="box" size="0.02 0.02 0.02"/></body>)";
  const auto logs = CompileLogs({TorusBallXml(UniqueK(27)), TorusBallXml(UniqueK(28)), TorusBallXml(UniqueK(27), box),
                                 TorusBallXml(UniqueK(29) + "<config key=\"leaf\" value=\"6\"/>")});
  EXPECT_EQ(Count(logs[0], "built 2 mesh BVH(s)"), 1) << logs[0];
  EXPECT_EQ(Count(logs[1], "built 2 mesh BVH(s)"), 1) << logs[1];  // another k: other BVHs
  EXPECT_EQ(Count(logs[2], "built 0 mesh BVH(s), 0 triangles"), 1) << logs[2];
  EXPECT_EQ(Count(logs[2], "; 2 from kcbp's build cache"), 1) << logs[2];
  EXPECT_EQ(Count(logs[3], "built 2 mesh BVH(s)"), 1) << logs[3];  // another leaf size
  // The model that reused the BVHs steps as one that built its own.
  std::string error;
  kcbp::sim::ClearKcbpBuildCache();
  ModelPtr fresh = LoadXmlString(TorusBallXml(UniqueK(27), box), &error);
  ASSERT_TRUE(fresh) << error;
  DataPtr d_fresh(mj_makeData(fresh.get()));
  const auto built = Trajectory(fresh.get(), d_fresh.get(), 200);
  d_fresh.reset();
  ModelPtr again = LoadXmlString(TorusBallXml(UniqueK(27), box), &error);
  ASSERT_TRUE(again) << error;
  DataPtr d_again(mj_makeData(again.get()));
  EXPECT_TRUE(BitIdentical(built, Trajectory(again.get(), d_again.get(), 200)));
}

// kcbp_clear_build_cache and kcbp_set_build_cache_capacity (plugin/kcbp_collision_api.h): after
// either, a model compiled again builds its BVHs again.
TEST_F(LifecycleTest, ClearingOrZeroingTheBuildCacheBuildsAgain) {
  const std::string other = TorusBallXml(UniqueK(30));  // compiled between: evicts the parked model build
  ASSERT_TRUE(ClearKcbpBuildCache()) << "the plugin exports no kcbp_clear_build_cache";
  auto logs = CompileLogs({TorusBallXml(UniqueK(31)), other, TorusBallXml(UniqueK(31))});
  EXPECT_EQ(Count(logs[2], "; 2 from kcbp's build cache"), 1) << logs[2];
  ClearKcbpBuildCache();
  logs = CompileLogs({TorusBallXml(UniqueK(31))});
  EXPECT_EQ(Count(logs[0], "built 2 mesh BVH(s)"), 1) << logs[0];
  const long long before = SetKcbpBuildCacheCapacity(0);
  ASSERT_GE(before, 0) << "the plugin exports no kcbp_set_build_cache_capacity";
  logs = CompileLogs({other, TorusBallXml(UniqueK(31)), other, TorusBallXml(UniqueK(31))});
  EXPECT_EQ(SetKcbpBuildCacheCapacity(static_cast<size_t>(before)), 0);
  EXPECT_EQ(Count(logs[1], "built 2 mesh BVH(s)"), 1) << logs[1];
  EXPECT_EQ(Count(logs[3], "built 2 mesh BVH(s)"), 1) << logs[3];
}

// A cached BVH still answers to KCBP_MAX_MESH_TRIANGLES: whether a model compiles does not
// depend on what was compiled before it.
TEST_F(LifecycleTest, AMeshFromTheBuildCacheStillMeetsTheSizeLimit) {
  std::string error;
  ASSERT_TRUE(LoadXmlString(TorusBallXml(UniqueK(32)), &error)) << error;   // cached: torus 2048, ball 320 triangles
  ASSERT_TRUE(LoadXmlString(TorusBallXml(UniqueK(33)), &error)) << error;   // evicts the parked model build
  auto saved = mju_user_warning;
  mju_user_warning = [](const char*) {};  // the plugin reports the failure as a warning, then init fails
  setenv("KCBP_MAX_MESH_TRIANGLES", "1000", 1);
  ModelPtr limited = LoadXmlString(TorusBallXml(UniqueK(32)), &error);
  unsetenv("KCBP_MAX_MESH_TRIANGLES");
  mju_user_warning = saved;
  EXPECT_FALSE(limited);
  EXPECT_NE(error.find("more than kcbp's limit of 1000"), std::string::npos) << error;
  EXPECT_TRUE(LoadXmlString(TorusBallXml(UniqueK(32)), &error)) << error;  // and from the cache again without the limit
}

TEST_F(LifecycleTest, BuildIsFreedOnceTheNextModelIsReleased) {
  std::string error;
  {
    // Quietly replaces whatever an earlier test left cached (this build logs nothing itself).
    ModelPtr quiet = LoadXmlString(TorusBallXml(UniqueK(20)), &error);
    ASSERT_TRUE(quiet) << error;
  }
  setenv("KCBP_VERBOSE", "1", 1);
  testing::internal::CaptureStderr();
  {
    ModelPtr a = LoadXmlString(TorusBallXml(UniqueK(18)), &error);
    ASSERT_TRUE(a) << error;
    DataPtr d(mj_makeData(a.get()));
  }
  std::string after_a = testing::internal::GetCapturedStderr();
  testing::internal::CaptureStderr();
  {
    ModelPtr b = LoadXmlString(TorusBallXml(UniqueK(19)), &error);
    ASSERT_TRUE(b) << error;
  }
  std::string after_b = testing::internal::GetCapturedStderr();
  unsetenv("KCBP_VERBOSE");
  // A's build outlives its last mjData only until B's is released (the compile-to-first-mjData bridge).
  EXPECT_EQ(Count(after_a, "freed"), 0) << after_a;
  EXPECT_EQ(Count(after_b, "freed a model build of 2 mesh BVH(s)"), 1) << after_b;
}

TEST_F(LifecycleTest, CopyDataContinuesIdentically) {
  std::string error;
  ModelPtr m = LoadXmlString(TorusBallXml(), &error);
  ASSERT_TRUE(m) << error;
  DataPtr d(mj_makeData(m.get()));
  Trajectory(m.get(), d.get(), 150);
  DataPtr copy(mj_copyData(nullptr, m.get(), d.get()));
  EXPECT_TRUE(BitIdentical(Trajectory(m.get(), d.get(), 150), Trajectory(m.get(), copy.get(), 150)));
}

// A model saved as MJB and loaded back keeps its kcbp instance (config and geom assignments
// travel in the binary) and builds again on load: it steps as the model it came from, with the
// ball in the torus's hole (on the hull's top it would rest at z 0.16).
TEST_F(LifecycleTest, BinaryModelStepsAsItsSource) {
  std::string error;
  ModelPtr m = LoadXmlString(TorusBallXml(UniqueK(21)), &error);
  ASSERT_TRUE(m) << error;
  std::vector<char> mjb(static_cast<size_t>(mj_sizeModel(m.get())));
  mj_saveModel(m.get(), nullptr, mjb.data(), static_cast<mjtSize>(mjb.size()));
  ModelPtr loaded(mj_loadModelBuffer(mjb.data(), static_cast<mjtSize>(mjb.size())));
  ASSERT_TRUE(loaded);
  EXPECT_EQ(loaded->nplugin, 1);
  DataPtr d(mj_makeData(m.get())), d_loaded(mj_makeData(loaded.get()));
  const std::vector<mjtNum> source = Trajectory(m.get(), d.get(), 600);
  EXPECT_TRUE(BitIdentical(source, Trajectory(loaded.get(), d_loaded.get(), 600)));
  EXPECT_LT(d_loaded->qpos[2], 0.13);
}

// A model compiled again later in the process, after other models (kcbp's build cache then
// holds another build, and the heap is in another state), steps bit for bit as the first time:
// the k-CBP build once depended on the heap through CGAL's hull order.
TEST_F(LifecycleTest, SceneCompiledAgainAfterOtherWorkStepsAlike) {
  std::vector<mjtNum> first;
  {
    auto [m, d] = Load("bowl_stack.xml");
    ASSERT_TRUE(m);
    first = Trajectory(m.get(), d.get(), 300);
  }
  for (const char* other : {"mug_peg.xml", "ball_torus.xml", "mug_hook.xml"}) {
    ModelPtr o = Scene(other);
    ASSERT_TRUE(o) << other;
    DataPtr d(mj_makeData(o.get()));
    Trajectory(o.get(), d.get(), 20);
  }
  std::vector<std::vector<double>> heap(300);  // the state of the heap that the build sees
  for (size_t i = 0; i < heap.size(); ++i) heap[i].resize(1 + (i * 7919) % 5000);
  ModelPtr again = Scene("bowl_stack.xml");
  ASSERT_TRUE(again);
  DataPtr d(mj_makeData(again.get()));
  EXPECT_TRUE(BitIdentical(first, Trajectory(again.get(), d.get(), 300)));
}

TEST_F(LifecycleTest, ResetDataReplaysIdentically) {
  std::string error;
  ModelPtr m = LoadXmlString(TorusBallXml(), &error);
  ASSERT_TRUE(m) << error;
  DataPtr fresh(mj_makeData(m.get())), reused(mj_makeData(m.get()));
  std::vector<mjtNum> first = Trajectory(m.get(), fresh.get(), 200);
  Trajectory(m.get(), reused.get(), 77);
  mj_resetData(m.get(), reused.get());
  EXPECT_TRUE(BitIdentical(first, Trajectory(m.get(), reused.get(), 200)));
}

TEST_F(LifecycleTest, TwoModelsInterleavedMatchEachAlone) {
  ModelPtr a = Scene("ball_torus.xml"), b = Scene("bowl_stack.xml");
  ASSERT_TRUE(a && b);
  DataPtr alone(mj_makeData(a.get()));
  std::vector<mjtNum> expected = Trajectory(a.get(), alone.get(), 300);
  DataPtr da(mj_makeData(a.get())), db(mj_makeData(b.get()));
  std::vector<mjtNum> got;
  for (int i = 0; i < 300; ++i) {
    mj_step(b.get(), db.get());
    mj_step(a.get(), da.get());
    got.insert(got.end(), da->qpos, da->qpos + a->nq);
  }
  EXPECT_TRUE(BitIdentical(expected, got));
}

TEST_F(LifecycleTest, ThreadPoolOnAndOffGiveIdenticalTrajectories) {
  ModelPtr m = Scene("bowl_stack.xml");
  ASSERT_TRUE(m);
  DataPtr serial(mj_makeData(m.get())), pooled(mj_makeData(m.get()));
  mju_threadpool(pooled.get(), 2);
  EXPECT_TRUE(BitIdentical(Trajectory(m.get(), serial.get(), 400), Trajectory(m.get(), pooled.get(), 400)));
  EXPECT_GT(serial->ncon, 0);  // the bowls are in contact: the pool had pairs to share
}

TEST_F(LifecycleTest, LoadingTheLibraryAgainChangesNothing) {
  int before = mjp_pluginCount();
  mj_loadPluginLibrary(PluginPath().c_str());
  EXPECT_EQ(mjp_pluginCount(), before);
  std::string error;
  ModelPtr m = LoadXmlString(TorusBallXml(), &error);
  ASSERT_TRUE(m) << error;
  DataPtr d(mj_makeData(m.get()));
  Run(m.get(), d.get(), 1.5);
  EXPECT_LT(d->xpos[3 * BodyId(m.get(), "ball") + 2], 0.13);  // inside the hole, not on the hull (0.16)
}

}  // namespace
}  // namespace kcbp::sim
