// Approximate inner convex hull after Bentley, Faust and Preparata (CACM 1982), in 3-D as in the
// thesis (section 2.1.1): a grid of xi x xi cells over a plane, the lowest and highest point
// along the third axis in every cell, plus the extreme points of the first grid axis; the exact
// hull of those at most 2 (xi + 2)^2 points lies inside the true hull and resembles it.
//
// The thesis grids the x-y plane. kcbp grids the plane of the two largest principal axes of the
// point set, so flat and elongated inputs get their cells where the points are.
#pragma once
#include <vector>

#include <glm/mat3x3.hpp>
#include <glm/vec3.hpp>

#include "kcbp/hull.h"

namespace kcbp {

struct ApproxHull {
  std::vector<uint32_t> extreme_points;  // indices of the grid extremes in the input
  ConvexHull hull;                       // exact hull of the extremes; faces give k-means samples
  glm::dmat3 axes;                       // columns: grid axes u, v and the third axis w
};

// Principal axes of a point set (columns, unit, by decreasing spread) and its centroid.
void principal_axes(const std::vector<glm::dvec3>& points, glm::dmat3& out_axes, glm::dvec3& out_centroid);

// grid >= 1. Throws InputError when the extremes span no volume. threads: how many scan the
// points, 0 for one per core (up to 8) from 2^17 points on and one below; the answer is the same
// for any count (ties go to the first point either way).
ApproxHull approximate_hull(const std::vector<glm::dvec3>& points, int grid, unsigned threads = 0);

}  // namespace kcbp
