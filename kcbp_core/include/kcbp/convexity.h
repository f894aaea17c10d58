// Whether a triangle mesh is convex, so that callers can send convex meshes to exact convex
// algorithms (MuJoCo's own hull collision is exact for them, and faster than any BVH).
#pragma once
#include "kcbp/mesh_io.h"

namespace kcbp {

// True when the mesh is closed (after welding vertices by exact position, every edge is used once
// in each direction) and encloses the volume of its convex hull to within `relative_tolerance`.
// Open, inconsistently oriented, flat and non-convex meshes are false.
bool is_convex_mesh(const TriMesh& mesh, double relative_tolerance = 1e-6);

}  // namespace kcbp
