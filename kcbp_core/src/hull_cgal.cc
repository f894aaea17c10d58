// Exact hulls through CGAL. This file and mesh_io_cgal.cc are the only ones that include CGAL.
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Surface_mesh.h>
#include <CGAL/convex_hull_3.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <map>
#include <numeric>
#include <unordered_map>

#include <glm/geometric.hpp>

#include "kcbp/error.h"
#include "kcbp/hull.h"

namespace kcbp {
namespace {

using Kernel = CGAL::Exact_predicates_inexact_constructions_kernel;
using Point = Kernel::Point_3;
using Mesh = CGAL::Surface_mesh<Point>;

Point to_cgal(const glm::dvec3& p) { return Point(p.x, p.y, p.z); }

constexpr uint32_t kNoFacet = 0xffffffffu;

// Key for finding a hull vertex's input index: the exact bits of its coordinates.
struct BitsKey {
  uint64_t b[3];
  bool operator==(const BitsKey& o) const { return b[0] == o.b[0] && b[1] == o.b[1] && b[2] == o.b[2]; }
};
struct BitsHash {
  size_t operator()(const BitsKey& k) const { return k.b[0] * 0x9E3779B97F4A7C15ull ^ (k.b[1] + 0x632BE59BD9B4E019ull) * 31 ^ k.b[2]; }
};
BitsKey key_of(double x, double y, double z) {
  BitsKey k;
  // +0.0 turns -0.0 into 0.0 so that the two compare as the same point, as CGAL does.
  const double c[3] = {x + 0.0, y + 0.0, z + 0.0};
  for (int i = 0; i < 3; ++i) std::memcpy(&k.b[i], &c[i], 8);
  return k;
}

}  // namespace

bool spans_volume(const std::vector<glm::dvec3>& points) {
  const size_t n = points.size();
  size_t i1 = 1, i2, i3;
  while (i1 < n && to_cgal(points[i1]) == to_cgal(points[0])) ++i1;
  if (i1 >= n) return false;
  for (i2 = i1 + 1; i2 < n && CGAL::collinear(to_cgal(points[0]), to_cgal(points[i1]), to_cgal(points[i2])); ++i2) {}
  if (i2 >= n) return false;
  for (i3 = i2 + 1; i3 < n && CGAL::coplanar(to_cgal(points[0]), to_cgal(points[i1]), to_cgal(points[i2]), to_cgal(points[i3])); ++i3) {}
  return i3 < n;
}

ConvexHull exact_hull(const std::vector<glm::dvec3>& points, const char* what) {
  // CGAL's exact fallback converts every coordinate to a GMP rational, and GMP raises SIGFPE on a
  // NaN or an infinity (found by fuzzing: dual points of a set 1e-307 thick overflowed). Refuse
  // them here, for every caller.
  for (size_t i = 0; i < points.size(); ++i)
    if (!std::isfinite(points[i].x) || !std::isfinite(points[i].y) || !std::isfinite(points[i].z))
      throw InputError(std::string(what) + ": point " + std::to_string(i) + " is not finite");
  if (!spans_volume(points))
    throw InputError(std::string(what) + ": the points span no volume (fewer than 4 affinely independent points: flat, collinear or repeated)");
  std::vector<Point> cgal_points;
  cgal_points.reserve(points.size());
  for (const auto& p : points) cgal_points.push_back(to_cgal(p));
  Mesh mesh;
  CGAL::convex_hull_3(cgal_points.begin(), cgal_points.end(), mesh);

  std::unordered_map<BitsKey, uint32_t, BitsHash> first_index;
  first_index.reserve(points.size() * 2);
  for (size_t i = points.size(); i-- > 0;) first_index[key_of(points[i].x, points[i].y, points[i].z)] = static_cast<uint32_t>(i);

  // The hull in a canonical form: its points in the order of their first input index, each
  // facet (faces exactly coplanar, by CGAL's exact predicate) a fan from its lowest point around
  // its boundary, every triangle starting at its lowest point (orientation kept), the triangles
  // in lexicographic order. CGAL's own order and its choice of diagonals across a planar facet
  // come from its containers and changed with the state of the heap: the same points gave their
  // hull in another order from one call to the next in one process (13 to 20 of 20 rebuilds of a
  // shipped mesh's k-CBP differed in their last bits), and a torus's flat top in other triangles
  // from the first call to the next, so face merging, k-means, the BVH's offsets and every
  // contact depended on what ran before.
  ConvexHull hull;
  std::vector<uint32_t> local(mesh.number_of_vertices() + mesh.number_of_removed_vertices(), 0);
  {
    std::vector<std::pair<uint32_t, Mesh::Vertex_index>> by_source;  // (first input index, vertex)
    for (auto v : mesh.vertices()) {
      const Point& p = mesh.point(v);
      by_source.push_back({first_index.at(key_of(p.x(), p.y(), p.z())), v});
    }
    std::sort(by_source.begin(), by_source.end());  // distinct: one vertex per position
    for (const auto& [src, v] : by_source) {
      local[v.idx()] = static_cast<uint32_t>(hull.points.size());
      const Point& p = mesh.point(v);
      hull.points.emplace_back(p.x(), p.y(), p.z());
      hull.source.push_back(src);
    }
  }
  const size_t nf = mesh.number_of_faces() + mesh.number_of_removed_faces();
  std::vector<uint32_t> parent(nf);
  std::iota(parent.begin(), parent.end(), 0u);
  auto find = [&](uint32_t x) { while (parent[x] != x) x = parent[x] = parent[parent[x]]; return x; };
  for (auto h : mesh.halfedges()) {
    const auto o = mesh.opposite(h);
    if (mesh.is_border(h) || mesh.is_border(o) || mesh.face(h).idx() > mesh.face(o).idx()) continue;  // each inner edge once
    if (CGAL::coplanar(mesh.point(mesh.source(h)), mesh.point(mesh.target(h)), mesh.point(mesh.target(mesh.next(h))),
                       mesh.point(mesh.target(mesh.next(o)))))
      parent[find(mesh.face(h).idx())] = find(mesh.face(o).idx());
  }
  auto facet = [&](Mesh::Halfedge_index h) { return mesh.is_border(h) ? kNoFacet : find(mesh.face(h).idx()); };
  std::vector<char> done(nf, 0);
  std::vector<uint32_t> loop;
  for (auto f : mesh.faces()) {
    const uint32_t r = find(f.idx());
    if (done[r]) continue;
    done[r] = 1;
    // The facet's boundary, from a halfedge of f whose other side is another facet, each next
    // one found by turning about the current one's target inside the facet.
    Mesh::Halfedge_index start = mesh.halfedge(f);
    bool found = false;
    for (auto h : CGAL::halfedges_around_face(mesh.halfedge(f), mesh))
      if (!found && facet(mesh.opposite(h)) != r) start = h, found = true;
    loop.clear();
    bool simple = found;
    Mesh::Halfedge_index h = start;
    do {
      loop.push_back(local[mesh.target(h).idx()]);
      Mesh::Halfedge_index n = mesh.next(h);
      for (size_t guard = 0; facet(mesh.opposite(n)) == r && guard < nf; ++guard) n = mesh.next(mesh.opposite(n));
      h = n;
    } while (h != start && loop.size() <= nf);
    simple = simple && h == start;
    if (!simple || loop.size() < 3) {  // not one boundary loop (not seen on a hull): CGAL's triangles of the facet
      for (auto g : mesh.faces())
        if (find(g.idx()) == r) {
          std::array<uint32_t, 3> tri{};
          int i = 0;
          for (auto v : CGAL::vertices_around_face(mesh.halfedge(g), mesh)) if (i < 3) tri[i++] = local[v.idx()];
          hull.triangles.push_back(tri);
        }
      continue;
    }
    std::rotate(loop.begin(), std::min_element(loop.begin(), loop.end()), loop.end());
    for (size_t i = 1; i + 1 < loop.size(); ++i) hull.triangles.push_back({loop[0], loop[i], loop[i + 1]});
  }
  for (auto& t : hull.triangles) std::rotate(t.begin(), std::min_element(t.begin(), t.end()), t.end());
  std::sort(hull.triangles.begin(), hull.triangles.end());
  // Volume by tetrahedra from the hull's centroid (inside, so every term is non-negative).
  glm::dvec3 c(0.0);
  for (const auto& p : hull.points) c += p;
  c /= static_cast<double>(hull.points.size());  // >= 4 points: spans_volume passed
  for (const auto& t : hull.triangles)
    hull.volume += glm::dot(hull.points[t[0]] - c, glm::cross(hull.points[t[1]] - c, hull.points[t[2]] - c)) / 6.0;
  return hull;
}

std::vector<HullFace> ConvexHull::merged_faces() const {
  // Union adjacent triangles whose planes agree to rounding; CGAL triangulates planar facets.
  // Edges are 64-bit keys (from << 32 | to) in sorted vectors, not std::maps: measured, the
  // maps' allocations were most of this function and a tenth of a small model's kcbp build.
  const size_t nt = triangles.size();
  std::vector<glm::dvec3> normal(nt);
  std::vector<double> area(nt);
  for (size_t t = 0; t < nt; ++t) {
    const glm::dvec3 cr = glm::cross(points[triangles[t][1]] - points[triangles[t][0]], points[triangles[t][2]] - points[triangles[t][0]]);
    area[t] = 0.5 * glm::length(cr);
    normal[t] = area[t] > 0 ? cr / (2.0 * area[t]) : glm::dvec3(0.0);
  }
  auto key = [](uint32_t from, uint32_t to) { return uint64_t(from) << 32 | to; };
  std::vector<uint32_t> parent(nt);
  std::iota(parent.begin(), parent.end(), 0u);
  auto find = [&](uint32_t x) { while (parent[x] != x) x = parent[x] = parent[parent[x]]; return x; };
  std::vector<std::pair<uint64_t, uint32_t>> edge_owner;  // (directed edge, triangle), sorted; a repeated edge keeps its last triangle
  edge_owner.reserve(3 * nt);
  for (size_t t = 0; t < nt; ++t)
    for (int e = 0; e < 3; ++e) edge_owner.push_back({key(triangles[t][e], triangles[t][(e + 1) % 3]), static_cast<uint32_t>(t)});
  std::stable_sort(edge_owner.begin(), edge_owner.end(), [](const auto& x, const auto& y) { return x.first < y.first; });
  auto owner = [&](uint64_t k) -> int64_t {  // the last triangle with that edge, as a std::map overwritten in order
    auto it = std::upper_bound(edge_owner.begin(), edge_owner.end(), k, [](uint64_t v, const auto& x) { return v < x.first; });
    return it != edge_owner.begin() && std::prev(it)->first == k ? std::prev(it)->second : -1;
  };
  constexpr double kParallel = 1e-12;  // 1 - cos: planes that agree to about 1e-6 rad
  for (size_t t = 0; t < nt; ++t)
    for (int e = 0; e < 3; ++e) {
      const int64_t o = owner(key(triangles[t][(e + 1) % 3], triangles[t][e]));
      if (o >= 0 && glm::dot(normal[t], normal[o]) > 1.0 - kParallel) parent[find(static_cast<uint32_t>(t))] = find(static_cast<uint32_t>(o));
    }
  std::vector<int64_t> face_of_root(nt, -1);
  std::vector<HullFace> faces;
  std::vector<std::vector<uint32_t>> members;
  for (size_t t = 0; t < nt; ++t) {
    const uint32_t r = find(static_cast<uint32_t>(t));
    if (face_of_root[r] < 0) face_of_root[r] = static_cast<int64_t>(faces.size()), faces.emplace_back(), members.emplace_back();
    HullFace& f = faces[face_of_root[r]];
    f.normal += normal[t] * area[t];
    f.area += area[t];
    members[face_of_root[r]].push_back(static_cast<uint32_t>(t));
  }
  std::vector<uint64_t> inside;
  std::vector<std::pair<uint32_t, uint32_t>> next;  // boundary edges (from, to), sorted by from
  for (size_t i = 0; i < faces.size(); ++i) {
    HullFace& f = faces[i];
    const double len = glm::length(f.normal);
    f.normal = len > 0 ? f.normal / len : normal[members[i][0]];
    // Boundary loop: directed edges whose reverse is not in the same face, chained from the
    // lowest vertex (a vertex with two boundary edges out keeps the one to the higher vertex).
    inside.clear(), next.clear();
    for (uint32_t t : members[i])
      for (int e = 0; e < 3; ++e) inside.push_back(key(triangles[t][e], triangles[t][(e + 1) % 3]));
    std::sort(inside.begin(), inside.end());
    inside.erase(std::unique(inside.begin(), inside.end()), inside.end());
    for (uint64_t edge : inside) {
      const uint32_t from = uint32_t(edge >> 32), to = uint32_t(edge);
      if (std::binary_search(inside.begin(), inside.end(), key(to, from))) continue;
      if (!next.empty() && next.back().first == from) next.back().second = to;
      else next.push_back({from, to});
    }
    if (next.empty()) continue;
    auto successor = [&](uint32_t v) -> int64_t {
      auto it = std::lower_bound(next.begin(), next.end(), std::make_pair(v, 0u), [](const auto& x, const auto& y) { return x.first < y.first; });
      return it != next.end() && it->first == v ? it->second : -1;
    };
    const uint32_t start = next.front().first;
    uint32_t v = start;
    do {
      f.vertices.push_back(v);
      const int64_t w = successor(v);
      if (w < 0) break;  // an open chain (not on a closed hull): the path so far
      v = static_cast<uint32_t>(w);
    } while (v != start && f.vertices.size() <= next.size());
  }
  return faces;
}

}  // namespace kcbp

