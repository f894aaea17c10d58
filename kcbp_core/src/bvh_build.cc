// build_mesh_bvh: Embree's SAH builder for the topology, then node volumes bottom-up.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstring>
#include <future>
#include <system_error>
#include <mutex>
#include <numeric>

#include <embree3/rtcore.h>
#include <embree3/rtcore_builder.h>
#include <glm/geometric.hpp>

#include "kcbp/build.h"
#include "kcbp/bvh.h"
#include "kcbp/clip_polytope.h"
#include "kcbp/error.h"
#include "float_round.h"
#include "orient.h"
#include "kcbp/mesh_limits.h"
#include "kcbp/sphere_partition.h"

namespace kcbp {
namespace {

using Clock = std::chrono::steady_clock;
using detail::round_down;
using detail::round_up;

// Meshes of this many triangles build their surface on a second thread (build_mesh_bvh).
constexpr size_t kParallelFrom = 1000;

// One Embree device for the process: creating one starts its thread pool (about a millisecond).
// rtcBuildBVH on one device is safe from several threads.
RTCDevice embree_device() {
  static std::once_flag once;
  static RTCDevice device = nullptr;
  std::call_once(once, [] { device = rtcNewDevice(nullptr); });
  if (!device) throw BackendError("Embree: rtcNewDevice failed");
  return device;
}

// Embree's nodes, allocated from its thread-local allocator and flattened afterwards.
struct TmpNode {
  TmpNode* child[2];
  const uint32_t* prims;  // leaf: triangle ids
  uint32_t count;         // leaf: number of triangles; 0 for an inner node
};

void* create_node(RTCThreadLocalAllocator alloc, unsigned int, void*) {
  auto* n = static_cast<TmpNode*>(rtcThreadLocalAlloc(alloc, sizeof(TmpNode), 16));
  n->child[0] = n->child[1] = nullptr, n->prims = nullptr, n->count = 0;
  return n;
}
void set_children(void* node, void** children, unsigned int count, void*) {
  auto* n = static_cast<TmpNode*>(node);
  for (unsigned i = 0; i < count && i < 2; ++i) n->child[i] = static_cast<TmpNode*>(children[i]);
}
void set_bounds(void*, const RTCBounds**, unsigned int, void*) {}  // bounds are recomputed in double
void* create_leaf(RTCThreadLocalAllocator alloc, const RTCBuildPrimitive* prims, size_t count, void*) {
  auto* n = static_cast<TmpNode*>(rtcThreadLocalAlloc(alloc, sizeof(TmpNode), 16));
  auto* ids = static_cast<uint32_t*>(rtcThreadLocalAlloc(alloc, sizeof(uint32_t) * count, 4));
  for (size_t i = 0; i < count; ++i) ids[i] = prims[i].primID;
  n->child[0] = n->child[1] = nullptr, n->prims = ids, n->count = static_cast<uint32_t>(count);
  return n;
}


std::vector<glm::dvec3> node_normals(const TriMesh& mesh, const MeshBvhOptions& o) {
  if (o.normals == NodeNormals::kMeshKcbp) {
    BuildOptions b;
    b.k = o.k;
    b.keep = o.keep;
    b.grid = o.grid;
    b.refine_iterations = o.refine_iterations;
    b.search = o.search;
    try {
      return kcbp_normals(mesh.vertices, b, mesh.name);
    } catch (const InputError&) {
      // A flat or tiny mesh has no k-CBP of its own; its nodes still get the equal-area set.
    }
  }
  return equal_area_normals(o.k);
}

void check_mesh(const TriMesh& mesh, const MeshBvhOptions& o) {
  const std::string what = mesh.name.empty() ? std::string("mesh") : mesh.name;
  if (o.k < 4 || o.k > 1024) throw InputError(what + ": option k must be in [4, 1024], got " + std::to_string(o.k));
  if (o.leaf < 1 || o.leaf > 64) throw InputError(what + ": option leaf must be in [1, 64], got " + std::to_string(o.leaf));
  if (mesh.triangles.empty()) throw InputError(what + ": no triangles");
  if (mesh.vertices.size() >= kInvalidNode) throw InputError(what + ": too many vertices");
  if (mesh.triangles.size() >= (1u << 31)) throw InputError(what + ": too many triangles");
  check_finite(mesh.vertices, what);
  check_mesh_limits(mesh, what);  // beyond float range embree's builder asserts: refuse it here too
  for (size_t t = 0; t < mesh.triangles.size(); ++t)
    for (uint32_t v : mesh.triangles[t])
      if (v >= mesh.vertices.size())
        throw InputError(what + ": triangle " + std::to_string(t) + " uses vertex " + std::to_string(v) + " of " +
                         std::to_string(mesh.vertices.size()));
}

// Welds vertices with bit-identical positions and builds the vertex adjacency over the
// representatives (the lowest index of each position).
void build_adjacency(MeshBvh& b) {
  const size_t nv = b.vertices.size();
  std::vector<uint32_t> order(nv);
  std::iota(order.begin(), order.end(), 0u);
  auto less = [&](uint32_t i, uint32_t j) {
    const auto &p = b.vertices[i], &q = b.vertices[j];
    return p.x < q.x || (p.x == q.x && (p.y < q.y || (p.y == q.y && (p.z < q.z || (p.z == q.z && i < j)))));
  };
  std::sort(order.begin(), order.end(), less);
  b.weld.resize(nv);
  for (size_t i = 0; i < nv; ++i)
    b.weld[order[i]] = i > 0 && b.vertices[order[i]] == b.vertices[order[i - 1]] ? b.weld[order[i - 1]] : order[i];
  // CSR by counting (each edge in both directions), then each vertex's short list sorted and
  // deduplicated: linear where one sort of all 6T directed edges was a fifth of the build.
  std::vector<uint32_t> count(nv + 1, 0);
  for (const auto& t : b.triangles)
    for (int e = 0; e < 3; ++e) {
      const uint32_t u = b.weld[t[e]], v = b.weld[t[(e + 1) % 3]];
      if (u != v) ++count[u + 1], ++count[v + 1];
    }
  for (size_t i = 0; i < nv; ++i) count[i + 1] += count[i];
  std::vector<uint32_t> slots(count[nv]);
  std::vector<uint32_t> fill(count.begin(), count.end() - 1);
  for (const auto& t : b.triangles)
    for (int e = 0; e < 3; ++e) {
      const uint32_t u = b.weld[t[e]], v = b.weld[t[(e + 1) % 3]];
      if (u != v) slots[fill[u]++] = v, slots[fill[v]++] = u;
    }
  // Each list deduplicated by a mark per neighbour before its sort, which then sorts half as
  // many (every edge is listed by both its faces; measured: the sorts were half of this pass).
  b.adj_begin.assign(nv + 1, 0);
  b.adj.clear();
  b.adj.reserve(slots.size() / 2);
  std::vector<uint32_t> listed_by(nv, kInvalidNode);
  for (size_t v = 0; v < nv; ++v) {
    const size_t start = b.adj.size();
    for (uint32_t i = count[v]; i < count[v + 1]; ++i) {
      const uint32_t w = slots[i];
      if (listed_by[w] != v) listed_by[w] = static_cast<uint32_t>(v), b.adj.push_back(w);
    }
    std::sort(b.adj.begin() + start, b.adj.end());
    b.adj_begin[v + 1] = static_cast<uint32_t>(b.adj.size());
  }
  // The triangles around each representative, by counting too (in triangle order, so ascending).
  b.vertex_triangles_begin.assign(nv + 1, 0);
  auto corners = [&](size_t t, auto&& visit) {
    const auto& tri = b.triangles[t];
    const uint32_t u = b.weld[tri[0]], v = b.weld[tri[1]], w = b.weld[tri[2]];
    visit(u);
    if (v != u) visit(v);
    if (w != u && w != v) visit(w);
  };
  for (size_t t = 0; t < b.triangles.size(); ++t) corners(t, [&](uint32_t x) { ++b.vertex_triangles_begin[x + 1]; });
  for (size_t i = 0; i < nv; ++i) b.vertex_triangles_begin[i + 1] += b.vertex_triangles_begin[i];
  b.vertex_triangles.resize(b.vertex_triangles_begin[nv]);
  std::vector<uint32_t> next(b.vertex_triangles_begin.begin(), b.vertex_triangles_begin.end() - 1);
  for (size_t t = 0; t < b.triangles.size(); ++t) corners(t, [&](uint32_t x) { b.vertex_triangles[next[x]++] = static_cast<uint32_t>(t); });
}

// A leaf's oriented box about its vertices, or its mesh-frame box (centre and half extents, which
// already hold the slop) where that has the smaller surface (an axis-aligned peg's wall):
// measured, peg_in_hole's cold resting queries 4.5% fewer instructions, the other pairs within 1%
// (by volume instead: flat leaves tie near zero, and the nut's resting queries lost 4%).
Obb leaf_box(const std::vector<glm::dvec3>& verts, const BvhNode& leaf, double slop) {
  const Obb fitted = fit_obb(verts, slop);
  auto surface = [](const glm::vec3& h) { return h.x * h.y + h.y * h.z + h.z * h.x; };
  if (surface(fitted.half) <= surface(leaf.half)) return fitted;
  Obb box;
  box.center = leaf.center, box.axes = glm::mat3(1.f), box.half = leaf.half;
  return box;
}

}  // namespace

std::shared_ptr<const MeshBvh> build_mesh_bvh(const TriMesh& mesh, const MeshBvhOptions& options) {
  const auto t0 = Clock::now();
  check_mesh(mesh, options);
  auto out = std::make_shared<MeshBvh>();
  MeshBvh& b = *out;
  b.name = mesh.name;
  b.vertices = mesh.vertices;
  b.triangles = mesh.triangles;
  const size_t nt = b.triangles.size();

  glm::dvec3 lo(INFINITY), hi(-INFINITY);
  double max_abs = 0;
  for (const auto& t : b.triangles)
    for (uint32_t v : t) {
      lo = glm::min(lo, b.vertices[v]), hi = glm::max(hi, b.vertices[v]);
      max_abs = std::max({max_abs, std::fabs(b.vertices[v].x), std::fabs(b.vertices[v].y), std::fabs(b.vertices[v].z)});
    }
  const double diag = glm::length(hi - lo);
  b.length_scale = diag > 0 ? diag : std::max(max_abs, 1.0);  // a mesh of one repeated point still gets a scale
  b.cull_slop = kCullSlop * (b.length_scale + max_abs);

  // The winding and the surface (adjacency, faces, their planes) beside the node normals and the
  // topology, which read only the input mesh: on a second thread from kParallelFrom triangles.
  // Measured on a 6k-face mug: adjacency and winding took 1.9 of the build's 9 ms, normals 1.9,
  // Embree's topology 2.4; builds (kcbp.Mesh, medians) went 8.8 -> 6.7 ms for the mug, 5.6 -> 5.0
  // for a 5k-face bowl, 15.6 -> 12.4 for the 15k-face nut, 2.1 -> 1.7 for a 1.2k-face peg. This
  // thread keeps the normals, whose support search may be GL's (a context is current on one thread).
  auto surface = [&b, nt] {
    build_adjacency(b);
    // Faces wound consistently and outward (orient.h): the contacts read inside from the winding.
    detail::Orientation orientation = detail::orient_faces(b.vertices, b.weld, b.adj_begin, b.adj, b.triangles);
    b.triangle_normals.resize(nt), b.triangle_cross.resize(nt);
    for (size_t t = 0; t < nt; ++t) {
      const auto& tri = b.triangles[t];
      const glm::dvec3 n = glm::cross(b.vertices[tri[1]] - b.vertices[tri[0]], b.vertices[tri[2]] - b.vertices[tri[0]]);
      const double len = glm::length(n);
      b.triangle_normals[t] = len > 0 ? n / len : glm::dvec3(0.0);  // len > 0 guards; zero-area keeps 0
      b.triangle_cross[t] = n;
    }
    return orientation;
  };
  // Declared after `out`: an exception below waits here for the thread before `b` goes.
  std::future<detail::Orientation> surface_done;
  detail::Orientation orientation;
  if (nt >= kParallelFrom) {
    try {
      surface_done = std::async(std::launch::async, surface);
    } catch (const std::system_error&) {  // no thread to be had: on this one
    }
  }
  if (!surface_done.valid()) orientation = surface();

  b.normals = node_normals(mesh, options);
  for (const auto& n : b.normals) b.normals_f.push_back(glm::vec3(n));
  const int k = b.k();

  // Topology.
  std::vector<RTCBuildPrimitive> prims(nt);
  for (size_t t = 0; t < nt; ++t) {  // the input's triangles: the other thread may be turning b's
    glm::dvec3 tl(INFINITY), th(-INFINITY);
    for (uint32_t v : mesh.triangles[t]) tl = glm::min(tl, mesh.vertices[v]), th = glm::max(th, mesh.vertices[v]);
    RTCBuildPrimitive& p = prims[t];
    p.lower_x = round_down(tl.x), p.lower_y = round_down(tl.y), p.lower_z = round_down(tl.z);
    p.upper_x = round_up(th.x), p.upper_y = round_up(th.y), p.upper_z = round_up(th.z);
    p.geomID = 0, p.primID = static_cast<unsigned>(t);
  }
  RTCBVH ebvh = rtcNewBVH(embree_device());
  RTCBuildArguments args = rtcDefaultBuildArguments();
  args.buildQuality = options.quality == MeshBvhOptions::Quality::kLow    ? RTC_BUILD_QUALITY_LOW
                      : options.quality == MeshBvhOptions::Quality::kHigh ? RTC_BUILD_QUALITY_HIGH
                                                                          : RTC_BUILD_QUALITY_MEDIUM;
  args.maxBranchingFactor = 2;
  args.maxDepth = 64;  // the pair traversal's fixed stack is sized from this (collide_mesh.cc)
  // Leaves of exactly `leaf` triangles where the mesh allows: SAH with unit costs would split
  // down to one or two triangles, doubling the node count for no gain in the pair traversal.
  args.maxLeafSize = static_cast<unsigned>(std::min(options.leaf, int(RTC_BUILD_MAX_PRIMITIVES_PER_LEAF)));
  args.minLeafSize = args.maxLeafSize;
  args.traversalCost = 1.0f;
  args.intersectionCost = 1.0f;
  args.bvh = ebvh;
  args.primitives = prims.data();
  args.primitiveCount = prims.size();
  args.primitiveArrayCapacity = prims.size();
  args.createNode = create_node;
  args.setNodeChildren = set_children;
  args.setNodeBounds = set_bounds;
  args.createLeaf = create_leaf;
  const TmpNode* root = static_cast<const TmpNode*>(rtcBuildBVH(&args));
  if (!root) {
    rtcReleaseBVH(ebvh);
    throw BackendError(b.name + ": Embree rtcBuildBVH failed");
  }

  // Flatten in depth-first pre-order: children have larger indices than their parent.
  std::vector<std::pair<const TmpNode*, uint32_t>> todo{{root, kInvalidNode}};
  b.leaf_of_triangle.assign(nt, kInvalidNode);
  std::vector<int> depth_of;
  while (!todo.empty()) {
    auto [tn, parent] = todo.back();
    todo.pop_back();
    const uint32_t id = static_cast<uint32_t>(b.nodes.size());
    b.nodes.emplace_back();
    b.parent.push_back(parent);
    const int d = parent == kInvalidNode ? 1 : depth_of[parent] + 1;
    depth_of.push_back(d);
    b.stats.depth = std::max(b.stats.depth, d);
    if (parent != kInvalidNode) {
      BvhNode& p = b.nodes[parent];
      p.child[p.child[0] == kInvalidNode ? 0 : 1] = id;
    }
    if (tn->count > 0 || !tn->child[0]) {
      BvhNode& n = b.nodes[id];
      n.first = static_cast<uint32_t>(b.leaf_triangles.size());
      n.count = tn->count;
      b.leaf_triangles.insert(b.leaf_triangles.end(), tn->prims, tn->prims + tn->count);
      for (uint32_t j = 0; j < tn->count; ++j) b.leaf_of_triangle[tn->prims[j]] = id;
      ++b.stats.leaves;
    } else {
      // Right pushed first so that the left child is visited (numbered) first.
      if (tn->child[1]) todo.push_back({tn->child[1], id});
      todo.push_back({tn->child[0], id});
    }
  }
  rtcReleaseBVH(ebvh);  // frees every TmpNode: nothing below reads them
  if (surface_done.valid()) orientation = surface_done.get();  // rethrows the thread's exception
  const size_t nn = b.nodes.size();

  // Inner nodes with one child (Embree gives none for binary trees, but be safe): the child
  // slot 1 stays kInvalidNode and the traversal handles it.
  // Leaf vertex groups, sorted ascending as the support search wants.
  std::vector<uint32_t> members, group_begin{0}, leaf_ids;
  for (uint32_t i = 0; i < nn; ++i) {
    const BvhNode& n = b.nodes[i];
    if (!n.leaf()) continue;
    const size_t start = members.size();
    for (uint32_t j = n.first; j < n.first + n.count; ++j)
      for (uint32_t v : b.triangles[b.leaf_triangles[j]]) members.push_back(v);
    std::sort(members.begin() + start, members.end());
    members.erase(std::unique(members.begin() + start, members.end()), members.end());
    group_begin.push_back(static_cast<uint32_t>(members.size()));
    leaf_ids.push_back(i);
  }
  const SupportSearch& search = options.search ? *options.search : default_cpu_search();
  SupportProblem problem;
  problem.points = b.vertices.data();
  problem.num_points = b.vertices.size();
  problem.members = members.data();
  problem.group_begin = group_begin.data();
  problem.num_groups = leaf_ids.size();
  problem.normals = b.normals.data();
  problem.num_normals = b.normals.size();
  SupportResult supports;
  search.search(problem, supports);

  // Offsets and boxes bottom-up (reverse pre-order visits children before parents). The float
  // offsets are rounded up at the leaves and maxed upwards: rounding up is monotonic, so that is
  // the rounded-up maximum, bit for bit, without a double array of them (measured: its page
  // faults, zeroing and rounding pass were 8% of a 5k-face build). Inner nodes that clip their
  // boxes by the planes keep the exact double offsets as well.
  std::vector<double> off;  // only with inner_vertices
  if (options.inner_vertices) off.assign(nn * k, -INFINITY);
  b.offsets.assign(nn * k, -INFINITY);
  std::vector<glm::dvec3> box_lo(nn, glm::dvec3(INFINITY)), box_hi(nn, glm::dvec3(-INFINITY));
  for (size_t g = 0; g < leaf_ids.size(); ++g) {
    const uint32_t id = leaf_ids[g];
    for (int j = 0; j < k; ++j) b.offsets[size_t(id) * k + j] = round_up(supports.offset[g * k + j]);
    if (options.inner_vertices) std::copy(&supports.offset[g * k], &supports.offset[g * k] + k, &off[size_t(id) * k]);
    for (uint32_t m = group_begin[g]; m < group_begin[g + 1]; ++m)
      box_lo[id] = glm::min(box_lo[id], b.vertices[members[m]]), box_hi[id] = glm::max(box_hi[id], b.vertices[members[m]]);
  }
  for (size_t i = nn; i-- > 0;) {
    const BvhNode& n = b.nodes[i];
    if (n.leaf()) continue;
    for (uint32_t c : n.child) {
      if (c == kInvalidNode) continue;
      float* mine = &b.offsets[i * k];
      const float* child = &b.offsets[size_t(c) * k];
      for (int j = 0; j < k; ++j) mine[j] = std::max(mine[j], child[j]);
      if (options.inner_vertices)
        for (int j = 0; j < k; ++j) off[i * k + j] = std::max(off[i * k + j], off[size_t(c) * k + j]);
      box_lo[i] = glm::min(box_lo[i], box_lo[c]), box_hi[i] = glm::max(box_hi[i], box_hi[c]);
    }
  }

  // Support points: a leaf's own vertices, an inner node's clipped box.
  std::vector<glm::dvec3> verts;
  size_t g = 0;
  for (uint32_t i = 0; i < nn; ++i) {
    BvhNode& n = b.nodes[i];
    verts.clear();
    if (n.leaf()) {
      for (uint32_t m = group_begin[g]; m < group_begin[g + 1]; ++m) verts.push_back(b.vertices[members[m]]);
      ++g;
    } else if (!options.inner_vertices) {
      // No support points: the sphere below still bounds the node's k-CBP via its box corners.
      for (int c = 0; c < 8; ++c)
        verts.push_back({c & 1 ? box_hi[i].x : box_lo[i].x, c & 2 ? box_hi[i].y : box_lo[i].y, c & 4 ? box_hi[i].z : box_lo[i].z});
    } else if (clip_box_by_planes(box_lo[i], box_hi[i], b.normals.data(), &off[size_t(i) * k], k, b.cull_slop, verts) == 0) {
      for (int c = 0; c < 8; ++c)  // clipping lost the polytope to rounding: the box is conservative
        verts.push_back({c & 1 ? box_hi[i].x : box_lo[i].x, c & 2 ? box_hi[i].y : box_lo[i].y, c & 4 ? box_hi[i].z : box_lo[i].z});
    }
    const glm::dvec3 c = (box_lo[i] + box_hi[i]) * 0.5;
    n.center = glm::vec3(c);
    double r2 = 0;  // squared: one square root per node (it is monotonic and correctly rounded: the same radius)
    for (const auto& v : verts) {
      const glm::dvec3 d = v - glm::dvec3(n.center);
      r2 = std::max(r2, glm::dot(d, d));
    }
    n.radius = round_up(std::sqrt(r2) + b.cull_slop);
    for (int a = 0; a < 3; ++a)
      n.half[a] = round_up(std::max(box_hi[i][a] - double(n.center[a]), double(n.center[a]) - box_lo[i][a]) + b.cull_slop);
    if (n.leaf()) {
      if (b.leaf_boxes.empty()) b.leaf_boxes.reserve(b.stats.leaves);
      n.box = static_cast<uint32_t>(b.leaf_boxes.size());
      b.leaf_boxes.push_back(leaf_box(verts, n, b.cull_slop));
    }
    n.vert_first = static_cast<uint32_t>(b.node_vertices.size());
    if (!n.leaf() && !options.inner_vertices) continue;  // vert_count 0: GJK skips this node
    n.vert_count = static_cast<uint32_t>(verts.size());
    for (const auto& v : verts) b.node_vertices.push_back(glm::vec3(v));
  }

  // Open pieces by ray parity, now that rays can be cast (orient.h).
  detail::orient_open_pieces(b, orientation);
  // The winding is final: each triangle's area vector shared out to its (welded) corners.
  b.vertex_areas.assign(b.vertices.size(), glm::dvec3(0.0));
  for (size_t t = 0; t < nt; ++t)
    for (uint32_t x : b.triangles[t]) b.vertex_areas[b.weld[x]] += b.triangle_cross[t] * (1.0 / 6.0);
  b.stats.turned_faces = 0;
  for (size_t t = 0; t < nt; ++t) b.stats.turned_faces += b.triangles[t] != mesh.triangles[t];
  b.stats.inside_out = orientation.inside_out;
  b.stats.inconsistent_pieces = static_cast<int>(orientation.inconsistent);
  b.stats.non_orientable_pieces = static_cast<int>(orientation.non_orientable);
  b.stats.open_pieces_turned = static_cast<int>(orientation.open_turned);
  b.stats.nodes = static_cast<int>(nn);
  b.stats.bytes_per_node = static_cast<double>(nn * sizeof(BvhNode) + b.offsets.size() * sizeof(float) + b.leaf_boxes.size() * sizeof(Obb) +
                                               b.node_vertices.size() * sizeof(glm::vec3) + b.parent.size() * sizeof(uint32_t)) /
                           static_cast<double>(nn);  // nn >= 1: a mesh has a triangle, so a root
  b.stats.mean_node_vertices = static_cast<double>(b.node_vertices.size()) / static_cast<double>(nn);
  b.stats.build_ms = std::chrono::duration<double, std::milli>(Clock::now() - t0).count();
  return out;
}

BvhStats bvh_stats(const MeshBvh& bvh) { return bvh.stats; }

}  // namespace kcbp
