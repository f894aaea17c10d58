// The benchmark's OBB tree (kcbp_core/bench/obb_tree.h) is a fair comparison only if it answers
// the same question: its box test separates only boxes that are apart, its boxes hold their
// nodes' triangles, and its query finds exactly the k-CBP query's intersecting pairs.
#include <gtest/gtest.h>

#include <algorithm>
#include <random>

#include <glm/geometric.hpp>

#include "../bench/obb_tree.h"
#include "kcbp/bvh.h"
#include "kcbp/collide.h"
#include "kcbp/gjk.h"
#include "shapes.h"

namespace kcbp {
namespace {

glm::dmat3 random_rotation(std::mt19937& rng) {
  std::normal_distribution<double> g;
  double q[4] = {g(rng), g(rng), g(rng), g(rng)};
  const double n = std::sqrt(q[0] * q[0] + q[1] * q[1] + q[2] * q[2] + q[3] * q[3]);  // > 0 almost surely
  const double w = q[0] / n, x = q[1] / n, y = q[2] / n, z = q[3] / n;
  glm::dmat3 r;
  r[0] = {1 - 2 * (y * y + z * z), 2 * (x * y + w * z), 2 * (x * z - w * y)};
  r[1] = {2 * (x * y - w * z), 1 - 2 * (x * x + z * z), 2 * (y * z + w * x)};
  r[2] = {2 * (x * z + w * y), 2 * (y * z - w * x), 1 - 2 * (x * x + y * y)};
  return r;
}

std::vector<glm::dvec3> corners(const Obb& box, const glm::dmat3& r, const glm::dvec3& t) {
  std::vector<glm::dvec3> out;
  for (int i = 0; i < 8; ++i) {
    const glm::dvec3 s((i & 1) ? 1 : -1, (i & 2) ? 1 : -1, (i & 4) ? 1 : -1);
    const glm::dvec3 local = glm::dvec3(box.center) + glm::dmat3(box.axes) * (s * glm::dvec3(box.half));
    out.push_back(r * local + t);
  }
  return out;
}

// Whether the boxes' six face axes alone separate them (corners projected on each).
bool face_axes_separate(const std::vector<glm::dvec3>& pa, const std::vector<glm::dvec3>& pb) {
  for (const auto* set : {&pa, &pb})
    for (int axis = 0; axis < 3; ++axis) {
      const glm::dvec3 n = (*set)[1 << axis] - (*set)[0];  // corners 0 and 1 << axis differ along one box axis
      double lo[2] = {INFINITY, INFINITY}, hi[2] = {-INFINITY, -INFINITY};
      for (int s = 0; s < 2; ++s)
        for (const auto& p : s ? pb : pa) lo[s] = std::min(lo[s], glm::dot(n, p)), hi[s] = std::max(hi[s], glm::dot(n, p));
      if (lo[0] > hi[1] || lo[1] > hi[0]) return true;
    }
  return false;
}

// The 15-axis test against GJK on the boxes' corners: apart (by GJK's proof, with room for the
// float test's rounding) means separated by the test, overlapping means not separated. Some of
// the apart pairs are separated by no face axis: a test missing the edge-edge axes fails there.
TEST(ObbTree, BoxTestAgreesWithGjkOnRandomBoxes) {
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> u(0.1, 1.0), c(-1.0, 1.0);
  int apart = 0, overlapping = 0, edge_only = 0;
  for (int trial = 0; trial < 20000; ++trial) {
    Obb a, b;
    a.axes = glm::mat3(random_rotation(rng)), b.axes = glm::mat3(random_rotation(rng));
    a.half = glm::vec3(u(rng), u(rng), u(rng)), b.half = glm::vec3(u(rng), u(rng), u(rng));
    a.center = glm::vec3(c(rng), c(rng), c(rng)), b.center = glm::vec3(c(rng), c(rng), c(rng));
    const glm::dmat3 r = glm::dmat3(glm::mat3(random_rotation(rng)));
    const glm::dvec3 t(glm::vec3(c(rng), c(rng), c(rng)));
    const auto pa = corners(a, glm::dmat3(1.0), glm::dvec3(0.0)), pb = corners(b, r, t);
    std::vector<glm::vec3> fa(pa.begin(), pa.end()), fb(pb.begin(), pb.end());
    GjkInput in;
    in.initial_direction = pa[0] - pb[0];
    in.separation = 1e-3;
    const GjkOutput g = gjk(PointsSupport{fa.data(), 8}, PointsSupport{fb.data(), 8}, in);
    const bool test = obb_overlap(a, b, glm::mat3(r), glm::vec3(t), 0.f);
    if (g.status == GjkStatus::kSeparated) {
      EXPECT_FALSE(test) << "trial " << trial << ": apart by at least " << g.lower_bound;
      ++apart;
      edge_only += !face_axes_separate(pa, pb);
    } else if (g.status == GjkStatus::kOverlap) {
      EXPECT_TRUE(test) << "trial " << trial;
      ++overlapping;
    }
  }
  EXPECT_GT(apart, 2000);
  EXPECT_GT(overlapping, 2000);
  EXPECT_GT(edge_only, 20);
}

TEST(ObbTree, EveryBoxHoldsItsNodesTriangles) {
  const auto bvh = build_mesh_bvh(test::torus(1.0, 0.3, 24, 16), {});
  const bench::ObbTree tree = bench::build_obb_tree(*bvh);
  ASSERT_EQ(tree.boxes.size(), bvh->nodes.size());
  // Triangles of each node by walking down; each corner's coordinates along the box axes lie
  // within the half extents (padding included).
  for (uint32_t i = 0; i < bvh->nodes.size(); ++i) {
    std::vector<uint32_t> todo{i};
    const Obb& box = tree.boxes[i];
    while (!todo.empty()) {
      const BvhNode& n = bvh->nodes[todo.back()];
      todo.pop_back();
      if (!n.leaf()) {
        for (uint32_t ch : n.child)
          if (ch != kInvalidNode) todo.push_back(ch);
        continue;
      }
      for (uint32_t j = 0; j < n.count; ++j)
        for (uint32_t v : bvh->triangles[bvh->leaf_triangles[n.first + j]]) {
          const glm::dvec3 d = bvh->vertices[v] - glm::dvec3(box.center);
          for (int axis = 0; axis < 3; ++axis)
            EXPECT_LE(std::abs(glm::dot(d, glm::dvec3(box.axes[axis]))), double(box.half[axis])) << "node " << i;
        }
    }
  }
}

// Random poses of B within 0.3 of A's diagonal (the benchmark's spread).
// The query's own leaf boxes (MeshBvh::leaf_boxes, which cull leaf pairs) hold their leaves'
// vertices, on a curved mesh, a flat one, a one-triangle mesh and one with a zero-area triangle.
TEST(ObbTree, LeafBoxesHoldTheirLeavesVertices) {
  TriMesh flat;
  flat.name = "flat";
  for (int i = 0; i < 6; ++i)
    for (int j = 0; j < 6; ++j) flat.vertices.push_back({0.1 * i, 0.07 * j, 0.3});
  for (uint32_t i = 0; i < 5; ++i)
    for (uint32_t j = 0; j < 5; ++j) {
      const uint32_t v = 6 * i + j;
      flat.triangles.push_back({v, v + 6, v + 1}), flat.triangles.push_back({v + 1, v + 6, v + 7});
    }
  TriMesh one;
  one.name = "one";
  one.vertices = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}};
  one.triangles = {{0, 1, 2}};
  TriMesh zero = one;
  zero.name = "zero";
  zero.vertices.push_back({2, 2, 2});
  zero.triangles.push_back({3, 3, 3});
  for (const TriMesh& m : {test::icosphere(3, 0.5), flat, one, zero}) {
    const auto bvh = build_mesh_bvh(m, {});
    int leaves = 0;
    for (const BvhNode& n : bvh->nodes) {
      if (!n.leaf()) continue;
      ++leaves;
      ASSERT_LT(n.box, bvh->leaf_boxes.size()) << m.name;
      const Obb& box = bvh->leaf_boxes[n.box];
      for (uint32_t j = 0; j < n.count; ++j)
        for (uint32_t v : bvh->triangles[bvh->leaf_triangles[n.first + j]]) {
          const glm::dvec3 d = bvh->vertices[v] - glm::dvec3(box.center);
          for (int axis = 0; axis < 3; ++axis)
            EXPECT_LE(std::abs(glm::dot(d, glm::dvec3(box.axes[axis]))), double(box.half[axis])) << m.name;
        }
    }
    EXPECT_EQ(size_t(leaves), bvh->leaf_boxes.size()) << m.name;
  }
}

void expect_same_pairs(const TriMesh& ma, const TriMesh& mb, int poses) {
  const auto a = build_mesh_bvh(ma, {}), b = build_mesh_bvh(mb, {});
  const double spread = 0.3 * a->length_scale;
  const bench::ObbTree ta = bench::build_obb_tree(*a), tb = bench::build_obb_tree(*b);
  std::mt19937 rng(17);
  std::uniform_real_distribution<double> u(-spread, spread);
  CollideOptions o;
  o.want_pairs = true;
  CollideResult r;
  bench::ObbQueryResult all, first;
  int hits = 0;
  for (int i = 0; i < poses; ++i) {
    Pose p;
    p.rotation = random_rotation(rng);
    p.translation = {u(rng), u(rng), u(rng)};
    collide(*a, Pose{}, *b, p, o, r);
    bench::obb_collide(*a, ta, *b, tb, p, false, all);
    bench::obb_collide(*a, ta, *b, tb, p, true, first);
    auto want = r.pairs, got = all.pairs;
    std::sort(want.begin(), want.end()), std::sort(got.begin(), got.end());
    ASSERT_EQ(got, want) << "pose " << i;
    EXPECT_EQ(first.intersect, r.intersect) << "pose " << i;
    EXPECT_LE(first.pairs.size(), 1u);
    hits += r.intersect;
  }
  EXPECT_GT(hits, poses / 10);  // the poses do test the overlap path
}

TEST(ObbTree, FindsTheKcbpQuerysPairsOnSphereAndTorus) {
  expect_same_pairs(test::icosphere(3, 0.5), test::torus(1.0, 0.3, 40, 30), 600);
}

TEST(ObbTree, FindsTheKcbpQuerysPairsOnAPegInItsHole) {
  const char* dir = std::getenv("KCBP_MODELS");
  const std::string m = std::string(dir ? dir : "models") + "/meshes/";
  expect_same_pairs(read_mesh(m + "factory_round_hole_8mm.obj"), read_mesh(m + "factory_round_peg_8mm.obj"), 300);
}

}  // namespace
}  // namespace kcbp
