#include "kcbp/halfspace.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <set>

#include <glm/geometric.hpp>

#include "kcbp/build.h"
#include "kcbp/error.h"
#include "kcbp/hull.h"
#include "kcbp/sphere_partition.h"
#include "test_support.h"

namespace kcbp {
namespace {

Polytope planes(std::vector<glm::dvec3> n, std::vector<double> d) {
  Polytope p;
  for (auto& v : n) v = glm::normalize(v);
  p.normals = n;
  p.offsets = d;
  return p;
}

Polytope cube(double h) { return planes({{1, 0, 0}, {-1, 0, 0}, {0, 1, 0}, {0, -1, 0}, {0, 0, 1}, {0, 0, -1}}, {h, h, h, h, h, h}); }

// Structural checks every intersection must pass.
void expect_well_formed(const Polytope& p) {
  double scale = 0;
  for (const auto& v : p.vertices) scale = std::max(scale, glm::length(v));
  size_t edges2 = 0;
  for (const auto& f : p.faces) {
    ASSERT_GE(f.vertices.size(), 3u);
    glm::dvec3 newell(0.0);
    for (size_t i = 0; i < f.vertices.size(); ++i) {
      const auto& v = p.vertices[f.vertices[i]];
      EXPECT_NEAR(glm::dot(p.normals[f.plane], v), p.offsets[f.plane], test::tol(scale, 1e-8)) << "vertex off its face's plane";
      newell += glm::cross(v, p.vertices[f.vertices[(i + 1) % f.vertices.size()]]);
    }
    EXPECT_GT(glm::dot(newell, p.normals[f.plane]), 0) << "face not counter-clockwise from outside";
    edges2 += f.vertices.size();
  }
  for (const auto& v : p.vertices)
    for (size_t i = 0; i < p.normals.size(); ++i) EXPECT_LE(glm::dot(p.normals[i], v), p.offsets[i] + test::tol(scale, 1e-8));
  // Euler: V - E + F = 2 for a convex polytope.
  EXPECT_EQ(static_cast<long>(p.vertices.size()) - static_cast<long>(edges2 / 2) + static_cast<long>(p.faces.size()), 2);
  for (size_t v = 0; v < p.neighbors.size(); ++v)
    for (uint32_t w : p.neighbors[v]) EXPECT_TRUE(std::count(p.neighbors[w].begin(), p.neighbors[w].end(), v)) << "adjacency not symmetric";
}

TEST(Halfspace, SixAxisPlanesGiveTheCube) {
  Polytope p = cube(1.5);
  intersect_halfspaces(p, glm::dvec3(0.1, -0.2, 0.3));
  EXPECT_EQ(p.vertices.size(), 8u);
  EXPECT_EQ(p.faces.size(), 6u);
  EXPECT_NEAR(p.volume, 27.0, 1e-12);
  for (const auto& v : p.vertices) EXPECT_NEAR(glm::length(v), 1.5 * std::sqrt(3.0), 1e-12);
  for (const auto& nb : p.neighbors) EXPECT_EQ(nb.size(), 3u);
  EXPECT_TRUE(p.redundant_planes.empty());
  expect_well_formed(p);
}

TEST(Halfspace, PlanesThatDoNotTouchOrTouchOnlyACornerAreRedundant) {
  Polytope p = cube(1.0);
  p.normals.push_back(glm::normalize(glm::dvec3(1, 1, 1)));
  p.offsets.push_back(std::sqrt(3.0));  // through the corner (1, 1, 1) only
  p.normals.push_back(glm::dvec3(0, 0, 1));
  p.offsets.push_back(5.0);  // far outside
  p.normals.push_back(glm::normalize(glm::dvec3(1, -1, 0)));
  p.offsets.push_back(std::sqrt(2.0));  // through the edge x = 1, y = -1
  intersect_halfspaces(p, glm::dvec3(0.0));
  EXPECT_EQ(p.redundant_planes, (std::vector<uint32_t>{6, 7, 8}));
  EXPECT_EQ(p.vertices.size(), 8u);
  EXPECT_NEAR(p.volume, 8.0, 1e-12);
  expect_well_formed(p);
}

TEST(Halfspace, CuttingACornerAddsATriangle) {
  Polytope p = cube(1.0);
  p.normals.push_back(glm::normalize(glm::dvec3(1, 1, 1)));
  p.offsets.push_back(2.0 / std::sqrt(3.0));  // cuts the corner at x + y + z = 2
  intersect_halfspaces(p, glm::dvec3(0.0));
  EXPECT_EQ(p.vertices.size(), 10u);
  EXPECT_EQ(p.faces.size(), 7u);
  EXPECT_NEAR(p.volume, 8.0 - 1.0 / 6.0, 1e-12);
  expect_well_formed(p);
}

TEST(Halfspace, DualMappingAgreesWithEnumerationOnRandomPolytopes) {
  for (unsigned seed = 1; seed <= 20; ++seed) {
    const auto pts = test::random_cloud(500, seed);
    for (int k : {8, 17, 26, 44}) {
      const BuildResult b = build_equal_area(pts, k);
      Polytope p = b.polytope;
      const auto oracle = enumerate_vertices(p.normals, p.offsets, 1e-9);
      ASSERT_EQ(p.vertices.size(), oracle.size()) << "seed " << seed << " k " << k;
      for (const auto& v : p.vertices) {
        double best = INFINITY;
        for (const auto& w : oracle) best = std::min(best, glm::length(v - w));
        EXPECT_LT(best, 1e-9);
      }
      expect_well_formed(p);
      // Volume against CGAL's hull of the enumerated vertices.
      EXPECT_NEAR(p.volume, exact_hull(oracle).volume, 1e-9 * p.volume);
    }
  }
}

TEST(Halfspace, DuplicateAndConcurrentPlanesAreHandled) {
  // A 26-DOP of a cube: the 20 diagonal planes all pass through corners or edges.
  const auto pts = test::cube_corners(1.0);
  const BuildResult b = build_kdop(pts, 26);
  EXPECT_EQ(b.polytope.vertices.size(), 8u);
  EXPECT_EQ(b.polytope.faces.size(), 6u);
  EXPECT_EQ(b.polytope.redundant_planes.size(), 20u);
  EXPECT_NEAR(b.polytope.volume, 8.0, 1e-12);
  expect_well_formed(b.polytope);
}

// Planes of fandisk's k-CBP at k = 20 (9 digits): planes 5 and 6 are 7e-5 rad apart and meet plane
// 10 in a shallow wedge, whose corner lies within rounding of plane 10's edge. Dropped from that
// face's ring alone, it left three edges unmatched: "numerically degenerate", and the build fell
// back to the equal-area normals (tau 0.61 instead of 0.97).
TEST(Halfspace, CornerOnANeighboursEdgeStaysInBothRings) {
  Polytope p = planes({{0.000000000, 0.000000000, 1.000000000},
      {0.000000000, 0.639916779, -0.768444218},
      {0.681752185, 0.142950218, -0.717481145},
      {1.000000000, 0.000000000, 0.000000000},
      {-0.535912271, 0.841550098, -0.067760394},
      {-0.789808621, -0.611019319, 0.053457781},
      {-0.789769808, -0.611074348, 0.053402172},
      {0.660278234, -0.399232064, -0.636118239},
      {-0.215321424, 0.975818639, -0.037612079},
      {0.661561055, -0.403474385, -0.632096030},
      {-1.000000000, 0.000000626, -0.000000010},
      {-0.553141886, -0.829912275, 0.072661338},
      {0.256251580, -0.957841853, 0.129900391},
      {0.352384186, 0.414765704, -0.838924786},
      {-0.195913870, 0.793375892, -0.576344037},
      {-0.000004048, -0.173647361, -0.984807897},
      {-0.105177587, -0.990603040, 0.087425930},
      {0.312605045, -0.754617604, 0.576914515},
      {-0.428811478, 0.844337998, -0.321269453},
      {0.002285618, -0.174616062, -0.984633946}},
                      {0.000000000, 11.786685296, 6.186021251, 4.827900000, 13.031359335, -8.972818695, -8.973472724, -1.938805022, 16.472831942, -2.004449021, 0.000009669, -11.458706037, -11.695928436, 9.504232308, 13.604462116, 0.000024425, -12.845741727, -8.762628931, 13.695445403, -0.006786713});
  ASSERT_NO_THROW(intersect_halfspaces(p, glm::dvec3(2.694, 14.833, -1.298)));
  expect_well_formed(p);
  const auto oracle = enumerate_vertices(p.normals, p.offsets, 1e-9);
  EXPECT_NEAR(p.volume, exact_hull(oracle).volume, 1e-9 * p.volume);
}

TEST(Halfspace, UnboundedOrBadInteriorIsAnError) {
  Polytope half = planes({{0, 0, 1}, {1, 0, 1}, {-1, 0, 1}, {0, 1, 1}, {0, -1, 1}}, {1, 1, 1, 1, 1});
  EXPECT_THROW(intersect_halfspaces(half, glm::dvec3(0.0)), InputError);  // open towards -z
  Polytope c = cube(1.0);
  EXPECT_THROW(intersect_halfspaces(c, glm::dvec3(2.0, 0, 0)), InputError);  // outside
  EXPECT_THROW(intersect_halfspaces(c, glm::dvec3(1.0, 0, 0)), InputError);  // on a plane
}

}  // namespace
}  // namespace kcbp
