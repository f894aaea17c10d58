// Ray casts on a MeshBvh: node spheres, then node boxes, then the node's k-CBP slabs, then triangles.
#include <algorithm>
#include <cmath>

#include <glm/geometric.hpp>

#include "collide_internal.h"

namespace kcbp::detail {
namespace {

// What every node test of one ray shares: the normals' dot products with o and d (k each), so
// a node costs k subtractions and divisions instead of 2k dot products on top.
struct RayPlanes {
  int k;
  double on[1024], dn[1024];  // n_j . o, n_j . d (k <= 1024)
  RayPlanes(const MeshBvh& m, const glm::dvec3& o, const glm::dvec3& d) : k(m.k()) {
    for (int j = 0; j < k; ++j) on[j] = glm::dot(m.normals[j], o), dn[j] = glm::dot(m.normals[j], d);
  }
};

// The ray's parameter interval inside node i's k-CBP, clipped to [0, t_max]; false when empty.
bool ray_node(const MeshBvh& m, uint32_t i, const glm::dvec3& o, const glm::dvec3& d, double t_max, const RayPlanes& rp) {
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
    double t0 = (-e - oc[a]) / d[a], t1 = (e - oc[a]) / d[a];  // d[a] != 0
    if (t0 > t1) std::swap(t0, t1);
    lo = std::max(lo, t0), hi = std::min(hi, t1);
    if (lo > hi) return false;
  }
  const float* off = m.node_offsets(i);
  for (int j = 0, k = rp.k; j < k; ++j) {
    const double den = rp.dn[j], num = double(off[j]) + m.cull_slop - rp.on[j];
    if (den > 0) hi = std::min(hi, num / den);       // den > 0 guards
    else if (den < 0) lo = std::max(lo, num / den);  // den < 0 guards
    else if (num < 0) return false;                  // parallel and outside
    if (lo > hi) return false;
  }
  return true;
}

}  // namespace

double ray_cast(const MeshBvh& m, const glm::dvec3& o, const glm::dvec3& d, double t_max, int32_t* out_triangle) {
  uint32_t stack[130];  // depth <= 64 (build's maxDepth): at most one pending sibling per level
  int top = 0;
  stack[top++] = 0;
  double best = -1, limit = t_max;
  const RayPlanes rp(m, o, d);
  while (top > 0) {
    const uint32_t i = stack[--top];
    if (!ray_node(m, i, o, d, limit, rp)) continue;
    const BvhNode& n = m.nodes[i];
    if (n.leaf()) {
      for (uint32_t j = n.first; j < n.first + n.count; ++j) {
        const double t = ray_triangle(o, d, limit, triangle(m, m.leaf_triangles[j]));
        if (t >= 0 && (best < 0 || t < best)) {
          best = t, limit = t;
          if (out_triangle) *out_triangle = static_cast<int32_t>(m.leaf_triangles[j]);
        }
      }
    } else {
      for (uint32_t c : n.child)
        if (c != kInvalidNode && top < 130) stack[top++] = c;
    }
  }
  return best;
}

}  // namespace kcbp::detail
