// Mesh against a primitive: the primitive's bounding sphere descends A's BVH (sphere test, then
// the node's k slabs); each triangle near enough gives the point of least signed distance to
// the primitive, plus the primitive's own extreme features (box corners, capsule end spheres,
// cylinder rim points deepest below the triangle's plane) where they project onto the triangle,
// so that a box or a cylinder lying on a few large triangles still gets contacts across its face.
#include <algorithm>
#include <cmath>

#include <glm/geometric.hpp>

#include "coherence.h"
#include "collide_internal.h"
#include "kcbp/primitive_sdf.h"
#include "thread_scratch.h"

namespace kcbp {
namespace {

using glm::dvec3;

bool projects_inside(const dvec3& p, const Tri& t, const dvec3& n) {
  for (int i = 0; i < 3; ++i)
    if (glm::dot(glm::cross(t.v[(i + 1) % 3] - t.v[i], p - t.v[i]), n) < 0) return false;
  return true;
}

// A feature point f of the primitive inflated by radius r (primitive frame), against triangle t
// with unit normal n: a candidate when it lies over the triangle and within the margin.
void feature_candidate(const dvec3& f, double r, const Tri& t, const dvec3& n, double margin, double limit,
                       int32_t tri, std::vector<Contact>& out) {
  const double h = glm::dot(n, f - t.v[0]);
  const dvec3 q = f - n * h;
  const double dist = h - r;
  if (dist > margin || dist < -limit || !projects_inside(q, t, n)) return;
  Contact c;
  c.pos = q + n * (0.5 * dist);
  c.normal = n;
  c.dist = dist;
  c.tri_a = tri;
  out.push_back(c);
}

// Separating-axis culls of the primitive's exact support (support_extent) against a node's
// box and k slabs, and against one triangle; everything the query needs per axis is computed
// once per query. Culls only what is farther apart than `sep` (the margin, scaled for the
// ellipsoid's estimate, plus the float slop; plus the skin when making a CandidateCache), so the
// triangles that reach the exact work are the same as without them.
struct PrimitiveCull {
  const Primitive& prim;
  glm::dmat3 rt;       // A's directions into the primitive's frame
  dvec3 center;        // primitive origin, A frame
  dvec3 axis[3];       // primitive axes, A frame
  dvec3 half;          // primitive half extents along its axes
  dvec3 mesh_half;     // primitive support along A's x, y, z
  int k;
  double low[1024];    // (k <= 1024) the primitive's min along A's normal j: n_j . center - h(n_j)

  PrimitiveCull(const MeshBvh& a, const Primitive& p, const detail::RelativePose& f)
      : prim(p), rt(glm::transpose(f.rotation)), center(f.translation), half(half_extents(p)), k(a.k()) {
    for (int i = 0; i < 3; ++i) axis[i] = f.rotation[i], mesh_half[i] = support_extent(p, rt[i]);
    for (int j = 0; j < k; ++j) low[j] = glm::dot(a.normals[j], center) - support_extent(p, rt * a.normals[j]);
  }

  bool separates(const BvhNode& n, const float* off, double sep) const {
    const dvec3 c(n.center), e(n.half), d = c - center;
    for (int i = 0; i < 3; ++i)  // A's axes: the node's box against the primitive's interval
      if (std::abs(d[i]) > e[i] + mesh_half[i] + sep) return true;
    // The primitive's axes; a sphere has none of its own (measured: skipping them there saves
    // 13% of ball_bowl's query and culls the same nodes).
    if (prim.type != PrimitiveType::kSphere)
      for (int i = 0; i < 3; ++i)
        if (std::abs(glm::dot(axis[i], d)) > half[i] + glm::dot(glm::abs(axis[i]), e) + sep) return true;
    double worst = -INFINITY;  // A's k normals: the primitive's lowest point above the node's slab
    for (int j = 0; j < k; ++j) worst = std::max(worst, low[j] - double(off[j]));
    return worst > sep;
  }

  // Triangle tp and its unit normal nt, both in the primitive's frame: the primitive's box axes,
  // then the triangle's plane against the primitive's support (it is symmetric about its origin).
  bool separates(const Tri& tp, const dvec3& nt, double sep) const {
    for (int i = 0; i < 3; ++i) {
      const double lo = std::min({tp.v[0][i], tp.v[1][i], tp.v[2][i]}), hi = std::max({tp.v[0][i], tp.v[1][i], tp.v[2][i]});
      if (lo > half[i] + sep || hi < -half[i] - sep) return true;
    }
    return std::abs(glm::dot(nt, tp.v[0])) > support_extent(prim, nt) + sep;
  }
};

struct PrimitiveQueryScratch {
  std::vector<Contact> found, found_in_a;
  std::vector<ContactCandidate> cands;
};

}  // namespace

int collide(const MeshBvh& a, const Pose& pose_a, const Primitive& prim, const Pose& pose_b,
            const CollideOptions& o, CollideResult& out, CandidateCache* cache, ContactMemory* memory) {
  detail::clear_result(out);
  detail::check_options(o, "collide");
  check_primitive(prim);
  const detail::RelativePose f = detail::relative_pose(pose_a, pose_b, "collide(mesh, primitive)");
  const double radius = bounding_radius(prim), sep = o.margin + a.cull_slop;
  if (detail::persisted_contacts(memory, o, pose_a, f, radius, std::min(a.length_scale, 2 * radius), out))
    return static_cast<int>(out.contacts.size());
  const dvec3 center = f.translation;  // the primitive's origin in A's frame
  const PrimitiveCull cull(a, prim, f);
  const double cull_sep = o.margin * sdf_distance_ratio(prim) + a.cull_slop;

  // Scratch per thread (queries run concurrently): no heap traffic once grown.
  PrimitiveQueryScratch& scratch = detail::thread_scratch<PrimitiveQueryScratch>();
  std::vector<Contact>& found = scratch.found;            // primitive frame
  std::vector<Contact>& found_in_a = scratch.found_in_a;  // A's frame (the sphere's contacts)
  std::vector<ContactCandidate>& cands = scratch.cands;
  found.clear(), found_in_a.clear(), cands.clear();
  const bool sphere = prim.type == PrimitiveType::kSphere;
  // Node tests at cull distances (sphere, slabs): the query's, or enlarged by a skin.
  auto node_passes = [&](uint32_t i, double sphere_sep, double slab_sep) {
    const BvhNode& n = a.nodes[i];
    ++out.stats.node_tests;
    const dvec3 d = dvec3(n.center) - center;
    const double rr = double(n.radius) + radius + sphere_sep;
    if (glm::dot(d, d) > rr * rr) return false;
    return o.node_test == NodeTest::kSphere || !cull.separates(n, a.node_offsets(i), slab_sep);
  };
  // A triangle touching or inside the primitive; true when a boolean query may stop.
  auto touches = [&](uint32_t tid) {
    out.intersect = true;
    if (o.want_pairs) out.pairs.push_back({static_cast<int32_t>(tid), -1});
    return o.boolean_only;
  };
  // A leaf's triangles; true when a boolean query may stop. For a sphere, `gap` (when given) gets
  // a lower bound on the distance from the sphere to each of the leaf's triangles (exact where the
  // closest point was computed; never lowered by a zero-area triangle, which never touches).
  auto leaf = [&](const BvhNode& n, double* gap = nullptr) {
    for (uint32_t j = n.first; j < n.first + n.count; ++j) {
      const uint32_t tid = a.leaf_triangles[j];
      const dvec3 nt_a = a.triangle_normals[tid];
      if (nt_a == dvec3(0.0)) continue;  // zero area: never in contact
      ++out.stats.triangle_tests;
      const Tri ta = detail::triangle(a, tid);
      if (sphere) {
        // Rotation-invariant, so in A's frame: the triangle's point nearest the centre decides
        // (measured: a third of ball_bowl's query went to the general path's frame change,
        // culls and SDF minimisation, which end at this same point for a sphere).
        const double plane = std::abs(glm::dot(nt_a, center - ta.v[0]));
        if (plane > radius + o.margin) {  // the plane alone is too far
          if (gap) *gap = std::min(*gap, plane - radius);
          continue;
        }
        const dvec3 c = closest_on_triangle(center, ta), v = center - c;
        const double len = glm::length(v), dist = len - radius;
        if (gap) *gap = std::min(*gap, dist);
        if (dist > o.margin) continue;
        if (dist <= 0 && touches(tid)) return true;
        Contact ct;
        ct.normal = len > 0 ? v / len : nt_a;  // centre on the triangle: out of A's face; len > 0 guards
        ct.pos = c + ct.normal * (0.5 * dist);
        ct.dist = dist;
        ct.tri_a = static_cast<int32_t>(tid);
        found_in_a.push_back(ct);
        continue;
      }
      // Work in the primitive's frame, where its sizes apply.
      Tri tp;
      for (int v = 0; v < 3; ++v) tp.v[v] = f.apply_inverse(ta.v[v]);
      const dvec3 nt = cull.rt * nt_a;
      if (cull.separates(tp, nt, cull_sep)) continue;
      const dvec3 c = closest_on_triangle(center, ta);
      if (glm::length(c - center) > radius + o.margin) continue;
      dvec3 x;
      const double dist = min_sdf_on_triangle(prim, tp, x);
      if (dist > o.margin) continue;
      if (dist <= 0 && touches(tid)) return true;
      dvec3 g;
      primitive_sdf(prim, x, &g);
      Contact ct;
      ct.normal = -g;                  // B moves along -grad to leave x: from A to B
      ct.pos = x - g * (0.5 * dist);  // midway between x and the primitive's surface point x - g dist
      ct.dist = dist;
      ct.tri_a = static_cast<int32_t>(tid);
      found.push_back(ct);
      const double limit = radius;  // deeper than the primitive's size: the feature is through the wall
      const dvec3& s = prim.size;
      switch (prim.type) {
        case PrimitiveType::kBox:
          for (int k = 0; k < 8; ++k)
            feature_candidate({k & 1 ? s.x : -s.x, k & 2 ? s.y : -s.y, k & 4 ? s.z : -s.z}, 0, tp, nt, o.margin, limit,
                              static_cast<int32_t>(tid), found);
          break;
        case PrimitiveType::kCapsule:
          for (double z : {-s.y, s.y}) feature_candidate({0, 0, z}, s.x, tp, nt, o.margin, limit, static_cast<int32_t>(tid), found);
          break;
        case PrimitiveType::kCylinder: {
          // On each cap circle the rim point deepest along -nt and three more at right angles,
          // so that a cylinder standing on its cap gets a spread of contacts too.
          const dvec3 lateral(-nt.x, -nt.y, 0);
          const double l = glm::length(lateral);
          const dvec3 u = l > 1e-12 ? lateral / l : dvec3(1, 0, 0);  // l > 0 guards; face-on: every rim point ties
          const dvec3 w(-u.y, u.x, 0);
          for (double z : {-s.y, s.y})
            for (const dvec3& e : {u, w, -u, -w})
              feature_candidate(e * s.x + dvec3(0, 0, z), 0, tp, nt, o.margin, limit, static_cast<int32_t>(tid), found);
          break;
        }
        default: break;
      }
    }
    return false;
  };
  // Returns true when a boolean query may stop.
  // With `record`, the leaves reached are listed (and for a sphere, each one's gap in `record_gaps`).
  auto traverse = [&](double skin, std::vector<std::pair<uint32_t, uint32_t>>* record, std::vector<float>* record_gaps) {
    uint32_t stack[130];  // depth <= 64
    int top = 0;
    stack[top++] = 0;
    while (top > 0) {
      const uint32_t i = stack[--top];
      if (!node_passes(i, sep + skin, cull_sep + skin)) continue;
      const BvhNode& n = a.nodes[i];
      if (!n.leaf()) {
        for (uint32_t c : n.child)
          if (c != kInvalidNode && top < 130) stack[top++] = c;
        continue;
      }
      if (record) record->push_back({i, 0});
      if (record && sphere) {
        double gap = INFINITY;
        leaf(n, &gap);  // lists are made by full queries only: nothing stops early
        record_gaps->push_back(std::nextafter(float(gap), -INFINITY));  // rounded down: still a lower bound
        continue;
      }
      if (leaf(n)) return true;
    }
    return false;
  };
  if (cache && !o.boolean_only) {
    cache->apart = false;  // a certificate of a pair apart is for mesh pairs only
    const detail::CacheUse use = detail::use_cache(*cache,
                                                   cache->a == &a && cache->b == nullptr && cache->margin == o.margin &&
                                                       cache->primitive.type == prim.type && cache->primitive.size == prim.size,
                                                   radius, std::min(a.length_scale, 2 * radius), f.rotation, f.translation);
    if (use.from_list) {
      out.stats.from_candidate_cache = true;
      // A sphere's listed leaves go straight to their triangles, whose own plane and closest-point
      // tests reject what the node test would have (it is conservative: a leaf it culls holds no
      // triangle within the margin of the sphere, whose distance is exact), so the answer is the
      // same; the node tests cost more than they saved on a resting sphere's few leaves. And a
      // leaf whose triangles were all farther than sep when listed, by more than the sphere has
      // moved since, holds none within the margin now: skipped (the ball resting in ball_bowl's
      // bowl lists 91 leaves, 285 triangles, and now tests 73 of them).
      for (size_t c = 0; c < cache->candidates.size(); ++c) {
        if (sphere && double(cache->gaps[c]) - use.motion > sep) continue;
        if (sphere || node_passes(cache->candidates[c].first, sep, cull_sep)) leaf(a.nodes[cache->candidates[c].first]);
      }
    } else {
      cache->a = &a, cache->b = nullptr, cache->margin = o.margin, cache->primitive = prim;
      if (cache->skin > 0) traverse(cache->skin, &cache->candidates, &cache->gaps);
      else traverse(0.0, nullptr, nullptr);  // moving fast: plain, no list
      detail::list_made(*cache);
    }
  } else if (traverse(0.0, nullptr, nullptr)) {
    if (memory) memory->count = 0;
    return 0;
  }
  if (o.boolean_only) {
    if (memory) memory->count = 0;
    return 0;
  }
  for (const Contact& c : found) {
    ContactCandidate cc;
    cc.contact = c;
    cc.contact.pos = f.apply(c.pos);
    cc.contact.normal = f.rotation * c.normal;
    if (cc.contact.dist <= 0) out.intersect = true;
    cands.push_back(cc);
  }
  for (const Contact& c : found_in_a) {
    ContactCandidate cc;
    cc.contact = c;
    cands.push_back(cc);
  }
  detail::finish_contacts(cands, pose_a, o, 1e-6 * std::max(a.length_scale, radius), out, f, std::min(a.length_scale, 2 * radius),
                          memory);
  return static_cast<int>(out.contacts.size());
}

}  // namespace kcbp
