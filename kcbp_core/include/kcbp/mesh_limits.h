// The largest mesh kcbp builds a BVH of, checked before any BVH work starts (by the CLI, the
// plugin's model build and the Python binding), so that an oversized input fails at once with a
// clear message instead of taking minutes and gigabytes or tripping an assertion in embree.
//
//  - Triangles: at most max_mesh_triangles() per mesh, kMaxMeshTriangles (4,000,000) unless the
//    environment variable KCBP_MAX_MESH_TRIANGLES sets another limit (to raise it on a large
//    machine, or to lower it). A BVH build peaks at about 0.5 KB per triangle (about 2 GB at the
//    default limit) and takes a few seconds per million triangles.
//  - Coordinates: |x|, |y|, |z| <= kMaxMeshCoordinate (1e36). The BVH stores float boxes whose
//    extents and centroids must stay finite; beyond float's range (3.4e38) embree's builder
//    asserts (the process aborts). 1e30 is inside the range. kcbp::build's point sets (doubles)
//    accept up to 1e100.
#pragma once
#include <cstddef>
#include <string>

#include "kcbp/mesh_io.h"

namespace kcbp {

inline constexpr size_t kMaxMeshTriangles = 4'000'000;
inline constexpr double kMaxMeshCoordinate = 1e36;

// kMaxMeshTriangles, or $KCBP_MAX_MESH_TRIANGLES when set (an integer >= 1; anything else is an
// InputError naming the variable).
size_t max_mesh_triangles();

// Throws InputError naming `what` (a file or mesh name) when the mesh has more triangles than
// max_mesh_triangles() or a vertex coordinate beyond kMaxMeshCoordinate. NaN/inf are left to
// check_finite (mesh_io.h) and build_mesh_bvh, which name them as such.
void check_mesh_limits(const TriMesh& mesh, const std::string& what);

}  // namespace kcbp
