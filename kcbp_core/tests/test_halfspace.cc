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

// Planes of octagonal_pocket's k-CBP at k = 44 (exact bits, with its interior point): a sliver
// face's two corners lie 2.2e-9 of the scale apart, just beyond the merge distance, and were
// merged on one ring but not the other: three edges unmatched, and the build fell back to the
// equal-area normals (tau 0.35 instead of 0.999). A coarser merge on retry closes it.
TEST(Halfspace, SliverFaceJustBeyondTheMergeDistanceCloses) {
  Polytope p;
  p.normals = {{0, 0, -1},
                     {0, 0, 1},
                     {0.49999999694243474, 0.86602540554971885, -1.0058661365751711e-07},
                     {-1, 2.1854783942001034e-15, 6.7904114113178822e-23},
                     {0.0018581570883561059, -0.99971538405097937, -0.023784409684456029},
                     {1.7074050166744849e-17, -1, -6.5707756254803334e-24},
                     {0.57294461227608739, 0.73270262718560819, 0.36726193837520316},
                     {0.34038260749329452, 0.89999393474152112, 0.27230607401330664},
                     {0.50000002479657146, -0.86602538946813101, 0},
                     {0.8191521541913489, 0.57357627939418176, 0},
                     {0.93725411006164872, -0.34113219405415152, 0.0719969398818288},
                     {0, 1, 0},
                     {0.98225208821109511, -0.17319733159314099, -0.071996663352955403},
                     {0.99619474898121718, 0.087155161076379689, 0},
                     {0.81915210418972584, -0.57357635080392255, 0},
                     {0.087155632085536741, -0.99619470777342034, 0},
                     {0.99619474898121718, 0.087155161076379689, 0},
                     {0.64371353574401746, 0.7095325678748301, 0.28669917862610794},
                     {0, 1, 0},
                     {-0.63254689554036514, 0.72999803207574854, 0.25881904510252074},
                     {-0.92679904335713859, 0.27213275275958987, 0.25881904510252074},
                     {-0.9267990433571387, -0.27213275275958959, 0.25881904510252074},
                     {-0.63254689554036536, -0.72999803207574843, 0.25881904510252074},
                     {0.50000002479657146, -0.86602538946813101, 0},
                     {0.91876692517545522, -0.39055400613491703, 0.057748640638604812},
                     {0.92679904335713859, 0.27213275275958987, -0.25881904510252063},
                     {0.63254689554036525, 0.72999803207574854, -0.25881904510252063},
                     {0.13746557775231805, 0.95609409412747692, -0.25881904510252063},
                     {-0.4012600896867311, 0.87863703673178717, -0.25881904510252063},
                     {-0.81258851381855646, 0.5222189283263956, -0.25881904510252063},
                     {-0.81258851381855657, -0.52221892832639538, -0.25881904510252063},
                     {-0.40126008968673194, -0.87863703673178672, -0.25881904510252063},
                     {0.6325468955403647, -0.72999803207574898, -0.25881904510252063},
                     {0.98225208821109511, -0.17319733159314099, -0.071996663352955403},
                     {0.70710678118654757, 0, -0.70710678118654746},
                     {0.50000000000000011, 0.5, -0.70710678118654746},
                     {4.329780281177467e-17, 0.70710678118654757, -0.70710678118654746},
                     {-0.5, 0.50000000000000011, -0.70710678118654746},
                     {-0.70710678118654757, 8.6595605623549341e-17, -0.70710678118654746},
                     {-0.50000000000000011, -0.5, -0.70710678118654746},
                     {-1.2989340843532401e-16, -0.70710678118654757, -0.70710678118654746},
                     {0.49999999999999989, -0.50000000000000011, -0.70710678118654746},
                     {-0.25881904510252102, 3.169619151431768e-17, -0.9659258262890682},
                     {0.12940952255126054, -0.22414386804201358, -0.9659258262890682}};
  p.offsets = {6.5999952669084739e-20,
                     0.015875000506639481,
                     0.14899704873304345,
                     3.6255720755713052e-16,
                     0.00037757751579085976,
                     2.8372841320166471e-18,
                     0.16447421655120029,
                     0.15688787665469561,
                     0.10500296216869569,
                     0.20632390267862022,
                     0.20826230597312814,
                     0.16471461951732635,
                     0.22052849392427304,
                     0.22994385607397286,
                     0.17718621533622414,
                     0.017710024225751988,
                     0.22994385607397286,
                     0.17769160730198066,
                     0.16471461951732635,
                     0.12435010057388439,
                     0.048932995301128948,
                     0.0041087524721307991,
                     0.0041087524721306924,
                     0.10500296216869569,
                     0.20301229136141719,
                     0.21972285128836122,
                     0.17160691090119823,
                     0.15922848775332613,
                     0.14472436519910742,
                     0.086017092084028177,
                     2.9251580910814239e-16,
                     1.4444570382363158e-16,
                     0.13452301131991617,
                     0.22052849392427304,
                     0.16164460690864932,
                     0.1321921702474356,
                     0.11647082442126352,
                     0.082357309758663191,
                     2.5454447719628236e-16,
                     1.8000379497683157e-16,
                     4.6669014090347844e-20,
                     0.10679217055439946,
                     9.3216414060958473e-17,
                     0.027176765003220454};
  ASSERT_NO_THROW(intersect_halfspaces(p, glm::dvec3(0.13087511332317558, 0.051681730760416635, 0.0084005210859080161)));
  expect_well_formed(p);
  EXPECT_NEAR(p.volume, exact_hull(enumerate_vertices(p.normals, p.offsets, 1e-12)).volume, 1e-6 * p.volume);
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
