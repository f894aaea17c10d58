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

// The volume enclosed by the triangles, signed by their orientation (meaningful for a closed,
// consistently oriented mesh).
double signed_volume(const TriMesh& mesh) {
  double volume = 0.0;
  for (const auto& t : mesh.triangles)
    volume += glm::dot(mesh.vertices[t[0]], glm::cross(mesh.vertices[t[1]], mesh.vertices[t[2]])) / 6.0;
  return volume;
}

// Closed and consistently oriented (after welding by position): every directed edge once, and
// its reverse once.
bool closed_oriented(const TriMesh& mesh) {
  const std::vector<uint32_t> weld = weld_by_position(mesh.vertices);
  const size_t nv = mesh.vertices.size();
  // Directed edges bucketed by their first vertex (counting, then each short list sorted):
  // linear where one sort of all 3T edges was most of this check (measured on a 5k-triangle bowl).
  std::vector<uint32_t> begin(nv + 1, 0);
  for (const auto& t : mesh.triangles)
    for (int e = 0; e < 3; ++e) {
      const uint32_t a = weld[t[e]], b = weld[t[(e + 1) % 3]];
      if (a != b) ++begin[a + 1];  // a degenerate triangle's collapsed edge joins nothing
    }
  for (size_t v = 0; v < nv; ++v) begin[v + 1] += begin[v];
  std::vector<uint32_t> to(begin[nv]), fill(begin.begin(), begin.end() - 1);
  for (const auto& t : mesh.triangles)
    for (int e = 0; e < 3; ++e) {
      const uint32_t a = weld[t[e]], b = weld[t[(e + 1) % 3]];
      if (a != b) to[fill[a]++] = b;
    }
  for (size_t v = 0; v < nv; ++v) {
    std::sort(to.begin() + begin[v], to.begin() + begin[v + 1]);
    for (uint32_t i = begin[v]; i + 1 < begin[v + 1]; ++i)
      if (to[i] == to[i + 1]) return false;  // a directed edge used twice
  }
  for (size_t v = 0; v < nv; ++v)
    for (uint32_t i = begin[v]; i < begin[v + 1]; ++i) {  // its reverse, once
      const uint32_t w = to[i];
      if (!std::binary_search(to.begin() + begin[w], to.begin() + begin[w + 1], static_cast<uint32_t>(v))) return false;
    }
  return true;
}

bool volume_matches(const TriMesh& mesh, double hull_volume, double relative_tolerance) {
  return std::fabs(std::fabs(signed_volume(mesh)) - hull_volume) <= relative_tolerance * hull_volume;
}

}  // namespace

// Convex: closed, and the enclosed volume equals the hull's. The cheaper test runs first: here
// the closedness (welding is cheaper than CGAL's exact hull, which an open mesh then skips)...
bool is_convex_mesh(const TriMesh& mesh, double relative_tolerance) {
  if (mesh.triangles.size() < 4 || !spans_volume(mesh.vertices) || !closed_oriented(mesh)) return false;
  return volume_matches(mesh, exact_hull(mesh.vertices, mesh.name.c_str()).volume, relative_tolerance);  // > 0: spans_volume
}

// ... and here, with the hull's volume given, the volumes: a concave mesh (every mesh kcbp then
// builds a BVH for) is told apart without welding its vertices (measured: the weld and edge
// checks were 10% of a bowl's load).
bool is_convex_mesh_with_hull_volume(const TriMesh& mesh, double hull_volume, double relative_tolerance) {
  if (mesh.triangles.size() < 4 || !(hull_volume > 0)) return false;
  return volume_matches(mesh, hull_volume, relative_tolerance) && closed_oriented(mesh);
}

}  // namespace kcbp
