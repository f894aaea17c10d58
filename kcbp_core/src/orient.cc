// Face orientation (orient.h): a breadth-first walk over the faces of each piece, across the
// edges that exactly two faces share, giving each face the winding that agrees with the face it
// was reached from; then the smaller area of a piece that disagreed is turned, and the whole
// mesh where its closed pieces enclose a negative volume.
#include "orient.h"

#include <algorithm>
#include <cmath>
#include <utility>

#include <glm/geometric.hpp>

#include "collide_internal.h"
#include "kcbp/bvh.h"

namespace kcbp::detail {

Orientation orient_faces(const std::vector<glm::dvec3>& vertices, const std::vector<uint32_t>& weld,
                         const std::vector<uint32_t>& adj_begin, const std::vector<uint32_t>& adj,
                         std::vector<std::array<uint32_t, 3>>& triangles) {
  Orientation out;
  const uint32_t nf = static_cast<uint32_t>(triangles.size());
  constexpr uint32_t kNone = 0xffffffffu;
  // Each undirected edge is the slot of its higher endpoint in its lower endpoint's (sorted)
  // neighbour list: its faces, how many, and which way the first runs it. No sort of the 3T
  // edge uses (measured: sorting them was most of this pass, 0.3 ms on a 5k-face bowl).
  auto slot = [&](uint32_t a, uint32_t b) {  // a count, not a binary search: the lists are short and its branches mispredicted
    const uint32_t lo = std::min(a, b), hi = std::max(a, b);
    uint32_t s = adj_begin[lo];
    for (uint32_t i = adj_begin[lo]; i < adj_begin[lo + 1]; ++i) s += adj[i] < hi;
    return s;
  };
  struct Edge {
    uint32_t face[2] = {kNone, kNone};
    uint8_t count = 0;
    uint8_t forward = 0;  // bit k: face k runs it from the lower endpoint to the higher
  };
  std::vector<Edge> edges(adj.size());
  std::vector<uint32_t> face_edge(3 * size_t(nf), kNone);  // kNone: a collapsed edge, joining nothing
  for (uint32_t f = 0; f < nf; ++f) {
    const uint32_t w[3] = {weld[triangles[f][0]], weld[triangles[f][1]], weld[triangles[f][2]]};
    for (int e = 0; e < 3; ++e) {
      const uint32_t a = w[e], b = w[(e + 1) % 3];
      if (a == b) continue;
      const uint32_t s = slot(a, b);
      face_edge[3 * size_t(f) + e] = s;
      Edge& edge = edges[s];
      if (edge.count < 2) {
        edge.face[edge.count] = f;
        if (a < b) edge.forward |= uint8_t(1u << edge.count);
      }
      if (edge.count < 255) ++edge.count;
    }
  }
  // The face across edge e of f when exactly two faces share it (else kNone: a boundary or a
  // non-manifold fan, which makes the piece open), and whether the two run it the same way.
  auto across = [&](uint32_t f, int e, bool* same, bool* open) -> uint32_t {
    const uint32_t s = face_edge[3 * size_t(f) + e];
    if (s == kNone) return kNone;
    const Edge& edge = edges[s];
    if (edge.count != 2 || edge.face[0] == edge.face[1]) {
      *open = true;
      return kNone;
    }
    *same = (edge.forward & 1) == (edge.forward >> 1);
    return f == edge.face[0] ? edge.face[1] : edge.face[0];
  };
  auto area = [&](uint32_t f) {
    const auto& t = triangles[f];
    return 0.5 * glm::length(glm::cross(vertices[t[1]] - vertices[t[0]], vertices[t[2]] - vertices[t[0]]));
  };

  out.piece_of.assign(nf, 0);
  std::vector<int8_t> turn(nf, -1);  // -1: not reached; else 0 or 1
  std::vector<uint32_t> piece, queue;
  double closed_volume = 0, closed_scale = 0;
  bool any_closed = false;
  for (uint32_t seed = 0; seed < nf; ++seed) {
    if (turn[seed] >= 0) continue;
    const uint32_t id = out.pieces++;
    piece.clear(), queue.assign(1, seed);
    turn[seed] = 0;
    bool conflict = false, open = false;
    for (size_t q = 0; q < queue.size(); ++q) {
      const uint32_t f = queue[q];
      piece.push_back(f);
      out.piece_of[f] = id;
      for (int e = 0; e < 3; ++e) {
        bool same = false;
        const uint32_t g = across(f, e, &same, &open);
        if (g == kNone) continue;
        const int8_t want = static_cast<int8_t>(turn[f] ^ (same ? 1 : 0));
        if (turn[g] < 0) turn[g] = want, queue.push_back(g);
        else conflict = conflict || turn[g] != want;
      }
    }
    out.piece_open.push_back(open ? 1 : 0);
    out.piece_decided.push_back(open ? 0 : 1);
    if (conflict) {  // a Moebius-like piece: no winding agrees everywhere; keep the file's
      ++out.non_orientable;
      out.piece_decided[id] = 1;
      for (uint32_t f : piece) turn[f] = 0;
      continue;
    }
    if (std::any_of(piece.begin(), piece.end(), [&](uint32_t f) { return turn[f] != 0; })) {
      ++out.inconsistent;
      double turned_area = 0, kept_area = 0;
      for (uint32_t f : piece) (turn[f] ? turned_area : kept_area) += area(f);
      if (turned_area > kept_area)
        for (uint32_t f : piece) turn[f] ^= 1;  // turn the smaller area
    }
    if (open) continue;
    // Closed: its enclosed volume with the windings chosen, about one of its own points (a closed
    // surface's volume does not depend on the point; a near one keeps the rounding small).
    any_closed = true;
    const glm::dvec3 c = vertices[triangles[piece[0]][0]];
    glm::dvec3 lo(INFINITY), hi(-INFINITY);
    for (uint32_t f : piece) {
      auto t = triangles[f];
      if (turn[f]) std::swap(t[1], t[2]);
      closed_volume += glm::dot(vertices[t[0]] - c, glm::cross(vertices[t[1]] - c, vertices[t[2]] - c)) / 6.0;
      for (uint32_t v : t) lo = glm::min(lo, vertices[v]), hi = glm::max(hi, vertices[v]);
    }
    closed_scale = std::max(closed_scale, glm::length(hi - lo));
  }
  // Inside out where the closed pieces together enclose a clearly negative volume (a flat closed
  // piece, two faces back to back, encloses none and decides nothing).
  out.inside_out = any_closed && closed_volume < -1e-9 * closed_scale * closed_scale * closed_scale;
  for (uint32_t f = 0; f < nf; ++f) {
    const bool t = (turn[f] > 0) != out.inside_out;
    if (t) std::swap(triangles[f][1], triangles[f][2]), ++out.turned;
  }
  return out;
}

namespace {

// A piece's faces agree already (the walk made them), so a few rays decide; each crosses the
// whole mesh (measured: 7 rays 0.02 ms on a 5k-face bowl whose build takes 4 ms).
constexpr uint32_t kRaysPerPiece = 15;
constexpr uint32_t kRaysPerMesh = 1024;  // a soup of many open pieces: the first ones get rays

// How many times the ray from o along d (unit) crosses the mesh, a hit and any other at the same
// point counting once.
int crossings(const MeshBvh& b, glm::dvec3 o, const glm::dvec3& d, double reach, double step) {
  int count = 0;
  for (int guard = 0; guard < 1000; ++guard) {
    const double t = ray_cast(b, o, d, reach);
    if (t < 0) break;
    ++count;
    o += d * (t + step), reach -= t + step;
    if (reach <= 0) break;
  }
  return count;
}

}  // namespace

uint32_t orient_open_pieces(MeshBvh& b, Orientation& o) {
  const uint32_t nf = static_cast<uint32_t>(b.triangles.size());
  // The faces of each piece still undecided, grouped by piece (counting sort: O(faces) memory
  // however many pieces a soup has).
  std::vector<uint32_t> begin(o.pieces + 1, 0), members(nf);
  for (uint32_t f = 0; f < nf; ++f)
    if (!o.piece_decided[o.piece_of[f]]) ++begin[o.piece_of[f] + 1];
  for (uint32_t p = 0; p < o.pieces; ++p) begin[p + 1] += begin[p];
  {
    std::vector<uint32_t> fill(begin.begin(), begin.end() - 1);
    for (uint32_t f = 0; f < nf; ++f)
      if (!o.piece_decided[o.piece_of[f]]) members[fill[o.piece_of[f]]++] = f;
  }
  const double reach = 4 * b.length_scale, step = 1e-9 * b.length_scale;
  uint32_t budget = kRaysPerMesh, turned = 0;
  std::vector<uint32_t> voters;  // the piece's faces with an area (a zero-area face has no normal)
  for (uint32_t p = 0; p < o.pieces && budget > 0; ++p) {
    voters.clear();
    for (uint32_t i = begin[p]; i < begin[p + 1]; ++i)
      if (b.triangle_normals[members[i]] != glm::dvec3(0.0)) voters.push_back(members[i]);
    if (voters.empty()) continue;
    const uint32_t rays = std::min<uint32_t>({kRaysPerPiece, budget, static_cast<uint32_t>(voters.size())});
    budget -= rays;
    double inward = 0, outward = 0;
    for (uint32_t r = 0; r < rays; ++r) {
      const uint32_t f = voters[size_t(r) * voters.size() / rays];  // spread over the piece
      const Tri t = triangle(b, f);
      const glm::dvec3 c = (t.v[0] + t.v[1] + t.v[2]) / 3.0, n = b.triangle_normals[f];
      const double area = 0.5 * glm::length(b.triangle_cross[f]);
      (crossings(b, c + n * step, n, reach, step) % 2 ? inward : outward) += area;
    }
    if (!(inward > 2 * outward)) continue;
    ++o.open_turned;
    for (uint32_t i = begin[p]; i < begin[p + 1]; ++i) {
      const uint32_t f = members[i];
      std::swap(b.triangles[f][1], b.triangles[f][2]);
      b.triangle_normals[f] = -b.triangle_normals[f], b.triangle_cross[f] = -b.triangle_cross[f];  // exact: cross(c, b) = -cross(b, c)
      ++turned;
    }
  }
  return turned;
}

}  // namespace kcbp::detail
