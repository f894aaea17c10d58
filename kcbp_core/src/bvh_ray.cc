// Ray casts on a MeshBvh: node boxes, then triangles; from the root, or up from a leaf near the hit.
#include <algorithm>
#include <cmath>

#include <glm/geometric.hpp>

#include "collide_internal.h"
#include "kcbp/error.h"

namespace kcbp::detail {
namespace {

// The ray's parameter interval inside node i, clipped to [0, t_max]; false when empty.
// *out_entry gets where the ray enters it. The node's box only: its bounding sphere first (a
// square root a node) culled nothing the box did not and cost 6% of bowl_stack's step at rest;
// nor its k-CBP slabs, which cost k multiply-adds a node where the box costs three, and culled
// too few more nodes to pay (measured: without the slab test the ball_torus step took 7% less
// time and bowl_stack's 6% less, deep overlaps 2-5% less, the same hits).
bool ray_node(const MeshBvh& m, uint32_t i, const glm::dvec3& o, const glm::dvec3& d, const glm::dvec3& inv_d,
              double t_max, double* out_entry) {
  const BvhNode& n = m.nodes[i];
  const glm::dvec3 oc = o - glm::dvec3(n.center);
  double lo = 0.0, hi = t_max;
  // Three slabs (half extents include the cull slop): a ray that misses the box misses every
  // triangle below.
  for (int a = 0; a < 3; ++a) {
    const double e = n.half[a];
    if (d[a] == 0) {
      if (std::abs(oc[a]) > e) return false;
      continue;
    }
    double t0 = (-e - oc[a]) * inv_d[a], t1 = (e - oc[a]) * inv_d[a];  // e holds the slop that covers the rounding
    if (t0 > t1) std::swap(t0, t1);
    lo = std::max(lo, t0), hi = std::min(hi, t1);
    if (lo > hi) return false;
  }
  *out_entry = lo;
  return true;
}

}  // namespace

namespace {

// The nearest hit below `root` (its box already passed), nearest child first, each pending node
// with its entry parameter: once a hit shortens the ray, farther nodes pop and drop without a
// test (measured: most of a ray's node tests went to subtrees behind the first hit; the contact
// rays start next to it). `best`, `limit` and `*out_triangle` carry over between calls.
void ray_subtree(const MeshBvh& m, uint32_t root, double root_entry, const glm::dvec3& o, const glm::dvec3& d,
                 const glm::dvec3& inv_d, double& best, double& limit, int32_t* out_triangle) {
  struct Pending { uint32_t node; double entry; };
  Pending stack[130];  // depth <= 64 (build's maxDepth): at most one pending sibling per level
  int top = 0;
  stack[top++] = {root, root_entry};
  double entry = 0;
  while (top > 0) {
    const Pending p = stack[--top];
    if (p.entry > limit) continue;
    const BvhNode& n = m.nodes[p.node];
    if (n.leaf()) {
      for (uint32_t j = n.first; j < n.first + n.count; ++j) {
        const double t = ray_triangle(o, d, limit, triangle(m, m.leaf_triangles[j]));
        if (t >= 0 && (best < 0 || t < best)) {
          best = t, limit = t;
          if (out_triangle) *out_triangle = static_cast<int32_t>(m.leaf_triangles[j]);
        }
      }
      continue;
    }
    Pending hit[2];
    int nhit = 0;
    for (uint32_t c : n.child)
      if (c != kInvalidNode && ray_node(m, c, o, d, inv_d, limit, &entry)) hit[nhit++] = {c, entry};
    if (nhit == 2 && hit[0].entry < hit[1].entry) std::swap(hit[0], hit[1]);  // the nearer pops first
    for (int c = 0; c < nhit; ++c) {
      if (top >= 130) throw InputError("ray_cast: BVH deeper than the traversal stack");  // unreachable for maxDepth 64
      stack[top++] = hit[c];
    }
  }
}

}  // namespace

double ray_cast(const MeshBvh& m, const glm::dvec3& o, const glm::dvec3& d, double t_max, int32_t* out_triangle,
                int32_t near_triangle) {
  glm::dvec3 inv_d(0.0);
  for (int a = 0; a < 3; ++a) inv_d[a] = d[a] != 0 ? 1.0 / d[a] : 0.0;  // d != 0 guards
  double best = -1, limit = t_max, entry = 0;
  const uint32_t start = near_triangle >= 0 && size_t(near_triangle) < m.leaf_of_triangle.size() && m.parent.size() == m.nodes.size()
                             ? m.leaf_of_triangle[near_triangle]
                             : kInvalidNode;
  if (start == kInvalidNode) {
    if (ray_node(m, 0, o, d, inv_d, limit, &entry)) ray_subtree(m, 0, entry, o, d, inv_d, best, limit, out_triangle);
    return best;
  }
  // From the leaf of a triangle near the hit, then up: at each ancestor the sibling subtree not
  // yet searched. The leaf and those siblings cover the tree once, so the nearest hit is the
  // same as from the root, but once the leaf has given a hit most siblings drop at their box.
  // Measured on the contact rays at rest (node tests a ray, from the root / from the hint):
  // bowl_stack 32.6 / 23.3, ball_torus 25.7 / 19.3, nut_bolt 48.4 / 33.7.
  if (ray_node(m, start, o, d, inv_d, limit, &entry)) ray_subtree(m, start, entry, o, d, inv_d, best, limit, out_triangle);
  for (uint32_t node = start; m.parent[node] != kInvalidNode; node = m.parent[node]) {
    const BvhNode& p = m.nodes[m.parent[node]];
    const uint32_t sibling = p.child[0] == node ? p.child[1] : p.child[0];
    if (sibling != kInvalidNode && ray_node(m, sibling, o, d, inv_d, limit, &entry))
      ray_subtree(m, sibling, entry, o, d, inv_d, best, limit, out_triangle);
  }
  return best;
}

}  // namespace kcbp::detail
