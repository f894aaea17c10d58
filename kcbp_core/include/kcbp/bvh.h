// A bounding volume hierarchy over a triangle mesh whose node volumes are k-CBPs that share one
// normal set per mesh. Topology from Embree's SAH builder (rtcBuildBVH); nodes live in one flat
// array, children by 32-bit index, kInvalidNode where there is none.
//
// Node volume of an internal node: its AABB intersected with the k half-spaces n_j . x <= d_j,
// d_j = max of its children's (so bottom-up from one batched support search over the leaves),
// stored as offsets for slab tests and, with MeshBvhOptions::inner_vertices, as vertices (from
// clipping the AABB) for GJK supports.
// A leaf keeps its k offsets too, but its GJK support runs over its own triangles' vertices:
// that hull lies inside the leaf's k-CBP, is exact, and needs no clipping.
#pragma once
#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include <glm/vec3.hpp>

#include "kcbp/collide.h"
#include "kcbp/obb.h"

namespace kcbp {

constexpr uint32_t kInvalidNode = 0xffffffffu;

struct BvhNode {
  uint32_t child[2] = {kInvalidNode, kInvalidNode};  // both kInvalidNode for a leaf
  uint32_t first = 0, count = 0;        // leaf: triangles leaf_triangles[first .. first + count)
  uint32_t vert_first = 0, vert_count = 0;  // support points node_vertices[vert_first ..); 0: none (no GJK)
  uint32_t box = kInvalidNode;          // leaf: its oriented box, MeshBvh::leaf_boxes[box]
  glm::vec3 center{0.f};                // mesh frame; centre of the node's AABB
  float radius = 0.f;                   // bounding sphere about center, rounded up
  glm::vec3 half{0.f};                  // half extents of the AABB about center, rounded up (+ cull_slop):
                                        // the box is much tighter than the sphere for flat or long nodes
  bool leaf() const { return child[0] == kInvalidNode; }
};

// Immutable once built; every query reads it through a const reference.
class MeshBvh {
 public:
  std::string name;
  // The mesh, in its own frame.
  std::vector<glm::dvec3> vertices;                // (V)
  std::vector<std::array<uint32_t, 3>> triangles;  // (T)
  std::vector<glm::dvec3> triangle_normals;        // (T) unit outward (right-hand rule); zero for a zero-area triangle
  std::vector<glm::dvec3> triangle_cross;          // (T) cross(v1 - v0, v2 - v0), unnormalised: the plane tri_tri_intersect
                                                   //     would compute for a triangle in its own frame, bit for bit
  // Vertex adjacency over vertices welded by exact position (so soups and duplicated seams
  // connect): neighbours of v are adj[adj_begin[v] .. adj_begin[v + 1]).
  std::vector<uint32_t> weld;       // (V) representative vertex of each vertex's position
  std::vector<uint32_t> adj_begin;  // (V + 1)
  std::vector<uint32_t> adj;        // neighbour vertex indices (representatives)
  // The triangles around each representative: vertex_triangles[vertex_triangles_begin[v] ..
  // vertex_triangles_begin[v + 1]), ascending (a triangle with a corner twice is listed once).
  std::vector<uint32_t> vertex_triangles_begin;  // (V + 1)
  std::vector<uint32_t> vertex_triangles;        // (at most 3T)
  // (V) at each representative, a third of the area vectors (area times outward normal) of the
  // triangles around it, zero elsewhere: summed over a region's vertices, its outward area vector.
  std::vector<glm::dvec3> vertex_areas;
  // The hierarchy.
  std::vector<glm::dvec3> normals;        // (k) unit, shared by every node
  std::vector<glm::vec3> normals_f;       // (k) the same in float, for the slab tests
  std::vector<BvhNode> nodes;             // (N) nodes[0] is the root
  std::vector<float> offsets;             // (N x k) row-major, rounded up so the slabs stay conservative
  std::vector<glm::vec3> node_vertices;   // support points of all nodes, see BvhNode::vert_first
  std::vector<uint32_t> leaf_triangles;   // triangle indices in leaf order
  std::vector<uint32_t> parent;           // (N) each node's parent, kInvalidNode for the root
  std::vector<uint32_t> leaf_of_triangle; // (T) the leaf holding each triangle: ray casts start there
  std::vector<Obb> leaf_boxes;            // (leaves) oriented box about each leaf's vertices, see BvhNode::box
  double length_scale = 1.0;  // diagonal of the mesh's AABB; every tolerance is a multiple of it
  double cull_slop = 0.0;     // kCullSlop * (length_scale + largest |coordinate|): float storage error bound
  BvhStats stats;

  int k() const { return static_cast<int>(normals.size()); }
  // Heap bytes held (every array above, at capacity): what caching this BVH costs.
  size_t heap_bytes() const {
    auto bytes = [](const auto& v) { return v.capacity() * sizeof(v[0]); };
    return name.capacity() + bytes(vertices) + bytes(triangles) + bytes(triangle_normals) + bytes(triangle_cross) + bytes(weld) +
           bytes(adj_begin) + bytes(adj) + bytes(vertex_triangles_begin) + bytes(vertex_triangles) + bytes(vertex_areas) + bytes(normals) + bytes(normals_f) + bytes(nodes) + bytes(offsets) + bytes(node_vertices) +
           bytes(leaf_triangles) + bytes(parent) + bytes(leaf_of_triangle) + bytes(leaf_boxes);
  }
  const float* node_offsets(uint32_t node) const { return &offsets[size_t(node) * normals.size()]; }
};

// Tolerances, all multiples of one length scale. Node culling only uses them to stay
// conservative: a looser cull costs time, never a miss, because the triangle tests decide.
// 1e-5 of (diagonal + largest |coordinate|) covers float storage of node data (relative error
// 6e-8 of each coordinate) with two orders of magnitude to spare.
constexpr double kCullSlop = 1e-5;

}  // namespace kcbp
