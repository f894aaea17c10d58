// Brute-force geometric references for the scene tests: a mesh geom's triangles in world
// coordinates, rays and point distances against them. Slow and obviously correct: every
// triangle is tested; nothing here is shared with kcbp's collision code.
#pragma once
#include <array>
#include <vector>

#include <mujoco/mujoco.h>

namespace kcbp::sim {

using Vec3 = std::array<double, 3>;
using Triangle = std::array<Vec3, 3>;

std::vector<Triangle> WorldTriangles(const mjModel* m, const mjData* d, int geom);
// Distance along unit `dir` to the nearest triangle (either side), or +inf.
double RayHit(const std::vector<Triangle>& tris, const Vec3& origin, const Vec3& dir);
double Distance(const std::vector<Triangle>& tris, const Vec3& p);
// Lowest height of a sphere centre of radius r above (x, y), coming down from z_top, at which
// it first touches the triangles (to 1e-6).
double RestHeight(const std::vector<Triangle>& tris, double x, double y, double r, double z_top);

}  // namespace kcbp::sim
