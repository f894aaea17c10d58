#include "fixture.h"

#include <cstring>

#include <mutex>

namespace kcbp::sim {
namespace {

// Test-only: the handler MuJoCo calls for warnings and errors.
std::mutex g_log_mutex;
std::vector<std::string> g_warnings;

void RecordWarning(const char* msg) {
  std::lock_guard<std::mutex> lock(g_log_mutex);
  g_warnings.push_back(msg);
}

void FailOnError(const char* msg) { FAIL() << "MuJoCo error: " << msg; }

}  // namespace

void MujocoTest::SetUp() {
  LoadKcbpPlugin();
  mju_user_warning = RecordWarning;
  mju_user_error = FailOnError;
  std::lock_guard<std::mutex> lock(g_log_mutex);
  g_warnings.clear();
}

void MujocoTest::TearDown() {
  mju_user_warning = nullptr;
  mju_user_error = nullptr;
  std::lock_guard<std::mutex> lock(g_log_mutex);
  for (const auto& w : g_warnings) ADD_FAILURE() << "MuJoCo warning: " << w;
  g_warnings.clear();
}

ModelPtr MujocoTest::Scene(const std::string& file, Variant variant) {
  std::string error;
  ModelPtr m = LoadScene(ScenePath(file), variant, &error);
  EXPECT_TRUE(m) << file << " (" << VariantName(variant) << "): " << error;
  return m;
}

LoadedScene MujocoTest::Load(const std::string& file, Variant variant) {
  LoadedScene s;
  s.m = Scene(file, variant);
  if (s.m) s.d.reset(mj_makeData(s.m.get()));
  return s;
}

LoadedScene MujocoTest::LoadAndRun(const std::string& file, Variant variant, double seconds) {
  LoadedScene s = Load(file, variant);
  if (s.d) Run(s.m.get(), s.d.get(), seconds);
  return s;
}

void MujocoTest::Run(const mjModel* m, mjData* d, double seconds) {
  double end = d->time + seconds;
  while (d->time < end) mj_step(m, d);
}

int BodyId(const mjModel* m, const char* body) { return mj_name2id(m, mjOBJ_BODY, body); }
int GeomId(const mjModel* m, const char* geom) { return mj_name2id(m, mjOBJ_GEOM, geom); }
const mjtNum* BodyPos(const mjModel* m, const mjData* d, const char* body) {
  return d->xpos + 3 * BodyId(m, body);
}

bool BitIdentical(const std::vector<mjtNum>& a, const std::vector<mjtNum>& b) {
  return a.size() == b.size() && std::memcmp(a.data(), b.data(), a.size() * sizeof(mjtNum)) == 0;
}

}  // namespace kcbp::sim
