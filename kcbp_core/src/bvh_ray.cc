// Ray casts on a MeshBvh: node spheres, then node boxes, then triangles.
#include <algorithm>
#include <cmath>

#include <glm/geometric.hpp>

#include "collide_internal.h"
#include "kcbp/error.h"

namespace kcbp::detail {
namespace {

// The ray's parameter interval inside node i, clipped to [0, t_max]; false when empty.
// *out_entry gets where the ray enters it. The node's sphere, then its box, and not its k-CBP
// slabs: they cost k multiply-adds a node where the box costs three, and culled too few more
// nodes to pay (measured: a ring contact's rays start next to their hit; without the slab test
// the ball_torus step took 7% less time and bowl_stack's 6% less, deep overlaps 2-5% less,
// the same hits).
bool ray_node(const MeshBvh& m, uint32_t i, const glm::dvec3& o, const glm::dvec3& d, const glm::dvec3& inv_d,
              double t_max, double* out_entry) {
  const BvhNode& n = m.nodes[i];
  // Sphere first: |o + t d - c|^2 <= r^2 for some t in [0, t_max] (d unit).
  const glm::dvec3 oc = o - glm::dvec3(n.center);
  const double b = glm::dot(oc, d), c = glm::dot(oc, oc) - double(n.radius) * n.radius;
  const double disc = b * b - c;
  if (disc < 0) return false;
  const double s = std::sqrt(disc);
  double lo = std::max(0.0, -b - s), hi = std::min(t_max, -b + s);
  if (lo > hi) return false;
  // Then the node's box (half extents include the cull slop): three slabs, much tighter than
  // the sphere for flat nodes; a ray that misses it misses every triangle below.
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

double ray_cast(const MeshBvh& m, const glm::dvec3& o, const glm::dvec3& d, double t_max, int32_t* out_triangle) {
  glm::dvec3 inv_d(0.0);
  for (int a = 0; a < 3; ++a) inv_d[a] = d[a] != 0 ? 1.0 / d[a] : 0.0;  // d != 0 guards
  // Nearest child first, each pending node with its entry parameter: once a hit shortens the
  // ray, farther nodes pop and drop without a test (measured: most of a ray's node tests went
  // to subtrees behind the first hit; the contact rays start next to it).
  struct Pending { uint32_t node; double entry; };
  Pending stack[130];  // depth <= 64 (build's maxDepth): at most one pending sibling per level
  int top = 0;
  double best = -1, limit = t_max;
  double entry = 0;
  if (!ray_node(m, 0, o, d, inv_d, limit, &entry)) return best;
  stack[top++] = {0, entry};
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
  return best;
}

}  // namespace kcbp::detail
