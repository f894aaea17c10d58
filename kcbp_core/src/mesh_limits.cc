#include "kcbp/mesh_limits.h"

#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>

#include "kcbp/error.h"

namespace kcbp {

size_t max_mesh_triangles() {
  const char* env = std::getenv("KCBP_MAX_MESH_TRIANGLES");
  if (!env) return kMaxMeshTriangles;
  errno = 0;
  char* end = nullptr;
  const long long v = std::strtoll(env, &end, 10);
  if (!*env || *end || errno || v < 1)
    throw InputError(std::string("KCBP_MAX_MESH_TRIANGLES must be an integer >= 1, got '") + env + "'");
  return static_cast<size_t>(v);
}

void check_mesh_limits(const TriMesh& mesh, const std::string& what) {
  const size_t limit = max_mesh_triangles();
  if (mesh.triangles.size() > limit) {
    const double bytes = static_cast<double>(mesh.triangles.size()) * 512.0;
    char size[32];
    if (bytes >= 1e9) std::snprintf(size, sizeof size, "%.1f GB", bytes / 1e9);
    else std::snprintf(size, sizeof size, "%.1f MB", bytes / 1e6);
    throw InputError(what + ": " + std::to_string(mesh.triangles.size()) + " triangles, more than kcbp's limit of " +
                     std::to_string(limit) + " per mesh (a BVH needs about 0.5 KB per triangle, " + size +
                     " here); decimate the mesh or set KCBP_MAX_MESH_TRIANGLES");
  }
  for (size_t i = 0; i < mesh.vertices.size(); ++i) {
    const glm::dvec3& p = mesh.vertices[i];
    if (std::fabs(p.x) > kMaxMeshCoordinate || std::fabs(p.y) > kMaxMeshCoordinate || std::fabs(p.z) > kMaxMeshCoordinate)
      throw InputError(what + ": vertex " + std::to_string(i) +
                       " has a coordinate beyond 1e36 (kcbp's limit for a mesh BVH, which stores floats; scale the input)");
  }
}

}  // namespace kcbp
