// Shared by the mesh-mesh and mesh-primitive queries: the motion bound and skin policy of a
// CandidateCache (kcbp/collide.h). Not installed.
#pragma once
#include <algorithm>
#include <cmath>
#include <cstddef>

#include <glm/geometric.hpp>
#include <glm/mat3x3.hpp>
#include <glm/vec3.hpp>

#include "kcbp/collide.h"

namespace kcbp::detail {

// How far from rotation matrix r is: |r^T r - I|_F, which bounds r's spectral distance to the
// nearest orthogonal matrix (its singular values s satisfy |s - 1| <= |s^2 - 1|).
inline double rotation_error(const glm::dmat3& r) {
  double e2 = 0;
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) {
      const double g = glm::dot(r[i], r[j]) - (i == j ? 1.0 : 0.0);
      e2 += g * g;
    }
  return std::sqrt(e2);
}

// How far B's points have moved relative to A from one relative pose to another: for every x
// of B with |x| <= reach, |(R1 - R0) x + (t1 - t0)| <= s reach + |t1 - t0|, s the largest
// singular value of R1 - R0. For two rotations s = |R1 - R0|_F / sqrt(2) (R0^T R1 turns by some
// angle a about some axis, and R1 - R0 has singular values 2 sin(a/2), 2 sin(a/2) and 0), where
// the Frobenius norm alone overstated a rotation's motion by sqrt(2) and so remade lists and
// certificates early (measured: bowl_stack's lists were remade for rotations mostly). Poses are
// rotations to rounding, or to is_rotation's 1e-6: within e0, e1 (rotation_error) of exact ones
// Q0, Q1, so s <= |Q1 - Q0|_F / sqrt(2) + e0 + e1 <= |R1 - R0|_F / sqrt(2) + (1 + sqrt(3/2)) (e0 + e1).
// NaN for a NaN pose (then no comparison holds).
inline double motion_bound(double reach, const glm::dmat3& r0, const glm::dvec3& t0, const glm::dmat3& r1, const glm::dvec3& t1) {
  double r2 = 0;
  for (int c = 0; c < 3; ++c) {
    const glm::dvec3 dc = r1[c] - r0[c];
    r2 += glm::dot(dc, dc);
  }
  const double s = std::sqrt(r2 * 0.5) + 2.25 * (rotation_error(r0) + rotation_error(r1));
  return s * reach + glm::length(t1 - t0);
}

// The skin of a new list from the motion per query and the size of the smaller shape: a
// thousandth of that size (a resting pair keeps its list for good; kMinSkinApart for one apart), or three times the motion
// per query (a moving pair makes a new list every few queries instead of every query); 0, no
// list at all, beyond kMaxSkin of the size: a pair that fast lists nearly everything it may meet,
// and making and re-testing that list costs more than plain queries.
// Measured (kcbp_bench_scenes, step kcbp/hull at kMinSkin 1e-3 / 3e-4 / 1e-4): ball_torus 28 / 28
// / 31, bowl_stack 16 / 17 / 22, nut_bolt 142 / 133 / 134, peg_in_hole 1.6 / 1.4 / 1.6.
constexpr double kMinSkin = 1e-3;
// kMaxSkin measured on the first 250 steps (falling into contact) at 0.05 / 0.01: peg_in_hole
// 133 / 72 us a step (78 without lists), bowl_stack 508 / 440 (1166), ball_torus 156 / 152 (230);
// the settled steps after them do not change.
constexpr double kMaxSkin = 0.01;
inline double skin_for(double size, double motion_per_query) {
  const double s = std::max(kMinSkin * size, 3 * motion_per_query);
  if (!std::isfinite(s)) return kMinSkin * size;
  return s <= kMaxSkin * size ? s : 0.0;
}

// A list made with a skin this many times what the pair's motion now asks for is remade: it
// holds many more candidates than a new traversal reaches (a pair that slowed down or came to rest).
constexpr double kOversizedSkin = 4.0;

// The skin of an outer list (CandidateCache::outer): kOuterSkin times the skin of a slow pair's
// list (kMinSkin of the size), so that several lists are cut from it. Not more for faster pairs:
// the bowls of bowl_stack falling into each other (skins of 1-2 mm) made outer lists of 200k
// pairs from 100k node tests, and their settling took 5-9% more instructions than with none.
constexpr double kOuterSkin = 4.0;
inline double outer_skin_for(double size) { return kOuterSkin * kMinSkin * size; }

constexpr size_t kMaxCachedCandidates = size_t(1) << 20;  // 8 MiB; beyond it the query keeps no list

// A query's use of its cache at relative pose (r, t): the list, when it still holds for this
// pair (`this_pair`: the caller's identity check) and the pose has moved less than its skin; else
// the cache is emptied and readied for a new list at this pose, with the skin its motion per
// query asks for (0: make none). reach bounds |x| over the moving shape's points; size is the
// smaller shape's.
struct CacheUse {
  bool from_list = false;
  double motion = 0;  // since the list was made (from_list only)
  double step = 0;    // since the pair's last query that used the cache (from_list only)
  bool lasting = false;  // the list's skin holds kLastingQueries queries at the pair's motion per query
};

// A list this many queries long at the pair's pace is worth measuring its near pairs for
// (collide_mesh.cc, run_candidates); a list of a moving pair, remade every few queries, is not.
constexpr double kLastingQueries = 10;
inline CacheUse use_cache(CandidateCache& cache, bool this_pair, double reach, double size, const glm::dmat3& r, const glm::dvec3& t) {
  const bool same = this_pair && cache.valid;
  const double motion = same ? motion_bound(reach, cache.rotation, cache.translation, r, t) : 0.0;
  const double step = this_pair && cache.tracked ? motion_bound(reach, cache.last_rotation, cache.last_translation, r, t) : 0.0;
  const double skin = skin_for(size, step);
  cache.last_rotation = r, cache.last_translation = t, cache.tracked = true;
  if (same && motion <= cache.skin && cache.skin <= kOversizedSkin * skin) return {true, motion, step, cache.skin >= kLastingQueries * step};
  cache.clear();
  cache.rotation = r, cache.translation = t, cache.skin = skin;
  return {false, 0.0, false};
}

// After a query made the cache's list (with cache.skin > 0), or made none (skin 0).
inline void list_made(CandidateCache& cache) {
  cache.valid = cache.skin > 0 && cache.candidates.size() <= kMaxCachedCandidates;
  if (!cache.valid) cache.clear();
}

}  // namespace kcbp::detail
