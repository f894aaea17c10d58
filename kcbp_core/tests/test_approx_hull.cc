#include "kcbp/approx_hull.h"

#include <gtest/gtest.h>

#include <glm/geometric.hpp>

#include "kcbp/error.h"
#include "test_support.h"

namespace kcbp {
namespace {

TEST(ApproxHull, PrincipalAxesFollowTheSpread) {
  auto pts = test::random_cloud(20000, 3);
  const glm::dvec3 a = glm::normalize(glm::dvec3(1, 2, 0)), b = glm::normalize(glm::dvec3(-2, 1, 0));
  for (auto& p : pts) p = 10.0 * p.x * a + 3.0 * p.y * b + 0.5 * p.z * glm::dvec3(0, 0, 1);
  glm::dmat3 axes;
  glm::dvec3 c;
  principal_axes(pts, axes, c);
  EXPECT_GT(std::fabs(glm::dot(axes[0], a)), 0.999);
  EXPECT_GT(std::fabs(glm::dot(axes[1], b)), 0.999);
  EXPECT_GT(std::fabs(axes[2].z), 0.999);
  EXPECT_NEAR(glm::dot(glm::cross(axes[0], axes[1]), axes[2]), 1.0, 1e-12);  // right-handed
}

TEST(ApproxHull, ExtremesAreInputPointsWithinTheBound) {
  const auto pts = test::random_cloud(50000, 4);
  for (int grid : {1, 3, 10, 20}) {
    const ApproxHull a = approximate_hull(pts, grid);
    EXPECT_LE(a.extreme_points.size(), static_cast<size_t>(2 * (grid + 2) * (grid + 2)));
    for (size_t i = 0; i < a.hull.points.size(); ++i) EXPECT_EQ(a.hull.points[i], pts[a.hull.source[i]]);
  }
}

// Threads scan consecutive ranges and merge: the same extremes as one pass, ties included. The
// cloud repeats 4000 points 50 times (every extreme value is reached once per copy, in every
// range) with coordinates on a coarse lattice (ties between distinct points too).
TEST(ApproxHull, ThreadedScanFindsTheSameExtremesAsOnePass) {
  auto base = test::random_cloud(4000, 9);
  for (auto& p : base) p = glm::round(p * 64.0) / 64.0;
  std::vector<glm::dvec3> pts;
  for (int copy = 0; copy < 50; ++copy) pts.insert(pts.end(), base.begin(), base.end());
  const ApproxHull one = approximate_hull(pts, 10, 1);
  for (unsigned threads : {0u, 2u, 3u, 7u}) {
    const ApproxHull many = approximate_hull(pts, 10, threads);
    EXPECT_EQ(many.extreme_points, one.extreme_points) << threads << " threads";
    EXPECT_EQ(many.hull.points, one.hull.points) << threads << " threads";
  }
  // Every extreme is the first copy's: no later copy of a tied point was taken.
  for (uint32_t i : one.extreme_points) EXPECT_LT(i, base.size());
}

TEST(ApproxHull, InnerHullIsInsideAndCloseToTheExactHull) {
  const auto pts = test::random_cloud(50000, 5);
  const double exact = exact_hull(pts).volume;
  double previous = 0;
  for (int grid : {2, 10, 40}) {
    const double v = approximate_hull(pts, grid).hull.volume;
    EXPECT_LE(v, exact * (1 + 1e-12));
    EXPECT_GE(v, previous * 0.98) << "a finer grid should not lose much volume";
    previous = v;
  }
  EXPECT_GT(previous, 0.8 * exact);
}

TEST(ApproxHull, FlatAndElongatedInputsKeepTheirExtent) {
  // A 100 x 1 x 0.01 slab: gridding x-y of the wrong axes would lose it; principal axes do not.
  auto pts = test::random_cloud(20000, 6);
  for (auto& p : pts) p = glm::dvec3(0.01 * p.z, 100.0 * p.x, 1.0 * p.y);
  const ApproxHull a = approximate_hull(pts, 10);
  EXPECT_GT(a.hull.volume, 0.6 * exact_hull(pts).volume);
}

TEST(ApproxHull, RejectsBadGridAndFlatSets) {
  const auto pts = test::random_cloud(100, 1);
  EXPECT_THROW(approximate_hull(pts, 0), InputError);
  std::vector<glm::dvec3> flat;
  for (int i = 0; i < 100; ++i) flat.emplace_back(i % 10, i / 10, 0.0);
  EXPECT_THROW(approximate_hull(flat, 10), InputError);
}

}  // namespace
}  // namespace kcbp
