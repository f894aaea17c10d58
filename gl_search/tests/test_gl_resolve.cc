// The exactness machinery without a GPU: packing (centring, bounds), merging lane partials, and
// resolving cells, including against a simulated GPU that rounds in float (with and without FMA).
#include <gtest/gtest.h>

#include <cmath>

#include "search/exact_resolve.h"
#include "search/packed_problem.h"
#include "support_problems.h"

namespace kcbp::test {
namespace {

using gl::CellEstimate;
using gl_layout::TopTwo;

constexpr gl::FloatErrorModel kModel{8.0, 0.0};

// What a GPU could return: every slot projected in float as the shaders do (optionally fused),
// best / second / slot per cell.
std::vector<CellEstimate> simulate_gpu(const gl::PackedProblem& packed, bool fused) {
  std::vector<CellEstimate> cells(packed.num_groups * packed.num_normals);
  for (size_t g = 0; g < packed.num_groups; ++g)
    for (size_t j = 0; j < packed.num_normals; ++j) {
      const glm::vec4 n = packed.normals[j];
      CellEstimate& e = cells[g * packed.num_normals + j];
      for (uint32_t s = packed.groups[g].begin; s < packed.groups[g].end; ++s) {
        const glm::vec4 p = packed.slots[s].position;
        const float f = fused ? std::fma(n.z, p.z, std::fma(n.y, p.y, n.x * p.x)) : (n.x * p.x + n.y * p.y) + n.z * p.z;
        if (e.slot == gl_layout::kInvalidSlot || f > e.best) {
          e.second = e.best, e.best = f, e.slot = s;
        } else if (f > e.second) {
          e.second = f;
        }
      }
    }
  return cells;
}

void expect_simulated_gpu_is_exact(const OwnedProblem& p) {
  const SupportProblem problem = p.view();
  SupportResult want;
  make_cpu_reference_search()->search(problem, want);
  const gl::PackedProblem packed = gl::pack_problem(problem, kModel);
  for (bool fused : {false, true}) {
    SupportResult got;
    GlSearchStats stats;
    gl::resolve_cells(problem, packed, simulate_gpu(packed, fused), got, stats);
    EXPECT_EQ(got.index, want.index) << (fused ? "fused" : "unfused");
    for (size_t c = 0; c < want.offset.size(); ++c) EXPECT_TRUE(same_bits(got.offset[c], want.offset[c])) << c;
  }
}

TEST(PackProblem, CentresEachGroupOnItsBoxAndKeepsGroupIds) {
  OwnedProblem p;
  p.points = {{10, 20, 30}, {12, 24, 30}, {-1, -1, -1}};
  p.normals = {{1, 0, 0}};
  p.members = {1, 0, 2};
  p.group_begin = {0, 2, 3};
  const gl::PackedProblem packed = gl::pack_problem(p.view(), kModel);
  ASSERT_EQ(packed.slots.size(), 3u);
  EXPECT_EQ(packed.slots[0].position, glm::vec4(1, 2, 0, 0));   // point 1 minus centre (11, 22, 30)
  EXPECT_EQ(packed.slots[1].position, glm::vec4(-1, -2, 0, 0));
  EXPECT_EQ(packed.slots[2].position, glm::vec4(0, 0, 0, 1));   // a single point is its own centre
  EXPECT_EQ(packed.slot_point, (std::vector<uint32_t>{1, 0, 2}));
  EXPECT_EQ(packed.groups[1].begin, 2u);
  EXPECT_EQ(packed.groups[1].end, 3u);
}

TEST(PackProblem, BoundGrowsWithDistanceFromTheOrigin) {
  OwnedProblem near = gaussian_cloud(100, 4, 1), far = near;
  for (auto& q : far.points) q += glm::dvec3(1e8, 0, 0);
  const auto a = gl::pack_problem(near.view(), kModel), b = gl::pack_problem(far.view(), kModel);
  for (size_t j = 0; j < 4; ++j) {
    EXPECT_GT(a.tie_bound[j], 0.0);
    if (std::fabs(near.normals[j].x) > 0.1) {
      EXPECT_GT(b.tie_bound[j], a.tie_bound[j]) << j;  // the double rounding of x ~ 1e8
    }
  }
}

TEST(PackProblem, NonFiniteOrHugeGroupsAreLeftToTheCpu) {
  OwnedProblem p = gaussian_cloud(30, 3, 2);
  p.points[0] = {NAN, 0, 0};
  p.points[15] = {1e35, 0, 0};
  p.members.resize(30);
  std::iota(p.members.begin(), p.members.end(), 0u);
  p.group_begin = {0, 10, 20, 30};
  const auto packed = gl::pack_problem(p.view(), kModel);
  EXPECT_EQ(packed.decide_on_cpu, (std::vector<uint8_t>{1, 1, 0}));
  EXPECT_EQ(packed.slots[0].position, glm::vec4(0, 0, 0, 0));  // the GPU sees harmless zeros
}

TEST(MergeLanes, LowestSlotWinsAndEqualBestsLeaveTheCellUncertain) {
  const TopTwo lanes[] = {{5.f, 1.f, 7, 0}, {5.f, 2.f, 3, 0}, {4.f, 4.f, 1, 0}, {-INFINITY, -INFINITY, gl_layout::kInvalidSlot, 0}};
  const auto cells = gl::merge_lanes(lanes, 1, 4);
  EXPECT_EQ(cells[0].slot, 3u);
  EXPECT_EQ(cells[0].best, 5.0);
  EXPECT_EQ(cells[0].second, 5.0);
  const auto two = gl::merge_lanes(lanes + 2, 1, 2);  // one real lane, one that saw nothing
  EXPECT_EQ(two[0].slot, 1u);
  EXPECT_EQ(two[0].second, 4.0);
}

TEST(ResolveCells, AcceptsAProvenWinnerAndRescansEverythingElse) {
  OwnedProblem p;
  p.points = {{0, 0, 0}, {1, 0, 0}, {3, 0, 0}};
  p.normals = {{1, 0, 0}};
  const SupportProblem problem = p.view();
  const auto packed = gl::pack_problem(problem, kModel);
  SupportResult out;
  GlSearchStats stats;
  // Slots are in point order here (one implicit group). A clear gap: accepted as given.
  gl::resolve_cells(problem, packed, {CellEstimate{1.5, -0.5, 2}}, out, stats);
  EXPECT_EQ(out.index[0], 2u);
  EXPECT_EQ(out.offset[0], 3.0);
  EXPECT_EQ(stats.certain, 1u);
  // A wrong winner whose runner-up is within the bound: rescanned, so the answer is still exact.
  gl::resolve_cells(problem, packed, {CellEstimate{1.5, 1.5, 0}}, out, stats);
  EXPECT_EQ(out.index[0], 2u);
  EXPECT_EQ(stats.rescanned, 1u);
  // A slot out of range or NaN estimates: rescanned, never trusted.
  gl::resolve_cells(problem, packed, {CellEstimate{NAN, NAN, 9}}, out, stats);
  EXPECT_EQ(out.index[0], 2u);
  EXPECT_EQ(stats.rescanned, 1u);
}

TEST(ResolveCells, SimulatedFloatGpuIsExactOnRandomCloud) { expect_simulated_gpu_is_exact(gaussian_cloud(3000, 26, 3)); }
TEST(ResolveCells, SimulatedFloatGpuIsExactOnIntegerGrid) { expect_simulated_gpu_is_exact(integer_grid(6, 4)); }
TEST(ResolveCells, SimulatedFloatGpuIsExactFarFromTheOrigin) {
  expect_simulated_gpu_is_exact(gaussian_cloud(3000, 26, 5, glm::dvec3(-4e7, 1e5, 3.3e6), 1e-3));
}
TEST(ResolveCells, SimulatedFloatGpuIsExactOnGroups) {
  OwnedProblem p = gaussian_cloud(2000, 14, 6);
  make_groups(p, {0, 1, 2, 129, 300, 1000, 7}, 7);
  expect_simulated_gpu_is_exact(p);
}

}  // namespace
}  // namespace kcbp::test
