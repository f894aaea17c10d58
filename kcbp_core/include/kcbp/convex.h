// Support functions as small value types, composed the way Jolt composes convex shapes
// (TransformedConvexObject, AddConvexRadius); GJK forms the Minkowski difference A - B itself
// so it can keep both witness points and pack the two indices into one key. A support type S has
//   glm::dvec3 support(const glm::dvec3& dir, uint32_t& out_index) const;
// returning a point of the set that maximises dir . x, and in out_index the point's index for
// polytopes (GJK stops when an index pair repeats) or kSmoothIndex for smooth sets.
// `dir` need not be unit. GJK (gjk.h) is a template over two of them: no virtual calls.
#pragma once
#include <cmath>
#include <cstdint>
#include <limits>

#include <glm/geometric.hpp>
#include <glm/mat3x3.hpp>
#include <glm/vec3.hpp>

namespace kcbp {

constexpr uint32_t kSmoothIndex = 0xfffffffeu;  // a support point with no discrete identity

// The convex hull of n points, by brute force, in the points' own precision: for the 6 to 100
// float points of a BVH node this beats hill climbing (no adjacency walk, no plateau handling,
// one branch-free loop).
template <class Point>  // glm::vec3 or glm::dvec3
struct PointSetSupport {
  const Point* points = nullptr;  // (n)
  uint32_t n = 0;                 // >= 1
  glm::dvec3 support(const glm::dvec3& dir, uint32_t& out_index) const {
    using S = typename Point::value_type;
    const S dx = static_cast<S>(dir.x), dy = static_cast<S>(dir.y), dz = static_cast<S>(dir.z);
    S best = -std::numeric_limits<S>::infinity();
    uint32_t bi = 0;
    for (uint32_t i = 0; i < n; ++i) {
      const S v = points[i].x * dx + points[i].y * dy + points[i].z * dz;
      if (v > best) best = v, bi = i;
    }
    out_index = bi;
    return glm::dvec3(points[bi]);
  }
};
using PointsSupport = PointSetSupport<glm::vec3>;  // a BVH node's vertices

// The origin alone (GJK then finds the point of the other set nearest the origin).
struct OriginSupport {
  glm::dvec3 support(const glm::dvec3&, uint32_t& out_index) const { return out_index = 0, glm::dvec3(0.0); }
};

// A triangle (or any 3 points) in double.
struct TriangleSupport {
  glm::dvec3 v[3];
  glm::dvec3 support(const glm::dvec3& dir, uint32_t& out_index) const {
    const double a = glm::dot(v[0], dir), b = glm::dot(v[1], dir), c = glm::dot(v[2], dir);
    out_index = a >= b ? (a >= c ? 0 : 2) : (b >= c ? 1 : 2);
    return v[out_index];
  }
};

// inner placed by x -> rotation * x + translation.
template <class S>
struct Transformed {
  S inner;
  glm::dmat3 rotation{1.0};
  glm::dvec3 translation{0.0};
  glm::dvec3 support(const glm::dvec3& dir, uint32_t& out_index) const {
    return rotation * inner.support(glm::transpose(rotation) * dir, out_index) + translation;
  }
};

// inner inflated by a ball of the given radius (Minkowski sum): capsules from segments, etc.
template <class S>
struct AddConvexRadius {
  S inner;
  double radius = 0.0;
  glm::dvec3 support(const glm::dvec3& dir, uint32_t& out_index) const {
    const double len = glm::length(dir);
    const glm::dvec3 p = inner.support(dir, out_index);
    out_index = kSmoothIndex;  // the sphere part has no vertices
    return len > 0 ? p + dir * (radius / len) : p;  // len > 0 guards the division
  }
};

}  // namespace kcbp
