#include "visualize.h"

#include <algorithm>
#include <cmath>
#include <set>
#include <utility>
#include <vector>

#include <glm/geometric.hpp>
#include <mujoco/mujoco.h>

#include "kcbp/bvh.h"

namespace kcbp::plugin {
namespace {

constexpr float kNodeRgba[4] = {0.1f, 0.9f, 0.3f, 1.0f};
constexpr float kLeafRgba[4] = {0.9f, 0.6f, 0.1f, 1.0f};

// Appends one line segment (mesh-frame endpoints) in world coordinates; false when full.
bool AddLine(mjvScene* scn, const mjtNum* xpos, const mjtNum* xmat, const glm::vec3& a, const glm::vec3& b,
             const float rgba[4], int geom_id) {
  if (scn->ngeom >= scn->maxgeom) return false;
  mjtNum from[3], to[3];
  for (int r = 0; r < 3; ++r) {
    from[r] = xpos[r] + xmat[3 * r] * a.x + xmat[3 * r + 1] * a.y + xmat[3 * r + 2] * a.z;
    to[r] = xpos[r] + xmat[3 * r] * b.x + xmat[3 * r + 1] * b.y + xmat[3 * r + 2] * b.z;
  }
  mjvGeom* g = scn->geoms + scn->ngeom;
  mjv_initGeom(g, mjGEOM_LINE, nullptr, nullptr, nullptr, rgba);
  mjv_connector(g, mjGEOM_LINE, 2, from, to);
  g->category = mjCAT_DECOR;
  g->objtype = mjOBJ_GEOM;
  g->objid = geom_id;
  scn->ngeom += 1;
  return true;
}

// Edges of an internal node's k-CBP: its stored vertices that lie on plane j form face j
// (ordered by angle about their centroid); each edge is drawn once.
std::set<std::pair<uint32_t, uint32_t>> PolytopeEdges(const MeshBvh& bvh, uint32_t node) {
  const BvhNode& n = bvh.nodes[node];
  const float* d = bvh.node_offsets(node);
  // Offsets are rounded up for conservative culling: accept vertices within that slack.
  float tol = 1e-3f * std::max(n.radius, 1e-9f) + static_cast<float>(bvh.cull_slop);
  std::set<std::pair<uint32_t, uint32_t>> edges;
  for (int j = 0; j < bvh.k(); ++j) {
    const glm::vec3& nj = bvh.normals_f[j];
    std::vector<uint32_t> face;
    glm::vec3 centroid(0.f);
    for (uint32_t v = n.vert_first; v < n.vert_first + n.vert_count; ++v) {
      if (std::fabs(glm::dot(nj, bvh.node_vertices[v]) - d[j]) <= tol) {
        face.push_back(v);
        centroid += bvh.node_vertices[v];
      }
    }
    if (face.size() < 3) continue;
    centroid /= static_cast<float>(face.size());
    glm::vec3 u = glm::normalize(bvh.node_vertices[face[0]] - centroid + glm::vec3(1e-12f));
    glm::vec3 w = glm::cross(nj, u);
    std::sort(face.begin(), face.end(), [&](uint32_t a, uint32_t b) {
      glm::vec3 pa = bvh.node_vertices[a] - centroid, pb = bvh.node_vertices[b] - centroid;
      return std::atan2(glm::dot(pa, w), glm::dot(pa, u)) < std::atan2(glm::dot(pb, w), glm::dot(pb, u));
    });
    for (size_t i = 0; i < face.size(); ++i) {
      uint32_t a = face[i], b = face[(i + 1) % face.size()];
      edges.insert({std::min(a, b), std::max(a, b)});
    }
  }
  return edges;
}

}  // namespace

void DrawBvhNodes(const MeshBvh& bvh, const mjtNum* xpos, const mjtNum* xmat, int depth, int geom_id,
                  mjvScene* scn) {
  if (bvh.nodes.empty()) return;
  // Nodes at `depth`, plus leaves that end above it (so every triangle stays covered).
  std::vector<uint32_t> level = {0};
  for (int dep = 0; dep < depth; ++dep) {
    std::vector<uint32_t> next;
    for (uint32_t node : level) {
      const BvhNode& n = bvh.nodes[node];
      if (n.leaf()) { next.push_back(node); continue; }
      for (uint32_t c : n.child) if (c != kInvalidNode) next.push_back(c);
    }
    level.swap(next);
  }
  for (uint32_t node : level) {
    const BvhNode& n = bvh.nodes[node];
    if (n.leaf()) {
      // A leaf's volume is the hull of its triangles: draw the triangles themselves.
      for (uint32_t t = n.first; t < n.first + n.count; ++t) {
        const auto& tri = bvh.triangles[bvh.leaf_triangles[t]];
        for (int e = 0; e < 3; ++e) {
          glm::vec3 a(bvh.vertices[tri[e]]), b(bvh.vertices[tri[(e + 1) % 3]]);
          if (!AddLine(scn, xpos, xmat, a, b, kLeafRgba, geom_id)) return;
        }
      }
      continue;
    }
    for (const auto& [a, b] : PolytopeEdges(bvh, node)) {
      if (!AddLine(scn, xpos, xmat, bvh.node_vertices[a], bvh.node_vertices[b], kNodeRgba, geom_id)) return;
    }
  }
}

}  // namespace kcbp::plugin
