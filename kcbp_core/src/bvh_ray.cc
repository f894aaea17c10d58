// Ray casts on a MeshBvh: node spheres, then node boxes, then the node's k-CBP slabs, then triangles.
#include <algorithm>
#include <cmath>

#include <glm/geometric.hpp>

#include "collide_internal.h"
#include "kcbp/error.h"

namespace kcbp::detail {
namespace {

// What every node test of one ray shares: its direction's (RayDirection) and the normals' dot
// products with o, so a node costs k subtractions and multiplications instead of 2k dot products
// and k divisions (measured: divisions were most of a ray's node tests).
struct RayPlanes {
  const RayDirection& dir;
  double on[1024];  // n_j . o
  RayPlanes(const MeshBvh& m, const glm::dvec3& o, const RayDirection& dir) : dir(dir) {
    for (int j = 0; j < dir.k; ++j) on[j] = glm::dot(m.normals[j], o);
  }
};

// The ray's parameter interval inside node i's k-CBP, clipped to [0, t_max]; false when empty.
// *out_entry gets where the ray enters it.
bool ray_node(const MeshBvh& m, uint32_t i, const glm::dvec3& o, double t_max, const RayPlanes& rp, double* out_entry) {
  const BvhNode& n = m.nodes[i];
  const glm::dvec3& d = rp.dir.d;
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
    double t0 = (-e - oc[a]) * rp.dir.inv_d[a], t1 = (e - oc[a]) * rp.dir.inv_d[a];  // e holds the slop that covers the rounding
    if (t0 > t1) std::swap(t0, t1);
    lo = std::max(lo, t0), hi = std::min(hi, t1);
    if (lo > hi) return false;
  }
  const float* off = m.node_offsets(i);
  for (int j = 0, k = rp.dir.k; j < k; ++j) {
    // The product's rounding (half an ulp of t) is far inside the slop already added to num.
    const double den = rp.dir.dn[j], num = double(off[j]) + m.cull_slop - rp.on[j];
    if (den > 0) hi = std::min(hi, num * rp.dir.inv_dn[j]);
    else if (den < 0) lo = std::max(lo, num * rp.dir.inv_dn[j]);
    else if (num < 0) return false;  // parallel and outside
    if (lo > hi) return false;
  }
  *out_entry = lo;
  return true;
}

}  // namespace

RayDirection::RayDirection(const MeshBvh& m, const glm::dvec3& dir) : d(dir), k(m.k()) {
  for (int a = 0; a < 3; ++a) inv_d[a] = d[a] != 0 ? 1.0 / d[a] : 0.0;  // d != 0 guards
  for (int j = 0; j < k; ++j) {
    dn[j] = glm::dot(m.normals[j], d);
    inv_dn[j] = dn[j] != 0 ? 1.0 / dn[j] : 0.0;  // dn != 0 guards
  }
}

double ray_cast(const MeshBvh& m, const glm::dvec3& o, const RayDirection& dir, double t_max, int32_t* out_triangle) {
  const glm::dvec3& d = dir.d;
  // Nearest child first, each pending node with its entry parameter: once a hit shortens the
  // ray, farther nodes pop and drop without a test (measured: most of a ray's node tests went
  // to subtrees behind the first hit; the contact rays start next to it).
  struct Pending { uint32_t node; double entry; };
  Pending stack[130];  // depth <= 64 (build's maxDepth): at most one pending sibling per level
  int top = 0;
  double best = -1, limit = t_max;
  const RayPlanes rp(m, o, dir);
  double entry = 0;
  if (!ray_node(m, 0, o, limit, rp, &entry)) return best;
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
      if (c != kInvalidNode && ray_node(m, c, o, limit, rp, &entry)) hit[nhit++] = {c, entry};
    if (nhit == 2 && hit[0].entry < hit[1].entry) std::swap(hit[0], hit[1]);  // the nearer pops first
    for (int c = 0; c < nhit; ++c) {
      if (top >= 130) throw InputError("ray_cast: BVH deeper than the traversal stack");  // unreachable for maxDepth 64
      stack[top++] = hit[c];
    }
  }
  return best;
}

}  // namespace kcbp::detail
