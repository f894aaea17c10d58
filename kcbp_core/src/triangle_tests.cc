#include "kcbp/triangle_tests.h"

#include <algorithm>
#include <cmath>

#include <glm/geometric.hpp>

namespace kcbp {
namespace {

using glm::cross;
using glm::dot;
using glm::dvec3;

inline bool is_zero(const dvec3& v) { return v.x == 0 && v.y == 0 && v.z == 0; }

// The points where triangle t meets the plane with signed vertex distances d (not all zero, not
// all of one strict sign): vertices on the plane and strict sign changes along edges. 1 or 2 points.
int plane_section(const Tri& t, const double d[3], dvec3 out[3]) {
  int n = 0;
  for (int i = 0; i < 3; ++i) {
    const int j = (i + 1) % 3;
    if (d[i] == 0) out[n++] = t.v[i];
    if ((d[i] < 0 && d[j] > 0) || (d[i] > 0 && d[j] < 0)) {
      const double s = d[i] / (d[i] - d[j]);  // d[i] - d[j] != 0: strict opposite signs
      out[n++] = t.v[i] + (t.v[j] - t.v[i]) * s;
    }
  }
  return n;  // <= 2 when not coplanar: at most two edges cross a plane or one edge plus one vertex
}

// 2-D helpers for the coplanar case, in the coordinate plane that drops axis `drop`.
struct P2 { double x, y; };
P2 proj(const dvec3& p, int drop) { return drop == 0 ? P2{p.y, p.z} : drop == 1 ? P2{p.x, p.z} : P2{p.x, p.y}; }
double orient(P2 a, P2 b, P2 c) { return (b.x - a.x) * (c.y - a.y) - (b.y - a.y) * (c.x - a.x); }
bool seg_seg_2d(P2 a, P2 b, P2 c, P2 d) {
  const double o1 = orient(a, b, c), o2 = orient(a, b, d), o3 = orient(c, d, a), o4 = orient(c, d, b);
  if (((o1 > 0 && o2 < 0) || (o1 < 0 && o2 > 0)) && ((o3 > 0 && o4 < 0) || (o3 < 0 && o4 > 0))) return true;
  auto on = [](P2 p, P2 q, P2 r) {  // r on segment pq, given collinear
    return std::min(p.x, q.x) <= r.x && r.x <= std::max(p.x, q.x) && std::min(p.y, q.y) <= r.y && r.y <= std::max(p.y, q.y);
  };
  return (o1 == 0 && on(a, b, c)) || (o2 == 0 && on(a, b, d)) || (o3 == 0 && on(c, d, a)) || (o4 == 0 && on(c, d, b));
}
bool point_in_tri_2d(P2 p, P2 a, P2 b, P2 c) {
  const double o1 = orient(a, b, p), o2 = orient(b, c, p), o3 = orient(c, a, p);
  return (o1 >= 0 && o2 >= 0 && o3 >= 0) || (o1 <= 0 && o2 <= 0 && o3 <= 0);
}

bool coplanar_overlap(const Tri& a, const Tri& b, const dvec3& n, TriTriOutput* out) {
  const dvec3 an(std::abs(n.x), std::abs(n.y), std::abs(n.z));
  const int drop = an.x >= an.y && an.x >= an.z ? 0 : an.y >= an.z ? 1 : 2;
  P2 pa[3], pb[3];
  for (int i = 0; i < 3; ++i) pa[i] = proj(a.v[i], drop), pb[i] = proj(b.v[i], drop);
  bool hit = false;
  dvec3 where = a.v[0];
  // The reported point lies in the overlap: where the two edges cross (not an edge's midpoint,
  // which can be far outside it and would mislead contact depths measured from such points).
  for (int i = 0; i < 3 && !hit; ++i)
    for (int j = 0; j < 3 && !hit; ++j) {
      const P2 p0 = pa[i], p1 = pa[(i + 1) % 3], q0 = pb[j], q1 = pb[(j + 1) % 3];
      if (!seg_seg_2d(p0, p1, q0, q1)) continue;
      hit = true;
      const double o3 = orient(q0, q1, p0), o4 = orient(q0, q1, p1);
      if (o3 != o4) {
        const double t = std::clamp(o3 / (o3 - o4), 0.0, 1.0);  // o3 != o4 guards the division
        where = a.v[i] + t * (a.v[(i + 1) % 3] - a.v[i]);
      } else {
        // Collinear edges: an endpoint of one that lies on the other is in the overlap.
        auto on = [](P2 u, P2 v, P2 r) { return std::min(u.x, v.x) <= r.x && r.x <= std::max(u.x, v.x) && std::min(u.y, v.y) <= r.y && r.y <= std::max(u.y, v.y); };
        where = on(q0, q1, p0) ? a.v[i] : on(q0, q1, p1) ? a.v[(i + 1) % 3] : on(p0, p1, q0) ? b.v[j] : b.v[(j + 1) % 3];
      }
    }
  if (!hit && point_in_tri_2d(pa[0], pb[0], pb[1], pb[2])) hit = true, where = a.v[0];
  if (!hit && point_in_tri_2d(pb[0], pa[0], pa[1], pa[2])) hit = true, where = b.v[0];
  if (hit && out) out->p = out->q = where, out->coplanar = true;
  return hit;
}

}  // namespace

bool tri_tri_intersect(const Tri& a, const Tri& b, TriTriOutput* out) {
  return tri_tri_intersect(a, cross(a.v[1] - a.v[0], a.v[2] - a.v[0]), b, out);
}

bool tri_tri_intersect(const Tri& a, const dvec3& na, const Tri& b, TriTriOutput* out) {
  const dvec3 nb = cross(b.v[1] - b.v[0], b.v[2] - b.v[0]);
  if (is_zero(nb)) return false;
  double da[3];
  for (int i = 0; i < 3; ++i) da[i] = dot(nb, a.v[i] - b.v[0]);
  if ((da[0] > 0 && da[1] > 0 && da[2] > 0) || (da[0] < 0 && da[1] < 0 && da[2] < 0)) return false;
  if (is_zero(na)) return false;
  double db[3];
  for (int i = 0; i < 3; ++i) db[i] = dot(na, b.v[i] - a.v[0]);
  if ((db[0] > 0 && db[1] > 0 && db[2] > 0) || (db[0] < 0 && db[1] < 0 && db[2] < 0)) return false;
  if (da[0] == 0 && da[1] == 0 && da[2] == 0) return coplanar_overlap(a, b, na, out);
  if (db[0] == 0 && db[1] == 0 && db[2] == 0) return coplanar_overlap(a, b, na, out);
  // Each triangle crosses the other's plane in a segment on the planes' common line L (direction
  // D); the triangles meet iff the two segments overlap on L.
  dvec3 sa[3], sb[3];
  const int ma = plane_section(a, da, sa), mb = plane_section(b, db, sb);
  if (ma == 0 || mb == 0) return false;  // cannot happen for mixed signs; kept for safety
  if (ma == 1) sa[1] = sa[0];
  if (mb == 1) sb[1] = sb[0];
  const dvec3 D = cross(na, nb);
  double ta0 = dot(D, sa[0]), ta1 = dot(D, sa[1]), tb0 = dot(D, sb[0]), tb1 = dot(D, sb[1]);
  if (ta0 > ta1) std::swap(ta0, ta1), std::swap(sa[0], sa[1]);
  if (tb0 > tb1) std::swap(tb0, tb1), std::swap(sb[0], sb[1]);
  if (ta1 < tb0 || tb1 < ta0) return false;
  if (out) {
    out->p = ta0 >= tb0 ? sa[0] : sb[0];
    out->q = ta1 <= tb1 ? sa[1] : sb[1];
    out->coplanar = false;
  }
  return true;
}

namespace {

// The largest delta (>= 0) for which det[u, v, w] (value `det`, |u| |v| |w| = lu lv lw), its
// vectors moved by at most delta times (eu, ev, ew), surely keeps its sign. With x_i = e_i delta /
// L_i the change is at most lu lv lw ((1 + x_u)(1 + x_v)(1 + x_w) - 1) <= lu lv lw (sum x)(1 +
// max x)^2 (multilinearity, Hadamard's bound); delta is held to x_i <= 0.1, where that is at most
// 1.21 c1 delta, c1 = eu lv lw + ev lu lw + ew lu lv (measured: a cube root and a square root per
// determinant for the exact cubic were a quarter of the bowl stack's step). 1e-9 lu lv lw of the
// value is kept back for rounding, far more than the double tests lose.
double sign_margin(double det, double lu, double lv, double lw, double eu, double ev, double ew) {
  const double volume = lu * lv * lw;
  const double margin = std::abs(det) - 1e-9 * volume;
  const double c1 = eu * lv * lw + ev * lu * lw + ew * lu * lv;
  if (!(margin > 0) || !(c1 > 0)) return 0.0;
  double d = margin / (1.21 * c1);
  if (eu > 0) d = std::min(d, 0.1 * lu / eu);
  if (ev > 0) d = std::min(d, 0.1 * lv / ev);
  if (ew > 0) d = std::min(d, 0.1 * lw / ew);
  return d;
}

double orient(const dvec3& a, const dvec3& b, const dvec3& c, const dvec3& d) { return dot(b - a, cross(c - a, d - a)); }

// How far the moving points may go while edge pq keeps crossing triangle t's interior, given the
// signed volumes dp = orient(t, p), dq = orient(t, q) (opposite signs: the edge straddles t's
// plane): t's corners move by `mt` per unit delta (0 or 1), the edge's ends by `me`. 0 when the
// edge passes beside t.
double crossing_margin(const dvec3& p, const dvec3& q, double dp, double dq, const Tri& t, double mt, double me) {
  const dvec3 &a = t.v[0], &b = t.v[1], &c = t.v[2];
  const double e1 = orient(p, q, a, b), e2 = orient(p, q, b, c), e3 = orient(p, q, c, a);
  if (!((e1 > 0 && e2 > 0 && e3 > 0) || (e1 < 0 && e2 < 0 && e3 < 0))) return 0.0;
  // A difference of two moving points moves by at most twice; of a moving and a fixed one, once.
  const double tt = 2 * mt, te = mt + me, ee = 2 * me;
  const double ab = glm::length(b - a), ac = glm::length(c - a), pq = glm::length(q - p);
  const double pa = glm::length(a - p), pb = glm::length(b - p), pc = glm::length(c - p), qa = glm::length(q - a);
  double d = sign_margin(dp, ab, ac, pa, tt, tt, te);  // det[b - a, c - a, p - a]
  d = std::min(d, sign_margin(dq, ab, ac, qa, tt, tt, te));
  d = std::min(d, sign_margin(e1, pq, pa, pb, ee, te, te));  // det[q - p, a - p, b - p]
  d = std::min(d, sign_margin(e2, pq, pb, pc, ee, te, te));
  d = std::min(d, sign_margin(e3, pq, pc, pa, ee, te, te));
  return d;
}

// The edges of `e` straddling the plane of `t` (signed volumes s, orient(t, vertex)) against t.
double crossings(const Tri& e, const double s[3], const Tri& t, double mt, double me) {
  double best = 0.0;
  for (int i = 0; i < 3; ++i) {
    const int j = (i + 1) % 3;
    if ((s[i] > 0 && s[j] < 0) || (s[i] < 0 && s[j] > 0)) best = std::max(best, crossing_margin(e.v[i], e.v[j], s[i], s[j], t, mt, me));
  }
  return best;
}

}  // namespace

double tri_tri_robustness(const Tri& a, const Tri& b) {
  double sa[3], sb[3];  // a's corners against b's plane, b's against a's: orient(t, vertex)
  for (int i = 0; i < 3; ++i) sa[i] = orient(b.v[0], b.v[1], b.v[2], a.v[i]), sb[i] = orient(a.v[0], a.v[1], a.v[2], b.v[i]);
  return std::max(crossings(a, sa, b, 1.0, 0.0), crossings(b, sb, a, 0.0, 1.0));  // b moves
}

dvec3 closest_on_triangle(const dvec3& p, const Tri& t) {
  const dvec3 &a = t.v[0], &b = t.v[1], &c = t.v[2];
  const dvec3 ab = b - a, ac = c - a, ap = p - a;
  const double d1 = dot(ab, ap), d2 = dot(ac, ap);
  if (d1 <= 0 && d2 <= 0) return a;
  const dvec3 bp = p - b;
  const double d3 = dot(ab, bp), d4 = dot(ac, bp);
  if (d3 >= 0 && d4 <= d3) return b;
  const double vc = d1 * d4 - d3 * d2;
  if (vc <= 0 && d1 >= 0 && d3 <= 0) {
    const double den = d1 - d3;  // > 0 here unless ab is zero, then a == b and a is as good
    return den > 0 ? a + ab * (d1 / den) : a;
  }
  const dvec3 cp = p - c;
  const double d5 = dot(ab, cp), d6 = dot(ac, cp);
  if (d6 >= 0 && d5 <= d6) return c;
  const double vb = d5 * d2 - d1 * d6;
  if (vb <= 0 && d2 >= 0 && d6 <= 0) {
    const double den = d2 - d6;  // > 0 unless ac is zero
    return den > 0 ? a + ac * (d2 / den) : a;
  }
  const double va = d3 * d6 - d5 * d4;
  if (va <= 0 && (d4 - d3) >= 0 && (d5 - d6) >= 0) {
    const double den = (d4 - d3) + (d5 - d6);  // > 0 unless bc is zero
    return den > 0 ? b + (c - b) * ((d4 - d3) / den) : b;
  }
  const double sum = va + vb + vc;  // twice the squared area times... > 0 for a proper triangle
  if (!(sum > 0)) return a;         // degenerate triangle: every region test above failed
  return a + ab * (vb / sum) + ac * (vc / sum);
}

double closest_segment_segment(const dvec3& p0, const dvec3& p1, const dvec3& q0, const dvec3& q1, dvec3& out_p,
                               dvec3& out_q) {
  const dvec3 d1 = p1 - p0, d2 = q1 - q0, r = p0 - q0;
  const double a = dot(d1, d1), e = dot(d2, d2), f = dot(d2, r);
  double s = 0, t = 0;
  if (a <= 0 && e <= 0) {
    s = t = 0;
  } else if (a <= 0) {
    t = std::clamp(f / e, 0.0, 1.0);  // e > 0 in this branch
  } else {
    const double c = dot(d1, r);
    if (e <= 0) {
      s = std::clamp(-c / a, 0.0, 1.0);  // a > 0
    } else {
      const double b = dot(d1, d2), denom = a * e - b * b;
      s = denom > 0 ? std::clamp((b * f - c * e) / denom, 0.0, 1.0) : 0.0;  // denom 0: parallel, any s
      t = (b * s + f) / e;  // e > 0
      if (t < 0) t = 0, s = std::clamp(-c / a, 0.0, 1.0);
      else if (t > 1) t = 1, s = std::clamp((b - c) / a, 0.0, 1.0);
    }
  }
  out_p = p0 + d1 * s;
  out_q = q0 + d2 * t;
  const dvec3 d = out_p - out_q;
  return dot(d, d);
}

double ray_triangle(const dvec3& o, const dvec3& d, double t_max, const Tri& tri) {
  const dvec3 e1 = tri.v[1] - tri.v[0], e2 = tri.v[2] - tri.v[0];
  const dvec3 pv = cross(d, e2);
  const double det = dot(e1, pv);
  if (det == 0) return -1;  // ray parallel to the plane (or degenerate triangle)
  const double inv = 1.0 / det;  // det != 0
  const dvec3 tv = o - tri.v[0];
  const double u = dot(tv, pv) * inv;
  if (u < 0 || u > 1) return -1;
  const dvec3 qv = cross(tv, e1);
  const double v = dot(d, qv) * inv;
  if (v < 0 || u + v > 1) return -1;
  const double t = dot(e2, qv) * inv;
  return t >= 0 && t <= t_max ? t : -1;
}

double closest_segment_triangle(const dvec3& s0, const dvec3& s1, const Tri& t, dvec3& out_s, dvec3& out_t) {
  const double hit = ray_triangle(s0, s1 - s0, 1.0, t);
  if (hit >= 0) {
    out_s = out_t = s0 + (s1 - s0) * hit;
    return 0;
  }
  double best = INFINITY;
  auto consider = [&](const dvec3& a, const dvec3& b) {
    const dvec3 d = a - b;
    const double d2 = dot(d, d);
    if (d2 < best) best = d2, out_s = a, out_t = b;
  };
  consider(s0, closest_on_triangle(s0, t));
  consider(s1, closest_on_triangle(s1, t));
  for (int i = 0; i < 3; ++i) {
    dvec3 p, q;
    closest_segment_segment(s0, s1, t.v[i], t.v[(i + 1) % 3], p, q);
    consider(p, q);
  }
  return best;
}

double closest_tri_tri(const Tri& a, const Tri& b, dvec3& out_a, dvec3& out_b) {
  double best = INFINITY;
  auto consider = [&](const dvec3& p, const dvec3& q) {
    const dvec3 d = p - q;
    const double d2 = dot(d, d);
    if (d2 < best) best = d2, out_a = p, out_b = q;
  };
  for (int i = 0; i < 3; ++i) {
    consider(a.v[i], closest_on_triangle(a.v[i], b));
    consider(closest_on_triangle(b.v[i], a), b.v[i]);
    for (int j = 0; j < 3; ++j) {
      dvec3 p, q;
      closest_segment_segment(a.v[i], a.v[(i + 1) % 3], b.v[j], b.v[(j + 1) % 3], p, q);
      consider(p, q);
    }
  }
  return best;
}

}  // namespace kcbp
