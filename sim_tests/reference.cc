#include "reference.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace kcbp::sim {
namespace {

Vec3 Sub(const Vec3& a, const Vec3& b) { return {a[0] - b[0], a[1] - b[1], a[2] - b[2]}; }
Vec3 Add(const Vec3& a, const Vec3& b) { return {a[0] + b[0], a[1] + b[1], a[2] + b[2]}; }
Vec3 Scale(const Vec3& a, double s) { return {a[0] * s, a[1] * s, a[2] * s}; }
double Dot(const Vec3& a, const Vec3& b) { return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]; }
Vec3 Cross(const Vec3& a, const Vec3& b) {
  return {a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]};
}

// Ericson, Real-Time Collision Detection, 5.1.5: closest point on triangle abc to p.
Vec3 ClosestPoint(const Vec3& p, const Triangle& t) {
  const Vec3 &a = t[0], &b = t[1], &c = t[2];
  Vec3 ab = Sub(b, a), ac = Sub(c, a), ap = Sub(p, a);
  double d1 = Dot(ab, ap), d2 = Dot(ac, ap);
  if (d1 <= 0 && d2 <= 0) return a;
  Vec3 bp = Sub(p, b);
  double d3 = Dot(ab, bp), d4 = Dot(ac, bp);
  if (d3 >= 0 && d4 <= d3) return b;
  double vc = d1 * d4 - d3 * d2;
  if (vc <= 0 && d1 >= 0 && d3 <= 0) return Add(a, Scale(ab, d1 / (d1 - d3)));  // d1 - d3 > 0 here
  Vec3 cp = Sub(p, c);
  double d5 = Dot(ab, cp), d6 = Dot(ac, cp);
  if (d6 >= 0 && d5 <= d6) return c;
  double vb = d5 * d2 - d1 * d6;
  if (vb <= 0 && d2 >= 0 && d6 <= 0) return Add(a, Scale(ac, d2 / (d2 - d6)));  // d2 - d6 > 0 here
  double va = d3 * d6 - d5 * d4;
  if (va <= 0 && (d4 - d3) >= 0 && (d5 - d6) >= 0) {
    return Add(b, Scale(Sub(c, b), (d4 - d3) / ((d4 - d3) + (d5 - d6))));  // sum > 0 here
  }
  double sum = va + vb + vc;
  if (sum <= 0) return a;  // zero-area triangle: any vertex is as good
  return Add(a, Add(Scale(ab, vb / sum), Scale(ac, vc / sum)));
}

}  // namespace

std::vector<Triangle> WorldTriangles(const mjModel* m, const mjData* d, int geom) {
  int mesh = m->geom_dataid[geom];
  const float* vert = m->mesh_vert + 3 * m->mesh_vertadr[mesh];
  const int* face = m->mesh_face + 3 * m->mesh_faceadr[mesh];
  const mjtNum* pos = d->geom_xpos + 3 * geom;
  const mjtNum* mat = d->geom_xmat + 9 * geom;
  std::vector<Triangle> tris(m->mesh_facenum[mesh]);
  for (size_t f = 0; f < tris.size(); ++f) {
    for (int c = 0; c < 3; ++c) {
      const float* v = vert + 3 * face[3 * f + c];
      for (int r = 0; r < 3; ++r) {
        tris[f][c][r] = pos[r] + mat[3 * r] * v[0] + mat[3 * r + 1] * v[1] + mat[3 * r + 2] * v[2];
      }
    }
  }
  return tris;
}

double RayHit(const std::vector<Triangle>& tris, const Vec3& origin, const Vec3& dir) {
  double best = std::numeric_limits<double>::infinity();
  for (const Triangle& t : tris) {  // Moller-Trumbore, two-sided
    Vec3 e1 = Sub(t[1], t[0]), e2 = Sub(t[2], t[0]);
    Vec3 pv = Cross(dir, e2);
    double det = Dot(e1, pv);
    if (std::fabs(det) < 1e-18) continue;  // ray parallel to the triangle
    double inv = 1.0 / det;
    Vec3 tv = Sub(origin, t[0]);
    double u = Dot(tv, pv) * inv;
    if (u < 0 || u > 1) continue;
    Vec3 qv = Cross(tv, e1);
    double v = Dot(dir, qv) * inv;
    if (v < 0 || u + v > 1) continue;
    double s = Dot(e2, qv) * inv;
    if (s >= 0) best = std::min(best, s);
  }
  return best;
}

double Distance(const std::vector<Triangle>& tris, const Vec3& p) {
  double best = std::numeric_limits<double>::infinity();
  for (const Triangle& t : tris) {
    Vec3 q = ClosestPoint(p, t);
    best = std::min(best, std::sqrt(Dot(Sub(p, q), Sub(p, q))));
  }
  return best;
}

double RestHeight(const std::vector<Triangle>& tris, double x, double y, double r, double z_top) {
  // March down in steps of r/4 (small enough not to jump through a wall thinner than r/2),
  // then bisect between the last free height and the first touching one.
  double free_z = z_top, step = r / 4;
  if (Distance(tris, {x, y, free_z}) < r) return free_z;
  double z = free_z;
  for (int i = 0; i < 100000; ++i) {
    z -= step;
    if (Distance(tris, {x, y, z}) < r) break;
    free_z = z;
  }
  double lo = z, hi = free_z;
  while (hi - lo > 1e-6) {
    double mid = 0.5 * (lo + hi);
    (Distance(tris, {x, y, mid}) < r ? lo : hi) = mid;
  }
  return hi;
}

}  // namespace kcbp::sim
