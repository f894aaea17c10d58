// Load/free cycles keep memory flat: 1000 times compile a small kcbp model from an XML string,
// mj_makeData, step, free; the resident set after the 1000th cycle is within a small bound of the
// one after a 50-cycle warm-up. The same for mjData churn on one model and for compiles that fail
// in the plugin (the error path). Resident memory from /proc/self/statm, after malloc_trim so that
// freed-but-cached heap pages do not count.
#include <malloc.h>
#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <string>

#include <gtest/gtest.h>

#include "fixture.h"
#include "inline_models.h"

namespace kcbp::sim {
namespace {

using MemoryTest = MujocoTest;

constexpr int kCycles = 1000, kWarmup = 50;
// A leak of 1 KB per cycle over the 950 measured cycles is 0.95 MB.
constexpr double kBoundMb = 0.75;

double ResidentMb() {
  malloc_trim(0);
  long pages = 0, resident = 0;
  FILE* f = std::fopen("/proc/self/statm", "r");
  if (!f) return -1;
  const int got = std::fscanf(f, "%ld %ld", &pages, &resident);
  std::fclose(f);
  return got == 2 ? static_cast<double>(resident) * static_cast<double>(sysconf(_SC_PAGESIZE)) / (1 << 20) : -1;
}

int Count(const std::string& text, const std::string& what) {
  int n = 0;
  for (size_t at = text.find(what); at != std::string::npos; at = text.find(what, at + 1)) ++n;
  return n;
}

// Two builtin meshes, both kcbp; `k` differs between consecutive cycles so that every compile
// builds its BVHs and every free releases them (the model cache keeps only the last released
// build, and the tests that count builds turn the mesh cache off).
std::string SmallModel(int k, int torus = 12, int sphere = 1, int grid = 10) {
  return R"(<mujoco>
  <option timestep="0.002"/>
  <extension><plugin plugin="kcbp.collision"><instance name="kcbp"><config key="k" value=")" +
         std::to_string(k) + R"("/><config key="grid" value=")" + std::to_string(grid) + R"("/></instance></plugin></extension>
  <asset>
    <mesh name="base" builtin="supertorus" params=")" + std::to_string(torus) + R"( 0.4 1 1" scale="0.1 0.1 0.1"/>
    <mesh name="ball" builtin="sphere" params=")" + std::to_string(sphere) + R"(" scale="0.05 0.05 0.05"/>
  </asset>
  <worldbody>
    <geom type="mesh" mesh="base"><plugin instance="kcbp"/></geom>
    <body pos="0.09 0 0.07"><freejoint/><geom type="mesh" mesh="ball"><plugin instance="kcbp"/></geom></body>
  </worldbody>
</mujoco>)";
}

// kcbp's mesh cache capacity for a test's span, restored after (also when an assertion returns).
struct MeshCacheCapacity {
  explicit MeshCacheCapacity(size_t bytes) : before(SetKcbpBuildCacheCapacity(bytes)) {}
  ~MeshCacheCapacity() {
    if (before >= 0) SetKcbpBuildCacheCapacity(static_cast<size_t>(before));
  }
  long long before;  // -1: the plugin exports no kcbp_set_build_cache_capacity
};

TEST_F(MemoryTest, CompileStepFreeCyclesDoNotGrow) {
  MeshCacheCapacity no_cache(0);
  ASSERT_GE(no_cache.before, 0) << "the plugin exports no kcbp_set_build_cache_capacity";
  const std::string xml[2] = {SmallModel(22), SmallModel(23)};
  double after_warmup = 0;
  int contacts = 0;
  setenv("KCBP_VERBOSE", "1", 1);
  testing::internal::CaptureStderr();
  for (int i = 0; i < kCycles; ++i) {
    std::string error;
    ModelPtr m = LoadXmlString(xml[i % 2], &error);
    ASSERT_TRUE(m) << "cycle " << i << ": " << error;
    DataPtr d(mj_makeData(m.get()));
    ASSERT_TRUE(d);
    for (int s = 0; s < 60; ++s) mj_step(m.get(), d.get());
    contacts += d->ncon > 0;
    d.reset();
    m.reset();
    if (i + 1 == kWarmup) after_warmup = ResidentMb();
  }
  const double end = ResidentMb();
  const std::string log = testing::internal::GetCapturedStderr();
  unsetenv("KCBP_VERBOSE");
  ASSERT_GT(after_warmup, 0);
  // Every cycle built and freed its two BVHs: the path under test really ran 1000 times.
  EXPECT_EQ(Count(log, "built 2 mesh BVH(s)"), kCycles);
  EXPECT_GE(Count(log, "freed a model build of 2 mesh BVH(s)"), kCycles - 1);
  EXPECT_EQ(contacts, kCycles);  // the ball rests on the torus by step 60: kcbp answered every run
  EXPECT_LT(end - after_warmup, kBoundMb) << "resident " << after_warmup << " MB after " << kWarmup << " cycles, " << end
                                          << " MB after " << kCycles;
}

TEST_F(MemoryTest, MakeDataStepFreeOnOneModelDoesNotGrow) {
  std::string error;
  ModelPtr m = LoadXmlString(SmallModel(24), &error);
  ASSERT_TRUE(m) << error;
  double after_warmup = 0;
  for (int i = 0; i < kCycles; ++i) {
    DataPtr d(mj_makeData(m.get()));
    for (int s = 0; s < 20; ++s) mj_step(m.get(), d.get());
    d.reset();
    if (i + 1 == kWarmup) after_warmup = ResidentMb();
  }
  const double end = ResidentMb();
  EXPECT_LT(end - after_warmup, kBoundMb) << after_warmup << " MB -> " << end << " MB";
}

// Models whose meshes differ every cycle (grid does: each is a new entry of kcbp's mesh cache) stay
// within the cache's capacity: released BVHs beyond it are dropped, oldest first.
TEST_F(MemoryTest, ManyDistinctMeshesStayWithinTheMeshCacheCapacity) {
  MeshCacheCapacity one_mib(size_t(1) << 20);
  ASSERT_GE(one_mib.before, 0) << "the plugin exports no kcbp_set_build_cache_capacity";
  double after_warmup = 0;
  setenv("KCBP_VERBOSE", "1", 1);
  testing::internal::CaptureStderr();
  // About 220 KB of BVHs a model: all kept, resident memory grew by 55 MB over 250 cycles here.
  constexpr int kDistinct = 200;
  for (int i = 0; i < kDistinct; ++i) {
    std::string error;
    ModelPtr m = LoadXmlString(SmallModel(26, 16, 2, 11 + i), &error);
    ASSERT_TRUE(m) << "cycle " << i << ": " << error;
    m.reset();
    if (i + 1 == kWarmup) after_warmup = ResidentMb();
  }
  const double end = ResidentMb();
  const std::string log = testing::internal::GetCapturedStderr();
  unsetenv("KCBP_VERBOSE");
  EXPECT_EQ(Count(log, "built 2 mesh BVH(s)"), kDistinct);
  EXPECT_LT(end - after_warmup, kBoundMb) << after_warmup << " MB -> " << end << " MB";
}

void IgnoreWarning(const char*) {}

TEST_F(MemoryTest, FailedCompilesDoNotGrow) {
  // k is valid for the plan but the second mesh is over KCBP_MAX_MESH_TRIANGLES: the failure comes
  // after the first mesh's BVH was built, so the partial build must be freed too.
  auto saved = mju_user_warning;
  mju_user_warning = IgnoreWarning;  // the plugin reports the failure as a warning, then init fails
  setenv("KCBP_MAX_MESH_TRIANGLES", "200", 1);
  const std::string xml = SmallModel(25, 8, 2);  // the torus: 128 triangles, then the ball: 320
  double after_warmup = 0;
  int failed = 0;
  std::string error;
  for (int i = 0; i < 400; ++i) {
    ModelPtr m = LoadXmlString(xml, &error);
    failed += !m;
    if (i + 1 == kWarmup) after_warmup = ResidentMb();
  }
  const double end = ResidentMb();
  unsetenv("KCBP_MAX_MESH_TRIANGLES");
  mju_user_warning = saved;
  EXPECT_EQ(failed, 400);
  EXPECT_NE(error.find("more than kcbp's limit of 200"), std::string::npos) << error;
  EXPECT_LT(end - after_warmup, kBoundMb) << after_warmup << " MB -> " << end << " MB";
}

}  // namespace
}  // namespace kcbp::sim
