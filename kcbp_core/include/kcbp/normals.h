// Choosing the k face normals of a k-CBP (thesis section 2.1): keep the `keep` largest faces of
// the approximate hull, seed the other centres from the equal-area partition, then run
// area-weighted spherical k-means under cosine similarity (eq. 2-2) over the hull's faces.
#pragma once
#include <vector>

#include <glm/vec3.hpp>

#include "kcbp/hull.h"

namespace kcbp {

struct KmeansOptions {
  int max_iterations = 100;
  double tolerance = 1e-12;  // stop when no centre moves by more than this (1 - cos)
};

struct KmeansStatus {
  int iterations = 0;
  int empty_clusters_reseeded = 0;
  bool converged = false;
};

// k >= 4, 0 <= keep <= k. Deterministic for a given input.
std::vector<glm::dvec3> cluster_normals(const std::vector<HullFace>& faces, int k, int keep,
                                        const KmeansOptions& options, KmeansStatus* out_status = nullptr);

}  // namespace kcbp
