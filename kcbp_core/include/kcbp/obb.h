// Oriented bounding boxes (Gottschalk et al., "OBBTree", SIGGRAPH 1996): fitted as FCL fits
// them (axes from the covariance of the points, extents from their projections) and tested by
// the 15 separating axes of two boxes (Ericson, Real-Time Collision Detection 4.4.1).
#pragma once
#include <vector>

#include <glm/mat3x3.hpp>
#include <glm/vec3.hpp>

namespace kcbp {

struct Obb {
  glm::vec3 center{0.f};
  glm::mat3 axes{1.f};  // columns: unit box axes
  glm::vec3 half{0.f};  // half extents along the axes
};

// The box of `points` (at least one), its half extents grown by `pad`, which must cover the float
// rounding of centre and axes (about 1e-6 of the points' coordinates).
Obb fit_obb(const std::vector<glm::dvec3>& points, double pad);

// The gap along the first of the 15 axes that keeps the boxes (as below) farther apart than
// `sep`: a lower bound on their distance; -INFINITY where none does. (The largest gap over all
// 15 would prove more separation but costs every axis of every culled pair: measured, 2-4% more
// instructions on cold resting queries.)
float obb_separation(const Obb& a, const Obb& b, const glm::mat3& r, const glm::vec3& t, float sep);
// False when the boxes (a in frame A, b in frame B; B in A is rotation r, translation t) are
// farther apart than `sep` along one of the 15 axes.
bool obb_overlap(const Obb& a, const Obb& b, const glm::mat3& r, const glm::vec3& t, float sep);

}  // namespace kcbp
