// Signed distance of MuJoCo's primitives (sizes as geom_size, primitive frame, axis z) and its
// minimum over a triangle. Every convex set's signed distance is a convex function, so the
// minimum over a triangle is found by projected gradient descent from the triangle point nearest
// the centre; spheres and separated capsules have closed forms. The ellipsoid's distance is the
// usual first-order estimate (exact on the surface, within a few percent near it).
#pragma once
#include <glm/vec3.hpp>

#include "kcbp/collide.h"
#include "kcbp/triangle_tests.h"

namespace kcbp {

// Throws InputError when a size the type uses is not finite and > 0.
void check_primitive(const Primitive& p);
// Radius of a sphere about the primitive's origin that holds it.
double bounding_radius(const Primitive& p);
// Support function: max over the primitive of dir . x (dir need not be unit). Exact for every
// type, so culls built on it are as tight as a convex test can be (the bounding sphere is not:
// a long cylinder's sphere covers a whole cavity).
double support_extent(const Primitive& p, const glm::dvec3& dir);
// Half extents of the primitive's own box (its axes): the support along x, y, z.
glm::dvec3 half_extents(const Primitive& p);
// The signed distance's worst ratio to the true distance outside: 1 but for the ellipsoid, whose
// first-order estimate is at least the distance times min(r) / max(r). A cull that skips what is
// farther than margin * this ratio skips nothing that primitive_sdf would place within the margin.
double sdf_distance_ratio(const Primitive& p);
// Signed distance at x (negative inside) and its unit gradient (outward).
double primitive_sdf(const Primitive& p, const glm::dvec3& x, glm::dvec3* out_gradient = nullptr);
// min over the triangle of primitive_sdf; out_x the point attaining it.
double min_sdf_on_triangle(const Primitive& p, const Tri& t, glm::dvec3& out_x);

}  // namespace kcbp
