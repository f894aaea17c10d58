// The vertices of a box cut by half-spaces, by successive plane clipping of a convex polyhedron
// (Sutherland-Hodgman per face, the cut closed by a cap face chained from the cut edges).
// It replaces the general half-space intersection (CGAL, tens of us) for BVH nodes, where the box
// (the node's AABB) bounds the result by construction and a few hundred ns per plane matter.
#pragma once
#include <vector>

#include <glm/vec3.hpp>

namespace kcbp {

// Appends to out_vertices the vertices of {x in [lo, hi] : normals[j] . x <= offsets[j]}.
// The polytope must not be empty: offsets[j] >= min over the box of normals[j] . x (a node's
// planes all touch its own triangles, which lie in its box). Planes that cut off less than
// `slop` (a length) are skipped, which only makes the result larger (still conservative).
// Returns the number of vertices appended.
int clip_box_by_planes(const glm::dvec3& lo, const glm::dvec3& hi, const glm::dvec3* normals,
                       const double* offsets, int k, double slop, std::vector<glm::dvec3>& out_vertices);

}  // namespace kcbp
