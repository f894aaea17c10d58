// Building a k-CBP (k-sided convex bounding polyhedron) of a point set, after the thesis
// "凸包围多面体生成算法及应用" (2015), chapter 2:
//   1. approximate inner hull from grid extremes (approx_hull.h),
//   2. k normals: the `keep` largest hull faces plus area-weighted spherical k-means (normals.h),
//   3. optional refinement: normals moved down the volume gradient (see refine_normals),
//   4. support points along every normal in one pass over the input (support_search.h),
//   5. half-space intersection through the dual mapping (halfspace.h).
#pragma once
#include <string>
#include <vector>

#include <glm/vec3.hpp>

#include "kcbp/normals.h"
#include "kcbp/polytope.h"
#include "kcbp/support_search.h"

namespace kcbp {

struct BuildOptions {
  int k = 26;          // planes, in [4, 1024]
  int keep = -1;       // the thesis's a: largest hull faces kept as normals; -1 picks min(6, k / 4)
  int grid = 10;       // the thesis's xi: grid cells per side, >= 1
  int refine_iterations = 40;  // volume-descent steps on the normals; 0 is the thesis's method
  KmeansOptions kmeans;
  const SupportSearch* search = nullptr;  // nullptr: the fast CPU search
};

struct BuildTimings {
  double approx_hull_ms = 0, kmeans_ms = 0, refine_ms = 0, search_ms = 0, intersect_ms = 0;
  double total_ms() const { return approx_hull_ms + kmeans_ms + refine_ms + search_ms + intersect_ms; }
};

struct BuildResult {
  Polytope polytope;
  BuildTimings timings;
  KmeansStatus kmeans;
  int approx_hull_faces = 0;
};

// Throws InputError for bad options (naming the option and value) or a point set with no volume
// (`what` names the input, e.g. the file).
void check_build_options(const BuildOptions& options);
BuildResult build_kcbp(const std::vector<glm::dvec3>& points, const BuildOptions& options,
                       const std::string& what = "point set");

// Steps 1-3 alone: the k normals, without the support search, the intersection and the k-DOP's
// competition (a BVH, whose node volumes are boxes clipped by its mesh's normals, needs no more:
// measured, the same node tests per query for 10-35% less build time; kcbp_bench_collide).
std::vector<glm::dvec3> kcbp_normals(const std::vector<glm::dvec3>& points, const BuildOptions& options,
                                     const std::string& what = "point set");

// The baselines, with the same search and intersection: a k-DOP (k in 6, 14, 18, 26), and the
// equal-area normals of the sphere partition without clustering.
BuildResult build_kdop(const std::vector<glm::dvec3>& points, int k, const std::string& what = "point set",
                       const SupportSearch* search = nullptr);
BuildResult build_equal_area(const std::vector<glm::dvec3>& points, int k, const std::string& what = "point set",
                             const SupportSearch* search = nullptr);

// A polytope from given normals: support search then intersection. normals must be unit.
BuildResult build_from_normals(const std::vector<glm::dvec3>& points, std::vector<glm::dvec3> normals,
                               const SupportSearch* search, const std::string& what);

// Points that span no volume (fewer than 4 affinely independent) or are not finite: InputError.
void check_point_set(const std::vector<glm::dvec3>& points, const std::string& what);

}  // namespace kcbp
