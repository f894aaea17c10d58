// Whether a triangle mesh is convex, so that callers can send convex meshes to exact convex
// algorithms (MuJoCo's own hull collision is exact for them, and faster than any BVH).
#pragma once
#include "kcbp/mesh_io.h"

namespace kcbp {

// True when the mesh is closed (after welding vertices by exact position, every edge is used once
// in each direction) and encloses the volume of its convex hull to within `relative_tolerance`.
// Open, inconsistently oriented, flat and non-convex meshes are false.
bool is_convex_mesh(const TriMesh& mesh, double relative_tolerance = 1e-6);
// The same with the volume of the mesh's convex hull already known (a caller that has the hull,
// as MuJoCo's compiler does, saves the exact hull: 13 ms of a 1,152-triangle peg's 15 ms).
bool is_convex_mesh_with_hull_volume(const TriMesh& mesh, double hull_volume, double relative_tolerance = 1e-6);

}  // namespace kcbp
