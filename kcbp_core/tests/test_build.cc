#include "kcbp/build.h"

#include <gtest/gtest.h>

#include <glm/geometric.hpp>

#include "kcbp/bvh.h"
#include "kcbp/collide.h"
#include "kcbp/error.h"
#include "kcbp/hull.h"
#include "kcbp/mesh_io.h"
#include "shapes.h"
#include "test_support.h"

namespace kcbp {
namespace {

// The properties every k-CBP must have, checked against the input and its exact hull.
void expect_bounds(const std::vector<glm::dvec3>& pts, const Polytope& p, double hull_volume, const std::string& what) {
  double scale = 0;
  for (const auto& q : pts) scale = std::max(scale, glm::length(q));
  for (size_t j = 0; j < p.normals.size(); ++j) {
    // Every plane touches its support point exactly (same rounding as the search).
    const glm::dvec3 s = pts[p.support_index[j]];
    EXPECT_EQ((p.normals[j].x * s.x + p.normals[j].y * s.y) + p.normals[j].z * s.z, p.offsets[j]) << what;
  }
  for (const auto& q : pts)
    for (size_t j = 0; j < p.normals.size(); ++j)
      ASSERT_LE((p.normals[j].x * q.x + p.normals[j].y * q.y) + p.normals[j].z * q.z, p.offsets[j]) << what << ": a point is outside";
  EXPECT_GE(p.volume, hull_volume * (1 - 1e-9)) << what;
}

TEST(Build, SixCbpOfACubeIsTheCube) {
  const auto pts = test::cube_corners(0.5);
  BuildOptions o;
  o.k = 6;
  const BuildResult b = build_kcbp(pts, o);
  EXPECT_NEAR(b.polytope.volume, 1.0, 1e-12);
  EXPECT_EQ(b.polytope.vertices.size(), 8u);
  EXPECT_EQ(b.polytope.faces.size(), 6u);
}

TEST(Build, KcbpOfRandomCloudsBoundsAndBeatsTheKdop) {
  for (unsigned seed : {1u, 2u, 3u}) {
    const auto pts = test::random_cloud(20000, seed);
    const double hull = exact_hull(pts).volume;
    BuildOptions o;
    o.k = 26;
    const BuildResult b = build_kcbp(pts, o);
    expect_bounds(pts, b.polytope, hull, "cloud");
    EXPECT_LT(b.polytope.volume, build_kdop(pts, 26).polytope.volume);
  }
}

TEST(Build, EveryShippedMeshIsBoundedTightly) {
  const auto meshes = test::shipped_meshes();
  ASSERT_GE(meshes.size(), 3u) << "models/meshes should hold the shipped meshes";
  double sum_tau = 0, sum_dop = 0;
  int counted = 0;
  for (const auto& path : meshes) {
    const TriMesh m = read_mesh(path);
    if (!spans_volume(m.vertices)) continue;
    const double hull = exact_hull(m.vertices).volume;
    BuildOptions o;
    const BuildResult b = build_kcbp(m.vertices, o, path);
    expect_bounds(m.vertices, b.polytope, hull, path);
    // The fast search inside build gives what the reference gives.
    const auto ref = make_cpu_reference_search();
    const BuildResult r = build_from_normals(m.vertices, b.polytope.normals, ref.get(), path);
    EXPECT_EQ(r.polytope.support_index, b.polytope.support_index) << path;
    EXPECT_EQ(r.polytope.offsets, b.polytope.offsets) << path;
    const double dop_volume = build_kdop(m.vertices, 26).polytope.volume;
    EXPECT_LE(b.polytope.volume, dop_volume * (1 + 1e-12)) << path << ": the k-CBP must never lose to the 26-DOP";
    sum_tau += hull / b.polytope.volume;
    sum_dop += hull / dop_volume;
    ++counted;
  }
  ASSERT_GE(counted, 3);
  EXPECT_GT(sum_tau / counted, 0.9) << "mean tightness at k = 26";
  EXPECT_GT(sum_tau, 1.05 * sum_dop) << "the k-CBP should be tighter than the 26-DOP";
}

// The same points give the same k-CBP, bit for bit, whatever ran before in the process: CGAL's
// hull came out in an order that followed the heap's state, and so did every later step (the
// bowl's k-CBP differed in 13 of 20 rebuilds with allocations between them).
TEST(Build, SamePointsGiveTheSameKcbpWhateverRanBefore) {
  const auto meshes = test::shipped_meshes();
  ASSERT_GE(meshes.size(), 3u);
  for (const auto& path : meshes) {
    const TriMesh m = read_mesh(path);
    if (!spans_volume(m.vertices)) continue;
    const BuildResult first = build_kcbp(m.vertices, BuildOptions{}, path);
    for (int round = 0; round < 4; ++round) {
      std::vector<std::vector<double>> heap(50 + 37 * round);  // other work's allocations
      for (size_t i = 0; i < heap.size(); ++i) heap[i].resize(1 + (i * 7919 + round) % 3000);
      exact_hull(test::random_cloud(2000 + 500 * round, round + 1));
      const BuildResult again = build_kcbp(m.vertices, BuildOptions{}, path);
      ASSERT_EQ(again.polytope.normals, first.polytope.normals) << path << " round " << round;
      ASSERT_EQ(again.polytope.offsets, first.polytope.offsets) << path << " round " << round;
      ASSERT_EQ(again.polytope.vertices, first.polytope.vertices) << path << " round " << round;
    }
  }
  // A torus's hull has a planar 32-gon on top and below, which CGAL triangulated otherwise from
  // its first call in a process to the next.
  const TriMesh torus = test::torus(1.0, 0.35, 32, 16);
  const auto torus_first = kcbp_normals(torus.vertices, BuildOptions{}, "torus");
  for (int round = 0; round < 3; ++round) {
    exact_hull(test::random_cloud(1000, round + 11));
    ASSERT_EQ(kcbp_normals(torus.vertices, BuildOptions{}, "torus"), torus_first) << "torus round " << round;
    ASSERT_EQ(exact_hull(torus.vertices).triangles, exact_hull(torus.vertices).triangles) << "torus round " << round;
  }
  // And the BVH over the mesh (its normals, node offsets and Embree's topology).
  const TriMesh m = read_mesh(meshes.front());
  const auto first = build_mesh_bvh(m, {});
  for (int round = 0; round < 3; ++round) {
    std::vector<std::vector<float>> heap(80 + 51 * round);
    for (size_t i = 0; i < heap.size(); ++i) heap[i].resize(1 + (i * 104729 + round) % 4000);
    exact_hull(test::random_cloud(3000, round + 7));
    const auto again = build_mesh_bvh(m, {});
    ASSERT_EQ(again->normals, first->normals) << meshes.front();
    ASSERT_EQ(again->offsets, first->offsets) << meshes.front();
    ASSERT_EQ(again->leaf_triangles, first->leaf_triangles) << meshes.front();
    ASSERT_EQ(again->node_vertices, first->node_vertices) << meshes.front();
  }
}

TEST(Build, RefinementDoesNotLoosen) {
  const auto pts = test::random_cloud(30000, 8);
  BuildOptions thesis, refined;
  thesis.refine_iterations = 0;
  EXPECT_LE(build_kcbp(pts, refined).polytope.volume, build_kcbp(pts, thesis).polytope.volume * (1 + 1e-3));
}

TEST(Build, BadOptionsNameTheOptionAndValue) {
  const auto pts = test::random_cloud(100, 1);
  auto message = [&](BuildOptions o) {
    try {
      build_kcbp(pts, o);
    } catch (const InputError& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  BuildOptions o;
  o.k = 3;
  EXPECT_NE(message(o).find("k must be an integer in [4, 1024], got 3"), std::string::npos);
  o.k = 100000;
  EXPECT_NE(message(o).find("got 100000"), std::string::npos);
  o = {};
  o.keep = 27;
  EXPECT_NE(message(o).find("keep"), std::string::npos);
  o = {};
  o.grid = 0;
  EXPECT_NE(message(o).find("grid"), std::string::npos);
}

TEST(Build, PointSetsWithoutVolumeOrWithNaNAreRejected) {
  auto message = [](const std::vector<glm::dvec3>& pts) {
    try {
      build_kcbp(pts, {}, "input.xyz");
    } catch (const InputError& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  EXPECT_NE(message({}).find("input.xyz: no points"), std::string::npos);
  EXPECT_NE(message({{0, 0, 0}, {1, 0, 0}, {0, 1, 0}}).find("no volume"), std::string::npos);
  std::vector<glm::dvec3> flat, line, same(50, glm::dvec3(1, 2, 3));
  for (int i = 0; i < 50; ++i) flat.emplace_back(i % 7, i / 7, 0), line.emplace_back(i, 2 * i, 3 * i);
  EXPECT_NE(message(flat).find("no volume"), std::string::npos);
  EXPECT_NE(message(line).find("no volume"), std::string::npos);
  EXPECT_NE(message(same).find("no volume"), std::string::npos);
  auto nan = test::random_cloud(10, 1);
  nan[7].y = NAN;
  EXPECT_NE(message(nan).find("vertex 7 is not finite"), std::string::npos);
  nan[7].y = INFINITY;
  EXPECT_NE(message(nan).find("vertex 7"), std::string::npos);
}

TEST(Build, CoordinatesBeyondTheLimitsAreRejected) {
  auto pts = test::random_cloud(100, 3);
  pts[42].z = 2e100;
  try {
    build_kcbp(pts, {}, "big.obj");
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("big.obj: vertex 42 has a coordinate beyond 1e100"), std::string::npos) << e.what();
  }
  auto tiny = test::random_cloud(100, 3, 1e-102);
  EXPECT_THROW(build_kcbp(tiny, {}), InputError);
}

TEST(Build, SetsTooAnisotropicForDoublesGiveAnErrorNotAWrongPolytope) {
  // Found by fuzzing: extents of 1e30 against 1e11 left the dual mapping with an open surface.
  const std::vector<glm::dvec3> pts = {{4.153225838609651e+21, -163863840279.8125, -2.7159972657049966e+22},
                                       {3.181243668071696e+30, 0, 0}, {0, -37502894697942, 0}, {1e11, 1e11, 1e22}};
  try {
    const BuildResult b = build_kcbp(pts, {});
    expect_bounds(pts, b.polytope, exact_hull(pts).volume, "anisotropic");
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("cannot bound"), std::string::npos) << e.what();
  }
}

TEST(Build, HugeAndTinyCoordinatesWork) {
  for (double s : {1e-30, 1e30}) {
    auto pts = test::random_cloud(2000, 12, s);
    const BuildResult b = build_kcbp(pts, {});
    expect_bounds(pts, b.polytope, exact_hull(pts).volume, "scaled cloud");
  }
}

}  // namespace
}  // namespace kcbp
