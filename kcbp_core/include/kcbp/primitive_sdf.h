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
// Signed distance at x (negative inside) and its unit gradient (outward).
double primitive_sdf(const Primitive& p, const glm::dvec3& x, glm::dvec3* out_gradient = nullptr);
// min over the triangle of primitive_sdf; out_x the point attaining it.
double min_sdf_on_triangle(const Primitive& p, const Tri& t, glm::dvec3& out_x);

}  // namespace kcbp
