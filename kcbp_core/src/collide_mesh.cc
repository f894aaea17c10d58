// Mesh against mesh: simultaneous descent of the two BVHs in A's frame, node pairs culled by
// bounding spheres, then each node's sphere against the other's k slabs, then GJK between the
// two k-CBPs; leaf pairs by exact triangle-triangle tests.
#include <algorithm>
#include <cmath>

#include <glm/geometric.hpp>

#include "collide_internal.h"
#include "kcbp/error.h"
#include "kcbp/gjk.h"

namespace kcbp {
namespace {

using detail::IntersectPair;
using detail::NearPair;
using detail::RelativePose;

struct Query {
  const MeshBvh& a;
  const MeshBvh& b;
  RelativePose f;
  glm::dmat3 rt;          // f.rotation transposed: A directions into B's frame
  double sep;             // cull a node pair only when provably farther apart than this
  const CollideOptions& o;
  QueryStats& stats;
  std::vector<IntersectPair>& pairs;
  std::vector<NearPair>& near;

  // Sphere of node `n` of mesh m against the slabs of node `node` of mesh `slabs`; centre in
  // `slabs`' frame. True when some slab separates them by more than sep.
  static bool slab_separates(const MeshBvh& slabs, uint32_t node, const glm::vec3& c, float r, float sep) {
    const float* off = slabs.node_offsets(node);
    const glm::vec3* nf = slabs.normals_f.data();
    float worst = -INFINITY;
    for (int j = 0, k = slabs.k(); j < k; ++j) worst = std::max(worst, glm::dot(nf[j], c) - off[j]);
    return worst - r > sep;
  }

  bool overlap(uint32_t ia, uint32_t ib) {
    ++stats.node_tests;
    const BvhNode &na = a.nodes[ia], &nb = b.nodes[ib];
    const glm::dvec3 ca(na.center), cb = f.apply(glm::dvec3(nb.center));
    const glm::dvec3 d = ca - cb;
    const double rr = double(na.radius) + nb.radius + sep;
    if (glm::dot(d, d) > rr * rr) return false;
    if (o.node_test == NodeTest::kSphere) return true;
    if (slab_separates(a, ia, glm::vec3(cb), nb.radius, float(sep))) return false;
    if (slab_separates(b, ib, glm::vec3(f.apply_inverse(ca)), na.radius, float(sep))) return false;
    if (o.node_test == NodeTest::kSlabs || na.vert_count == 0 || nb.vert_count == 0) return true;
    ++stats.gjk_calls;
    PointsSupport sa{&a.node_vertices[na.vert_first], na.vert_count};
    Transformed<PointsSupport> sb{{&b.node_vertices[nb.vert_first], nb.vert_count}, f.rotation, f.translation};
    GjkInput in;
    in.initial_direction = d;
    in.separation = sep;
    in.tolerance = 1e-3 * sep;  // sep > 0 (it includes the cull slop)
    return gjk(sa, sb, in).status != GjkStatus::kSeparated;
  }

  // Returns true when the query may stop (boolean and a pair was found).
  bool leaf_pair(uint32_t ia, uint32_t ib) {
    const BvhNode &na = a.nodes[ia], &nb = b.nodes[ib];
    Tri tb[RTC_MAX_LEAF];
    for (uint32_t j = 0; j < nb.count; ++j) tb[j] = detail::triangle(b, b.leaf_triangles[nb.first + j], f);
    for (uint32_t i = 0; i < na.count; ++i) {
      const uint32_t ta_id = a.leaf_triangles[na.first + i];
      const Tri ta = detail::triangle(a, ta_id);
      for (uint32_t j = 0; j < nb.count; ++j) {
        ++stats.triangle_tests;
        const uint32_t tb_id = b.leaf_triangles[nb.first + j];
        TriTriOutput seg;
        if (tri_tri_intersect(ta, tb[j], &seg)) {
          pairs.push_back({ta_id, tb_id, seg.p, seg.q});
          if (o.boolean_only) return true;
          continue;
        }
        if (o.margin > 0 && pairs.empty()) near_pair(ta_id, ta, tb_id, tb[j]);
      }
    }
    return false;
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
    if (d2 <= o.margin * o.margin) near.push_back({ta_id, tb_id, pa, pb, std::sqrt(d2)});
  }

  static constexpr uint32_t RTC_MAX_LEAF = 32;  // Embree's cap on primitives per leaf

  void run() {
    constexpr int kStack = 256;  // depth <= 64 per tree: the stack grows by at most one per level of either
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
      const bool split_a = nb.leaf() || (!na.leaf() && na.radius >= nb.radius);
      for (int c = 1; c >= 0; --c) {
        const uint32_t child = split_a ? na.child[c] : nb.child[c];
        if (child == kInvalidNode) continue;
        if (top >= kStack) throw InputError("collide: BVH deeper than the traversal stack");  // unreachable for maxDepth 64
        stack[top][0] = split_a ? child : ia, stack[top][1] = split_a ? ib : child, ++top;
      }
    }
  }
};

void check_options(const CollideOptions& o) {
  if (!(o.margin >= 0) || !std::isfinite(o.margin)) throw InputError("collide: margin must be finite and >= 0, got " + std::to_string(o.margin));
  if (o.max_contacts < 1) throw InputError("collide: max_contacts must be >= 1, got " + std::to_string(o.max_contacts));
}

}  // namespace

int collide(const MeshBvh& a, const Pose& pose_a, const MeshBvh& b, const Pose& pose_b, const CollideOptions& o,
            CollideResult& out) {
  out.intersect = false;
  out.contacts.clear();
  out.pairs.clear();
  out.stats = QueryStats{};
  check_options(o);
  const RelativePose f = detail::relative_pose(pose_a, pose_b, "collide(mesh, mesh)");
  std::vector<IntersectPair> pairs;
  std::vector<NearPair> near;
  Query q{a, b, f, glm::transpose(f.rotation), o.margin + a.cull_slop + b.cull_slop, o, out.stats, pairs, near};
  q.run();
  out.intersect = !pairs.empty();
  if (o.want_pairs)
    for (const auto& p : pairs) out.pairs.push_back({static_cast<int32_t>(p.ta), static_cast<int32_t>(p.tb)});
  if (o.boolean_only) return 0;
  std::vector<ContactCandidate> cands;
  if (!pairs.empty()) {
    detail::penetration_candidates(a, b, f, pairs, cands);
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
  detail::finish_contacts(cands, pose_a, o, 1e-6 * std::max(a.length_scale, b.length_scale), out);
  return static_cast<int>(out.contacts.size());
}

}  // namespace kcbp
