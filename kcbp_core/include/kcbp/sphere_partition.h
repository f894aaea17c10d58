// Equal-area partition of the unit sphere into exactly k regions (Deserno, "How to generate
// equidistributed points on the surface of a sphere", 2004; thesis algorithm 2), returning the
// region centres as unit normals. These seed the k-means of the k-CBP normals and, unclustered,
// give the "equal-area" baseline.
#pragma once
#include <vector>

#include <glm/vec3.hpp>

namespace kcbp {

// k >= 1. Deterministic. Bands of constant polar angle at the band centres pi (m + 1/2) / M (the
// thesis's pi m / M puts a band on the pole that holds no point); the points per band are
// apportioned by largest remainder so that they sum to exactly k.
std::vector<glm::dvec3> equal_area_normals(int k);

}  // namespace kcbp
