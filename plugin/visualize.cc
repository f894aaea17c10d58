#include "visualize.h"

#include <algorithm>
#include <cmath>
#include <exception>
#include <set>
#include <utility>
#include <vector>

#include <glm/geometric.hpp>
#include <mujoco/mujoco.h>

#include "kcbp/bvh.h"
#include "kcbp/halfspace.h"
#include "kcbp/polytope.h"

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

// Edges of an internal node's k-CBP, rebuilt for drawing from its k offsets (the BVH stores
// only the offsets for internal nodes) by kcbp's own half-space intersection. Each edge once.
std::set<std::pair<uint32_t, uint32_t>> PolytopeEdges(const MeshBvh& bvh, uint32_t node, Polytope* out) {
  const BvhNode& n = bvh.nodes[node];
  const float* d = bvh.node_offsets(node);
  out->normals = bvh.normals;
  out->offsets.assign(d, d + bvh.k());
  std::set<std::pair<uint32_t, uint32_t>> edges;
  try {
    intersect_halfspaces(*out, glm::dvec3(n.center));
  } catch (const std::exception&) {
    return edges;  // the AABB centre lies outside this node's k-CBP: nothing is drawn for it
  }
  for (const PolytopeFace& f : out->faces) {
    for (size_t i = 0; i < f.vertices.size(); ++i) {
      uint32_t a = f.vertices[i], b = f.vertices[(i + 1) % f.vertices.size()];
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
    Polytope poly;
    for (const auto& [a, b] : PolytopeEdges(bvh, node, &poly)) {
      if (!AddLine(scn, xpos, xmat, glm::vec3(poly.vertices[a]), glm::vec3(poly.vertices[b]), kNodeRgba, geom_id))
        return;
    }
  }
}

}  // namespace kcbp::plugin
