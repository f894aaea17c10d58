// Exact-as-double tests on triangles: triangle-triangle intersection with its segment (after
// Moller, "A fast triangle-triangle intersection test", JGT 1997: plane-side rejection, then the
// two triangles' intervals on the planes' common line), closest points between triangles, a
// point, a segment, and rays.
//
// Zero-area triangles (normal exactly zero) never intersect anything: they bound no area and
// their plane is undefined. Every function is pure and thread-safe.
#pragma once
#include <glm/vec3.hpp>

namespace kcbp {

struct Tri {
  glm::dvec3 v[3];
};

struct TriTriOutput {
  glm::dvec3 p{0.0}, q{0.0};  // the intersection segment (same frame as the input), p == q for a point
  bool coplanar = false;       // coplanar overlap: p, q span part of the overlap only
};

// True when the closed triangles share a point. Plane-side signs are exact double products;
// a vertex exactly on the other plane counts as touching.
bool tri_tri_intersect(const Tri& a, const Tri& b, TriTriOutput* out = nullptr);
// The same, with a's plane normal given: a_cross = cross(a.v[1] - a.v[0], a.v[2] - a.v[0]), as
// the plain overload computes it (the answer is then bit for bit that one's). The mesh-mesh query
// passes A's precomputed ones (MeshBvh::triangle_cross): A's triangles are in their own frame.
bool tri_tri_intersect(const Tri& a, const glm::dvec3& a_cross, const Tri& b, TriTriOutput* out = nullptr);

// How far b's vertices may each move (a fixed) while the triangles surely still intersect: the
// largest delta for which some edge of one keeps piercing the other's interior, each of the five
// orientation determinants of that crossing (Shewchuk's orient3d, as doubles) keeping its strict
// sign. A determinant det[u, v, w] moved by at most |du|, |dv|, |dw| changes by at most
// (|u| + |du|)(|v| + |dv|)(|w| + |dw|) - |u||v||w| (multilinearity and Hadamard's bound); each
// keeps a share 1e-9 |u||v||w| of its value for rounding, far above what the double tests lose,
// so tri_tri_intersect finds such a pair too. 0 where no crossing is that clear (touching,
// coplanar, zero-area, apart). Temporal coherence uses it to skip the exact test of a pair that
// cannot have come apart since (collide_mesh.cc, run_candidates).
double tri_tri_robustness(const Tri& a, const Tri& b);

// Closest point on triangle t to p (Ericson, Real-Time Collision Detection, 5.1.5).
glm::dvec3 closest_on_triangle(const glm::dvec3& p, const Tri& t);

// Closest points between segments p0p1 and q0q1 (Ericson 5.1.9); returns squared distance.
double closest_segment_segment(const glm::dvec3& p0, const glm::dvec3& p1, const glm::dvec3& q0,
                               const glm::dvec3& q1, glm::dvec3& out_p, glm::dvec3& out_q);

// Closest points between segment s0s1 and triangle t; returns squared distance (0 when they cross).
double closest_segment_triangle(const glm::dvec3& s0, const glm::dvec3& s1, const Tri& t, glm::dvec3& out_s,
                                glm::dvec3& out_t);

// Closest points between two triangles that do not intersect; returns squared distance.
double closest_tri_tri(const Tri& a, const Tri& b, glm::dvec3& out_a, glm::dvec3& out_b);

// Ray o + t d, t in [0, t_max], against a triangle (Moller-Trumbore, both sides). Returns the
// hit's t or a negative number when there is none.
double ray_triangle(const glm::dvec3& o, const glm::dvec3& d, double t_max, const Tri& t);

}  // namespace kcbp
