// The separating axis test on one small patch whose two sides are convex near it.
//
// The lens's thinnest face-normal direction (patch_normal.cc) misses the contacts where the
// penetration is least along a cross product of two edges (a box's edge across another's), and
// the rays from inside vertices then measure nothing (no vertex is inside) or too little. Where
// both sides of a patch are convex near it, the separating axis test over the patch's own features
// gives the least overlap (Gregorius, "The Separating Axis Test between Convex Polyhedra", GDC
// 2013): every face's normal, and the cross product of each pair of edges that builds a face of
// the Minkowski difference (their Gauss-map arcs cross), over the cut faces and the faces around
// the vertices inside the other side. Those last hold the edges that lie wholly inside the lens (a
// faceted sphere's edges under a prism's): with the cut faces alone, cylinder24-sphere400 (python
// -m kcbp.compare --suite convex --exact, 200 poses) matched the exact penetration at 93 of its 155
// penetrating poses, with them at 135, and at 148 with mesh_contacts.cc's smaller margin for
// edge-edge axes (MuJoCo 82); resting queries of kcbp_bench_collide's pairs cost 0.1-0.4% more
// instructions. Supports along an axis are found by hill climbing over the welded vertex
// adjacency from the best of the patch's vertices, a few steps at most:
// exact on a convex neighbourhood, and never less than the patch's vertices alone give (a support too
// small would make an axis look better than it is). Where the cut faces are only a piece of a
// non-convex surface, the overlap found is that of the pieces' hulls and may exceed the real one;
// the tight test (B moved out along the axis by 95% of the overlap still cuts A) tells the two
// apart, and mesh_contacts.cc trusts an untight axis only where it beats the lens's width.
#include <algorithm>
#include <cmath>

#include <glm/geometric.hpp>

#include "collide_internal.h"
#include "thread_scratch.h"

namespace kcbp::detail {
namespace {

constexpr double kTightSlack = 0.05;  // the tight test moves B out by this share less than the overlap
constexpr size_t kMaxCutFaces = 32;   // cut faces per side: larger patches are not tried
constexpr size_t kMaxFaces = 64;      // faces per side with those around its inside vertices: beyond, neither
constexpr int kMaxClimb = 16;         // hill-climbing steps per support: farther, the side is not convex near the patch

// A set of a patch's few keys (faces, vertices, edges) by open addressing, with a value per key:
// cheaper than sorting or scanning them. It holds at most half of its 2^kBits slots (callers
// insert fewer keys than that).
template <int kBits>
struct SmallSet {
  static constexpr size_t kSlots = size_t(1) << kBits;
  static constexpr uint64_t kEmpty = ~uint64_t(0);
  uint64_t keys[kSlots];
  uint32_t values[kSlots];
  uint32_t used[kSlots / 2];  // the slots taken, emptied again by clear()
  size_t n_used = 0;
  SmallSet() { std::fill(keys, keys + kSlots, kEmpty); }
  void clear() {
    for (size_t i = 0; i < n_used; ++i) keys[used[i]] = kEmpty;
    n_used = 0;
  }
  // The value kept with `key`; nullptr where the key is new, and then it is kept with `value`.
  uint32_t* find_or_insert(uint64_t key, uint32_t value) {
    for (size_t i = (key * 0x9E3779B97F4A7C15ull) >> (64 - kBits);; i = (i + 1) & (kSlots - 1)) {
      if (keys[i] == key) return &values[i];
      if (keys[i] == kEmpty) {
        keys[i] = key, values[i] = value, used[n_used++] = uint32_t(i);
        return nullptr;
      }
    }
  }
};

// One side of the patch in A's frame: its faces (cut, and around its inside vertices) and their
// welded vertices.
struct Side {
  const MeshBvh* m = nullptr;
  const RelativePose* f = nullptr;  // null for A
  std::vector<uint32_t> faces;
  std::vector<uint32_t> verts;      // welded
  std::vector<glm::dvec3> at;       // their positions
  SmallSet<8> face_set;              // cut_sides(): faces (at most kMaxFaces + 1)
  SmallSet<9> vert_set;              // cut_sides(): welded vertices (3 a face)
  SmallSet<9> edge_set;              // find_edges(): welded ends -> the first face holding the edge
  struct Edge { glm::dvec3 p, q, a, b; uint32_t face; };  // face: one of the two (a triangle index)
  std::vector<Edge> edges;          // find_edges()
  glm::dvec3 pos(uint32_t v) const { return f ? f->apply(m->vertices[v]) : m->vertices[v]; }
  glm::dvec3 normal(uint32_t t) const { return f ? f->rotation * m->triangle_normals[t] : m->triangle_normals[t]; }

  // max over the side's vertices of d . x, climbing from the best of `verts`; false when the climb
  // does not end within kMaxClimb steps. B's vertices stay in B's frame: d turns instead.
  bool support(const glm::dvec3& d, double* out) const {
    const glm::dvec3 dl = f ? glm::transpose(f->rotation) * d : d;
    const double base = f ? glm::dot(d, f->translation) : 0.0;
    const auto& x = m->vertices;
    uint32_t best = verts[0];
    double value = glm::dot(dl, x[best]);
    for (uint32_t v : verts)
      if (const double s = glm::dot(dl, x[v]); s > value) value = s, best = v;
    for (int step = 0; step < kMaxClimb; ++step) {
      uint32_t next = best;
      for (uint32_t e = m->adj_begin[best]; e < m->adj_begin[best + 1]; ++e)
        if (const double s = glm::dot(dl, x[m->adj[e]]); s > value) value = s, next = m->adj[e];
      if (next == best) {
        *out = value + base;
        return true;
      }
      best = next;
    }
    return false;
  }

  // Every vertex of `verts` on or below every face's plane (within `tol`).
  bool convex(double tol) const {
    for (uint32_t t : faces) {
      const glm::dvec3 n = normal(t), p = pos(m->weld[m->triangles[t][0]]);
      if (n == glm::dvec3(0.0)) continue;
      for (const glm::dvec3& x : at)
        if (glm::dot(n, x - p) > tol) return false;
    }
    return true;
  }

  // The edges that two of `faces` hold, with those faces' normals (a, b), into edges.
  void find_edges() {
    constexpr uint32_t kPaired = ~0u;  // both faces seen (a third, non-manifold, is left out)
    edge_set.clear(), edges.clear();
    for (uint32_t i = 0; i < faces.size(); ++i) {
      const auto& tri = m->triangles[faces[i]];
      for (int k = 0; k < 3; ++k) {
        const uint32_t u = m->weld[tri[k]], w = m->weld[tri[(k + 1) % 3]];
        const uint32_t lo = std::min(u, w), hi = std::max(u, w);
        uint32_t* first = edge_set.find_or_insert(uint64_t(lo) << 32 | hi, i);
        if (!first || *first == kPaired) continue;  // an edge seen once so far, or already taken
        const glm::dvec3 a = normal(faces[*first]), b = normal(faces[i]);
        const uint32_t face = faces[*first];
        *first = kPaired;
        // An edge between two faces of one plane (a flat face's diagonal) is a point on the Gauss
        // map and crosses no arc.
        if (a == glm::dvec3(0.0) || b == glm::dvec3(0.0) || glm::dot(a, b) > 1.0 - 1e-12) continue;
        edges.push_back({pos(lo), pos(hi), a, b, face});
      }
    }
  }
};

struct Sides {
  Side a, b;
};

// Whether the Gauss-map arcs a-b (A's edge) and c-d (B's edge, its normals negated by the caller)
// cross: then the two edges build a face of the Minkowski difference (Gregorius).
bool minkowski_face(const glm::dvec3& a, const glm::dvec3& b, const glm::dvec3& c, const glm::dvec3& d) {
  const glm::dvec3 bxa = glm::cross(b, a), dxc = glm::cross(d, c);
  const double cba = glm::dot(c, bxa), dba = glm::dot(d, bxa), adc = glm::dot(a, dxc), bdc = glm::dot(b, dxc);
  return cba * dba < 0 && adc * bdc < 0 && cba * bdc > 0;
}

// The patch's two sides: their distinct cut faces and the faces around their inside vertices, and
// those faces' welded vertices. False where a side has more than kMaxCutFaces cut faces.
bool cut_sides(const MeshBvh& a, const MeshBvh& b, const RelativePose& f, const PatchFeatures& features, Side* sa, Side* sb) {
  const std::vector<IntersectPair>& pairs = *features.pairs;
  const std::vector<uint32_t>& patch = *features.patch;
  if (patch.size() > kMaxCutFaces * kMaxCutFaces) return false;  // a side has more than kMaxCutFaces faces: no need to count them
  sa->m = &a, sb->m = &b, sa->f = nullptr, sb->f = &f;
  for (Side* s : {sa, sb}) s->faces.clear(), s->verts.clear(), s->at.clear(), s->face_set.clear(), s->vert_set.clear();
  auto add = [](Side* s, uint32_t t, size_t limit) {
    if (!s->face_set.find_or_insert(t, 0)) s->faces.push_back(t);
    return s->faces.size() <= limit;
  };
  for (uint32_t pi : patch)
    if (!add(sa, pairs[pi].ta, kMaxCutFaces) || !add(sb, pairs[pi].tb, kMaxCutFaces)) return false;
  // The faces around the inside vertices, where they fit (else the cut faces alone, as before
  // them: a large patch's inside vertices are not the ones an edge-edge axis needs).
  for (Side* s : {sa, sb}) {
    const size_t cut = s->faces.size();
    bool fits = true;
    for (uint32_t v : s == sa ? *features.inside_a : *features.inside_b)
      for (uint32_t i = s->m->vertex_triangles_begin[v]; fits && i < s->m->vertex_triangles_begin[v + 1]; ++i)
        fits = add(s, s->m->vertex_triangles[i], kMaxFaces);
    if (!fits) s->faces.resize(cut);
  }
  for (Side* s : {sa, sb})
    for (uint32_t t : s->faces)
      for (uint32_t x : s->m->triangles[t])
        if (const uint32_t v = s->m->weld[x]; !s->vert_set.find_or_insert(v, 0)) s->verts.push_back(v), s->at.push_back(s->pos(v));
  return true;
}

}  // namespace

bool convex_patch_axis(const MeshBvh& a, const MeshBvh& b, const RelativePose& f, const PatchFeatures& features,
                       const glm::dvec3& current, ConvexPatchAxis* out) {
  Sides& scratch = thread_scratch<Sides>();  // kept from query to query: no allocations once grown
  Side &sa = scratch.a, &sb = scratch.b;
  if (!cut_sides(a, b, f, features, &sa, &sb)) return false;
  const double tol = 1e-9 * std::max(a.length_scale, b.length_scale);
  if (!sa.convex(tol) || !sb.convex(tol)) return false;
  // The overlap along n (A to B): how far B must move along n to clear A.
  auto overlap = [&](const glm::dvec3& n, double* o) {
    double ha, hb;
    if (!sa.support(n, &ha) || !sb.support(-n, &hb)) return false;
    *o = ha + hb;
    return true;
  };
  double now;
  if (!overlap(current, &now)) return false;
  ConvexPatchAxis best;
  best.overlap = now, best.normal = current;
  auto consider = [&](const glm::dvec3& n) {
    double o;
    if (overlap(n, &o) && o < best.overlap) {
      best.overlap = o, best.normal = n, best.edge_edge = false;
      return true;
    }
    return false;
  };
  for (uint32_t t : sa.faces)
    if (const glm::dvec3 n = sa.normal(t); n != glm::dvec3(0.0)) consider(n);
  for (uint32_t t : sb.faces)
    if (const glm::dvec3 n = sb.normal(t); n != glm::dvec3(0.0)) consider(-n);
  sa.find_edges(), sb.find_edges();
  for (const auto& x : sa.edges)
    for (const auto& y : sb.edges) {
      if (!minkowski_face(x.a, x.b, -y.a, -y.b)) continue;
      glm::dvec3 n = glm::cross(x.q - x.p, y.q - y.p);
      const double len = glm::length(n);
      if (!(len > 1e-12 * glm::length(x.q - x.p) * glm::length(y.q - y.p))) continue;  // parallel edges
      n /= len;
      if (glm::dot(n, x.a + x.b) < 0) n = -n;  // outward from A at its edge
      if (consider(n)) {
        glm::dvec3 p, q;
        closest_segment_segment(x.p, x.q, y.p, y.q, p, q);
        best.edge_edge = true, best.point = 0.5 * (p + q), best.tri_a = int32_t(x.face), best.tri_b = int32_t(y.face);
      }
    }
  best.current_overlap = now;
  if (best.normal == current || !(best.overlap > 0)) return false;
  *out = best;
  return true;
}

bool convex_patch_tight(const MeshBvh& a, const MeshBvh& b, const RelativePose& f, const PatchFeatures& features,
                        const ConvexPatchAxis& axis) {
  Sides& scratch = thread_scratch<Sides>();
  Side &sa = scratch.a, &sb = scratch.b;
  if (!cut_sides(a, b, f, features, &sa, &sb)) return false;
  const glm::dvec3 shift = (1.0 - kTightSlack) * axis.overlap * axis.normal;
  for (uint32_t tb : sb.faces) {
    Tri y = triangle(b, tb, f);
    for (auto& v : y.v) v += shift;
    for (uint32_t ta : sa.faces)
      if (tri_tri_intersect(triangle(a, ta), y)) return true;
  }
  return false;
}

}  // namespace kcbp::detail
