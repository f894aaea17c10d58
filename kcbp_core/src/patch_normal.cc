// The normal of a penetration patch: the direction along which the local intersection of the two
// meshes (the "lens": A's vertices inside B, B's vertices inside A and the points where the
// surfaces cross) is thinnest, among the face normals of the patch's cut triangles (A's outward,
// B's inward, so every candidate points from A to B) and the caller's mean normal.
//
// For two convex shapes in shallow contact the lens is the intersection volume, and its thinnest
// face-normal direction approaches the minimum translation that MuJoCo's EPA reports for convex
// pairs, where a curve-weighted mean of face normals blends the faces of an edge or a corner.
// The thickness is also the patch's depth where no vertex is inside (two large faces crossing),
// where rays from inside vertices have nothing to measure.
//
// Tried and dropped (measured with python -m kcbp.compare --suite convex and sim_tests): a
// separating-axis test on the two sides' local parts with edge-edge axes. It fits boxes better
// (box-box agreement 91% against 64%) but its overlap is meaningless on non-convex patches: a
// ball seated in a torus ring tilted by up to 8 degrees from step to step and gained energy.
#include <algorithm>
#include <cmath>

#include <glm/geometric.hpp>

#include "collide_internal.h"

namespace kcbp::detail {
namespace {

constexpr size_t kMaxCandidates = 48;        // distinct directions tried per patch
constexpr size_t kMaxLensPoints = 1536;      // lens points measured per direction (evenly subsampled)
constexpr double kSameDirection = 0.99996;   // cos 0.5 deg: candidates closer than this are one

// The lens's extent along n, or any value above `give_up` once the extent is known to exceed it:
// a candidate that cannot beat the best so far stops early (the choice is the same).
double width_along(const glm::dvec3& n, const std::vector<glm::dvec3>& lens, double give_up = INFINITY) {
  double lo = INFINITY, hi = -INFINITY;
  for (const auto& x : lens) {
    const double s = glm::dot(n, x);
    lo = std::min(lo, s), hi = std::max(hi, s);
    if (hi - lo > give_up) return hi - lo;
  }
  return hi - lo;
}

}  // namespace

glm::dvec3 thinnest_direction(const MeshBvh& a, const MeshBvh& b, const RelativePose& f, const std::vector<IntersectPair>& pairs,
                              const std::vector<uint32_t>& patch, const std::vector<glm::dvec3>& lens_in,
                              const glm::dvec3& fallback, double* out_width) {
  std::vector<glm::dvec3> lens;
  const size_t stride = std::max<size_t>(1, lens_in.size() / kMaxLensPoints);
  for (size_t i = 0; i < lens_in.size(); i += stride) lens.push_back(lens_in[i]);
  // Candidates by the length of intersection curve they carry, longest first: the faces that
  // dominate the contact are tried before the cap cuts the list.
  std::vector<std::pair<double, glm::dvec3>> weighted;
  weighted.reserve(2 * patch.size());
  for (uint32_t pi : patch) {
    const IntersectPair& p = pairs[pi];
    const double w = glm::length(p.q - p.p);
    const glm::dvec3 na = a.triangle_normals[p.ta], nb = -(f.rotation * b.triangle_normals[p.tb]);
    if (na != glm::dvec3(0.0)) weighted.push_back({w, na});
    if (nb != glm::dvec3(0.0)) weighted.push_back({w, nb});
  }
  std::stable_sort(weighted.begin(), weighted.end(), [](const auto& x, const auto& y) { return x.first > y.first; });
  std::vector<glm::dvec3> candidates = {fallback};
  for (const auto& entry : weighted) {
    const glm::dvec3& n = entry.second;  // a named reference: C++17 lambdas cannot capture bindings
    if (candidates.size() >= kMaxCandidates) break;
    if (std::none_of(candidates.begin(), candidates.end(), [&](const glm::dvec3& c) { return glm::dot(c, n) > kSameDirection; }))
      candidates.push_back(n);
  }
  glm::dvec3 best = fallback;
  double best_width = width_along(fallback, lens);
  for (size_t i = 1; i < candidates.size(); ++i) {
    const double w = width_along(candidates[i], lens, best_width);
    if (w < best_width) best_width = w, best = candidates[i];  // strict: the mean normal wins ties
  }
  *out_width = lens.empty() ? 0.0 : best_width;
  return best;
}

}  // namespace kcbp::detail
