// Many threads compiling, stepping and freeing kcbp models at once: the plugin's shared state (the
// build registry and its mutex, the collision-table installation) under contention. Each thread's
// trajectories must be bit-identical to the same model stepped alone on the main thread, and
// every build must be freed (the registry ends empty: a later compile rebuilds).
#include <atomic>
#include <cstring>
#include <string>
#include <thread>
#include <vector>

#include <gtest/gtest.h>

#include "fixture.h"
#include "inline_models.h"

namespace kcbp::sim {
namespace {

using ThreadsTest = MujocoTest;

constexpr int kThreads = 8, kRounds = 12, kSteps = 250, kModels = 3;

// Three contents (k and the ball's start differ): three distinct builds in the registry at once
// and three distinct trajectories.
std::string Model(int i) {
  std::string xml = TorusBallXml("<config key=\"k\" value=\"" + std::to_string(30 + i) + "\"/>");
  const std::string start = "<body name=\"ball\" pos=\"0.01 0 0.25\">";
  const size_t at = xml.find(start);
  if (at != std::string::npos)
    xml.replace(at, start.size(), "<body name=\"ball\" pos=\"0.0" + std::to_string(1 + 2 * i) + " 0 0.25\">");
  return xml;
}

std::vector<mjtNum> Trajectory(const std::string& xml, std::string* error) {
  ModelPtr m = LoadXmlString(xml, error);
  if (!m) return {};
  DataPtr d(mj_makeData(m.get()));
  std::vector<mjtNum> out;
  for (int i = 0; i < kSteps; ++i) {
    mj_step(m.get(), d.get());
    out.insert(out.end(), d->qpos, d->qpos + m->nq);
  }
  return out;
}

TEST_F(ThreadsTest, ConcurrentCompileStepFreeMatchesSerial) {
  std::vector<std::vector<mjtNum>> expected(kModels);
  for (int i = 0; i < kModels; ++i) {
    std::string error;
    expected[i] = Trajectory(Model(i), &error);
    ASSERT_FALSE(expected[i].empty()) << error;
  }
  ASSERT_NE(std::memcmp(expected[0].data(), expected[1].data(), expected[0].size() * sizeof(mjtNum)), 0)
      << "models 0 and 1 gave the same trajectory: the comparison could not tell them apart";
  std::atomic<int> runs{0}, mismatches{0}, failures{0};
  std::vector<std::thread> threads;
  for (int t = 0; t < kThreads; ++t) {
    threads.emplace_back([&, t] {
      for (int r = 0; r < kRounds; ++r) {
        const int i = (t + r) % kModels;
        std::string error;
        std::vector<mjtNum> got = Trajectory(Model(i), &error);
        if (got.empty()) {
          ++failures;
          continue;
        }
        ++runs;
        if (got.size() != expected[i].size() ||
            std::memcmp(got.data(), expected[i].data(), got.size() * sizeof(mjtNum)) != 0)
          ++mismatches;
      }
    });
  }
  for (auto& th : threads) th.join();
  EXPECT_EQ(failures.load(), 0);
  EXPECT_EQ(runs.load(), kThreads * kRounds);
  EXPECT_EQ(mismatches.load(), 0);
}

TEST_F(ThreadsTest, SharedModelManyDataInParallel) {
  // One model, one build, kThreads mjData stepped at once, each from its own start.
  std::string error;
  ModelPtr m = LoadXmlString(TorusBallXml(), &error);
  ASSERT_TRUE(m) << error;
  auto run = [&](int t) {
    DataPtr d(mj_makeData(m.get()));
    d->qpos[0] += 1e-3 * t;  // the ball's x
    std::vector<mjtNum> out;
    for (int i = 0; i < 3 * kSteps; ++i) {
      mj_step(m.get(), d.get());
      out.insert(out.end(), d->qpos, d->qpos + m->nq);
    }
    return out;
  };
  std::vector<std::vector<mjtNum>> serial(kThreads), parallel(kThreads);
  for (int t = 0; t < kThreads; ++t) serial[t] = run(t);
  std::vector<std::thread> threads;
  for (int t = 0; t < kThreads; ++t) threads.emplace_back([&, t] { parallel[t] = run(t); });
  for (auto& th : threads) th.join();
  for (int t = 0; t < kThreads; ++t)
    EXPECT_EQ(std::memcmp(serial[t].data(), parallel[t].data(), serial[t].size() * sizeof(mjtNum)), 0) << "thread " << t;
}

}  // namespace
}  // namespace kcbp::sim
