// Box clipped by planes, one plane at a time. Faces are kept as point polygons (not indices):
// the only output is the vertex set, and a point cut from a shared edge is computed from the
// edge's endpoints in a fixed order, so both faces get the same bits.
#include "kcbp/clip_polytope.h"

#include <algorithm>
#include <cmath>

#include <glm/geometric.hpp>

namespace kcbp {
namespace {

struct Polys {
  std::vector<glm::dvec3> pts;  // all faces' points, face f is pts[start[f] .. start[f + 1])
  std::vector<int> start{0};
  int faces() const { return static_cast<int>(start.size()) - 1; }
  void clear() { pts.clear(), start.assign(1, 0); }
  void close_face() { start.push_back(static_cast<int>(pts.size())); }
};

inline bool lex_less(const glm::dvec3& a, const glm::dvec3& b) {
  return a.x < b.x || (a.x == b.x && (a.y < b.y || (a.y == b.y && a.z < b.z)));
}
struct LexLess {  // a functor, so std::sort inlines the comparison
  bool operator()(const glm::dvec3& a, const glm::dvec3& b) const { return lex_less(a, b); }
};

// The point where the plane crosses edge ab, from the endpoints in lexicographic order so the
// two faces sharing the edge agree exactly. da, db have opposite signs: |da - db| > 0.
glm::dvec3 cut(glm::dvec3 a, glm::dvec3 b, double da, double db) {
  if (lex_less(b, a)) std::swap(a, b), std::swap(da, db);
  const double t = da / (da - db);  // da - db != 0: the signs differ
  return a + (b - a) * t;
}

void box_faces(const glm::dvec3& lo, const glm::dvec3& hi, Polys& out) {
  out.clear();
  auto c = [&](int i) { return glm::dvec3(i & 1 ? hi.x : lo.x, i & 2 ? hi.y : lo.y, i & 4 ? hi.z : lo.z); };
  // Counter-clockwise from outside; orientation is not used later but kept consistent.
  static constexpr int kFaces[6][4] = {{0, 4, 6, 2}, {1, 3, 7, 5}, {0, 1, 5, 4}, {2, 6, 7, 3}, {0, 2, 3, 1}, {4, 5, 7, 6}};
  for (const auto& f : kFaces) {
    for (int i : f) out.pts.push_back(c(i));
    out.close_face();
  }
}

// Orders cap points by angle about their centroid in the plane with normal n.
void order_cap(std::vector<glm::dvec3>& cap, const glm::dvec3& n) {
  glm::dvec3 centroid(0.0);
  for (const auto& p : cap) centroid += p;
  centroid /= static_cast<double>(cap.size());  // cap.size() >= 3 here
  const glm::dvec3 u = glm::normalize(std::abs(n.x) < 0.9 ? glm::cross(n, glm::dvec3(1, 0, 0)) : glm::cross(n, glm::dvec3(0, 1, 0)));
  const glm::dvec3 v = glm::cross(n, u);
  std::vector<std::pair<double, glm::dvec3>> keyed;
  keyed.reserve(cap.size());
  for (const auto& p : cap) keyed.push_back({std::atan2(glm::dot(p - centroid, v), glm::dot(p - centroid, u)), p});
  std::sort(keyed.begin(), keyed.end(), [](const auto& a, const auto& b) { return a.first < b.first; });
  for (size_t i = 0; i < cap.size(); ++i) cap[i] = keyed[i].second;
}

// Small sets (a cap's points): quadratic, no sort.
void dedupe_small(std::vector<glm::dvec3>& pts, double tol) {
  size_t out = 0;
  for (size_t i = 0; i < pts.size(); ++i) {
    bool dup = false;
    for (size_t j = 0; j < out && !dup; ++j) {
      const glm::dvec3 d = pts[i] - pts[j];
      dup = std::abs(d.x) <= tol && std::abs(d.y) <= tol && std::abs(d.z) <= tol;
    }
    if (!dup) pts[out++] = pts[i];
  }
  pts.resize(out);
}

void dedupe(std::vector<glm::dvec3>& pts, double tol) {
  std::sort(pts.begin(), pts.end(), LexLess{});
  size_t out = 0;
  for (size_t i = 0; i < pts.size(); ++i) {
    bool dup = false;
    // Near-equal points sort near each other in x; scan back while x is within tol.
    for (size_t j = out; j-- > 0 && pts[i].x - pts[j].x <= tol;)
      if (glm::length(pts[i] - pts[j]) <= tol) { dup = true; break; }
    if (!dup) pts[out++] = pts[i];
  }
  pts.resize(out);
}

}  // namespace

int clip_box_by_planes(const glm::dvec3& lo, const glm::dvec3& hi, const glm::dvec3* normals,
                       const double* offsets, int k, double slop, std::vector<glm::dvec3>& out_vertices) {
  thread_local Polys cur, next;
  thread_local std::vector<glm::dvec3> cap, verts;
  box_faces(lo, hi, cur);
  const double on_plane = 1e-12 * (glm::length(hi - lo) + glm::length(hi) + glm::length(lo));
  for (int j = 0; j < k; ++j) {
    const glm::dvec3 n = normals[j];
    const double d = offsets[j];
    double worst = -INFINITY;
    for (const auto& p : cur.pts) worst = std::max(worst, glm::dot(n, p) - d);
    if (worst <= slop) continue;  // cuts off (almost) nothing
    next.clear();
    cap.clear();
    for (int f = 0; f < cur.faces(); ++f) {
      const int b = cur.start[f], e = cur.start[f + 1], m = e - b;
      const size_t before = next.pts.size();
      for (int i = 0; i < m; ++i) {
        const glm::dvec3& p = cur.pts[b + i];
        const glm::dvec3& q = cur.pts[b + (i + 1) % m];  // m >= 3 for every kept face
        const double dp = glm::dot(n, p) - d, dq = glm::dot(n, q) - d;
        if (dp <= 0) {
          next.pts.push_back(p);
          if (dp >= -on_plane) cap.push_back(p);
        }
        if ((dp <= 0) != (dq <= 0)) {
          const glm::dvec3 c = cut(p, q, dp, dq);
          next.pts.push_back(c);
          cap.push_back(c);
        }
      }
      if (next.pts.size() - before >= 3) next.close_face();
      else next.pts.resize(before);
    }
    dedupe_small(cap, on_plane);
    if (cap.size() >= 3) {
      order_cap(cap, n);
      for (const auto& p : cap) next.pts.push_back(p);
      next.close_face();
    }
    std::swap(cur, next);
  }
  verts = cur.pts;
  dedupe(verts, on_plane);
  out_vertices.insert(out_vertices.end(), verts.begin(), verts.end());
  return static_cast<int>(verts.size());
}

}  // namespace kcbp
