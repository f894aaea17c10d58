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
#include "thread_scratch.h"

namespace kcbp::detail {
namespace {

// Measured (python -m kcbp.compare --suite convex, kcbp's own contacts; ball_torus step): 48 and
// 1536 gave the same agreement as these (24 and kMaxLensPoints = 512) at 7% more time, 16 and 256
// lost 0.4% on cylinder-sphere.
constexpr size_t kMaxCandidates = 24;        // distinct directions tried per patch
constexpr double kSameDirection = 0.99996;   // cos 0.5 deg: candidates closer than this are one
// Measured on the ball on the torus ring and the bowl stack: 0.02, 0.05 and 0.1 rest the same.
constexpr double kKeepWidth = 0.05;
constexpr double kNearDirection = 0.5;       // cos 60 deg: how far a remembered normal may lie from the choice

// The lens (structure of arrays) and its extent along a direction, four independent min/max
// chains so the loop is not one long dependency; a block of points at a time, then the
// early exit: a candidate that cannot beat the best so far stops (the choice is the same).
struct Lens {
  std::vector<double> x, y, z;
  size_t size() const { return x.size(); }
};

double width_along(const glm::dvec3& n, const Lens& lens, double give_up = INFINITY) {
  constexpr size_t kBlock = 64;
  double lo[4] = {INFINITY, INFINITY, INFINITY, INFINITY}, hi[4] = {-INFINITY, -INFINITY, -INFINITY, -INFINITY};
  const size_t count = lens.size();
  const double *px = lens.x.data(), *py = lens.y.data(), *pz = lens.z.data();
  size_t i = 0;
  while (i < count) {
    const size_t end = std::min(count, i + kBlock);
    for (; i + 4 <= end; i += 4)
      for (int l = 0; l < 4; ++l) {
        const double s = n.x * px[i + l] + n.y * py[i + l] + n.z * pz[i + l];
        lo[l] = std::min(lo[l], s), hi[l] = std::max(hi[l], s);
      }
    for (; i < end; ++i) {
      const double s = n.x * px[i] + n.y * py[i] + n.z * pz[i];
      lo[0] = std::min(lo[0], s), hi[0] = std::max(hi[0], s);
    }
    const double w = std::max({hi[0], hi[1], hi[2], hi[3]}) - std::min({lo[0], lo[1], lo[2], lo[3]});
    if (w > give_up) return w;
  }
  return std::max({hi[0], hi[1], hi[2], hi[3]}) - std::min({lo[0], lo[1], lo[2], lo[3]});
}

struct Weighted {  // a candidate direction and the intersection curve length it carries
  double w;
  uint32_t order;  // its place in the patch: ties keep patch order
  glm::dvec3 n;
};

struct NormalScratch {
  Lens lens;
  std::vector<Weighted> weighted;
  std::vector<glm::dvec3> candidates;  // kept with its capacity: no allocation per patch
};

}  // namespace

glm::dvec3 thinnest_direction(const MeshBvh& a, const std::vector<IntersectPair>& pairs, const PairGeometry& geometry,
                              const std::vector<uint32_t>& patch, const std::vector<glm::dvec3>& lens_in,
                              const glm::dvec3& fallback, double* out_width, const std::vector<glm::dvec3>& remembered) {
  NormalScratch& scratch = thread_scratch<NormalScratch>();  // per thread: queries run concurrently
  Lens& lens = scratch.lens;
  lens.x.clear(), lens.y.clear(), lens.z.clear();
  for (const glm::dvec3& p : lens_in) lens.x.push_back(p.x), lens.y.push_back(p.y), lens.z.push_back(p.z);  // subsampled by the caller
  // Candidates by the length of intersection curve they carry, longest first (ties in patch
  // order): the faces that dominate the contact are tried before the cap cuts the list. Only
  // the head of that order is needed, so it is sorted a window at a time.
  std::vector<Weighted>& weighted = scratch.weighted;
  // Written by index into a vector sized once (push_back's growth path kept it out of line: 4%
  // of a ring contact's query).
  weighted.resize(2 * patch.size());
  uint32_t count = 0;
  for (uint32_t pi : patch) {
    const double w = geometry.length[pi];
    const glm::dvec3& na = a.triangle_normals[pairs[pi].ta];
    const glm::dvec3 nb = -geometry.normal_b[pi];
    if (na != glm::dvec3(0.0)) weighted[count] = {w, count, na}, ++count;
    if (nb != glm::dvec3(0.0)) weighted[count] = {w, count, nb}, ++count;
  }
  weighted.resize(count);
  auto longer = [](const Weighted& x, const Weighted& y) { return x.w > y.w || (x.w == y.w && x.order < y.order); };
  std::vector<glm::dvec3>& candidates = scratch.candidates;
  candidates.assign(1, fallback);
  size_t sorted = 0;
  for (size_t i = 0; i < weighted.size() && candidates.size() < kMaxCandidates; ++i) {
    if (i == sorted) {  // the next window of the order: select it (linear), then sort it
      const size_t end = std::min(weighted.size(), sorted + 4 * kMaxCandidates);
      if (end < weighted.size()) std::nth_element(weighted.begin() + sorted, weighted.begin() + end, weighted.end(), longer);
      std::sort(weighted.begin() + sorted, weighted.begin() + end, longer);
      sorted = end;
    }
    const glm::dvec3& n = weighted[i].n;  // a named reference: C++17 lambdas cannot capture bindings
    if (std::none_of(candidates.begin(), candidates.end(), [&](const glm::dvec3& c) { return glm::dot(c, n) > kSameDirection; }))
      candidates.push_back(n);
  }
  glm::dvec3 best = fallback;
  double best_width = width_along(fallback, lens);
  for (size_t i = 1; i < candidates.size(); ++i) {
    const double w = width_along(candidates[i], lens, best_width);
    if (w < best_width) best_width = w, best = candidates[i];  // strict: the mean normal wins ties
  }
  // Hysteresis: a normal the pair's last contacts had keeps its place while the lens along it is
  // within kKeepWidth of the thinnest (the thinnest of those). Two face normals of a resting
  // patch about as thin otherwise alternate from step to step, and the object rocks (a ball on a
  // torus ring: one patch's normal switched by 25 degrees every few steps). The depths, measured
  // along the normal, then come out at most that much deeper. Only a unit normal within 60
  // degrees of the choice: the width along -n is the width along n, and a normal remembered from
  // a patch on the other side (a plate pinched between two fingers) must not turn this one round.
  if (!remembered.empty() && lens.size() > 0) {
    const double limit = best_width * (1 + kKeepWidth);
    const glm::dvec3* keep = nullptr;
    double keep_width = INFINITY;
    for (const glm::dvec3& r : remembered) {
      if (glm::dot(r, best) > kSameDirection) {  // the choice already
        keep = nullptr;
        break;
      }
      if (!(std::abs(glm::dot(r, r) - 1) < 1e-9 && glm::dot(r, best) > kNearDirection)) continue;
      const double w = width_along(r, lens, std::min(limit, keep_width));
      if (w <= limit && w < keep_width) keep = &r, keep_width = w;
    }
    if (keep) best = *keep, best_width = keep_width;
  }
  *out_width = lens.size() == 0 ? 0.0 : best_width;
  return best;
}

}  // namespace kcbp::detail
