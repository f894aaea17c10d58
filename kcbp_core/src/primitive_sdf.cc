#include "kcbp/primitive_sdf.h"

#include <algorithm>
#include <cmath>
#include <string>

#include <glm/geometric.hpp>

#include "kcbp/error.h"

namespace kcbp {
namespace {

using glm::dvec3;

dvec3 unit_or(const dvec3& v, const dvec3& fallback) {
  const double l = glm::length(v);
  return l > 0 ? v / l : fallback;  // l > 0 guards
}

double sdf_box(const dvec3& s, const dvec3& x, dvec3* g) {
  const dvec3 q = glm::abs(x) - s;
  const dvec3 sg(x.x < 0 ? -1 : 1, x.y < 0 ? -1 : 1, x.z < 0 ? -1 : 1);
  const dvec3 qp = glm::max(q, dvec3(0.0));
  const double out = glm::length(qp);
  if (out > 0) {
    if (g) *g = sg * qp / out;  // out > 0
    return out;
  }
  const int m = q.x >= q.y && q.x >= q.z ? 0 : q.y >= q.z ? 1 : 2;
  if (g) *g = dvec3(0.0), (*g)[m] = sg[m];
  return q[m];
}

double sdf_cylinder(double r, double h, const dvec3& x, dvec3* g) {
  const double rho = std::sqrt(x.x * x.x + x.y * x.y);
  const dvec3 radial = rho > 0 ? dvec3(x.x / rho, x.y / rho, 0) : dvec3(1, 0, 0);  // rho > 0 guards
  const double dr = rho - r, dz = std::abs(x.z) - h, sz = x.z < 0 ? -1 : 1;
  if (dr > 0 && dz > 0) {
    const double l = std::sqrt(dr * dr + dz * dz);  // > 0: both terms positive
    if (g) *g = (radial * dr + dvec3(0, 0, sz * dz)) / l;
    return l;
  }
  if (dr >= dz) {
    if (g) *g = radial;
    return dr;
  }
  if (g) *g = dvec3(0, 0, sz);
  return dz;
}

double sdf_ellipsoid(const dvec3& r, const dvec3& x, dvec3* g) {
  // f = k0 (k0 - 1) / k1 with k0 = |x / r|, k1 = |x / r^2| (r > 0 checked by check_primitive).
  auto f = [&](const dvec3& p) {
    const double k0 = glm::length(p / r), k1 = glm::length(p / (r * r));
    return k1 > 0 ? k0 * (k0 - 1) / k1 : -std::min({r.x, r.y, r.z});  // the centre: k1 = 0
  };
  const double v = f(x);
  if (g) {
    const double h = 1e-7 * std::max({r.x, r.y, r.z});
    dvec3 d;
    for (int i = 0; i < 3; ++i) {
      dvec3 e(0.0);
      e[i] = h;
      d[i] = f(x + e) - f(x - e);
    }
    *g = unit_or(d, dvec3(0, 0, 1));
  }
  return v;
}

// Projected gradient descent with step doubling/halving on the triangle.
double descend(const Primitive& p, const Tri& t, dvec3 x, dvec3& out_x) {
  dvec3 g;
  double fx = primitive_sdf(p, x, &g);
  const double scale = bounding_radius(p);
  double step = 0.25 * scale;
  for (int it = 0; it < 80 && step > 1e-10 * scale; ++it) {
    const dvec3 y = closest_on_triangle(x - g * step, t);
    dvec3 gy;
    const double fy = primitive_sdf(p, y, &gy);
    if (fy < fx) x = y, fx = fy, g = gy, step *= 1.5;
    else step *= 0.5;
  }
  out_x = x;
  return fx;
}

}  // namespace

void check_primitive(const Primitive& p) {
  auto bad = [](double v) { return !(v > 0) || !std::isfinite(v); };
  const dvec3& s = p.size;
  bool ok = true;
  switch (p.type) {
    case PrimitiveType::kSphere: ok = !bad(s.x); break;
    case PrimitiveType::kCapsule:
    case PrimitiveType::kCylinder: ok = !bad(s.x) && !bad(s.y); break;
    case PrimitiveType::kEllipsoid:
    case PrimitiveType::kBox: ok = !bad(s.x) && !bad(s.y) && !bad(s.z); break;
  }
  if (!ok)
    throw InputError("collide: primitive size (" + std::to_string(s.x) + ", " + std::to_string(s.y) + ", " +
                     std::to_string(s.z) + ") must be finite and > 0 where the type uses it");
}

double bounding_radius(const Primitive& p) {
  const dvec3& s = p.size;
  switch (p.type) {
    case PrimitiveType::kSphere: return s.x;
    case PrimitiveType::kCapsule: return s.x + s.y;
    case PrimitiveType::kEllipsoid: return std::max({s.x, s.y, s.z});
    case PrimitiveType::kCylinder: return std::sqrt(s.x * s.x + s.y * s.y);
    case PrimitiveType::kBox: return glm::length(s);
  }
  return 0;
}

double support_extent(const Primitive& p, const dvec3& m) {
  const dvec3& s = p.size;
  switch (p.type) {
    case PrimitiveType::kSphere: return s.x * glm::length(m);
    case PrimitiveType::kCapsule: return std::abs(m.z) * s.y + s.x * glm::length(m);
    case PrimitiveType::kCylinder: return std::abs(m.z) * s.y + s.x * std::sqrt(m.x * m.x + m.y * m.y);
    case PrimitiveType::kBox: return std::abs(m.x) * s.x + std::abs(m.y) * s.y + std::abs(m.z) * s.z;
    case PrimitiveType::kEllipsoid: return glm::length(s * m);
  }
  return INFINITY;
}

dvec3 half_extents(const Primitive& p) {
  const dvec3& s = p.size;
  switch (p.type) {
    case PrimitiveType::kSphere: return dvec3(s.x);
    case PrimitiveType::kCapsule: return dvec3(s.x, s.x, s.y + s.x);
    case PrimitiveType::kCylinder: return dvec3(s.x, s.x, s.y);
    case PrimitiveType::kBox:
    case PrimitiveType::kEllipsoid: return s;
  }
  return dvec3(INFINITY);
}

double sdf_distance_ratio(const Primitive& p) {
  // Ellipsoid (sdf_ellipsoid): with g = |x / r| - 1 convex, the distance D from the surface point
  // nearest x obeys D <= g(x) max(r), while the estimate g / |grad g| >= g min(r).
  if (p.type == PrimitiveType::kEllipsoid) return std::max({p.size.x, p.size.y, p.size.z}) / std::min({p.size.x, p.size.y, p.size.z});
  return 1.0;
}

double primitive_sdf(const Primitive& p, const dvec3& x, dvec3* g) {
  const dvec3& s = p.size;
  switch (p.type) {
    case PrimitiveType::kSphere: {
      if (g) *g = unit_or(x, dvec3(0, 0, 1));
      return glm::length(x) - s.x;
    }
    case PrimitiveType::kCapsule: {
      const dvec3 q(0, 0, std::clamp(x.z, -s.y, s.y));
      if (g) *g = unit_or(x - q, dvec3(1, 0, 0));
      return glm::length(x - q) - s.x;
    }
    case PrimitiveType::kEllipsoid: return sdf_ellipsoid(s, x, g);
    case PrimitiveType::kCylinder: return sdf_cylinder(s.x, s.y, x, g);
    case PrimitiveType::kBox: return sdf_box(s, x, g);
  }
  return INFINITY;
}

double min_sdf_on_triangle(const Primitive& p, const Tri& t, dvec3& out_x) {
  const dvec3 c = closest_on_triangle(dvec3(0.0), t);
  if (p.type == PrimitiveType::kSphere) {
    out_x = c;
    return glm::length(c) - p.size.x;
  }
  if (p.type == PrimitiveType::kCapsule) {
    dvec3 ps, pt;
    const double d2 = closest_segment_triangle(dvec3(0, 0, -p.size.y), dvec3(0, 0, p.size.y), t, ps, pt);
    if (d2 > 0) {
      out_x = pt;
      return std::sqrt(d2) - p.size.x;
    }
    return descend(p, t, pt, out_x);  // the axis pierces the triangle: the descent finds the depth
  }
  return descend(p, t, c, out_x);
}

}  // namespace kcbp
