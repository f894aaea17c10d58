// An OBB tree on a MeshBvh's own topology, for the benchmark's comparison of node volumes only:
// the same nodes, leaves and exact triangle tests as the k-CBP query, with each node's volume an
// oriented box (Gottschalk et al., "OBBTree", SIGGRAPH 1996) tested by the 15 separating axes.
// It answers which triangle pairs intersect (first hit or all), not contacts.
//
// Boxes are fitted as FCL fits its OBBs: axes from the covariance of the node's triangles'
// vertices, extents from projecting them. Float storage, padded by the BVH's cull_slop so that
// the test stays conservative (the exact tests decide, as in the k-CBP query).
#pragma once
#include <cstdint>
#include <utility>
#include <vector>

#include <glm/mat3x3.hpp>
#include <glm/vec3.hpp>

#include "kcbp/bvh.h"
#include "kcbp/collide.h"
#include "kcbp/obb.h"

namespace kcbp::bench {

struct ObbTree {
  std::vector<Obb> boxes;  // one per MeshBvh node, same index
};

ObbTree build_obb_tree(const MeshBvh& bvh);

struct ObbQueryResult {
  bool intersect = false;
  std::vector<std::pair<int32_t, int32_t>> pairs;  // all intersecting triangle pairs (unless first_hit)
  int node_tests = 0, triangle_tests = 0;
};

// B (pose b_in_a, in A's frame) against A through both trees; stops at the first intersecting
// pair with first_hit.
void obb_collide(const MeshBvh& a, const ObbTree& ta, const MeshBvh& b, const ObbTree& tb, const Pose& b_in_a, bool first_hit,
                 ObbQueryResult& out);

}  // namespace kcbp::bench
