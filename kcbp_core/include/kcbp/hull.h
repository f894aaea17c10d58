// Exact convex hull of a point set (CGAL's convex_hull_3 with exact predicates). The only
// header through which the rest of kcbp reaches CGAL's hull code.
#pragma once
#include <array>
#include <cstdint>
#include <vector>

#include <glm/vec3.hpp>

namespace kcbp {

struct HullFace {
  glm::dvec3 normal;   // unit outward normal
  double area = 0.0;
  std::vector<uint32_t> vertices;  // indices into ConvexHull::points, counter-clockwise from outside
};

struct ConvexHull {
  std::vector<glm::dvec3> points;  // the hull's vertices (a subset of the input)
  std::vector<uint32_t> source;    // (points) index of each hull vertex in the input
  std::vector<std::array<uint32_t, 3>> triangles;  // counter-clockwise from outside
  double volume = 0.0;
  // Coplanar triangles merged into planar faces (polygons), for callers that want faces.
  std::vector<HullFace> merged_faces() const;
};

// Throws InputError when the points span no volume (fewer than 4 affinely independent points).
// `what` names the input in that message.
ConvexHull exact_hull(const std::vector<glm::dvec3>& points, const char* what = "point set");

// Whether the points hold 4 affinely independent ones, decided with exact predicates. O(n).
bool spans_volume(const std::vector<glm::dvec3>& points);

}  // namespace kcbp
