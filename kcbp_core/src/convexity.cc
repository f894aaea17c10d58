#include "kcbp/convexity.h"

#include <cmath>
#include <map>
#include <utility>

#include <glm/geometric.hpp>

#include "kcbp/error.h"
#include "kcbp/hull.h"

namespace kcbp {

bool is_convex_mesh(const TriMesh& mesh, double relative_tolerance) {
  if (mesh.triangles.size() < 4 || !spans_volume(mesh.vertices)) return false;
  // Weld by exact position: STL and OBJ files often repeat a vertex per face.
  std::map<std::tuple<double, double, double>, uint32_t> id;
  std::vector<uint32_t> weld(mesh.vertices.size());
  for (size_t i = 0; i < mesh.vertices.size(); ++i) {
    const auto& v = mesh.vertices[i];
    weld[i] = id.emplace(std::make_tuple(v.x, v.y, v.z), static_cast<uint32_t>(id.size())).first->second;
  }
  std::map<std::pair<uint32_t, uint32_t>, int> directed;
  double volume = 0.0;
  for (const auto& t : mesh.triangles) {
    for (int e = 0; e < 3; ++e) ++directed[{weld[t[e]], weld[t[(e + 1) % 3]]}];
    volume += glm::dot(mesh.vertices[t[0]], glm::cross(mesh.vertices[t[1]], mesh.vertices[t[2]])) / 6.0;
  }
  for (const auto& [edge, count] : directed) {
    if (edge.first == edge.second) continue;  // a degenerate triangle's collapsed edge
    const auto back = directed.find({edge.second, edge.first});
    if (count != 1 || back == directed.end() || back->second != 1) return false;
  }
  const double hull = exact_hull(mesh.vertices, mesh.name.c_str()).volume;  // > 0: spans_volume above
  return std::fabs(std::fabs(volume) - hull) <= relative_tolerance * hull;
}

}  // namespace kcbp
