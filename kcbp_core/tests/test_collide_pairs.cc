// The intersecting triangle pairs the BVH query finds equal the brute-force set (every pair
// tested, after an exact AABB pre-filter), over 10^4 random poses of concave mesh pairs.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdlib>
#include <random>
#include <string>

#include "kcbp/bvh.h"
#include "kcbp/collide.h"
#include "kcbp/triangle_tests.h"
#include "shapes.h"

namespace kcbp {
namespace {

using Pairs = std::vector<std::pair<int32_t, int32_t>>;

Pose random_pose(std::mt19937& rng, double spread) {
  std::normal_distribution<double> g;
  std::uniform_real_distribution<double> u(-spread, spread);
  double q[4] = {g(rng), g(rng), g(rng), g(rng)};
  const double n = std::sqrt(q[0] * q[0] + q[1] * q[1] + q[2] * q[2] + q[3] * q[3]);  // > 0 almost surely
  for (double& x : q) x /= n;
  const double w = q[0], x = q[1], y = q[2], z = q[3];
  Pose p;
  p.rotation[0] = {1 - 2 * (y * y + z * z), 2 * (x * y + w * z), 2 * (x * z - w * y)};
  p.rotation[1] = {2 * (x * y - w * z), 1 - 2 * (x * x + z * z), 2 * (y * z + w * x)};
  p.rotation[2] = {2 * (x * z + w * y), 2 * (y * z - w * x), 1 - 2 * (x * x + y * y)};
  p.translation = {u(rng), u(rng), u(rng)};
  return p;
}

Pairs brute_force(const TriMesh& a, const TriMesh& b, const Pose& pb) {
  std::vector<Tri> tb(b.triangles.size());
  std::vector<glm::dvec3> lo(tb.size()), hi(tb.size());
  for (size_t j = 0; j < tb.size(); ++j) {
    for (int v = 0; v < 3; ++v) tb[j].v[v] = pb.rotation * b.vertices[b.triangles[j][v]] + pb.translation;
    lo[j] = glm::min(tb[j].v[0], glm::min(tb[j].v[1], tb[j].v[2]));
    hi[j] = glm::max(tb[j].v[0], glm::max(tb[j].v[1], tb[j].v[2]));
  }
  Pairs out;
  for (size_t i = 0; i < a.triangles.size(); ++i) {
    Tri ta;
    for (int v = 0; v < 3; ++v) ta.v[v] = a.vertices[a.triangles[i][v]];
    const glm::dvec3 l = glm::min(ta.v[0], glm::min(ta.v[1], ta.v[2])), h = glm::max(ta.v[0], glm::max(ta.v[1], ta.v[2]));
    for (size_t j = 0; j < tb.size(); ++j) {
      if (l.x > hi[j].x || l.y > hi[j].y || l.z > hi[j].z || lo[j].x > h.x || lo[j].y > h.y || lo[j].z > h.z) continue;
      if (tri_tri_intersect(ta, tb[j])) out.push_back({int32_t(i), int32_t(j)});
    }
  }
  return out;
}

// Runs `poses` random poses; returns the fraction that intersect.
double check_pairs(const TriMesh& ma, const TriMesh& mb, int poses, double spread, uint32_t seed,
                   const MeshBvhOptions& bo = {}) {
  const auto a = build_mesh_bvh(ma, bo), b = build_mesh_bvh(mb, bo);
  std::mt19937 rng(seed);
  CollideOptions o;
  o.want_pairs = true;
  CollideResult r;
  int hits = 0;
  for (int i = 0; i < poses; ++i) {
    const Pose pb = random_pose(rng, spread);
    collide(*a, Pose{}, *b, pb, o, r);
    Pairs got = r.pairs;
    std::sort(got.begin(), got.end());
    const Pairs want = brute_force(ma, mb, pb);
    EXPECT_EQ(got, want) << ma.name << " vs " << mb.name << " pose " << i;
    if (got != want) return -1;
    EXPECT_EQ(r.intersect, !want.empty());
    hits += !want.empty();
  }
  return double(hits) / poses;
}

TriMesh shipped(const std::string& name) {
  const char* dir = std::getenv("KCBP_MODELS");
  return read_mesh(std::string(dir ? dir : "models") + "/meshes/" + name);
}

TEST(CollidePairs, IcosphereTorusMatchesBruteForce) {
  const double rate = check_pairs(test::icosphere(2, 0.6), test::torus(1.0, 0.35, 24, 12), 4000, 1.2, 1);
  EXPECT_GT(rate, 0.3);
  EXPECT_LT(rate, 0.8);
}

TEST(CollidePairs, BowlSphereMatchesBruteForce) {
  const double rate = check_pairs(test::bowl(1.0, 0.85, 10, 24), test::icosphere(2, 0.4), 3000, 1.0, 2);
  EXPECT_GT(rate, 0.3);
  EXPECT_LT(rate, 0.8);
}

TEST(CollidePairs, EqualAreaNormalsAndLeafOneMatchBruteForce) {
  MeshBvhOptions bo;
  bo.normals = NodeNormals::kEqualArea;
  bo.leaf = 1;
  bo.k = 14;
  const double rate = check_pairs(test::torus(1.0, 0.3, 20, 10), test::torus(0.8, 0.25, 16, 10), 1000, 1.0, 3, bo);
  EXPECT_GT(rate, 0.3);
}

TEST(CollidePairs, ShippedPegAndHoleMatchBruteForce) {
  const TriMesh peg = shipped("factory_round_peg_8mm.obj"), hole = shipped("factory_round_hole_8mm.obj");
  // Scale of the parts: the spread is a fraction of the hole's size.
  glm::dvec3 lo(INFINITY), hi(-INFINITY);
  for (const auto& v : hole.vertices) lo = glm::min(lo, v), hi = glm::max(hi, v);
  const double rate = check_pairs(hole, peg, 2000, 0.25 * glm::length(hi - lo), 4);
  EXPECT_GT(rate, 0.2);
}

// CollideResult::separation (the plugin skips a pair while its motion stays below it) is a lower
// bound on the true distance: checked against every triangle pair's exact distance, with a
// margin and without, and it is large enough to be of use on most separated poses.
TEST(CollidePairs, SeparationBoundNeverExceedsBruteForceDistance) {
  const TriMesh ma = test::torus(1.0, 0.3, 16, 10), mb = test::icosphere(2, 0.35);
  const auto a = build_mesh_bvh(ma, {}), b = build_mesh_bvh(mb, {});
  std::mt19937 rng(5);
  CollideResult r;
  int separated = 0, useful = 0;
  for (int i = 0; i < 150; ++i) {
    const Pose pb = random_pose(rng, 1.2);
    CollideOptions o;
    o.margin = i % 2 ? 0.0 : 0.02;
    collide(*a, Pose{}, *b, pb, o, r);
    if (!r.contacts.empty()) {
      EXPECT_EQ(r.separation, 0.0);
      continue;
    }
    double d2 = INFINITY;
    for (const auto& ta_i : ma.triangles) {
      Tri ta;
      for (int v = 0; v < 3; ++v) ta.v[v] = ma.vertices[ta_i[v]];
      for (const auto& tb_i : mb.triangles) {
        Tri tb;
        for (int v = 0; v < 3; ++v) tb.v[v] = pb.rotation * mb.vertices[tb_i[v]] + pb.translation;
        glm::dvec3 p, q;
        d2 = std::min(d2, closest_tri_tri(ta, tb, p, q));
      }
    }
    ++separated;
    EXPECT_LE(r.separation, std::sqrt(d2)) << "pose " << i;
    EXPECT_GT(std::sqrt(d2), o.margin) << "pose " << i;  // no contact: farther than the margin
    useful += r.separation > 0.25 * std::sqrt(d2);
  }
  EXPECT_GT(separated, 30);
  EXPECT_GT(useful, separated / 3);  // measured: half of the bounds are within 4x of the distance
}

// The certificate that lets a list's query skip the exact test of a pair intersecting step after
// step: every move of the second triangle's corners by at most its robustness keeps the pair
// intersecting (random moves within it and moves of exactly 0.999 of it, each corner its own
// way); it is given for nearly every clearly crossing pair, never for pairs apart, and is not
// vacuous: a triangle through another one by a depth h gets a good share of h.
TEST(TriTriRobustness, MovesWithinItKeepThePairIntersecting) {
  std::mt19937 rng(17);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  std::normal_distribution<double> g;
  auto random_tri = [&](double size) {
    const glm::dvec3 c(0.3 * u(rng), 0.3 * u(rng), 0.3 * u(rng));
    return Tri{{c + size * glm::dvec3(u(rng), u(rng), u(rng)), c + size * glm::dvec3(u(rng), u(rng), u(rng)),
                c + size * glm::dvec3(u(rng), u(rng), u(rng))}};
  };
  int intersecting = 0, certified = 0, apart = 0;
  for (int trial = 0; trial < 20000; ++trial) {
    const Tri a = random_tri(1.0), b = random_tri(trial % 3 == 0 ? 0.1 : 1.0);
    const double d = tri_tri_robustness(a, b);
    ASSERT_GE(d, 0.0);
    if (!tri_tri_intersect(a, b)) {
      ++apart;
      ASSERT_EQ(d, 0.0) << "trial " << trial;
      continue;
    }
    ++intersecting;
    if (d == 0) continue;
    ++certified;
    for (int k = 0; k < 20; ++k) {
      Tri moved = b;
      for (auto& v : moved.v) {
        glm::dvec3 dir(g(rng), g(rng), g(rng));
        dir /= glm::length(dir);  // > 0 almost surely
        v += dir * (k % 2 ? 0.999 * d : d * std::abs(u(rng)));
      }
      ASSERT_TRUE(tri_tri_intersect(a, moved)) << "trial " << trial << " move " << k << " robustness " << d;
    }
  }
  EXPECT_GT(apart, 1000);
  EXPECT_GT(intersecting, 1000);
  EXPECT_GT(certified, 0.95 * intersecting);
  // A unit right triangle in z = 0, and one standing through it by h at its middle.
  const Tri flat{{{0, 0, 0}, {1, 0, 0}, {0, 1, 0}}};
  for (double h : {1e-1, 1e-3, 1e-6}) {
    const Tri standing{{{0.25, 0.2, -h}, {0.3, 0.25, -h}, {0.27, 0.22, 0.5}}};
    const double d = tri_tri_robustness(flat, standing);
    EXPECT_GT(d, 0.02 * h) << "depth " << h;
    EXPECT_LT(d, h) << "depth " << h;  // a move by h lifts the lower corners out
  }
  EXPECT_EQ(tri_tri_robustness(flat, Tri{{{0.2, 0.2, 0}, {0.6, 0.2, 0}, {0.2, 0.6, 0}}}), 0.0);  // coplanar
  EXPECT_EQ(tri_tri_robustness(flat, Tri{{{0.2, 0.2, 0}, {0.6, 0.2, 1}, {0.2, 0.6, 1}}}), 0.0);  // touching at a corner
}

}  // namespace
}  // namespace kcbp
