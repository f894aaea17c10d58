// Mesh against mesh: simultaneous descent of the two BVHs in A's frame, node pairs culled by
// bounding spheres, then the two node boxes along A's axes, then (inner nodes) each node's box
// against the other's k slabs and GJK between the two k-CBPs where both have support points (inner
// nodes built with inner_vertices) or (two leaves) the leaves' oriented boxes; leaf pairs by
// per-triangle box tests and exact triangle-triangle tests.
#include <algorithm>
#include <cmath>

#include <glm/geometric.hpp>

#include "coherence.h"
#include "float_round.h"
#include "collide_internal.h"
#include "kcbp/error.h"
#include "kcbp/gjk.h"
#include "thread_scratch.h"

namespace kcbp {
namespace {

using detail::IntersectPair;
using detail::NearPair;
using detail::RelativePose;

// One mesh's normals seen from the other mesh's frame, as structure-of-arrays floats so that the
// slab loops vectorise: for the node box of the other mesh (centre c, half extents e, in that
// mesh's frame) the lowest point along normal j is n_j . c_here - |n_j in there| . e.
struct SlabFrame {
  std::vector<float> nx, ny, nz;  // normals in their own mesh's frame
  std::vector<float> ax, ay, az;  // |normals| rotated into the other mesh's frame
  void set(const MeshBvh& m, const glm::dmat3& into_other) {
    const size_t k = m.normals.size();
    for (auto* v : {&nx, &ny, &nz, &ax, &ay, &az}) v->resize(k);
    for (size_t j = 0; j < k; ++j) {
      const glm::dvec3 r = into_other * m.normals[j];
      nx[j] = m.normals_f[j].x, ny[j] = m.normals_f[j].y, nz[j] = m.normals_f[j].z;
      ax[j] = float(std::abs(r.x)), ay[j] = float(std::abs(r.y)), az[j] = float(std::abs(r.z));
    }
  }
  // How far the box (centre c in the slabs' frame, half extents e in its own frame) lies beyond
  // the farthest slab of `off`: a lower bound on the distance (the normals are unit); the pair
  // separates when it exceeds the cull distance. Eight independent lanes so that it vectorises,
  // one pass for both the test and the query's separation bound (measured: a second pass for
  // the bound of a culled pair was 3% of a cold resting query). An exit after each block of
  // eight once past the cull distance, where no bound is tracked (after a query's first contact),
  // cost 1.5-3% more instructions per cold query: the blocks' horizontal max outweighs them.
  float largest_gap(const float* off, const glm::vec3& c, const glm::vec3& e) const {
    const size_t k = nx.size();
    auto gap = [&](size_t j) { return nx[j] * c.x + ny[j] * c.y + nz[j] * c.z - (ax[j] * e.x + ay[j] * e.y + az[j] * e.z) - off[j]; };
    float lane[8];
    for (float& l : lane) l = -INFINITY;
    size_t j = 0;
    for (; j + 8 <= k; j += 8)
      for (size_t l = 0; l < 8; ++l) {
        const float g = gap(j + l);
        lane[l] = g > lane[l] ? g : lane[l];
      }
    float g = -INFINITY;
    for (; j < k; ++j) g = std::max(g, gap(j));
    for (float l : lane) g = std::max(g, l);
    return g;
  }
};

// B's vertices in A's frame, transformed on first use: a vertex is shared by about six
// triangles and a triangle by several leaf pairs, so most lookups hit. One per thread.
struct VertexCache {
  std::vector<uint32_t> gen_of;
  std::vector<glm::dvec3> pos;
  uint32_t gen = 0;
  void clear(size_t n) {
    if (gen_of.size() < n) gen_of.resize(n, 0), pos.resize(n);
    if (++gen == 0) std::fill(gen_of.begin(), gen_of.end(), 0), gen = 1;  // wrapped: every entry stale
  }
  const glm::dvec3& get(const MeshBvh& m, const RelativePose& f, uint32_t v) {
    if (gen_of[v] != gen) gen_of[v] = gen, pos[v] = f.apply(m.vertices[v]);
    return pos[v];
  }
};

struct Query {
  const MeshBvh& a;
  const MeshBvh& b;
  RelativePose f;
  glm::dmat3 rt;          // f.rotation transposed: A directions into B's frame
  double sep;             // cull a node pair only when provably farther apart than this
  double node_sep;        // the same for every box and node test: sep, or sep + skin when making a CandidateCache
  std::vector<std::pair<uint32_t, uint32_t>>* record = nullptr;  // triangle pairs past the box tests, for a CandidateCache
  std::vector<float>* record_gaps = nullptr;                      // ... and a lower bound on each one's distance
  const CollideOptions& o;
  QueryStats& stats;
  std::vector<IntersectPair>& pairs;
  std::vector<NearPair>& near;
  SlabFrame& slabs_a;     // A's normals, |.| in B's frame
  SlabFrame& slabs_b;     // B's normals, |.| in A's frame
  glm::mat3 abs_r;        // |f.rotation| in float: B's box extents along A's axes
  glm::mat3 rf;           // f in float, for the leaves' oriented boxes
  glm::vec3 tf;
  VertexCache& b_in_a;
  // Intersecting pairs a list's certificate vouched for (run_candidates): indices into `pairs`,
  // whose segments are not computed (refresh_certified computes them where contacts are generated).
  std::vector<uint32_t>* certified = nullptr;
  double certificate_slack = 0;  // the points' rounding in A's frame, taken off every certificate
  bool certify_pairs = false;    // make certificates (CandidateCache::last_tracked)
  // A lower bound on the distance between the meshes: the least gap over every culled node
  // pair, triangle and triangle pair (valid when the query finds no contact). Only tracked by
  // full queries (a boolean one stops early).
  // Spheres and boxes carry the float slop in their padding; slab offsets and node vertices do
  // not, so their gaps give up `slop` (a.cull_slop + b.cull_slop).
  bool track = false;
  bool defer_exact = false;  // recording an outer list: no exact tests (the list cut from it makes them)
  double gap = INFINITY, slop = 0;
  void bound(double g) { gap = std::min(gap, g); }

  // B's triangle t in A's frame, its corners through the query's vertex cache.
  Tri triangle_b(uint32_t t) {
    const auto& iv = b.triangles[t];
    return {{b_in_a.get(b, f, iv[0]), b_in_a.get(b, f, iv[1]), b_in_a.get(b, f, iv[2])}};
  }

  bool overlap(uint32_t ia, uint32_t ib) {
    ++stats.node_tests;
    const BvhNode &na = a.nodes[ia], &nb = b.nodes[ib];
    const glm::dvec3 ca(na.center), cb = f.apply(glm::dvec3(nb.center));
    const glm::dvec3 d = ca - cb;
    const double rr = double(na.radius) + nb.radius + node_sep;
    const glm::vec3 ext_b = abs_r * nb.half;  // B's box extents along A's axes
    // The boxes' gap along A's axes: a lower bound on the distance (positive when apart).
    auto box_gap = [&] {
      float g = -INFINITY;
      for (int i = 0; i < 3; ++i) g = std::max(g, float(std::abs(d[i])) - (na.half[i] + ext_b[i]));
      return double(g);
    };
    if (glm::dot(d, d) > rr * rr) {
      if (track) bound(std::max(glm::length(d) - (double(na.radius) + nb.radius), box_gap()));
      return false;
    }
    if (o.node_test == NodeTest::kSphere) return true;
    // The two boxes along A's axes, then the boxes against the other mesh's k slabs. Leaf pairs
    // skip the slabs and GJK: the per-triangle box tests of leaf_pair cull as much for less
    // (measured against GJK on the leaves' points: peg_in_hole -17%, ball_torus -13%, bowl_stack +4%;
    // slabs at leaf pairs: -3% to -10% query time on the scene pairs).
    const float fsep = float(node_sep);
    for (int i = 0; i < 3; ++i)
      if (float(std::abs(d[i])) > na.half[i] + ext_b[i] + fsep) {
        if (track) bound(box_gap());
        return false;
      }
    // Two leaves: their oriented boxes, whose 15 axes fit a leaf's few triangles where the mesh
    // frame's box does not (a tilted patch). Measured in instructions per cold query (kcbp
    // collide on kcbp_bench_collide's poses, k 26): resting contact 8-24% fewer, deep overlaps
    // 1-30%, boolean 3-38%. Not while a candidate list is recorded: the skin there is wide, few
    // pairs are culled, and peg_in_hole's landing cost 2% more with it (the bowl stack's 3% less);
    // without, the first 0.5 s of the ball in the torus, peg in hole and bowl stack take 1.6-4%
    // fewer, the other scenes within noise. OBBs for inner nodes too (in place of the slabs or
    // before them) cost 3-17% more per cold query: the k slabs win there.
    if (na.leaf() && nb.leaf()) {
      if (record) return true;
      if (const float g = obb_separation(a.leaf_boxes[na.box], b.leaf_boxes[nb.box], rf, tf, fsep); g > fsep) {
        if (track) bound(g);
        return false;
      }
      return true;
    }
    if (const float g = slabs_a.largest_gap(a.node_offsets(ia), glm::vec3(cb), nb.half); g > fsep) {
      if (track) bound(g - slop);
      return false;
    }
    const glm::vec3 ca_in_b(rt * (ca - f.translation));  // f.apply_inverse(ca), its transpose made once per query
    if (const float g = slabs_b.largest_gap(b.node_offsets(ib), ca_in_b, na.half); g > fsep) {
      if (track) bound(g - slop);
      return false;
    }
    if (o.node_test == NodeTest::kSlabs || na.vert_count == 0 || nb.vert_count == 0) return true;
    ++stats.gjk_calls;
    PointsSupport sa{&a.node_vertices[na.vert_first], na.vert_count};
    Transformed<PointsSupport> sb{{&b.node_vertices[nb.vert_first], nb.vert_count}, f.rotation, f.translation};
    GjkInput in;
    in.initial_direction = d;
    in.separation = node_sep;
    in.tolerance = 1e-3 * node_sep;  // sep > 0 (it includes the cull slop)
    const GjkOutput g = gjk(sa, sb, in);
    if (g.status != GjkStatus::kSeparated) return true;
    if (track) bound(g.lower_bound - slop);
    return false;
  }

  // Returns true when the query may stop (boolean and a pair was found). Before the exact
  // tests, each triangle's box is tested against the other leaf's box and then against the
  // other triangle's box (all within sep): most triangle pairs of two touching leaves are far
  // apart, and these tests cost a few compares where tri_tri_intersect costs two crosses.
  bool leaf_pair(uint32_t ia, uint32_t ib) {
    const double s = node_sep;  // the box tests' cull distance
    const BvhNode &na = a.nodes[ia], &nb = b.nodes[ib];
    struct Kept { Tri t; glm::dvec3 lo, hi; uint32_t id; };
    Kept kb[kMaxLeaf], ka[kMaxLeaf];
    int nkb = 0, nka = 0;
    const glm::dvec3 ca(na.center), ea = glm::dvec3(na.half) + s;
    for (uint32_t j = 0; j < nb.count; ++j) {
      Kept& k = kb[nkb];
      k.id = b.leaf_triangles[nb.first + j];
      k.t = triangle_b(k.id);
      k.lo = box_low(k.t), k.hi = box_high(k.t);
      if (!box_apart(k.lo, k.hi, ca - ea, ca + ea)) ++nkb;
      else if (track) bound(box_gap(k.lo, k.hi, ca - ea, ca + ea) + s);  // ea holds s
    }
    if (nkb == 0) return false;
    // A's triangles against B's leaf's oriented box, along its axes in A's frame. Measured against
    // B's mesh-frame leaf box (instructions per cold query, kcbp_bench_collide's pairs): 2-6%
    // fewer on three pairs, peg_in_hole's deep poses 0.2% more; B's triangles against A's leaf's
    // oriented box as well cost 0.5-4% more on the deep poses.
    const Obb& ob = b.leaf_boxes[nb.box];
    const glm::dvec3 cb = f.apply(glm::dvec3(ob.center)), eb = glm::dvec3(ob.half) + s;
    const glm::dmat3 ub = f.rotation * glm::dmat3(ob.axes);
    for (uint32_t i = 0; i < na.count; ++i) {
      Kept& k = ka[nka];
      k.id = a.leaf_triangles[na.first + i];
      k.t = detail::triangle(a, k.id);
      bool apart = false;
      for (int axis = 0; axis < 3 && !apart; ++axis) {
        const glm::dvec3& u = ub[axis];
        const double p0 = glm::dot(u, k.t.v[0] - cb), p1 = glm::dot(u, k.t.v[1] - cb), p2 = glm::dot(u, k.t.v[2] - cb);
        const double g = std::max(std::min({p0, p1, p2}) - eb[axis], -eb[axis] - std::max({p0, p1, p2}));
        apart = g > 0;
        if (apart && track) bound(g + s);  // eb holds s
      }
      if (apart) continue;
      k.lo = box_low(k.t) - s, k.hi = box_high(k.t) + s;
      ++nka;
    }
    for (int i = 0; i < nka; ++i) {
      for (int j = 0; j < nkb; ++j) {
        if (box_apart(kb[j].lo, kb[j].hi, ka[i].lo, ka[i].hi)) {
          if (track) bound(box_gap(kb[j].lo, kb[j].hi, ka[i].lo, ka[i].hi) + s);  // ka's box holds s
          continue;
        }
        if (record) {
          record_pair(ka[i].id, ka[i].t, ka[i].lo, ka[i].hi, kb[j].id, kb[j].t, kb[j].lo, kb[j].hi);
          continue;
        }
        if (exact_pair(ka[i].id, ka[i].t, kb[j].id, kb[j].t)) return true;
      }
    }
    return false;
  }

  // A pair whose boxes (A's grown by node_sep: lo_a, hi_a) overlap, while a list is recorded.
  // Pairs whose planes keep them farther apart than node_sep cannot come within sep while the list
  // lasts: left out. The rest keep that bound, so that a query from the list skips them unread
  // while they stay apart (measured: most box-overlapping pairs of a resting contact lie a
  // millimetre or more off each other's plane). A zero-area triangle has no plane: listed with
  // bound 0, tested as the plain query would. Then the exact tests, only within the query's own
  // cull distance sep (not for an outer list: the lists cut from it test): the skin's extra pairs
  // are far apart now, and their triangle_gap bounds cost a closest-point search each. (Lists are
  // made by full queries only, never boolean ones, so nothing stops early here.)
  [[gnu::always_inline]] void record_pair(uint32_t ta_id, const Tri& ta, const glm::dvec3& lo_a, const glm::dvec3& hi_a, uint32_t tb_id,
                   const Tri& tb, const glm::dvec3& lo_b, const glm::dvec3& hi_b) {
    const double plane_bound = plane_gap(ta_id, ta, tb_id, tb);
    const double planes = plane_bound == INFINITY ? 0.0 : plane_bound;
    if (planes > node_sep) {
      if (track) bound(planes);
      return;
    }
    record->push_back({ta_id, tb_id});
    record_gaps->push_back(std::nextafter(float(planes), 0.0f));  // rounded down: still a lower bound
    if (defer_exact) return;
    const glm::dvec3 shrink(node_sep - sep), lo = lo_a + shrink, hi = hi_a - shrink;  // A's box with sep
    if (box_apart(lo_b, hi_b, lo, hi)) {
      if (track) bound(box_gap(lo_b, hi_b, lo, hi) + sep);
      return;
    }
    exact_pair(ta_id, ta, tb_id, tb);
  }

  // A listed pair, its bound `gap` made `motion` ago, that may lie within `cull` by that bound and
  // then by its boxes (A's grown by cull): its triangles (B's in A's frame) and boxes are written;
  // else false, and the pair bounds the query.
  // Both helpers are forced inline: they run once per listed pair, and as calls they cost the
  // bowl stack's settling steps 1.8% more instructions.
  struct Listed {
    Tri ta, tb;
    glm::dvec3 lo_a, hi_a, lo_b, hi_b;  // A's grown by cull
  };
  [[gnu::always_inline]] bool listed_within(const std::pair<uint32_t, uint32_t>& pair, float gap, double motion, double cull, Listed& l) {
    const double apart = double(gap) - motion;  // a lower bound on the pair's distance now
    if (apart > cull) {
      if (track) bound(apart);
      return false;
    }
    l.ta = detail::triangle(a, pair.first);
    l.tb = triangle_b(pair.second);
    l.lo_a = box_low(l.ta) - cull, l.hi_a = box_high(l.ta) + cull;
    l.lo_b = box_low(l.tb), l.hi_b = box_high(l.tb);
    if (box_apart(l.lo_b, l.hi_b, l.lo_a, l.hi_a)) {
      if (track) bound(box_gap(l.lo_b, l.hi_b, l.lo_a, l.hi_a) + cull);  // A's box holds cull
      return false;
    }
    return true;
  }

  // The exact tests of one triangle pair that passed the box tests; true when a boolean query may stop.
  bool exact_pair(uint32_t ta_id, const Tri& ta, uint32_t tb_id, const Tri& tb) {
    ++stats.triangle_tests;
    TriTriOutput seg;
    if (tri_tri_intersect(ta, a.triangle_cross[ta_id], tb, &seg)) {
      pairs.push_back({ta_id, tb_id, seg.p, seg.q});
      track = false;  // a contact: no separation to prove
      return o.boolean_only;
    }
    if (o.margin > 0 && pairs.empty()) near_pair(ta_id, ta, tb_id, tb);
    if (track) bound(triangle_gap(ta_id, ta, tb_id, tb));
    return false;
  }

  // A triangle's axis-aligned box.
  static glm::dvec3 box_low(const Tri& t) { return glm::min(glm::min(t.v[0], t.v[1]), t.v[2]); }
  static glm::dvec3 box_high(const Tri& t) { return glm::max(glm::max(t.v[0], t.v[1]), t.v[2]); }

  // Largest gap between two boxes along the axes (positive when apart).
  static double box_gap(const glm::dvec3& lo0, const glm::dvec3& hi0, const glm::dvec3& lo1, const glm::dvec3& hi1) {
    const glm::dvec3 g = glm::max(lo0 - hi1, lo1 - hi0);
    return std::max({g.x, g.y, g.z});
  }

  // A lower bound on the distance between two triangles that do not intersect: the larger of
  // their boxes' gap and the nearest vertex of one beyond the other's plane (where all three lie
  // beyond it); the exact distance where that could lower the query's bound (measured: the cheap
  // bounds alone left separations a thousand times below the true gap, so a resting pair's
  // certificate broke at every step). A zero-area triangle never makes a contact: no bound.
  double triangle_gap(uint32_t ta_id, const Tri& ta, uint32_t tb_id, const Tri& tb) const {
    const double planes = plane_gap(ta_id, ta, tb_id, tb);
    if (planes == INFINITY) return INFINITY;
    const glm::dvec3 lo_a = box_low(ta), hi_a = box_high(ta);
    const glm::dvec3 lo_b = box_low(tb), hi_b = box_high(tb);
    const double g = std::max(planes, box_gap(lo_a, hi_a, lo_b, hi_b));
    if (g >= gap) return g;  // cannot lower the bound
    glm::dvec3 pa, pb;
    return std::max(g, std::sqrt(closest_tri_tri(ta, tb, pa, pb)));
  }

  // The nearest vertex of one triangle beyond the other's plane, where all three lie beyond it
  // (0 where both straddle): a lower bound on their distance. Zero area: INFINITY (never a contact).
  double plane_gap(uint32_t ta_id, const Tri& ta, uint32_t tb_id, const Tri& tb) const {
    const glm::dvec3 na = a.triangle_normals[ta_id], nb = f.rotation * b.triangle_normals[tb_id];
    if (na == glm::dvec3(0.0) || b.triangle_normals[tb_id] == glm::dvec3(0.0)) return INFINITY;
    auto beyond = [](const glm::dvec3& n, const glm::dvec3& p, const Tri& t) {
      const double s0 = glm::dot(n, t.v[0] - p), s1 = glm::dot(n, t.v[1] - p), s2 = glm::dot(n, t.v[2] - p);
      if (s0 > 0 && s1 > 0 && s2 > 0) return std::min({s0, s1, s2});
      if (s0 < 0 && s1 < 0 && s2 < 0) return std::min({-s0, -s1, -s2});
      return 0.0;
    };
    return std::max(beyond(na, ta.v[0], tb), beyond(nb, tb.v[0], ta));
  }

  static bool box_apart(const glm::dvec3& lo0, const glm::dvec3& hi0, const glm::dvec3& lo1, const glm::dvec3& hi1) {
    return lo0.x > hi1.x || lo0.y > hi1.y || lo0.z > hi1.z || hi0.x < lo1.x || hi0.y < lo1.y || hi0.z < lo1.z;
  }

  void near_pair(uint32_t ta_id, const Tri& ta, uint32_t tb_id, const Tri& tb) {
    // Cheap bound first: all of tb on one side of ta's plane, farther than the margin.
    const glm::dvec3 n = a.triangle_normals[ta_id];
    if (n == glm::dvec3(0.0) || b.triangle_normals[tb_id] == glm::dvec3(0.0)) return;  // zero area: never in contact
    double lo = INFINITY, hi = -INFINITY;
    for (const auto& v : tb.v) {
      const double s = glm::dot(n, v - ta.v[0]);
      lo = std::min(lo, s), hi = std::max(hi, s);
    }
    if (lo > o.margin || hi < -o.margin) return;
    glm::dvec3 pa, pb;
    const double d2 = closest_tri_tri(ta, tb, pa, pb);
    if (d2 <= o.margin * o.margin) near.push_back({ta_id, tb_id, pa, pb, std::sqrt(d2)}), track = false;
  }

  static constexpr uint32_t kMaxLeaf = 32;  // Embree's cap on primitives per leaf

  // The query again on a CandidateCache's triangle pairs (node_sep == sep): the same pairs that
  // run() would test exactly now, plus some it would cull, in its order. Each pair's boxes first.
  // With `measure` (a list that lasts: kLastingQueries) and a contact found, a near pair found
  // apart the second time from this list gets its exact distance now, less the motion since the
  // list was made, as its bound at the list's pose (B's points have moved at most that far, so
  // the distance has changed by at most that): a near pair of a resting contact is then skipped
  // while it stays apart, where its plane bound had it tested at every query (measured: 617 of
  // ball_torus's 1035 tests a step were such pairs, 12k of nut_bolt's 23k). Not the first time:
  // measuring all of a new list's pairs at once doubled the first query from it. Not before a
  // contact (a pair that may be apart): measured, peg_in_hole, sliding in its hole without
  // touching it, lost 9% a step with its gaps raised.
  // `step`: B's motion since the last query from this list (or the one that made it).
  void run_candidates(const std::vector<std::pair<uint32_t, uint32_t>>& list, std::vector<float>& gaps,
                      std::vector<uint8_t>& measured, double motion, double step, bool measure) {
    if (measure && measured.size() != list.size()) measured.assign(list.size(), 0);  // read only when measuring
    const double rounding = 1e-12 * (a.length_scale + b.length_scale);  // of the closest points' distance
    Listed l;
    for (size_t c = 0; c < list.size(); ++c) {
      if (gaps[c] < 0) {
        // A certificate, made at the last query's pose or before: what is left of it after B's
        // motion since that query (certify).
        const float left = detail::round_down(-double(gaps[c]) - step);  // rounded down: what is left stays a certificate
        if (left > 0) {
          // Still intersecting: the pair the exact test would give, its segment left to
          // refresh_certified (measured: on the bowl stack's resting steps the exact tests of
          // pairs intersecting step after step were half of all instructions).
          gaps[c] = -left;
          certified->push_back(static_cast<uint32_t>(pairs.size()));
          pairs.push_back({list[c].first, list[c].second, glm::dvec3(0.0), glm::dvec3(0.0)});
          ++stats.certified;
          track = false;
          continue;
        }
        gaps[c] = 0;  // ran out: tested, and certified again where it still crosses clearly
      }
      if (!listed_within(list[c], gaps[c], motion, sep, l)) continue;
      const auto [ta_id, tb_id] = list[c];
      const Tri &ta = l.ta, &tb = l.tb;
      if (!measure) {
        exact_pair(ta_id, ta, tb_id, tb);
        continue;
      }
      const bool before_contact = track;  // no contact found yet: this query may prove the pair apart
      const size_t intersecting = pairs.size();
      exact_pair(ta_id, ta, tb_id, tb);
      if (pairs.size() != intersecting) {
        if (certify_pairs) certify(c, ta, tb, step, gaps, measured);
        continue;
      }
      if (before_contact || measured[c] == 2 || a.triangle_normals[ta_id] == glm::dvec3(0.0) ||
          b.triangle_normals[tb_id] == glm::dvec3(0.0))
        continue;  // may be apart, measured before, or zero area (listed with bound 0, tested as the plain query does)
      if (measured[c]++ == 0) continue;  // the first time apart: measured the next time
      glm::dvec3 pa, pb;
      const double then = std::sqrt(closest_tri_tri(ta, tb, pa, pb)) - rounding - motion;
      const float bound_then = std::nextafter(float(then), -INFINITY);  // rounded down: still a lower bound
      if (bound_then > gaps[c]) gaps[c] = bound_then;
    }
  }

  // Listed pair c, found intersecting: the second time (a pair passing through costs no
  // certificate), its certificate as its gap, -d: it intersects while B moves less than d from
  // this query's pose. Unlike the gaps of pairs apart, which hold at the list's pose, d holds at
  // this query's, and each later query takes its motion since the one before off it (a bound at
  // the list's pose would lose all the motion since then: measured, the bowl stack's crossings,
  // clear by about 6e-5 m, drift as far from the list's pose long before the list runs out).
  // None where the crossing is not clear by two steps at the pair's pace (`step`, the motion since
  // the last query; measured on the bowl stack's settling: a tenth of the crossings are clear by
  // under one, and certifying those again at every query cost more than their tests saved).
  // measured[c] is then 2: not tried again on this list.
  void certify(size_t c, const Tri& ta, const Tri& tb, double step, std::vector<float>& gaps, std::vector<uint8_t>& measured) {
    if (measured[c] == 2 || measured[c]++ == 0) return;
    const float d = detail::round_down(tri_tri_robustness(ta, tb) - certificate_slack);
    if (d > 2 * step) gaps[c] = -d, measured[c] = 1;  // 1: certified again when this one runs out
  }

  // The segments of the pairs found by their certificates, for contact generation: each one's
  // exact test now. The certificate makes it intersect; a pair the test still finds apart (only
  // if the bound were wrong) is dropped, so that contacts come from exact tests alone. Returns
  // whether one was.
  bool refresh_certified() {
    bool dropped = false;
    for (uint32_t i : *certified) {
      IntersectPair& p = pairs[i];
      const Tri ta = detail::triangle(a, p.ta);
      const Tri tb = triangle_b(p.tb);
      TriTriOutput seg;
      ++stats.triangle_tests;
      if (tri_tri_intersect(ta, a.triangle_cross[p.ta], tb, &seg)) p.p = seg.p, p.q = seg.q;
      else p.ta = kInvalidNode, dropped = true;
    }
    certified->clear();
    if (dropped) pairs.erase(std::remove_if(pairs.begin(), pairs.end(), [](const IntersectPair& p) { return p.ta == kInvalidNode; }), pairs.end());
    return dropped;
  }

  // A new list (record, record_gaps at node_sep) cut from an outer one made `motion` ago: each
  // outer pair that its plane gap then, less the motion, no longer keeps beyond node_sep gets the
  // boxes and plane test leaf_pair gives a pair when recording, and the exact tests within sep;
  // in the outer list's order, which is the traversal's, so the list and the exact tests come in
  // the plain query's order too (with pairs it would cull). A pair outside the outer list lies
  // beyond margin + outer skin - motion, so beyond node_sep (the caller bounds those).
  void run_outer(const std::vector<std::pair<uint32_t, uint32_t>>& list, const std::vector<float>& gaps, double motion) {
    Listed l;
    for (size_t c = 0; c < list.size(); ++c)
      if (listed_within(list[c], gaps[c], motion, node_sep, l))
        record_pair(list[c].first, l.ta, l.lo_a, l.hi_a, list[c].second, l.tb, l.lo_b, l.hi_b);
  }

  void run() {
    constexpr int kStack = 512;  // depth <= 64 per tree: the stack grows by at most three per level of either
    uint32_t stack[kStack][2];
    int top = 0;
    stack[top][0] = 0, stack[top][1] = 0, ++top;
    while (top > 0) {
      --top;
      const uint32_t ia = stack[top][0], ib = stack[top][1];
      if (!overlap(ia, ib)) continue;
      const BvhNode &na = a.nodes[ia], &nb = b.nodes[ib];
      if (na.leaf() && nb.leaf()) {
        if (leaf_pair(ia, ib)) return;
        continue;
      }
      // Two inner nodes: descend both at once. Most pairs of a deep contact overlap, and the
      // four grandchild pairs then cost four tests instead of six (measured: node tests -8% to
      // -48%, peg_in_hole query -45%); splitting only the larger of very unequal nodes lost.
      if (!na.leaf() && !nb.leaf()) {
        for (int c = 1; c >= 0; --c)
          for (int e = 1; e >= 0; --e) {
            if (na.child[c] == kInvalidNode || nb.child[e] == kInvalidNode) continue;
            if (top >= kStack) throw InputError("collide: BVH deeper than the traversal stack");  // unreachable for maxDepth 64
            stack[top][0] = na.child[c], stack[top][1] = nb.child[e], ++top;
          }
        continue;
      }
      const bool split_a = nb.leaf();
      for (int c = 1; c >= 0; --c) {
        const uint32_t child = split_a ? na.child[c] : nb.child[c];
        if (child == kInvalidNode) continue;
        if (top >= kStack) throw InputError("collide: BVH deeper than the traversal stack");  // unreachable for maxDepth 64
        stack[top][0] = split_a ? child : ia, stack[top][1] = split_a ? ib : child, ++top;
      }
    }
  }
};

// A new list for the cache (its skin just set by use_cache) from this query. It is cut from the
// outer list while B has moved less than the outer skin less this list's since; else a traversal
// makes a new outer list first and the list is cut from that. A pair too fast for an outer list to
// outlast two of its lists (skin above half the outer skin), or whose outer list was too long to
// keep (over kMaxCachedCandidates: not tried again for the pair), makes its list by a traversal of
// its own; skin 0 (moving fast): the plain query, and no list.
void make_list(Query& q, CandidateCache& cache, double reach_b, QueryStats& stats) {
  const MeshBvh &a = q.a, &b = q.b;
  const double margin = q.o.margin, sep = q.sep;
  if (cache.skin <= 0) {
    q.run();
    return;
  }
  const bool same_pair = cache.outer_a == &a && cache.outer_b == &b && cache.outer_margin == margin;
  const bool outer_here = same_pair && cache.outer_skin > 0;
  const bool overflowed = same_pair && cache.outer_skin < 0;  // this pair's last one was too long to keep
  double outer_motion =
      outer_here ? detail::motion_bound(reach_b, cache.outer_rotation, cache.outer_translation, q.f.rotation, q.f.translation) : 0.0;
  const double outer_skin = detail::outer_skin_for(std::min(a.length_scale, b.length_scale));
  if (outer_here && outer_motion + cache.skin <= cache.outer_skin) {
    stats.from_candidate_cache = true;  // no traversal
  } else if (cache.skin > 0.5 * outer_skin || overflowed) {
    // Too fast for one, or its outer list would be dropped again: a traversal per list.
    if (!overflowed) cache.outer_skin = 0;
    cache.outer.clear(), cache.outer_gaps.clear();
  } else {
    cache.outer.clear(), cache.outer_gaps.clear();
    cache.outer_a = &a, cache.outer_b = &b, cache.outer_margin = margin;
    cache.outer_skin = outer_skin;
    cache.outer_rotation = q.f.rotation, cache.outer_translation = q.f.translation;
    q.node_sep = sep + cache.outer_skin;
    q.record = &cache.outer, q.record_gaps = &cache.outer_gaps, q.defer_exact = true;
    q.run();
    outer_motion = 0;
    if (cache.outer.size() > detail::kMaxCachedCandidates) cache.outer_skin = -1, cache.outer.clear(), cache.outer_gaps.clear();
  }
  q.node_sep = sep + cache.skin;
  q.record = &cache.candidates, q.record_gaps = &cache.gaps, q.defer_exact = false;
  if (cache.outer_skin > 0) {
    q.bound(margin + cache.outer_skin - outer_motion);  // the pairs outside the outer list
    q.run_outer(cache.outer, cache.outer_gaps, outer_motion);
  } else {
    q.run();  // no outer list (too fast, or too long to keep): the list from a traversal of its own
  }
}

struct MeshQueryScratch {
  std::vector<IntersectPair> pairs;
  std::vector<uint32_t> certified;
  std::vector<NearPair> near;
  std::vector<ContactCandidate> cands;
  VertexCache b_in_a;
  SlabFrame slabs_a, slabs_b;
};

}  // namespace

int collide(const MeshBvh& a, const Pose& pose_a, const MeshBvh& b, const Pose& pose_b, const CollideOptions& o,
            CollideResult& out, CandidateCache* cache, ContactMemory* memory) {
  detail::clear_result(out);
  detail::check_options(o, "collide");
  const RelativePose f = detail::relative_pose(pose_a, pose_b, "collide(mesh, mesh)");
  const BvhNode& root_b = b.nodes[0];
  const double reach_b = glm::length(glm::dvec3(root_b.center)) + double(root_b.radius);  // |x| <= |c| + r over B's points
  if (detail::persisted_contacts(memory, o, pose_a, f, reach_b, std::min(a.length_scale, b.length_scale), out, &a, &b))
    return static_cast<int>(out.contacts.size());
  if (cache && !o.boolean_only && cache->apart && cache->a == &a && cache->b == &b) {
    // Apart by more than the margin plus the motion since the certificate: no contact (a NaN
    // motion fails the comparison; relative_pose has refused NaN poses already).
    const double motion = detail::motion_bound(reach_b, cache->apart_rotation, cache->apart_translation, f.rotation, f.translation);
    const double left = cache->apart_separation - motion;
    if (left > o.margin * (1 + 1e-12) + 1e-12 * cache->apart_separation) {
      out.separation = left;
      out.stats.from_candidate_cache = true;
      if (memory) memory->count = 0;
      return 0;
    }
  }
  // Scratch per thread (queries run concurrently, each on its own thread's): no heap traffic
  // once the vectors have grown.
  MeshQueryScratch& scratch = detail::thread_scratch<MeshQueryScratch>();
  std::vector<IntersectPair>& pairs = scratch.pairs;
  std::vector<NearPair>& near = scratch.near;
  std::vector<ContactCandidate>& cands = scratch.cands;
  VertexCache& b_in_a = scratch.b_in_a;
  pairs.clear(), near.clear(), cands.clear();
  b_in_a.clear(b.vertices.size());
  SlabFrame &slabs_a = scratch.slabs_a, &slabs_b = scratch.slabs_b;
  slabs_a.set(a, glm::transpose(f.rotation));
  slabs_b.set(b, f.rotation);
  glm::mat3 abs_r;
  for (int c = 0; c < 3; ++c)
    for (int r = 0; r < 3; ++r) abs_r[c][r] = float(std::abs(f.rotation[c][r]));
  const double sep = o.margin + a.cull_slop + b.cull_slop;
  Query q{a, b, f, glm::transpose(f.rotation), sep, sep, nullptr, nullptr, o, out.stats, pairs, near, slabs_a, slabs_b, abs_r, glm::mat3(f.rotation), glm::vec3(f.translation), b_in_a};
  q.track = !o.boolean_only;
  q.slop = a.cull_slop + b.cull_slop;
  scratch.certified.clear();
  q.certified = &scratch.certified;
  // Every point a certificate reads lies within this of A's origin (B's within |t| + reach_b),
  // and rounds by far less than a millionth of a millionth of it.
  const BvhNode& root_a = a.nodes[0];
  q.certificate_slack = 1e-12 * (glm::length(glm::dvec3(root_a.center)) + double(root_a.radius) + glm::length(f.translation) + reach_b);
  bool lasting_list = false;  // from a list that lasts kLastingQueries at the pair's pace
  double list_motion = 0;     // from a list: the motion since it was made
  if (cache && !o.boolean_only) {
    const detail::CacheUse use =
        detail::use_cache(*cache, cache->a == &a && cache->b == &b && cache->margin == o.margin, reach_b,
                          std::min(a.length_scale, b.length_scale), f.rotation, f.translation);
    if (use.from_list) {
      // Separation: pairs outside the list were farther than margin + skin when it was made
      // (the float slop is inside sep), so now farther than margin + skin - motion; the
      // candidates bound themselves. A separated pair near contact so keeps its certificate.
      q.bound(o.margin + cache->skin - use.motion);
      lasting_list = use.lasting, list_motion = use.motion;
      out.stats.from_candidate_cache = true;
      q.certify_pairs = cache->last_tracked;
      q.run_candidates(cache->candidates, cache->gaps, cache->measured, use.motion, use.step, use.lasting);
    } else {
      cache->a = &a, cache->b = &b, cache->margin = o.margin;
      make_list(q, *cache, reach_b, out.stats);
      detail::list_made(*cache);
    }
  } else {
    q.run();
  }
  // The intersecting pairs into the result (again where a failed certificate dropped one below).
  auto report_pairs = [&] {
    out.intersect = !pairs.empty();
    out.pairs.clear();
    if (o.want_pairs)
      for (const auto& p : pairs) out.pairs.push_back({static_cast<int32_t>(p.ta), static_cast<int32_t>(p.tb)});
  };
  report_pairs();
  if (o.boolean_only) {
    if (memory) memory->count = 0;
    return 0;
  }
  const double size = std::min(a.length_scale, b.length_scale);
  uint64_t pair_set = memory && o.track > 0 && !pairs.empty() ? detail::pair_set_fingerprint(pairs) : 0;
  if (!pairs.empty() && detail::tracked_contacts(a, b, f, pose_a, o, pair_set, reach_b, size, memory, out)) {
    // The remembered contacts, measured again: no contact generation.
  } else if (!pairs.empty()) {
    if (!scratch.certified.empty() && q.refresh_certified()) {  // a certificate failed: the exact tests' answer instead
      if (pair_set != 0) pair_set = detail::pair_set_fingerprint(pairs);
      report_pairs();
    }
    detail::penetration_candidates(a, b, f, pairs, cands, memory);
  } else {
    for (const auto& p : near) {
      ContactCandidate c;
      const glm::dvec3 d = p.pb - p.pa;
      const double len = glm::length(d);
      c.contact.normal = len > 0 ? d / len : a.triangle_normals[p.ta];  // len > 0 guards
      c.contact.pos = (p.pa + p.pb) * 0.5;
      c.contact.dist = p.dist;
      c.contact.tri_a = static_cast<int32_t>(p.ta), c.contact.tri_b = static_cast<int32_t>(p.tb);
      cands.push_back(c);  // one patch: the reduction spreads them
    }
  }
  if (!out.stats.tracked) {
    detail::finish_contacts(cands, pose_a, o, 1e-6 * std::max(a.length_scale, b.length_scale), out, f, size, memory);
    if (memory) {  // tracking may follow generated penetration contacts only
      memory->generated = o.track > 0 && !pairs.empty() && memory->count > 0;
      memory->pair_set = pair_set, memory->generated_rotation = f.rotation, memory->generated_translation = f.translation;
    }
  }
  // Less the double rounding of the triangle-level bounds.
  if (out.contacts.empty() && pairs.empty()) out.separation = std::max(0.0, q.gap - 1e-12 * (a.length_scale + b.length_scale));
  if (cache && !o.boolean_only) {
    cache->apart = out.separation > o.margin;  // a certificate from this query, or none
    cache->last_tracked = out.stats.tracked;
    cache->apart_separation = out.separation, cache->apart_rotation = f.rotation, cache->apart_translation = f.translation;
    // A slow pair apart (its list lasts kLastingQueries at its pace) whose list is old (it has
    // moved over half the skin since) and whose proof came out under a quarter of the skin makes
    // a new list when this certificate runs out: the list's bounds are its pairs' gaps when
    // listed less all the motion since, so they prove less and less (measured: peg_in_hole's
    // peg, hovering micrometres off the wall, re-proved a 2 um separation from an 800-test list
    // every ~5 steps: 18.6 -> 8.2 us a step). A faster pair's new list would soon be as old: a
    // ball drifting over the ring (SeparationFromTheListIsALowerBound) did 17-30% more tests with
    // the rule. The answers are the same either way.
    if (cache->apart && lasting_list && list_motion > 0.5 * cache->skin && out.separation < 0.25 * cache->skin) cache->valid = false;
  }
  return static_cast<int>(out.contacts.size());
}

}  // namespace kcbp
