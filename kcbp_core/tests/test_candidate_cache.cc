// A query that runs a CandidateCache's leaf pairs gives what the plain query gives, bit for bit,
// along trajectories of concave pairs in contact: resting (the list kept for good), drifting
// slowly (kept for a while, new lists cut from the outer list) and jumping (remade every query),
// with and without a margin; and the same for every primitive against a mesh (a resting sphere
// skipping the listed leaves that its list found far from it).
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include <glm/gtc/matrix_transform.hpp>

#include "kcbp/bvh.h"
#include "kcbp/collide.h"
#include "kcbp/triangle_tests.h"
#include "../src/coherence.h"
#include "shapes.h"

namespace kcbp {
namespace {

Pose rotated(double angle, glm::dvec3 axis, glm::dvec3 t) {
  Pose p;
  p.rotation = glm::dmat3(glm::rotate(glm::dmat4(1.0), angle, glm::normalize(axis)));
  p.translation = t;
  return p;
}

// The motion bound that lists and certificates rely on: no point within reach moves farther,
// small and large turns, exact rotations and ones a few 1e-7 off orthonormal (is_rotation lets
// 1e-6 through); and it is tight: the farthest-moving point (at right angles to the turn's axis)
// moves within 1e-9 of it, where the Frobenius norm it replaced overstated turns by sqrt(2).
TEST(MotionBound, HoldsForEveryPointAndIsTightForTurns) {
  std::mt19937 rng(5);
  std::normal_distribution<double> g;
  const double reach = 0.3;
  for (int trial = 0; trial < 2000; ++trial) {
    const glm::dvec3 axis0(g(rng), g(rng), g(rng)), axis1(g(rng), g(rng), g(rng));
    const double turn = trial % 2 ? 1e-4 * std::fabs(g(rng)) : std::fabs(g(rng));
    glm::dmat3 r0 = rotated(g(rng), axis0, {}).rotation;
    glm::dmat3 r1 = r0 * rotated(turn, axis1, {}).rotation;
    const bool skewed = trial % 4 >= 2;
    if (skewed)
      for (int c = 0; c < 3; ++c) r1[c] += 3e-7 * glm::dvec3(g(rng), g(rng), g(rng));
    const glm::dvec3 t0(g(rng), g(rng), g(rng)), t1 = t0 + 1e-3 * glm::dvec3(g(rng), g(rng), g(rng));
    const double bound = detail::motion_bound(reach, r0, t0, r1, t1);
    for (int k = 0; k < 50; ++k) {
      const glm::dvec3 x = glm::normalize(glm::dvec3(g(rng), g(rng), g(rng))) * reach;
      ASSERT_LE(glm::length((r1 - r0) * x + (t1 - t0)), bound * (1 + 1e-12)) << "trial " << trial;
    }
    if (skewed) continue;
    // A point at right angles to the turn's axis (r1 = r0 turn, so in B's frame): it moves 2 sin(turn/2) reach.
    const glm::dvec3 u = glm::normalize(glm::cross(axis1, glm::dvec3(g(rng), g(rng), g(rng))));
    const double farthest = glm::length((r1 - r0) * (u * reach));
    EXPECT_NEAR(bound - glm::length(t1 - t0), farthest, 1e-9 * reach + 1e-12 * farthest) << "trial " << trial;
  }
}

void expect_same(const CollideResult& plain, const CollideResult& cached, int step) {
  ASSERT_EQ(plain.intersect, cached.intersect) << "step " << step;
  ASSERT_EQ(plain.contacts.size(), cached.contacts.size()) << "step " << step;
  for (size_t i = 0; i < plain.contacts.size(); ++i) {
    const Contact &p = plain.contacts[i], &c = cached.contacts[i];
    EXPECT_EQ(p.pos, c.pos) << "step " << step << " contact " << i;
    EXPECT_EQ(p.normal, c.normal) << "step " << step << " contact " << i;
    EXPECT_EQ(p.dist, c.dist) << "step " << step << " contact " << i;
    EXPECT_EQ(p.tri_a, c.tri_a) << "step " << step << " contact " << i;
    EXPECT_EQ(p.tri_b, c.tri_b) << "step " << step << " contact " << i;
  }
  EXPECT_EQ(plain.pairs, cached.pairs) << "step " << step;
}

struct Trajectory {
  const char* name;
  double step;  // translation per query
};

// A ball seated in a torus ring, then moved along the trajectory with a slow wobble.
// `cuts` counts the queries that made a new list without a traversal: cut from the outer list.
// `certified` counts the intersecting pairs known by their certificates, without an exact test.
void run(const Trajectory& tr, double margin, int* from_cache, int* cuts = nullptr, int* certified = nullptr) {
  const auto torus = build_mesh_bvh(test::torus(1.0, 0.3, 40, 24), {});
  const auto ball = build_mesh_bvh(test::icosphere(3, 0.8), {});
  const double seat = std::sqrt((0.3 + 0.8) * (0.3 + 0.8) - 1.0) - 0.01;  // slightly sunk into the ring
  CandidateCache cache;
  CollideOptions o;
  o.margin = margin, o.max_contacts = 8, o.want_pairs = true;
  std::mt19937 rng(3);
  std::normal_distribution<double> g;
  glm::dvec3 t(0, 0, seat);
  for (int i = 0; i < 200; ++i) {
    t += tr.step * glm::dvec3(g(rng), g(rng), 0.2 * g(rng));
    const Pose pb = rotated(0.01 * std::sin(0.05 * i), {1, 2, 3}, t);
    CollideResult plain, cached;
    collide(*torus, Pose{}, *ball, pb, o, plain);
    collide(*torus, Pose{}, *ball, pb, o, cached, &cache);
    expect_same(plain, cached, i);
    *from_cache += cached.stats.from_candidate_cache;
    if (certified) *certified += cached.stats.certified;
    EXPECT_EQ(plain.stats.certified, 0);
    const bool list_made_here = cache.valid && cache.rotation == pb.rotation && cache.translation == pb.translation;
    if (cuts && list_made_here && cached.stats.node_tests == 0) ++*cuts;
    if (!cached.stats.from_candidate_cache) {
      EXPECT_EQ(cached.separation, plain.separation);
    }
  }
}

TEST(CandidateCache, RestingPairRunsFromTheListAndMatchesThePlainQuery) {
  int hits = 0, certified = 0;
  run({"resting", 0.0}, 0.0, &hits, nullptr, &certified);
  EXPECT_GT(hits, 100);  // the wobble alone may outrun the skin now and then
  EXPECT_EQ(certified, 0);  // no tracking (no memory): certificates would not pay
}

// A ball creeping on the ring, both queries with a contact memory and tracking: while tracking
// answers, the list certifies the pairs found intersecting again and skips their exact tests, and
// every answer is still the plain query's (whose own memory follows the same steps).
TEST(CandidateCache, CertifiedPairsMatchThePlainQuery) {
  const auto torus = build_mesh_bvh(test::torus(1.0, 0.3, 40, 24), {});
  const auto ball = build_mesh_bvh(test::icosphere(3, 0.8), {});
  const double seat = std::sqrt((0.3 + 0.8) * (0.3 + 0.8) - 1.0) - 0.01;
  CandidateCache cache;
  ContactMemory plain_memory, cached_memory;
  CollideOptions o;
  o.max_contacts = 4, o.track = 2e-4;  // not want_pairs: tracking gives no pairs
  int certified = 0, tracked = 0;
  for (int i = 0; i < 200; ++i) {
    const Pose pb = rotated(1e-7 * i, {1, 2, 3}, {2e-8 * i, 0, seat});
    CollideResult plain, cached;
    collide(*torus, Pose{}, *ball, pb, o, plain, nullptr, &plain_memory);
    collide(*torus, Pose{}, *ball, pb, o, cached, &cache, &cached_memory);
    expect_same(plain, cached, i);
    EXPECT_EQ(plain.stats.tracked, cached.stats.tracked) << "step " << i;
    certified += cached.stats.certified, tracked += cached.stats.tracked;
  }
  EXPECT_GT(tracked, 100);
  EXPECT_GT(certified, 50 * tracked);  // most of each tracked query's ~100 intersecting pairs
}

TEST(CandidateCache, DriftingPairMatchesThePlainQuery) {
  int hits = 0, cuts = 0;
  run({"drifting", 2e-4}, 0.0, &hits, &cuts);
  EXPECT_GT(hits, 0);
  EXPECT_LT(hits, 200);
  EXPECT_GT(cuts, 0);  // new lists cut from the outer list, with the plain query's answers
}

TEST(CandidateCache, JumpingPairMatchesThePlainQuery) {
  int hits = 0;
  run({"jumping", 0.02}, 0.0, &hits);
  EXPECT_GT(200 - hits, 5);  // the skin grows with the motion, yet a random walk outruns it
}

TEST(CandidateCache, MarginQueriesMatchThePlainQuery) {
  int hits = 0;
  int cuts = 0;
  run({"drifting with margin", 2e-4}, 0.02, &hits, &cuts);
  EXPECT_GT(hits, 0);
  EXPECT_GT(cuts, 0);
}

// A ball hovering just above the ring: queries from the list still prove a separation, and it
// never exceeds the true distance (the deepest contact of a query with a large margin).
// Zero-area triangles (collapsed and collinear, on every triangle of the ring) have no plane:
// listed like any other pair and tested as the plain query tests them.
TEST(CandidateCache, ZeroAreaTrianglesMatchThePlainQuery) {
  TriMesh ring = test::torus(1.0, 0.3, 40, 24);
  const size_t nt = ring.triangles.size();
  for (size_t t = 0; t < nt; ++t) {
    const auto tri = ring.triangles[t];
    const uint32_t mid = static_cast<uint32_t>(ring.vertices.size());
    ring.vertices.push_back(0.5 * (ring.vertices[tri[0]] + ring.vertices[tri[1]]));
    ring.triangles.push_back({tri[0], tri[0], tri[2]});  // collapsed
    ring.triangles.push_back({tri[0], mid, tri[1]});     // collinear
  }
  const auto torus = build_mesh_bvh(ring, {});
  const auto ball = build_mesh_bvh(test::icosphere(3, 0.8), {});
  CandidateCache cache;
  CollideOptions o;
  o.max_contacts = 8, o.want_pairs = true;
  glm::dvec3 t(0, 0, std::sqrt(1.1 * 1.1 - 1.0) - 0.01);
  int hits = 0;
  for (int i = 0; i < 60; ++i) {
    t.x += 1e-4;
    const Pose pb = rotated(0.001 * i, {1, 2, 3}, t);
    CollideResult plain, cached;
    collide(*torus, Pose{}, *ball, pb, o, plain);
    collide(*torus, Pose{}, *ball, pb, o, cached, &cache);
    expect_same(plain, cached, i);
    EXPECT_FALSE(plain.contacts.empty());
    hits += cached.stats.from_candidate_cache;
  }
  EXPECT_GT(hits, 30);
}

// One step of a pair hovering apart: the plain query, the cached one (checked equal to it) and
// one with `wide`, a margin beyond the gap, whose deepest contact is the true distance.
struct Hovering {
  CollideResult plain, cached, truth;
};
Hovering hover(const MeshBvh& a, const MeshBvh& b, const Pose& pb, const CollideOptions& o, const CollideOptions& wide,
               CandidateCache& cache, int step) {
  Hovering h;
  collide(a, Pose{}, b, pb, o, h.plain);
  collide(a, Pose{}, b, pb, o, h.cached, &cache);
  collide(a, Pose{}, b, pb, wide, h.truth);
  expect_same(h.plain, h.cached, step);
  return h;
}

// A ball hovering above the ring, farther than the skin and within it: every separation (from
// the list or from a traversal that makes one) is at most the true distance (the deepest contact
// of a query with a large margin), and queries from the list still prove one.
TEST(CandidateCache, SeparationFromTheListIsALowerBound) {
  const auto torus = build_mesh_bvh(test::torus(1.0, 0.3, 40, 24), {});
  const auto ball = build_mesh_bvh(test::icosphere(3, 0.8), {});
  for (double lift : {0.02, 0.002}) {
    SCOPED_TRACE("lift " + std::to_string(lift));
    const double seat = std::sqrt((0.3 + 0.8) * (0.3 + 0.8) - 1.0) + lift;  // gaps about 8 mm and 0.8 mm
    CandidateCache cache;
    CollideOptions o, wide;
    wide.margin = 0.05;  // beyond the gap: the deepest of these contacts is the true distance
    std::mt19937 rng(9);
    std::normal_distribution<double> g;
    glm::dvec3 t(0, 0, seat);
    int proven_from_list = 0;
    for (int i = 0; i < 150; ++i) {
      t += 2e-5 * glm::dvec3(g(rng), g(rng), g(rng));
      const Pose pb = rotated(0.0005 * i, {1, 2, 3}, t);
      const Hovering h = hover(*torus, *ball, pb, o, wide, cache, i);
      const CollideResult &plain = h.plain, &cached = h.cached, &truth = h.truth;
      ASSERT_TRUE(cached.contacts.empty());
      ASSERT_FALSE(truth.contacts.empty());
      EXPECT_LE(cached.separation, truth.contacts[0].dist) << "step " << i;
      EXPECT_LE(plain.separation, truth.contacts[0].dist) << "step " << i;
      proven_from_list += cached.stats.from_candidate_cache && cached.separation > 0;
    }
    EXPECT_GT(proven_from_list, 100);
  }
}

// Queries from the list measure the pairs they find apart once (kcbp/collide.h: `measured`):
// every raised gap is still a lower bound on that pair's distance at the pose the list was made
// at (checked against the exact distance there), and the resting ball then needs fewer exact
// tests per query than the first query from the list ran.
TEST(CandidateCache, MeasuredGapsAreLowerBoundsAtTheListsPose) {
  const auto torus = build_mesh_bvh(test::torus(1.0, 0.3, 40, 24), {});
  const auto ball = build_mesh_bvh(test::icosphere(3, 0.8), {});
  const double seat = std::sqrt((0.3 + 0.8) * (0.3 + 0.8) - 1.0) - 0.01;
  CandidateCache cache;
  CollideOptions o;
  std::mt19937 rng(5);
  std::normal_distribution<double> g;
  int first_from_list = -1, last = -1, raised = 0;
  for (int i = 0; i < 60; ++i) {
    const Pose pb = rotated(1e-4 * g(rng), {1, 2, 3}, {1e-5 * g(rng), 1e-5 * g(rng), seat + 1e-5 * g(rng)});
    CollideResult plain, cached;
    collide(*torus, Pose{}, *ball, pb, o, plain);
    collide(*torus, Pose{}, *ball, pb, o, cached, &cache);
    expect_same(plain, cached, i);
    if (!cached.stats.from_candidate_cache) continue;
    if (first_from_list < 0) first_from_list = cached.stats.triangle_tests;
    last = cached.stats.triangle_tests;
  }
  ASSERT_GE(first_from_list, 0) << "no query ran from the list";
  EXPECT_LT(last, first_from_list);  // measured pairs apart are skipped
  ASSERT_EQ(cache.measured.size(), cache.candidates.size());
  Pose listed;
  listed.rotation = cache.rotation, listed.translation = cache.translation;
  for (size_t c = 0; c < cache.candidates.size(); ++c) {
    if (cache.measured[c] != 2) continue;
    ++raised;
    const auto [ta, tb] = cache.candidates[c];
    Tri a_tri, b_tri;
    for (int k = 0; k < 3; ++k) {
      a_tri.v[k] = torus->vertices[torus->triangles[ta][k]];
      b_tri.v[k] = listed.rotation * ball->vertices[ball->triangles[tb][k]] + listed.translation;
    }
    glm::dvec3 pa, pb;
    const double truth = std::sqrt(closest_tri_tri(a_tri, b_tri, pa, pb));
    EXPECT_LE(double(cache.gaps[c]), truth + 1e-12) << "candidate " << c;
  }
  EXPECT_GT(raised, 10);
}

// A ball hovering 8 mm above the ring and drifting by about 10 um a query: the separation a
// query proves answers the next ones with no test at all (the certificate of a pair apart) until
// the drift uses it up, and every answer is the plain query's, with a separation below the truth.
TEST(CandidateCache, ApartPairIsAnsweredFromItsCertificate) {
  const auto torus = build_mesh_bvh(test::torus(1.0, 0.3, 40, 24), {});
  const auto ball = build_mesh_bvh(test::icosphere(3, 0.8), {});
  const double seat = std::sqrt((0.3 + 0.8) * (0.3 + 0.8) - 1.0) + 0.02;
  CandidateCache cache;
  CollideOptions o, wide;
  wide.margin = 0.05;
  std::mt19937 rng(4);
  std::normal_distribution<double> g;
  glm::dvec3 t(0, 0, seat);
  int answered = 0, queried = 0;
  for (int i = 0; i < 300; ++i) {
    t += 1e-5 * glm::dvec3(g(rng), g(rng), g(rng));
    const Pose pb = rotated(1e-5 * i, {1, 2, 3}, t);
    const Hovering h = hover(*torus, *ball, pb, o, wide, cache, i);
    const CollideResult &cached = h.cached, &truth = h.truth;
    ASSERT_FALSE(truth.contacts.empty());
    EXPECT_GT(cached.separation, 0.0) << "step " << i;
    EXPECT_LE(cached.separation, truth.contacts[0].dist) << "step " << i;
    const bool certificate = cached.stats.from_candidate_cache && cached.stats.node_tests == 0 && cached.stats.triangle_tests == 0;
    answered += certificate, queried += !certificate;
  }
  EXPECT_GT(answered, 200);  // measured: 267 of 300
  EXPECT_GT(queried, 5);     // the drift used certificates up: they were re-proven (33)
  // A margin beyond the separation: the certificate does not answer, the query finds the contacts.
  CollideResult near;
  collide(*torus, Pose{}, *ball, rotated(1e-5 * 300, {1, 2, 3}, t), wide, near, &cache);
  EXPECT_FALSE(near.contacts.empty());
}

// Two boxes face to face, closer than the skin and farther (an empty list, where the skin alone
// bounds the separation): box gaps are exact along the faces' axis, so a separation above the
// true gap shows at once.
TEST(CandidateCache, SeparationOfFacesWithinTheSkin) {
  const auto a = build_mesh_bvh(test::box({0.5, 0.5, 0.5}, 4), {});
  const auto b = build_mesh_bvh(test::box({0.5, 0.5, 0.5}, 4), {});
  for (double gap : {5e-4, 5e-5, 0.01}) {  // the skin is 1e-3 of the boxes' diagonal: 1.7e-3
    CandidateCache cache;
    for (int i = 0; i < 5; ++i) {
      Pose pb;
      pb.translation = {0.001 * i, 0, 1.0 + gap};
      CollideResult r;
      collide(*a, Pose{}, *b, pb, CollideOptions{}, r, &cache);
      ASSERT_TRUE(r.contacts.empty());
      EXPECT_LE(r.separation, gap * (1 + 1e-9)) << "gap " << gap << " step " << i;
      EXPECT_GT(r.separation, 0.0) << "gap " << gap << " step " << i;
    }
  }
}

TEST(CandidateCache, AnotherPairOrMarginRemakesTheList) {
  const auto torus = build_mesh_bvh(test::torus(1.0, 0.3, 40, 24), {});
  const auto ball = build_mesh_bvh(test::icosphere(3, 0.8), {});
  const auto ball2 = build_mesh_bvh(test::icosphere(2, 0.8), {});
  const Pose pb = rotated(0.0, {0, 0, 1}, {0, 0, 0.7});
  CandidateCache cache;
  CollideOptions o;
  CollideResult r;
  collide(*torus, Pose{}, *ball, pb, o, r, &cache);
  EXPECT_FALSE(r.stats.from_candidate_cache);
  collide(*torus, Pose{}, *ball, pb, o, r, &cache);
  EXPECT_TRUE(r.stats.from_candidate_cache);
  collide(*torus, Pose{}, *ball2, pb, o, r, &cache);  // another B
  EXPECT_FALSE(r.stats.from_candidate_cache);
  // Another margin, one beyond the separation just proven (else its certificate answers).
  o.margin = r.separation + 0.01;
  collide(*torus, Pose{}, *ball2, pb, o, r, &cache);  // another margin
  EXPECT_FALSE(r.stats.from_candidate_cache);
  Pose nan_pose = pb;
  nan_pose.translation.x = NAN;
  EXPECT_ANY_THROW(collide(*torus, Pose{}, *ball2, nan_pose, o, r, &cache));
  collide(*torus, Pose{}, *ball2, pb, o, r, &cache);  // a NaN pose never validates a list
  CollideResult plain;
  collide(*torus, Pose{}, *ball2, pb, o, plain);
  expect_same(plain, r, 0);
}

// Every primitive resting in a bowl and drifting: the mesh's leaves kept the same way.
TEST(CandidateCache, PrimitivesMatchThePlainQuery) {
  const auto bowl = build_mesh_bvh(test::bowl(1.0, 0.9, 24, 48), {});
  const Primitive prims[] = {{PrimitiveType::kSphere, {0.3, 0, 0}},
                             {PrimitiveType::kCapsule, {0.2, 0.2, 0}},
                             {PrimitiveType::kEllipsoid, {0.3, 0.2, 0.25}},
                             {PrimitiveType::kCylinder, {0.25, 0.15, 0}},
                             {PrimitiveType::kBox, {0.2, 0.25, 0.15}}};
  for (const Primitive& prim : prims) {
    for (double step : {0.0, 3e-4, 0.02}) {
      for (double margin : {0.0, 0.01}) {
        SCOPED_TRACE("primitive " + std::to_string(int(prim.type)) + " step " + std::to_string(step) + " margin " + std::to_string(margin));
        CandidateCache cache;
        CollideOptions o;
        o.margin = margin, o.max_contacts = 8, o.want_pairs = true;
        std::mt19937 rng(5);
        std::normal_distribution<double> g;
        glm::dvec3 t(0, 0, -0.3);  // lowered until it sinks a little into the bowl's inner bottom
        for (CollideResult r; t.z > -1.0; t.z -= 0.002) {
          collide(*bowl, Pose{}, prim, rotated(0.3, {1, 2, 3}, t), CollideOptions{}, r);
          if (!r.contacts.empty() && r.contacts[0].dist < -0.005) break;
        }
        int hits = 0, with_contacts = 0;
        long plain_tests = 0, listed_tests = 0;  // triangle tests of the queries answered from the list
        for (int i = 0; i < 120; ++i) {
          t += step * glm::dvec3(g(rng), g(rng), 0.3 * g(rng));
          const Pose pb = rotated(0.3 + 0.01 * std::sin(0.07 * i), {1, 2, 3}, t);
          CollideResult plain, cached;
          collide(*bowl, Pose{}, prim, pb, o, plain);
          collide(*bowl, Pose{}, prim, pb, o, cached, &cache);
          expect_same(plain, cached, i);
          hits += cached.stats.from_candidate_cache;
          with_contacts += !plain.contacts.empty();
          if (cached.stats.from_candidate_cache) plain_tests += plain.stats.triangle_tests, listed_tests += cached.stats.triangle_tests;
        }
        EXPECT_GT(with_contacts, 10);
        if (prim.type == PrimitiveType::kSphere && step == 0.0) {
          // A resting sphere's list skips the leaves it was listed far from: fewer triangle tests
          // (measured: 0.62x the plain query's with margin 0, 0.77x with 0.01; 1.006x without).
          EXPECT_LT(listed_tests, 0.9 * plain_tests);
        }
        if (step == 0.0) {
          EXPECT_GT(hits, 60);
        }
        if (step == 0.02) {
          EXPECT_LT(hits, 110);
        }
      }
    }
  }
  // Another size of the same primitive type remakes the list.
  CandidateCache cache;
  CollideResult r;
  const Pose pb = rotated(0.0, {0, 0, 1}, {0, 0, -0.62});
  collide(*bowl, Pose{}, prims[0], pb, CollideOptions{}, r, &cache);
  collide(*bowl, Pose{}, prims[0], pb, CollideOptions{}, r, &cache);
  EXPECT_TRUE(r.stats.from_candidate_cache);
  Primitive bigger = prims[0];
  bigger.size.x = 0.35;
  collide(*bowl, Pose{}, bigger, pb, CollideOptions{}, r, &cache);
  EXPECT_FALSE(r.stats.from_candidate_cache);
}

}  // namespace
}  // namespace kcbp
