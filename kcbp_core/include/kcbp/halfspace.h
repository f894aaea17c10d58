// Half-space intersection by dual mapping (thesis section 2.3.2; Preparata and Shamos): with the
// origin moved to a strictly interior point c, the plane n . x = d maps to the dual point
// n / (d - n . c); the hull of the dual points is the polar of the polytope, its facets are the
// polytope's vertices and its vertices the planes that form faces. Planes whose dual point is not
// a hull vertex do not touch the polytope in a face and are reported as redundant. Planes whose
// normals agree to 1e-10 count once (the tightest); where the dual's facet vertices are too
// ill-conditioned to assemble (planes 1e-10 to 1e-5 rad apart), a box clipped plane by plane
// gives the polytope instead, its faces from the exact hull of the clipped vertices.
#pragma once
#include <vector>

#include <glm/vec3.hpp>

#include "kcbp/polytope.h"

namespace kcbp {

// Fills vertices, faces, neighbours, redundant planes and volume of `io_polytope` from its
// normals and offsets. `interior` must satisfy n_i . c < d_i for every plane; throws InputError
// when it does not, or when the intersection is unbounded.
void intersect_halfspaces(Polytope& io_polytope, const glm::dvec3& interior);

// The test oracle (thesis algorithm 5): every triple of planes by Cramer's rule, kept when inside
// all the others within `tolerance`. O(k^4); returns the vertices, duplicates merged.
std::vector<glm::dvec3> enumerate_vertices(const std::vector<glm::dvec3>& normals,
                                           const std::vector<double>& offsets, double tolerance);

}  // namespace kcbp
