#include "kcbp/support_search.h"

#include <gtest/gtest.h>

#include <numeric>
#include <random>

#include "kcbp/error.h"
#include "kcbp/sphere_partition.h"
#include "test_support.h"

namespace kcbp {
namespace {

SupportResult run(const SupportSearch& s, const std::vector<glm::dvec3>& pts, const std::vector<glm::dvec3>& normals,
                  const std::vector<uint32_t>* members = nullptr, const std::vector<uint32_t>* begin = nullptr) {
  SupportProblem p;
  p.points = pts.data();
  p.num_points = pts.size();
  p.normals = normals.data();
  p.num_normals = normals.size();
  if (members) {
    p.members = members->data();
    p.group_begin = begin->data();
    p.num_groups = begin->size() - 1;
  }
  SupportResult r;
  s.search(p, r);
  return r;
}

void expect_same(const SupportResult& a, const SupportResult& b) {
  ASSERT_EQ(a.index.size(), b.index.size());
  for (size_t i = 0; i < a.index.size(); ++i) {
    ASSERT_EQ(a.index[i], b.index[i]) << "cell " << i;
    ASSERT_EQ(a.offset[i], b.offset[i]) << "cell " << i;  // bit for bit, not within a tolerance
  }
}

TEST(SupportSearch, CubeCornersAlongTheAxesGiveTheLowestIndexCorner) {
  const auto pts = test::cube_corners(2.0);
  const std::vector<glm::dvec3> normals = {{1, 0, 0}, {0, -1, 0}, {0, 0, 1}};
  const auto r = run(*make_cpu_reference_search(), pts, normals);
  EXPECT_EQ(r.offset[0], 2.0);
  EXPECT_EQ(r.index[0], 1u);  // corners 1, 3, 5, 7 have x = +2: the lowest wins
  EXPECT_EQ(r.index[1], 0u);  // y = -2: corners 0, 1, 4, 5
  EXPECT_EQ(r.index[2], 4u);  // z = +2: corners 4..7
}

TEST(SupportSearch, FastEqualsReferenceOnRandomClouds) {
  for (unsigned seed : {1u, 2u, 3u}) {
    const auto pts = test::random_cloud(100003, seed);
    for (int k : {6, 26, 44, 206}) expect_same(run(*make_cpu_fast_search(), pts, equal_area_normals(k)), run(*make_cpu_reference_search(), pts, equal_area_normals(k)));
  }
}

TEST(SupportSearch, FastEqualsReferenceOnIntegerGridsFullOfTies) {
  // Every axis and diagonal direction ties across a whole face or edge of the grid.
  std::vector<glm::dvec3> pts;
  for (int x = -20; x <= 20; ++x)
    for (int y = -20; y <= 20; ++y)
      for (int z = -20; z <= 20; ++z) pts.emplace_back(x, y, z);
  std::vector<glm::dvec3> normals;
  for (int x = -1; x <= 1; ++x)
    for (int y = -1; y <= 1; ++y)
      for (int z = -1; z <= 1; ++z)
        if (x || y || z) normals.emplace_back(x, y, z);  // unnormalised: exact integer products
  const auto fast = run(*make_cpu_fast_search(2), pts, normals);
  expect_same(fast, run(*make_cpu_reference_search(), pts, normals));
  EXPECT_EQ(fast.index[0], 0u);  // (-1,-1,-1): only the corner (-20,-20,-20), index 0
}

TEST(SupportSearch, FastEqualsReferenceFarFromTheOrigin) {
  const auto pts = test::random_cloud(70001, 7, 1e-3, glm::dvec3(1e6, -2e6, 3e5));
  expect_same(run(*make_cpu_fast_search(), pts, equal_area_normals(26)), run(*make_cpu_reference_search(), pts, equal_area_normals(26)));
}

TEST(SupportSearch, OneMillionPointsMatch) {
  const auto pts = test::random_cloud(1000000, 11);
  expect_same(run(*make_cpu_fast_search(), pts, equal_area_normals(26)), run(*make_cpu_reference_search(), pts, equal_area_normals(26)));
}

TEST(SupportSearch, GroupsSortedUnsortedAndEmptyMatchTheReference) {
  const auto pts = test::random_cloud(5000, 5);
  std::mt19937 rng(9);
  std::vector<uint32_t> members, begin = {0};
  for (int g = 0; g < 37; ++g) {
    const int size = g == 5 ? 0 : 1 + static_cast<int>(rng() % 300);  // group 5 is empty
    std::vector<uint32_t> group;
    for (int i = 0; i < size; ++i) group.push_back(rng() % pts.size());
    if (g % 2) std::sort(group.begin(), group.end());  // odd groups sorted, even ones not
    members.insert(members.end(), group.begin(), group.end());
    begin.push_back(static_cast<uint32_t>(members.size()));
  }
  const auto normals = equal_area_normals(19);
  const auto fast = run(*make_cpu_fast_search(), pts, normals, &members, &begin);
  expect_same(fast, run(*make_cpu_reference_search(), pts, normals, &members, &begin));
  EXPECT_EQ(fast.index[5 * 19], SupportResult::kInvalidIndex);
  EXPECT_EQ(fast.offset[5 * 19], -INFINITY);
}

TEST(SupportSearch, MalformedProblemsAreRejected) {
  const auto pts = test::random_cloud(10, 1);
  const auto normals = equal_area_normals(6);
  std::vector<uint32_t> members = {0, 1, 10}, begin = {0, 3};
  EXPECT_THROW(run(*make_cpu_fast_search(), pts, normals, &members, &begin), InputError);  // index 10 of 10 points
  std::vector<uint32_t> decreasing = {0, 2, 1};
  members = {0, 1, 2};
  EXPECT_THROW(run(*make_cpu_reference_search(), pts, normals, &members, &decreasing), InputError);
  EXPECT_THROW(run(*make_cpu_reference_search(), pts, {}), InputError);
}

}  // namespace
}  // namespace kcbp
