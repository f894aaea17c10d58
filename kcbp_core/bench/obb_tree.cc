#include "obb_tree.h"

#include <algorithm>
#include <cmath>

#include <glm/geometric.hpp>
#include <glm/mat3x3.hpp>

#include "kcbp/triangle_tests.h"

namespace kcbp::bench {
namespace {

// Eigenvectors of a symmetric 3x3 matrix by cyclic Jacobi rotations (columns of the result);
// converges to double precision in a handful of sweeps.
glm::dmat3 symmetric_eigenvectors(glm::dmat3 m) {
  glm::dmat3 v(1.0);
  for (int sweep = 0; sweep < 32; ++sweep) {
    const double off = m[0][1] * m[0][1] + m[0][2] * m[0][2] + m[1][2] * m[1][2];
    const double scale = m[0][0] * m[0][0] + m[1][1] * m[1][1] + m[2][2] * m[2][2];
    if (off <= 1e-30 * scale || off == 0) break;
    for (int p = 0; p < 2; ++p)
      for (int q = p + 1; q < 3; ++q) {
        if (m[p][q] == 0) continue;
        const double theta = (m[q][q] - m[p][p]) / (2 * m[p][q]);
        const double t = (theta >= 0 ? 1.0 : -1.0) / (std::abs(theta) + std::sqrt(theta * theta + 1));
        const double c = 1 / std::sqrt(t * t + 1), s = t * c;
        glm::dmat3 j(1.0);  // rotation in the (p, q) plane; m <- j^T m j, v <- v j
        j[p][p] = c, j[q][q] = c, j[q][p] = s, j[p][q] = -s;
        m = glm::transpose(j) * m * j;
        v = v * j;
      }
  }
  return v;
}

// The box of a set of points: axes from their covariance, extents from their projections.
Obb fit(const std::vector<glm::dvec3>& pts, double pad) {
  glm::dvec3 mean(0.0);
  for (const auto& p : pts) mean += p;
  mean /= double(pts.size());
  glm::dmat3 cov(0.0);
  for (const auto& p : pts) {
    const glm::dvec3 d = p - mean;
    for (int c = 0; c < 3; ++c)
      for (int r = 0; r < 3; ++r) cov[c][r] += d[c] * d[r];
  }
  glm::dmat3 axes = symmetric_eigenvectors(cov);
  for (int c = 0; c < 3; ++c) axes[c] = glm::normalize(axes[c]);
  axes[2] = glm::normalize(glm::cross(axes[0], axes[1]));  // right-handed and orthonormal to rounding
  axes[1] = glm::cross(axes[2], axes[0]);
  glm::dvec3 lo(INFINITY), hi(-INFINITY);
  for (const auto& p : pts) {
    const glm::dvec3 s(glm::dot(axes[0], p), glm::dot(axes[1], p), glm::dot(axes[2], p));
    lo = glm::min(lo, s), hi = glm::max(hi, s);
  }
  Obb box;
  const glm::dvec3 mid = 0.5 * (lo + hi);
  box.center = glm::vec3(axes * mid);
  box.axes = glm::mat3(axes);
  // Float rounding of the centre and axes moves a point's projection by at most ~1e-6 of its
  // distance; cull_slop (1e-5 of the mesh's size and coordinates) covers it.
  box.half = glm::vec3(0.5 * (hi - lo) + pad);
  return box;
}

void subtree_triangles(const MeshBvh& bvh, uint32_t node, std::vector<uint32_t>& out) {
  const BvhNode& n = bvh.nodes[node];
  if (n.leaf()) {
    for (uint32_t i = 0; i < n.count; ++i) out.push_back(bvh.leaf_triangles[n.first + i]);
    return;
  }
  for (uint32_t c : n.child)
    if (c != kInvalidNode) subtree_triangles(bvh, c, out);
}

}  // namespace

ObbTree build_obb_tree(const MeshBvh& bvh) {
  ObbTree tree;
  tree.boxes.resize(bvh.nodes.size());
  std::vector<uint32_t> tris;
  std::vector<glm::dvec3> pts;
  for (uint32_t i = 0; i < bvh.nodes.size(); ++i) {
    tris.clear(), pts.clear();
    subtree_triangles(bvh, i, tris);
    for (uint32_t t : tris)  // each triangle's corners, as FCL's fitter reads them
      for (uint32_t v : bvh.triangles[t]) pts.push_back(bvh.vertices[v]);
    tree.boxes[i] = pts.empty() ? Obb{} : fit(pts, bvh.cull_slop);
  }
  return tree;
}

bool obb_overlap(const Obb& a, const Obb& b, const glm::mat3& r, const glm::vec3& t, float sep) {
  // Ericson, Real-Time Collision Detection 4.4.1: B's axes and centre in A's box frame.
  const glm::mat3 at = glm::transpose(a.axes);
  const glm::mat3 rm = at * (r * b.axes);  // column j: B's axis j in A's box frame
  const glm::vec3 d = at * (r * b.center + t - a.center);
  glm::mat3 ar;
  for (int c = 0; c < 3; ++c)
    for (int w = 0; w < 3; ++w) ar[c][w] = std::abs(rm[c][w]) + 1e-6f;  // near-parallel edges: no zero cross product
  const glm::vec3 &ea = a.half, &eb = b.half;
  for (int i = 0; i < 3; ++i)  // A's axes
    if (std::abs(d[i]) > ea[i] + eb[0] * ar[0][i] + eb[1] * ar[1][i] + eb[2] * ar[2][i] + sep) return false;
  for (int j = 0; j < 3; ++j)  // B's axes
    if (std::abs(glm::dot(d, rm[j])) > ea[0] * ar[j][0] + ea[1] * ar[j][1] + ea[2] * ar[j][2] + eb[j] + sep) return false;
  for (int i = 0; i < 3; ++i)  // A's axis i cross B's axis j
    for (int j = 0; j < 3; ++j) {
      const int i1 = (i + 1) % 3, i2 = (i + 2) % 3, j1 = (j + 1) % 3, j2 = (j + 2) % 3;
      const float ra = ea[i1] * ar[j][i2] + ea[i2] * ar[j][i1];
      const float rb = eb[j1] * ar[j2][i] + eb[j2] * ar[j1][i];
      const float dist = std::abs(d[i2] * rm[j][i1] - d[i1] * rm[j][i2]);
      // The cross axis is not unit (|A_i x B_j| <= 1): sep scaled by 1 keeps the test conservative.
      if (dist > ra + rb + sep) return false;
    }
  return true;
}

namespace {

glm::dvec3 box_low(const Tri& t) { return glm::min(glm::min(t.v[0], t.v[1]), t.v[2]); }
glm::dvec3 box_high(const Tri& t) { return glm::max(glm::max(t.v[0], t.v[1]), t.v[2]); }
bool boxes_apart(const glm::dvec3& lo0, const glm::dvec3& hi0, const glm::dvec3& lo1, const glm::dvec3& hi1) {
  return lo0.x > hi1.x || lo0.y > hi1.y || lo0.z > hi1.z || lo1.x > hi0.x || lo1.y > hi0.y || lo1.z > hi0.z;
}

// B's vertices in A's frame, transformed on first use, kept per thread with a stamp per query
// (as the k-CBP query's vertex cache is): no clearing or allocation per query.
struct VertexScratch {
  std::vector<glm::dvec3> verts;
  std::vector<uint32_t> stamp;
  uint32_t now = 0;
  void reset(size_t n) {
    if (stamp.size() < n || ++now == 0) verts.resize(n), stamp.assign(n, 0), now = 1;
  }
};

struct ObbQuery {
  const MeshBvh &a, &b;
  const ObbTree &ta, &tb;
  const Pose& f;
  glm::mat3 r;
  glm::vec3 t;
  float sep;
  bool first_hit;
  ObbQueryResult& out;
  VertexScratch& s;

  const glm::dvec3& vertex_b(uint32_t v) {
    if (s.stamp[v] != s.now) s.verts[v] = f.rotation * b.vertices[v] + f.translation, s.stamp[v] = s.now;
    return s.verts[v];
  }
  Tri triangle_b(uint32_t id) {
    const auto& iv = b.triangles[id];
    return {{vertex_b(iv[0]), vertex_b(iv[1]), vertex_b(iv[2])}};
  }

  // The node test: the bounding spheres (as in the k-CBP query), then the boxes' 15 axes.
  bool overlap(uint32_t ia, uint32_t ib) {
    ++out.node_tests;
    const BvhNode &na = a.nodes[ia], &nb = b.nodes[ib];
    const glm::dvec3 d = glm::dvec3(na.center) - (f.rotation * glm::dvec3(nb.center) + f.translation);
    const double rr = double(na.radius) + nb.radius + sep;
    if (glm::dot(d, d) > rr * rr) return false;
    return obb_overlap(ta.boxes[ia], tb.boxes[ib], r, t, sep);
  }

  // Every triangle pair of two leaves whose triangle boxes overlap, then the exact test: what the
  // k-CBP query's leaf pairs reach less its per-triangle tests against the other leaf's box.
  bool leaf_pair(uint32_t ia, uint32_t ib) {
    const BvhNode &na = a.nodes[ia], &nb = b.nodes[ib];
    for (uint32_t j = 0; j < nb.count; ++j) {
      const uint32_t idb = b.leaf_triangles[nb.first + j];
      const Tri tb_ = triangle_b(idb);
      const glm::dvec3 lob = box_low(tb_) - double(sep), hib = box_high(tb_) + double(sep);
      for (uint32_t i = 0; i < na.count; ++i) {
        const uint32_t ida = a.leaf_triangles[na.first + i];
        Tri ta_;
        for (int v = 0; v < 3; ++v) ta_.v[v] = a.vertices[a.triangles[ida][v]];
        if (boxes_apart(box_low(ta_), box_high(ta_), lob, hib)) continue;
        ++out.triangle_tests;
        if (tri_tri_intersect(ta_, a.triangle_cross[ida], tb_)) {
          out.pairs.push_back({int32_t(ida), int32_t(idb)});
          out.intersect = true;
          if (first_hit) return true;
        }
      }
    }
    return false;
  }

  void run() {
    thread_local std::vector<std::pair<uint32_t, uint32_t>> stack;
    stack.assign(1, {0, 0});
    while (!stack.empty()) {
      const auto [ia, ib] = stack.back();
      stack.pop_back();
      if (!overlap(ia, ib)) continue;
      const BvhNode &na = a.nodes[ia], &nb = b.nodes[ib];
      if (na.leaf() && nb.leaf()) {
        if (leaf_pair(ia, ib)) return;
        continue;
      }
      // The k-CBP query's descent: both inner nodes split at once, else the inner one.
      for (int c = 1; c >= 0; --c) {
        if (!na.leaf() && !nb.leaf()) {
          for (int e = 1; e >= 0; --e)
            if (na.child[c] != kInvalidNode && nb.child[e] != kInvalidNode) stack.push_back({na.child[c], nb.child[e]});
        } else if (nb.leaf()) {
          if (na.child[c] != kInvalidNode) stack.push_back({na.child[c], ib});
        } else if (nb.child[c] != kInvalidNode) {
          stack.push_back({ia, nb.child[c]});
        }
      }
    }
  }
};

}  // namespace

void obb_collide(const MeshBvh& a, const ObbTree& ta, const MeshBvh& b, const ObbTree& tb, const Pose& b_in_a, bool first_hit,
                 ObbQueryResult& out) {
  out.intersect = false, out.pairs.clear(), out.node_tests = 0, out.triangle_tests = 0;
  thread_local VertexScratch scratch;
  scratch.reset(b.vertices.size());
  ObbQuery q{a, b, ta, tb, b_in_a, glm::mat3(b_in_a.rotation), glm::vec3(b_in_a.translation), float(a.cull_slop + b.cull_slop),
             first_hit, out, scratch};
  q.run();
}

}  // namespace kcbp::bench
