#include "kcbp/convexity.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <numeric>
#include <utility>

#include <glm/geometric.hpp>

#include "kcbp/error.h"
#include "kcbp/hull.h"

namespace kcbp {
namespace {

// Representative of each vertex among those at the same exact position (STL and OBJ files often
// repeat a vertex per face). Sorting keeps it O(n log n) with no per-vertex allocation.
std::vector<uint32_t> weld_by_position(const std::vector<glm::dvec3>& v) {
  std::vector<uint32_t> order(v.size());
  std::iota(order.begin(), order.end(), 0u);
  auto less = [&](uint32_t a, uint32_t b) {
    return v[a].x < v[b].x || (v[a].x == v[b].x && (v[a].y < v[b].y || (v[a].y == v[b].y && v[a].z < v[b].z)));
  };
  std::sort(order.begin(), order.end(), less);
  std::vector<uint32_t> rep(v.size());
  for (size_t i = 0; i < order.size(); ++i)
    rep[order[i]] = (i > 0 && v[order[i]] == v[order[i - 1]]) ? rep[order[i - 1]] : order[i];
  return rep;
}

// Closed and consistently oriented (after welding by position): every directed edge once, and
// its reverse once. *out_volume gets the enclosed volume (signed by orientation).
bool closed_oriented(const TriMesh& mesh, double* out_volume) {
  const std::vector<uint32_t> weld = weld_by_position(mesh.vertices);
  std::vector<std::pair<uint32_t, uint32_t>> edges;
  edges.reserve(3 * mesh.triangles.size());
  double volume = 0.0;
  for (const auto& t : mesh.triangles) {
    for (int e = 0; e < 3; ++e) {
      const uint32_t a = weld[t[e]], b = weld[t[(e + 1) % 3]];
      if (a != b) edges.push_back({a, b});  // a degenerate triangle's collapsed edge joins nothing
    }
    volume += glm::dot(mesh.vertices[t[0]], glm::cross(mesh.vertices[t[1]], mesh.vertices[t[2]])) / 6.0;
  }
  std::sort(edges.begin(), edges.end());
  for (size_t i = 0; i < edges.size(); ++i) {
    if (i + 1 < edges.size() && edges[i + 1] == edges[i]) return false;  // a directed edge used twice
    if (!std::binary_search(edges.begin(), edges.end(), std::make_pair(edges[i].second, edges[i].first))) return false;
  }
  *out_volume = volume;
  return true;
}

}  // namespace

bool is_convex_mesh(const TriMesh& mesh, double relative_tolerance) {
  if (mesh.triangles.size() < 4 || !spans_volume(mesh.vertices)) return false;
  double volume = 0;
  if (!closed_oriented(mesh, &volume)) return false;
  const double hull = exact_hull(mesh.vertices, mesh.name.c_str()).volume;  // > 0: spans_volume above
  return std::fabs(std::fabs(volume) - hull) <= relative_tolerance * hull;
}

bool is_convex_mesh_with_hull_volume(const TriMesh& mesh, double hull_volume, double relative_tolerance) {
  double volume = 0;
  if (mesh.triangles.size() < 4 || !(hull_volume > 0) || !closed_oriented(mesh, &volume)) return false;
  return std::fabs(std::fabs(volume) - hull_volume) <= relative_tolerance * hull_volume;
}

}  // namespace kcbp
