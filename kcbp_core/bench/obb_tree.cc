#include "obb_tree.h"

#include <algorithm>
#include <cmath>

#include <glm/geometric.hpp>
#include <glm/mat3x3.hpp>

#include "kcbp/triangle_tests.h"

namespace kcbp::bench {
namespace {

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
    tree.boxes[i] = pts.empty() ? Obb{} : fit_obb(pts, bvh.cull_slop);
  }
  return tree;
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
