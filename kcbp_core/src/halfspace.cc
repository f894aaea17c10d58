#include "kcbp/halfspace.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <numeric>
#include <set>

#include <glm/geometric.hpp>

#include "kcbp/clip_polytope.h"
#include "kcbp/error.h"
#include "kcbp/hull.h"

namespace kcbp {
namespace {

constexpr uint32_t kNoVertex = 0xffffffffu;

// From the faces: the redundant planes (those without one), each vertex's neighbours along the
// faces' edges, and the volume (faces fanned from c).
void finish_from_faces(const glm::dvec3& c, Polytope& io) {
  std::vector<bool> has_face(io.normals.size(), false);
  std::vector<std::set<uint32_t>> adjacent(io.vertices.size());
  io.volume = 0.0;
  for (const auto& f : io.faces) {
    has_face[f.plane] = true;
    for (size_t i = 0; i < f.vertices.size(); ++i) {
      const uint32_t a = f.vertices[i], b = f.vertices[(i + 1) % f.vertices.size()];
      adjacent[a].insert(b), adjacent[b].insert(a);
    }
    for (size_t i = 1; i + 1 < f.vertices.size(); ++i)
      io.volume += glm::dot(io.vertices[f.vertices[0]] - c,
                            glm::cross(io.vertices[f.vertices[i]] - c, io.vertices[f.vertices[i + 1]] - c)) / 6.0;
  }
  io.redundant_planes.clear();
  for (size_t i = 0; i < has_face.size(); ++i)
    if (!has_face[i]) io.redundant_planes.push_back(static_cast<uint32_t>(i));
  io.neighbors.assign(io.vertices.size(), {});
  for (size_t v = 0; v < adjacent.size(); ++v) io.neighbors[v].assign(adjacent[v].begin(), adjacent[v].end());
}

// The polytope from the dual hull's valid facets (facet_vertex: each facet's polytope vertex;
// plane_of: the plane of each of the hull's input points), vertices closer than `merge` merged;
// false where it comes out open or flat.
bool assemble_polytope(const ConvexHull& hull, const std::vector<uint32_t>& plane_of, const std::vector<glm::dvec3>& facet_vertex,
                       const std::vector<bool>& valid, const glm::dvec3& c, double merge, Polytope& io) {
  const size_t nt = hull.triangles.size();
  // Several planes through one vertex give several dual facets with the same vertex: merge
  // facets whose vertices agree.
  std::vector<uint32_t> parent(nt);
  std::iota(parent.begin(), parent.end(), 0u);
  auto find = [&](uint32_t x) { while (parent[x] != x) x = parent[x] = parent[parent[x]]; return x; };
  // Not only edge-adjacent ones: a sliver between two facets of one vertex separates them.
  std::vector<uint32_t> order;
  for (size_t t = 0; t < nt; ++t)
    if (valid[t]) order.push_back(static_cast<uint32_t>(t));
  std::sort(order.begin(), order.end(), [&](uint32_t x, uint32_t y) { return facet_vertex[x].x < facet_vertex[y].x; });
  for (size_t i = 0; i < order.size(); ++i)
    for (size_t j = i + 1; j < order.size() && facet_vertex[order[j]].x - facet_vertex[order[i]].x <= merge; ++j)
      if (glm::length(facet_vertex[order[i]] - facet_vertex[order[j]]) <= merge) parent[find(order[i])] = find(order[j]);
  std::map<uint32_t, uint32_t> vertex_of_root;
  std::vector<uint32_t> facet_to_vertex(nt, kNoVertex);
  std::vector<glm::dvec3> sum;
  std::vector<int> count;
  for (size_t t = 0; t < nt; ++t) {
    if (!valid[t]) continue;
    const auto [it, fresh] = vertex_of_root.emplace(find(static_cast<uint32_t>(t)), static_cast<uint32_t>(sum.size()));
    if (fresh) sum.emplace_back(0.0), count.push_back(0);
    facet_to_vertex[t] = it->second;
    sum[it->second] += facet_vertex[t];
    ++count[it->second];
  }
  io.vertices.resize(sum.size());
  for (size_t v = 0; v < sum.size(); ++v) io.vertices[v] = sum[v] / static_cast<double>(count[v]);

  // Faces: the facets around each dual hull vertex, in order, mapped to polytope vertices.
  std::vector<std::map<uint32_t, uint32_t>> next_facet(hull.points.size());  // around dual vertex: second vertex -> facet
  for (size_t t = 0; t < nt; ++t)
    for (int e = 0; e < 3; ++e) next_facet[hull.triangles[t][e]][hull.triangles[t][(e + 1) % 3]] = static_cast<uint32_t>(t);
  io.faces.clear();
  for (size_t dv = 0; dv < hull.points.size(); ++dv) {
    const auto& around = next_facet[dv];
    if (around.empty()) continue;
    std::vector<uint32_t> ring;
    uint32_t t = around.begin()->second;
    for (size_t steps = 0; steps < around.size(); ++steps) {
      const uint32_t v = facet_to_vertex[t];
      if (v != kNoVertex && (ring.empty() || ring.back() != v)) ring.push_back(v);
      // Facet (dv, a, b) is followed around dv by the facet whose edge leaves dv towards b.
      const auto& tri = hull.triangles[t];
      const int at = tri[0] == dv ? 0 : tri[1] == dv ? 1 : 2;
      const auto it = around.find(tri[(at + 2) % 3]);
      if (it == around.end()) break;
      t = it->second;
    }
    while (ring.size() > 1 && ring.front() == ring.back()) ring.pop_back();
    if (ring.size() < 3) continue;
    PolytopeFace face;
    face.plane = plane_of[hull.source[dv]];
    face.vertices = ring;
    // Orient counter-clockwise seen from outside (Newell normal along the plane's normal).
    glm::dvec3 newell(0.0);
    for (size_t i = 0; i < ring.size(); ++i) newell += glm::cross(io.vertices[ring[i]], io.vertices[ring[(i + 1) % ring.size()]]);
    if (glm::dot(newell, io.normals[face.plane]) < 0) std::reverse(face.vertices.begin(), face.vertices.end());
    io.faces.push_back(std::move(face));
  }
  // A sliver's vertex can land on an edge between two true vertices: inside every plane, but no
  // corner. Drop the vertices where no ring turns, then the vertices no face uses. A vertex that
  // is a corner of some face stays in every ring, also where it sits on an edge: dropped there
  // alone, it left the neighbouring faces' edges unmatched (two near-parallel planes meeting a
  // third at a shallow wedge: fandisk's k-CBP at k = 18, 20, 28, 40 failed and fell back to the
  // equal-area normals, tau 0.61-0.78 against 0.97).
  std::vector<char> corner(io.vertices.size(), 0);
  for (const auto& f : io.faces) {
    const size_t m = f.vertices.size();
    for (size_t i = 0; i < m; ++i) {
      const glm::dvec3 prev = io.vertices[f.vertices[(i + m - 1) % m]], cur = io.vertices[f.vertices[i]], next = io.vertices[f.vertices[(i + 1) % m]];
      const glm::dvec3 a = cur - prev, b = next - cur;
      if (glm::length(glm::cross(a, b)) > merge * (glm::length(a) + glm::length(b))) corner[f.vertices[i]] = 1;
    }
  }
  for (auto& f : io.faces)
    f.vertices.erase(std::remove_if(f.vertices.begin(), f.vertices.end(), [&](uint32_t v) { return !corner[v]; }), f.vertices.end());
  io.faces.erase(std::remove_if(io.faces.begin(), io.faces.end(), [](const PolytopeFace& f) { return f.vertices.size() < 3; }), io.faces.end());
  std::vector<uint32_t> remap(io.vertices.size(), kNoVertex);
  std::vector<glm::dvec3> used;
  for (auto& f : io.faces)
    for (auto& v : f.vertices) {
      if (remap[v] == kNoVertex) remap[v] = static_cast<uint32_t>(used.size()), used.push_back(io.vertices[v]);
      v = remap[v];
    }
  io.vertices = std::move(used);
  finish_from_faces(c, io);
  // Planes whose distances from c span more than double precision resolves can leave no vertex
  // that passes the tolerance: say so rather than hand back an empty or flat polytope.
  // A closed polytope: at least 4 faces, and every edge used once in each direction.
  std::map<std::pair<uint32_t, uint32_t>, int> directed;
  for (const auto& f : io.faces)
    for (size_t i = 0; i < f.vertices.size(); ++i) ++directed[{f.vertices[i], f.vertices[(i + 1) % f.vertices.size()]}];
  bool closed = io.faces.size() >= 4;
  for (const auto& [e, n] : directed) closed = closed && n == 1 && directed.count({e.second, e.first});
  return closed && io.vertices.size() >= 4 && io.volume > 0 && std::isfinite(io.volume);
}

// The polytope as a box of half-size `half` around c clipped by every plane (clip_polytope.h),
// with faces from the exact hull of the clipped vertices, each given the plane it lies on; false
// where the box was too small (a vertex left on it) or a face lies on no plane.
bool clipped_polytope(const glm::dvec3& c, double half, double tolerance, Polytope& io) {
  const size_t k = io.normals.size();
  std::vector<glm::dvec3> vertices;
  clip_box_by_planes(c - glm::dvec3(half), c + glm::dvec3(half), io.normals.data(), io.offsets.data(), static_cast<int>(k), 0.0,
                     vertices);
  for (const auto& v : vertices) {
    const glm::dvec3 d = glm::abs(v - c);
    if (std::max({d.x, d.y, d.z}) > 0.99 * half) return false;  // on the box, not on the planes
  }
  ConvexHull hull;
  try {
    hull = exact_hull(vertices, "clipped vertices");
  } catch (const InputError&) {
    return false;
  }
  io.vertices = hull.points;
  io.faces.clear();
  // A face of two planes closer than the hull's own coplanarity test (1.4e-6 rad) is one merged
  // face, its vertices on either plane: they fit the chosen one to that angle times the size.
  const double fit_tolerance = std::max(1e3 * tolerance, 1e-5 * half);
  for (const HullFace& f : hull.merged_faces()) {
    // The plane the face lies on: of the planes facing its way, the one its vertices fit best; a
    // face of rounding's size between near-equal vertices (its normal arbitrary) takes the plane
    // that fits best whichever way it faces.
    int best = -1;
    double best_fit = INFINITY;
    for (double facing : {0.9, -2.0}) {
      if (best_fit <= fit_tolerance) break;  // a plane facing its way fits
      for (size_t i = 0; i < k; ++i) {
        if (glm::dot(io.normals[i], f.normal) < facing) continue;
        double fit = 0;
        for (uint32_t v : f.vertices) fit = std::max(fit, std::fabs(glm::dot(io.normals[i], io.vertices[v]) - io.offsets[i]));
        if (fit < best_fit) best_fit = fit, best = static_cast<int>(i);
      }
    }
    if (best < 0 || best_fit > fit_tolerance) return false;
    io.faces.push_back(PolytopeFace{f.vertices, static_cast<uint32_t>(best)});
  }
  finish_from_faces(c, io);
  return io.volume > 0 && std::isfinite(io.volume);
}

// The planes that go into the dual hull: where normals agree to 1e-10 only the tightest. Two
// such dual points are within rounding of each other and of the hull's facets through them, and
// their slivers broke the assembly (found by fuzz_halfspace: a plane and its copy turned by
// 1e-11). Dropping the looser one moves no vertex outside it by more than 1e-10 of its distance
// from c.
std::vector<uint32_t> distinct_planes(const Polytope& io, const glm::dvec3& c) {
  constexpr double kSameNormal = 1e-10;
  const size_t k = io.normals.size();
  std::vector<uint32_t> by_x(k);
  std::iota(by_x.begin(), by_x.end(), 0u);
  std::sort(by_x.begin(), by_x.end(), [&](uint32_t a, uint32_t b) { return io.normals[a].x < io.normals[b].x; });
  std::vector<char> dropped(k, 0);
  auto slack = [&](uint32_t i) { return io.offsets[i] - glm::dot(io.normals[i], c); };
  for (size_t a = 0; a < k; ++a)
    for (size_t b = a + 1; b < k && io.normals[by_x[b]].x - io.normals[by_x[a]].x <= kSameNormal; ++b) {
      const uint32_t i = by_x[a], j = by_x[b];
      if (dropped[i] || dropped[j] || glm::length(io.normals[i] - io.normals[j]) > kSameNormal) continue;
      dropped[slack(i) <= slack(j) ? j : i] = 1;
    }
  std::vector<uint32_t> kept;
  for (uint32_t i = 0; i < k; ++i)
    if (!dropped[i]) kept.push_back(i);
  return kept;
}

}  // namespace

void intersect_halfspaces(Polytope& io, const glm::dvec3& c) {
  const size_t k = io.normals.size();
  if (k < 4 || io.offsets.size() != k)
    throw InputError("half-space intersection: need at least 4 planes with one offset each, got " + std::to_string(k) +
                     " normals and " + std::to_string(io.offsets.size()) + " offsets");
  // Length scale of the problem, for the one tolerance below.
  double scale = 0.0;
  for (size_t i = 0; i < k; ++i) scale = std::max(scale, std::fabs(io.offsets[i] - glm::dot(io.normals[i], c)));
  std::vector<glm::dvec3> dual(k);
  for (size_t i = 0; i < k; ++i) {
    const double s = io.offsets[i] - glm::dot(io.normals[i], c);
    // s > 0 is the definition of "c strictly inside"; it also guards the division.
    if (!(s > 1e-12 * scale))
      throw InputError("half-space intersection: the interior point is not strictly inside plane " + std::to_string(i));
    dual[i] = io.normals[i] / s;
    if (!std::isfinite(dual[i].x) || !std::isfinite(dual[i].y) || !std::isfinite(dual[i].z))
      throw InputError("half-space intersection: numerically degenerate (plane " + std::to_string(i) +
                       " lies within rounding of the interior point: the set is too thin for doubles)");
  }
  const std::vector<uint32_t> plane_of = distinct_planes(io, c);  // dual point of the hull's input -> plane
  std::vector<glm::dvec3> hull_input;
  for (uint32_t i : plane_of) hull_input.push_back(dual[i]);
  ConvexHull hull;
  try {
    hull = exact_hull(hull_input, "dual points");
  } catch (const InputError&) {
    throw InputError("half-space intersection: the planes bound no volume (their normals do not surround the origin)");
  }
  // Every dual facet a.q = h with h > 0 gives the polytope vertex c + a / h; h <= 0 on a proper
  // facet means the origin is outside the dual hull, i.e. the normals leave a direction unbounded.
  // Rounded dual points make near-degenerate facets real: three planes through (nearly) one line
  // give a sliver facet whose vertex is ill-conditioned. Such a vertex is kept only when it lies
  // inside every plane (to the tolerance below); a sliver's garbage vertex never does.
  const double tolerance = 1e-9 * scale;  // the one length tolerance, relative to the planes' distances from c
  const size_t nt = hull.triangles.size();
  std::vector<glm::dvec3> facet_vertex(nt);
  std::vector<bool> valid(nt, false);
  double dual_size = 0.0;
  for (const auto& q : hull.points) dual_size = std::max(dual_size, glm::length(q));
  for (size_t t = 0; t < nt; ++t) {
    const auto& tri = hull.triangles[t];
    const glm::dvec3 e1 = hull.points[tri[1]] - hull.points[tri[0]], e2 = hull.points[tri[2]] - hull.points[tri[0]];
    const glm::dvec3 a = glm::cross(e1, e2);
    const double h = glm::dot(a, hull.points[tri[0]]);
    const double len = glm::length(a);
    const double longest = std::max({glm::length(e1), glm::length(e2), glm::length(e2 - e1)});
    const bool proper = len > 1e-6 * longest * longest;  // not a sliver: its plane is well defined
    if (proper && !(h > 1e-12 * len * dual_size))
      throw InputError("half-space intersection: the planes do not bound a finite polytope (unbounded direction)");
    if (!(h > 0)) continue;
    facet_vertex[t] = c + a / h;  // h > 0 guards the division
    bool inside = true;
    for (size_t i = 0; i < k && inside; ++i) inside = glm::dot(io.normals[i], facet_vertex[t]) <= io.offsets[i] + tolerance;
    valid[t] = inside;
  }
  // A sliver face with two corners just beyond the merge distance apart can come out missing, its
  // neighbours' edges unmatched (octagonal_pocket's k-CBP at k = 44: corners 2.2e-9 of the scale
  // apart; the build fell back to the equal-area normals, tau 0.35 against 0.999). Retried with a
  // coarser merge, each vertex still within 1e-7 of the scale of where its facets put it.
  for (double merge : {tolerance, 10 * tolerance, 100 * tolerance})
    if (assemble_polytope(hull, plane_of, facet_vertex, valid, c, merge, io)) return;
  // Planes 1e-10 to 1e-5 rad apart can still leave the dual's facet vertices too ill-conditioned
  // to assemble (fuzz_halfspace): then a box around the valid vertices, clipped plane by plane.
  double reach = scale;
  for (size_t t = 0; t < nt; ++t)
    if (valid[t]) reach = std::max(reach, glm::length(facet_vertex[t] - c));
  if (clipped_polytope(c, 4 * reach, tolerance, io)) return;
  throw InputError("half-space intersection: numerically degenerate (" + std::to_string(io.vertices.size()) +
                   " vertices; the planes' extents differ by more than double precision resolves)");
}

std::vector<glm::dvec3> enumerate_vertices(const std::vector<glm::dvec3>& n, const std::vector<double>& d, double tolerance) {
  const size_t k = n.size();
  std::vector<glm::dvec3> out;
  for (size_t i = 0; i < k; ++i)
    for (size_t j = i + 1; j < k; ++j)
      for (size_t l = j + 1; l < k; ++l) {
        // Cramer's rule (thesis eq. 2-4) written with cross products: x = sum d_i (n_j x n_l) / det.
        const glm::dvec3 c_jl = glm::cross(n[j], n[l]), c_li = glm::cross(n[l], n[i]), c_ij = glm::cross(n[i], n[j]);
        const double det = glm::dot(n[i], c_jl);
        if (std::fabs(det) < 1e-12) continue;  // (near-)parallel planes meet in no single point
        const glm::dvec3 x = (d[i] * c_jl + d[j] * c_li + d[l] * c_ij) / det;
        bool inside = true;
        for (size_t m = 0; m < k && inside; ++m) inside = glm::dot(n[m], x) <= d[m] + tolerance;
        if (!inside) continue;
        if (std::none_of(out.begin(), out.end(), [&](const glm::dvec3& y) { return glm::length(y - x) <= tolerance; }))
          out.push_back(x);
      }
  return out;
}

}  // namespace kcbp
