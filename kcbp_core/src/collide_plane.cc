// Mesh against a plane (MuJoCo's plane geom: z = 0 of its frame, solid below, unbounded). The
// deepest point of a triangle mesh against a half-space is one of its vertices, and the vertices
// within the margin span the contact region: each is a candidate, and the reduction (with the
// pair's ContactMemory) keeps MuJoCo's cap of them. Unlike MuJoCo's own plane-mesh collision,
// which takes up to four hull vertices chosen afresh at every step, a bowl standing on its foot
// ring then keeps one set of contacts (measured: MuJoCo's set changed at most steps among the
// ring's equally deep vertices, and the bowl rocked at |w| 0.006 rad/s on its own).
#include <algorithm>
#include <cmath>
#include <vector>

#include <glm/geometric.hpp>

#include "collide_internal.h"
#include "thread_scratch.h"

namespace kcbp {
namespace {

struct PlaneQueryScratch {
  std::vector<uint32_t> stamp;  // per welded vertex: the query that listed it (dedupes shared vertices)
  uint32_t query = 0;
  std::vector<ContactCandidate> cands;
};

}  // namespace

int collide_plane(const MeshBvh& a, const Pose& pose_a, const Pose& pose_plane, const CollideOptions& o,
                  CollideResult& out, ContactMemory* memory) {
  detail::clear_result(out);
  detail::check_options(o, "collide_plane");
  const detail::RelativePose f = detail::relative_pose(pose_a, pose_plane, "collide_plane");
  const glm::dvec3 n = f.rotation[2], origin = f.translation;  // the plane's normal and a point of it, A's frame
  // The plane's points near A lie within |origin| + A's reach of the plane's origin.
  const BvhNode& root = a.nodes[0];
  const double reach = glm::length(origin) + glm::length(glm::dvec3(root.center)) + double(root.radius);
  if (detail::persisted_contacts(memory, o, pose_a, f, reach, a.length_scale, out)) return static_cast<int>(out.contacts.size());

  PlaneQueryScratch& scratch = detail::thread_scratch<PlaneQueryScratch>();
  if (scratch.stamp.size() < a.vertices.size()) scratch.stamp.resize(a.vertices.size(), 0);
  if (++scratch.query == 0) std::fill(scratch.stamp.begin(), scratch.stamp.end(), 0), scratch.query = 1;
  std::vector<ContactCandidate>& cands = scratch.cands;
  cands.clear();
  const double cull = o.margin + a.cull_slop;
  const glm::dvec3 abs_n = glm::abs(n);
  uint32_t stack[130];  // depth <= 64
  int top = 0;
  stack[top++] = 0;
  while (top > 0) {
    const BvhNode& node = a.nodes[stack[--top]];
    ++out.stats.node_tests;
    // The node's box, lowest along n, above the margin: nothing of it can touch.
    if (glm::dot(n, glm::dvec3(node.center) - origin) - glm::dot(abs_n, glm::dvec3(node.half)) > cull) continue;
    if (!node.leaf()) {
      for (uint32_t c : node.child)
        if (c != kInvalidNode && top < 130) stack[top++] = c;
      continue;
    }
    for (uint32_t j = node.first; j < node.first + node.count; ++j) {
      const uint32_t tid = a.leaf_triangles[j];
      if (a.triangle_normals[tid] == glm::dvec3(0.0)) continue;  // zero area: never in contact
      ++out.stats.triangle_tests;
      bool touching = false;
      for (uint32_t x : a.triangles[tid]) {
        const uint32_t w = a.weld[x];
        const double h = glm::dot(n, a.vertices[w] - origin);
        if (h > o.margin) continue;
        touching = touching || h <= 0;
        if (scratch.stamp[w] == scratch.query) continue;
        scratch.stamp[w] = scratch.query;
        ContactCandidate c;
        c.contact.pos = a.vertices[w] - n * (0.5 * h);  // midway between the vertex and the plane
        c.contact.normal = -n;                          // from A into the plane
        c.contact.dist = h;
        c.contact.tri_a = static_cast<int32_t>(tid);
        cands.push_back(c);
      }
      if (touching) {
        out.intersect = true;
        if (o.want_pairs) out.pairs.push_back({static_cast<int32_t>(tid), -1});
        if (o.boolean_only) {
          if (memory) memory->count = 0;
          return 0;
        }
      }
    }
  }
  if (o.boolean_only) {
    if (memory) memory->count = 0;
    return 0;
  }
  detail::finish_contacts(cands, pose_a, o, 1e-6 * a.length_scale, out, f, a.length_scale, memory);
  return static_cast<int>(out.contacts.size());
}

}  // namespace kcbp
