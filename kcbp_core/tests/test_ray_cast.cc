// Ray casts on a MeshBvh (the depth rays of penetration contacts): the first hit equals the
// brute-force minimum over every triangle, and a search started at any triangle's leaf (the
// near_triangle hint) finds the same hit as one started at the root.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include <glm/geometric.hpp>

#include "../src/collide_internal.h"
#include "kcbp/collide.h"
#include "kcbp/triangle_tests.h"
#include "shapes.h"

namespace kcbp {
namespace {

// The nearest hit of every triangle, tested one by one.
double brute_force(const MeshBvh& m, const glm::dvec3& o, const glm::dvec3& d, double t_max) {
  double best = -1;
  for (size_t t = 0; t < m.triangles.size(); ++t) {
    const double h = ray_triangle(o, d, t_max, detail::triangle(m, static_cast<uint32_t>(t)));
    if (h >= 0 && (best < 0 || h < best)) best = h;
  }
  return best;
}

void check_rays(const TriMesh& mesh, double spread, int rays) {
  const auto bvh = build_mesh_bvh(mesh, {});
  const MeshBvh& m = *bvh;
  ASSERT_EQ(m.parent.size(), m.nodes.size());
  ASSERT_EQ(m.leaf_of_triangle.size(), m.triangles.size());
  std::mt19937 rng(7);
  std::normal_distribution<double> g;
  std::uniform_real_distribution<double> u(-spread, spread);
  std::uniform_int_distribution<int32_t> tri(0, static_cast<int32_t>(m.triangles.size()) - 1);
  int hits = 0;
  for (int r = 0; r < rays; ++r) {
    const glm::dvec3 o(u(rng), u(rng), u(rng));
    const glm::dvec3 d = glm::normalize(glm::dvec3(g(rng), g(rng), g(rng)));  // nonzero almost surely
    const double t_max = r % 3 == 0 ? 0.3 * spread : 4 * spread;               // short rays miss more
    const double expected = brute_force(m, o, d, t_max);
    int32_t from_root = -1;
    const double t_root = detail::ray_cast(m, o, d, t_max, &from_root);
    ASSERT_EQ(t_root, expected) << "ray " << r;
    hits += expected >= 0;
    // Hints: the triangle the ray hits (the contact rays' usual case), a random one (far from the
    // hit), and invalid ones, which fall back to the root.
    for (int32_t hint : {from_root, tri(rng), int32_t(-1), static_cast<int32_t>(m.triangles.size())}) {
      int32_t hit = -1;
      const double t = detail::ray_cast(m, o, d, t_max, &hit, hint);
      ASSERT_EQ(t, expected) << "ray " << r << " hint " << hint;
      if (expected >= 0) {
        // The triangle reported is one that the ray hits there (ties between the triangles of a
        // shared edge may resolve either way).
        ASSERT_GE(hit, 0);
        EXPECT_EQ(ray_triangle(o, d, t_max, detail::triangle(m, static_cast<uint32_t>(hit))), expected);
      }
    }
  }
  // Both outcomes occur, or the test shows nothing.
  EXPECT_GT(hits, rays / 10);
  EXPECT_LT(hits, rays);
}

TEST(RayCast, HintedSearchFindsTheRootsHitOnATorus) { check_rays(test::torus(1.0, 0.35, 32, 16), 1.4, 3000); }

TEST(RayCast, HintedSearchFindsTheRootsHitInABowl) { check_rays(test::bowl(1.0, 0.9, 24, 32), 1.1, 3000); }

TEST(RayCast, HintedSearchFindsTheRootsHitOnAFineSphere) { check_rays(test::icosphere(4, 0.5), 0.7, 2000); }

}  // namespace
}  // namespace kcbp
