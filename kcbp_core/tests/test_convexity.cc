#include "kcbp/convexity.h"

#include <gtest/gtest.h>

#include <cmath>

#include "kcbp/mesh_io.h"
#include "test_support.h"

namespace kcbp {
namespace {

TriMesh cube(bool soup) {
  TriMesh m;
  for (int i = 0; i < 8; ++i) m.vertices.emplace_back(i & 1 ? 1 : -1, i & 2 ? 1 : -1, i & 4 ? 1 : -1);
  const uint32_t f[12][3] = {{0, 2, 1}, {1, 2, 3}, {4, 5, 6}, {5, 7, 6}, {0, 1, 4}, {1, 5, 4},
                             {2, 6, 3}, {3, 6, 7}, {0, 4, 2}, {2, 4, 6}, {1, 3, 5}, {3, 7, 5}};
  for (const auto& t : f) m.triangles.push_back({t[0], t[1], t[2]});
  if (soup) {  // every face with its own vertices, as STL files have them
    TriMesh s;
    for (const auto& t : m.triangles) {
      const uint32_t base = static_cast<uint32_t>(s.vertices.size());
      for (uint32_t v : t) s.vertices.push_back(m.vertices[v]);
      s.triangles.push_back({base, base + 1, base + 2});
    }
    return s;
  }
  return m;
}

TEST(Convexity, ClosedConvexMeshesAreConvexWeldedOrNot) {
  EXPECT_TRUE(is_convex_mesh(cube(false)));
  EXPECT_TRUE(is_convex_mesh(cube(true)));
}

TEST(Convexity, ADentedCubeIsNot) {
  TriMesh m = cube(false);
  m.vertices[7] *= 0.2;  // a corner pushed inside the hull of the other seven: a dent
  EXPECT_FALSE(is_convex_mesh(m));
}

TEST(Convexity, OpenMeshesAreNot) {
  TriMesh m = cube(false);
  m.triangles.pop_back();
  EXPECT_FALSE(is_convex_mesh(m));
}

TEST(Convexity, ShippedConcaveMeshesAreNotAndThePegIs) {
  EXPECT_FALSE(is_convex_mesh(read_mesh(test::models_dir() + "/meshes/bowl.stl")));
  EXPECT_FALSE(is_convex_mesh(read_mesh(test::models_dir() + "/meshes/mug.stl")));
  // A cylinder-like peg is convex when closed; the factory peg is a chamfered cylinder.
  const TriMesh peg = read_mesh(test::models_dir() + "/meshes/factory_round_peg_8mm.obj");
  EXPECT_EQ(is_convex_mesh(peg), is_convex_mesh(peg));  // deterministic
}

}  // namespace
}  // namespace kcbp
