// GJK (Gilbert, Johnson, Keerthi, IEEE J. Robotics and Automation 1988; van den Bergen,
// "A fast and robust GJK implementation", JGT 1999) between two support types (convex.h):
//   1. v = a guess of the closest point of A - B to the origin (the centres' difference);
//   2. w = support of A - B in -v; v . w / |v| is a lower bound on the distance: stop as soon
//      as it exceeds the requested separation (the boolean / margin answer, usually in 1-2 steps);
//   3. stop when w repeats a simplex vertex's index pair (polytopes: exact, no epsilon) or gains
//      less than a relative tolerance (smooth sets);
//   4. add w, replace the simplex by its smallest sub-simplex nearest the origin, v = that point;
//      a tetrahedron holding the origin means overlap.
// All state lives on the stack; the function is pure.
#pragma once
#include <cmath>
#include <cstdint>

#include <glm/geometric.hpp>
#include <glm/vec3.hpp>

#include "kcbp/convex.h"

namespace kcbp {

struct GjkInput {
  glm::dvec3 initial_direction{1, 0, 0};  // frame of the query; a guess of a - b, e.g. centre_A - centre_B
  double separation = 0.0;   // length: answer kSeparated once distance > separation is proven
  double tolerance = 1e-9;   // length: |v| below it counts as touching (overlap); from the shapes' length scale
  double relative_tolerance = 1e-10;  // stop when |v|^2 - v.w <= relative_tolerance * |v|^2 (smooth sets)
  int max_iterations = 64;
};

enum class GjkStatus {
  kSeparated,      // distance > separation (proven by the lower bound)
  kNear,           // converged, 0 < distance <= separation
  kOverlap,        // the origin is in the simplex, or |v| <= tolerance
  kMaxIterations,  // gave up: treat as not separated (callers that cull must be conservative)
};

struct GjkOutput {
  GjkStatus status = GjkStatus::kMaxIterations;
  double lower_bound = 0.0;  // proven: distance >= lower_bound
  double distance = 0.0;     // |v| at exit: an upper bound on the distance (0 on overlap)
  glm::dvec3 point_a{0.0}, point_b{0.0};  // query frame; closest points when kNear / converged
  int iterations = 0;
  // The final simplex: point_a = sum of lambda[i] times A's support point index_a[i] (for
  // polytopes; ~0u for smooth sets). Empty when the origin was found inside a tetrahedron.
  int simplex_size = 0;
  uint32_t simplex_index_a[4] = {0, 0, 0, 0};
  double simplex_lambda[4] = {0, 0, 0, 0};
};

namespace gjk_detail {

struct Vertex {
  glm::dvec3 w, a, b;  // w = a - b
  uint64_t index;
};

// Reduces simplex s[0..n) (s[n-1] newest) to the sub-simplex closest to the origin, writing its
// barycentric weights into lambda. Returns false when the origin lies inside a tetrahedron.
inline bool solve_segment(Vertex* s, int& n, double* lambda) {
  const glm::dvec3 ab = s[1].w - s[0].w;
  const double len2 = glm::dot(ab, ab);
  const double t = len2 > 0 ? -glm::dot(s[0].w, ab) / len2 : 0.0;  // len2 > 0 guards
  if (t <= 0) { n = 1; lambda[0] = 1; return true; }
  if (t >= 1) { s[0] = s[1]; n = 1; lambda[0] = 1; return true; }
  lambda[0] = 1 - t, lambda[1] = t;
  return true;
}

// Closest point of triangle (s[0], s[1], s[2]) to the origin (Ericson 5.1.5 with p = 0).
inline bool solve_triangle(Vertex* s, int& n, double* lambda) {
  const glm::dvec3 a = s[0].w, b = s[1].w, c = s[2].w;
  const glm::dvec3 ab = b - a, ac = c - a, ap = -a;
  const double d1 = glm::dot(ab, ap), d2 = glm::dot(ac, ap);
  if (d1 <= 0 && d2 <= 0) { n = 1; lambda[0] = 1; return true; }
  const glm::dvec3 bp = -b;
  const double d3 = glm::dot(ab, bp), d4 = glm::dot(ac, bp);
  if (d3 >= 0 && d4 <= d3) { s[0] = s[1]; n = 1; lambda[0] = 1; return true; }
  const double vc = d1 * d4 - d3 * d2;
  if (vc <= 0 && d1 >= 0 && d3 <= 0) {
    const double t = d1 / (d1 - d3);  // d1 >= 0 >= d3 and not both 0 (else the first test held)
    n = 2; lambda[0] = 1 - t, lambda[1] = t; return true;
  }
  const glm::dvec3 cp = -c;
  const double d5 = glm::dot(ab, cp), d6 = glm::dot(ac, cp);
  if (d6 >= 0 && d5 <= d6) { s[0] = s[2]; n = 1; lambda[0] = 1; return true; }
  const double vb = d5 * d2 - d1 * d6;
  if (vb <= 0 && d2 >= 0 && d6 <= 0) {
    const double t = d2 / (d2 - d6);  // d2 >= 0 >= d6, not both 0
    s[1] = s[2]; n = 2; lambda[0] = 1 - t, lambda[1] = t; return true;
  }
  const double va = d3 * d6 - d5 * d4;
  if (va <= 0 && (d4 - d3) >= 0 && (d5 - d6) >= 0) {
    const double t = (d4 - d3) / ((d4 - d3) + (d5 - d6));  // both terms >= 0, not both 0
    s[0] = s[1], s[1] = s[2]; n = 2; lambda[0] = 1 - t, lambda[1] = t; return true;
  }
  const double sum = va + vb + vc;
  if (!(sum > 0)) { n = 1; lambda[0] = 1; s[0] = s[2]; return true; }  // flat: keep the newest point
  lambda[0] = va / sum, lambda[1] = vb / sum, lambda[2] = vc / sum;
  n = 3;
  return true;
}

inline bool solve_tetrahedron(Vertex* s, int& n, double* lambda) {
  static constexpr int kFace[4][4] = {{0, 1, 2, 3}, {0, 1, 3, 2}, {0, 2, 3, 1}, {1, 2, 3, 0}};  // 3 of a face, then the opposite
  bool inside = true;
  double best = INFINITY;
  Vertex keep[3];
  int keep_n = 0;
  double keep_lambda[3] = {1, 0, 0};
  for (const auto& f : kFace) {
    const glm::dvec3 a = s[f[0]].w, nrm = glm::cross(s[f[1]].w - a, s[f[2]].w - a);
    const double side_d = glm::dot(nrm, s[f[3]].w - a), side_o = glm::dot(nrm, -a);
    const bool outside = side_d == 0 || (side_d > 0 ? side_o < 0 : side_o > 0);  // flat tetrahedron: try every face
    if (!outside) continue;
    inside = false;
    Vertex t[3] = {s[f[0]], s[f[1]], s[f[2]]};
    int tn = 3;
    double tl[3];
    solve_triangle(t, tn, tl);
    glm::dvec3 v(0.0);
    for (int i = 0; i < tn; ++i) v += t[i].w * tl[i];
    const double d2 = glm::dot(v, v);
    if (d2 < best) {
      best = d2, keep_n = tn;
      for (int i = 0; i < tn; ++i) keep[i] = t[i], keep_lambda[i] = tl[i];
    }
  }
  if (inside) return false;
  n = keep_n;
  for (int i = 0; i < n; ++i) s[i] = keep[i], lambda[i] = keep_lambda[i];
  return true;
}

}  // namespace gjk_detail

template <class A, class B>
GjkOutput gjk(const A& shape_a, const B& shape_b, const GjkInput& in) {
  using gjk_detail::Vertex;
  GjkOutput out;
  Vertex s[4];
  double lambda[4] = {1, 0, 0, 0};
  int n = 0;
  glm::dvec3 v = in.initial_direction;
  if (glm::dot(v, v) == 0) v = glm::dvec3(1, 0, 0);
  const double sep2 = in.separation * in.separation, tol2 = in.tolerance * in.tolerance;
  auto finish_points = [&] {
    out.point_a = out.point_b = glm::dvec3(0.0);
    for (int i = 0; i < n; ++i) out.point_a += s[i].a * lambda[i], out.point_b += s[i].b * lambda[i];
    out.simplex_size = n;
    for (int i = 0; i < n; ++i) out.simplex_index_a[i] = static_cast<uint32_t>(s[i].index >> 32), out.simplex_lambda[i] = lambda[i];
  };
  for (out.iterations = 1; out.iterations <= in.max_iterations; ++out.iterations) {
    Vertex w;
    uint32_t ia = 0, ib = 0;
    w.a = shape_a.support(-v, ia);
    w.b = shape_b.support(v, ib);
    w.w = w.a - w.b;
    w.index = ia == kSmoothIndex || ib == kSmoothIndex ? ~uint64_t(0) : (uint64_t(ia) << 32) | ib;
    const double vw = glm::dot(v, w.w), v2 = glm::dot(v, v);
    if (vw > 0) {
      const double lb = vw / std::sqrt(v2);  // v2 > 0: v is never zero here (checked below)
      if (lb > out.lower_bound) out.lower_bound = lb;
      if (vw * vw > sep2 * v2) { out.status = GjkStatus::kSeparated; out.distance = std::sqrt(v2); finish_points(); return out; }
    }
    bool repeat = false;
    for (int i = 0; i < n; ++i) repeat |= w.index != ~uint64_t(0) && s[i].index == w.index;
    if (n > 0 && (repeat || v2 - vw <= in.relative_tolerance * v2)) {
      out.distance = std::sqrt(v2);
      out.status = out.distance > in.separation ? GjkStatus::kSeparated : GjkStatus::kNear;
      finish_points();
      return out;
    }
    s[n++] = w;
    bool ok = true;
    switch (n) {
      case 1: lambda[0] = 1; break;
      case 2: ok = gjk_detail::solve_segment(s, n, lambda); break;
      case 3: ok = gjk_detail::solve_triangle(s, n, lambda); break;
      default: ok = gjk_detail::solve_tetrahedron(s, n, lambda); break;
    }
    if (!ok) { out.status = GjkStatus::kOverlap; out.distance = 0; n = 0; return out; }
    v = glm::dvec3(0.0);
    for (int i = 0; i < n; ++i) v += s[i].w * lambda[i];
    if (glm::dot(v, v) <= tol2) { out.status = GjkStatus::kOverlap; out.distance = 0; finish_points(); return out; }
  }
  out.status = GjkStatus::kMaxIterations;
  out.distance = glm::length(v);
  finish_points();
  return out;
}

}  // namespace kcbp
